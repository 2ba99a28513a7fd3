//! Materials whose directional reflectance is a function file or a data file (Radiance
//! m_brdf.c): `BRTDfunc` (m_brdf: reflected and transmitted colours as expressions,
//! diffuse parts as numbers, the bidirectional part as up to three functions of the
//! source direction) and `plasfunc`, `metfunc`, `transfunc`, `plasdata`, `metdata`,
//! `transdata` (m_brdf2: plastic-, metal- and trans-like materials whose non-diffuse part
//! toward light sources is a function or interpolated data). As in Radiance, the function
//! is used for the direct component only; indirect specular light is not sampled.

use crate::datafile::DataArray;
use crate::geometry::FTINY;
use crate::material::{is_flat_hit, modifier_of, texture_facing, Modifier};
use crate::patterns::{build_ctx, FuncCtx, FuncEnv, FuncXf};
use crate::ray::{bright, rtype, Color, Ray};
use crate::renderer::Tracer;
use crate::scene_input::Primitive;
use glam::DVec3;
use rad_expr::Evaluator;
use std::cell::RefCell;
use std::f64::consts::PI;
use std::sync::Arc;

/// How the three BRTD function arguments map to functions (m_brdf.c dirbrdf's special
/// cases: "0" is zero, a repeated name reuses the earlier channel).
#[derive(Debug, Clone, Copy)]
enum Channel {
    Zero,
    Func(usize),
    Same(usize),
}

/// BRTDfunc.
pub struct BrtdFunc {
    ctx: FuncCtx,
    channels: [Channel; 3],
    /// rdf gdf bdf (front), rdb gdb bdb (back), rdt gdt bdt.
    front: Color,
    back: Color,
    tdiff: Color,
    /// m_brdf calls direct() when the first BRTD function argument does not start with '0'.
    brtd_direct: bool,
    /// 6.0a's istransp(): a BRTDfunc is transparent when any of its specular
    /// transmission expressions (string arguments 4 to 6) is not "0".
    transparent: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FuncKind {
    Plastic,
    Metal,
    Trans,
}

/// plasfunc, metfunc, transfunc, plasdata, metdata, transdata.
pub struct FuncMat {
    kind: FuncKind,
    ctx: FuncCtx,
    data: Option<Arc<DataArray>>,
    color: Color,
    rspec: f64,
    trans: f64,
    tspec: f64,
}

/// The state of one shading (BRDFDAT).
struct BrdfDat {
    mcolor: Color,
    rdiff: Color,
    tdiff: Color,
    rspec: f64,
    trans: f64,
    tspec: f64,
    pnorm: DVec3,
}

/// Build one of the m_brdf.c materials, or None if `p` is not one.
pub fn build(p: &Primitive, env: &mut FuncEnv) -> Option<Result<Box<dyn Modifier>, String>> {
    let kind = match p.kind.as_str() {
        "BRTDfunc" => return Some(build_brtd(p, env)),
        "plasfunc" | "plasdata" => FuncKind::Plastic,
        "metfunc" | "metdata" => FuncKind::Metal,
        "transfunc" | "transdata" => FuncKind::Trans,
        _ => return None,
    };
    let hasdata = p.kind.ends_with("data");
    Some((|| -> Result<Box<dyn Modifier>, String> {
        let nsmin = if hasdata { 4 } else { 2 };
        let nfmin = if kind == FuncKind::Trans { 6 } else { 4 };
        if p.sargs.len() < nsmin || p.rargs.len() < nfmin {
            return Err(format!(
                "bad # arguments ({} string and {} real given, at least {nsmin} and {nfmin} expected)",
                p.sargs.len(),
                p.rargs.len()
            ));
        }
        let (ctx, data) = if hasdata {
            let data = env.data_array(&p.sargs[1])?;
            let nd = data.dimensions();
            if p.sargs.len() < 3 + nd {
                return Err(format!(
                    "bad # arguments ({} coordinate functions needed for \"{}\")",
                    nd, p.sargs[1]
                ));
            }
            let mut funcs = vec![0];
            funcs.extend(3..3 + nd);
            (build_ctx(p, env, 2, &[], &funcs)?, Some(data))
        } else {
            (build_ctx(p, env, 1, &[], &[0])?, None)
        };
        let rspec = p.rargs[3];
        let (trans, tspec) = if kind == FuncKind::Trans {
            let trans = p.rargs[4] * (1.0 - rspec);
            (trans, trans * p.rargs[5])
        } else {
            (0.0, 0.0)
        };
        Ok(Box::new(FuncMat {
            kind,
            ctx,
            data,
            color: Color::new(p.rargs[0], p.rargs[1], p.rargs[2]),
            rspec,
            trans,
            tspec,
        }))
    })())
}

fn build_brtd(p: &Primitive, env: &mut FuncEnv) -> Result<Box<dyn Modifier>, String> {
    if p.sargs.len() < 10 || p.rargs.len() < 9 {
        return Err(format!(
            "bad # arguments ({} string and {} real given, at least 10 and 9 expected)",
            p.sargs.len(),
            p.rargs.len()
        ));
    }
    let s = &p.sargs;
    let mut channels = [Channel::Zero; 3];
    let mut funcs = Vec::new();
    for i in 0..3 {
        let name = &s[6 + i];
        channels[i] = if name == "0" {
            Channel::Zero
        } else if let Some(j) = (0..i).find(|&j| s[6 + j] == *name) {
            Channel::Same(j)
        } else {
            funcs.push(6 + i);
            Channel::Func(funcs.len() - 1)
        };
    }
    let ctx = build_ctx(p, env, 9, &[0, 1, 2, 3, 4, 5], &funcs)?;
    let a = &p.rargs;
    Ok(Box::new(BrtdFunc {
        ctx,
        channels,
        front: Color::new(a[0], a[1], a[2]),
        back: Color::new(a[3], a[4], a[5]),
        tdiff: Color::new(a[6], a[7], a[8]),
        brtd_direct: !s[6].starts_with('0'),
        transparent: s[3..6].iter().any(|e| e != "0"),
    }))
}

impl BrdfDat {
    /// The diffuse part of dirbrdf() and whether the non-diffuse part applies.
    fn diffuse(&self, ldot: f64, omega: f64) -> Option<(Color, bool)> {
        if (-FTINY..=FTINY).contains(&ldot) {
            return None;
        }
        if if ldot < 0.0 {
            self.trans <= FTINY
        } else {
            self.trans >= 1.0 - FTINY
        } {
            return None;
        }
        let c = if ldot > 0.0 {
            self.rdiff * (ldot * omega / PI)
        } else {
            self.tdiff * (-ldot * omega / PI)
        };
        let spec = if ldot > 0.0 {
            self.rspec > FTINY
        } else {
            self.tspec > FTINY
        };
        Some((c, spec))
    }
}

/// Radiance dirbrdf(): the diffuse part toward a source and, where the non-diffuse part
/// applies, `brdf`'s value for the source direction in function space and the solid angle
/// (the four function arguments), coloured by the material for `colour_refl` (metfunc,
/// metdata) or `colour_trans` (transfunc, transdata).
#[allow(clippy::too_many_arguments)]
fn dirbrdf(
    nd: &BrdfDat,
    fxf: &FuncXf,
    ev: &RefCell<Evaluator>,
    ldir: DVec3,
    omega: f64,
    colour_refl: bool,
    colour_trans: bool,
    brdf: impl FnOnce(&mut Evaluator, &[f64; 4]) -> Option<Color>,
) -> Color {
    let ldot = nd.pnorm.dot(ldir);
    let Some((cval, spec)) = nd.diffuse(ldot, omega) else {
        return Color::ZERO;
    };
    if !spec {
        return cval;
    }
    let l = fxf.dir(ldir);
    let Some(mut ctmp) = brdf(&mut ev.borrow_mut(), &[l.x, l.y, l.z, omega]) else {
        return cval;
    };
    if bright(ctmp) <= FTINY {
        return cval;
    }
    if ldot > 0.0 {
        if colour_refl {
            ctmp *= nd.mcolor;
        }
        cval + ctmp * (ldot * omega * nd.rspec)
    } else {
        if colour_trans {
            ctmp *= nd.mcolor;
        }
        cval + ctmp * (-ldot * omega * nd.tspec)
    }
}

impl BrtdFunc {
    /// The colour of expressions `first..first + 3` (the reflected or transmitted ray's
    /// coefficient); None after an evaluation error (Radiance's "compute error").
    fn colour(
        &self,
        t: &mut Tracer,
        r: &Ray,
        brdf: Option<(DVec3, f64, Color)>,
        first: usize,
    ) -> Option<Color> {
        self.ctx
            .with_context(t, r, brdf, |ev| {
                let mut c = [0.0; 3];
                for (o, &x) in c.iter_mut().zip(&self.ctx.exprs[first..first + 3]) {
                    *o = ev.eval_expr(x).ok()?;
                }
                Some(Color::from_array(c))
            })
            .flatten()
    }

    /// The BRTD functions' colour toward a source (dirbrdf's MAT_BRTDF case), before the
    /// cosine and solid angle; None after an evaluation error.
    fn brtd(&self, ev: &mut Evaluator, args: &[f64; 4]) -> Option<Color> {
        let mut c = [0.0; 3];
        for i in 0..3 {
            c[i] = match self.channels[i] {
                Channel::Zero => 0.0,
                Channel::Same(j) => c[j],
                Channel::Func(k) => ev.call(self.ctx.funcs[k], args).ok()?,
            };
        }
        Some(Color::from_array(c))
    }
}

impl Modifier for BrtdFunc {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        let mut nd = BrdfDat {
            mcolor: Color::ONE,
            rdiff: if r.rod > 0.0 { self.front } else { self.back },
            tdiff: self.tdiff,
            // m_brdf's dummy values
            rspec: 1.0,
            trans: 0.5,
            tspec: 1.0,
            pnorm: r.ron,
        };
        let omod = modifier_of(t, this);
        t.raytexture(r, omod);
        let hastexture = r.pert.dot(r.pert) > FTINY * FTINY;
        let mut pdot = r.rod;
        if hastexture {
            let (n, d) = r.perturbed_normal();
            nd.pnorm = n;
            pdot = d;
        }
        let hitfront = r.rod >= 0.0;
        if !hitfront {
            pdot = -pdot;
            nd.pnorm = -nd.pnorm;
            r.pert = -r.pert;
        }
        nd.mcolor = r.pcol;
        nd.rdiff *= nd.mcolor;
        nd.tdiff *= nd.mcolor;
        let hasrefl = bright(nd.rdiff) > FTINY;
        let hastrans = bright(nd.tdiff) > FTINY;
        let brdf = Some((nd.pnorm, pdot, nd.mcolor));
        // transmitted ray
        if let Some(coef) = self.colour(t, r, brdf, 3) {
            if let Ok(mut sr) = t.spawn(r, rtype::TRANS, Some(coef)) {
                sr.dir = r.dir;
                if hastexture
                    && r.crtype & (rtype::SHADOW | rtype::AMBIENT) == 0
                    && !crate::material::uses_phong_smoothing(t, r)
                {
                    let d = r.dir - r.pert;
                    if d.length() > 0.0 {
                        sr.dir = d.normalize();
                    }
                }
                t.rayvalue(&mut sr);
                sr.rcol *= sr.rcoef;
                r.rcol += sr.rcol;
                if (!hastexture || r.crtype & (rtype::SHADOW | rtype::AMBIENT) != 0)
                    && nd.tspec > bright(nd.tdiff) + bright(nd.rdiff)
                {
                    r.rxt = r.rot + sr.distance();
                }
            }
        }
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        // reflected ray
        if let Some(coef) = self.colour(t, r, brdf, 0) {
            if let Ok(mut sr) = t.spawn(r, rtype::REFLECTED, Some(coef)) {
                sr.dir = r.dir + nd.pnorm * (2.0 * pdot);
                let l2 = sr.dir.length_squared();
                if (l2 - 1.0).abs() > FTINY {
                    sr.dir /= l2.sqrt();
                }
                t.rayvalue(&mut sr);
                sr.rcol *= sr.rcoef;
                r.mcol = sr.rcol;
                r.rcol += sr.rcol;
                r.rmt = r.rot;
                if is_flat_hit(t, r) && (!hastexture || r.crtype & rtype::AMBIENT != 0) {
                    r.rmt += sr.distance();
                }
            }
        }
        // (6.0a's m_brdf.c turns no surface over: a normal against the surface's, as
        // the reflection's of a back-side hit, asks the ambient code for the hemisphere
        // behind, with transmitted ambient rays)
        if hasrefl {
            let mut ctmp = nd.rdiff;
            t.mult_ambient(&mut ctmp, r, nd.pnorm);
            r.rcol += ctmp;
        }
        if hastrans {
            let mut ctmp = nd.tdiff;
            t.mult_ambient(&mut ctmp, r, -nd.pnorm);
            r.rcol += ctmp;
        }
        if hasrefl || hastrans || self.brtd_direct {
            let fxf = self.ctx.func_xf_at(t, r);
            self.ctx.with_spare_context(t, r, brdf, |t, r, ev| {
                t.direct(r, &|l, om| {
                    dirbrdf(&nd, &fxf, ev, l, om, false, false, |e, a| self.brtd(e, a))
                });
            });
        }
        true
    }
    fn is_transparent(&self) -> bool {
        self.transparent
    }
    fn diffuse_reflectance(&self) -> Color {
        self.front
    }
}

impl FuncMat {
    /// The function's (or data's) grey value toward a source (dirbrdf's *func and *data
    /// cases), before the colour, cosine and solid angle; None after an evaluation error.
    fn brdf(&self, ev: &mut Evaluator, args: &[f64; 4]) -> Option<Color> {
        let v = match &self.data {
            None => ev.call(self.ctx.funcs[0], args).ok()?,
            Some(d) => {
                let mut pt = [0.0; crate::datafile::MAX_DIMENSIONS];
                for i in 0..d.dimensions() {
                    pt[i] = ev.call(self.ctx.funcs[1 + i], args).ok()?;
                }
                let v = d.value(&pt);
                ev.call(self.ctx.funcs[0], &[v, args[0], args[1], args[2], args[3]])
                    .ok()?
            }
        };
        Some(Color::splat(v))
    }
}

impl Modifier for FuncMat {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        // m_brdf2: these materials are always opaque to shadow rays
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        if !texture_facing(t, this, r) {
            return true;
        }
        let (pnorm, pdot) = r.perturbed_normal();
        let mcolor = self.color * r.pcol;
        let rdiff = 1.0 - self.trans - self.rspec;
        let tdiff = self.trans - self.tspec;
        let nd = BrdfDat {
            mcolor,
            rdiff: mcolor * rdiff,
            tdiff: mcolor * tdiff,
            rspec: self.rspec,
            trans: self.trans,
            tspec: self.tspec,
            pnorm,
        };
        if nd.trans < 1.0 - FTINY {
            let mut ctmp = mcolor * (1.0 - nd.trans);
            t.mult_ambient(&mut ctmp, r, pnorm);
            r.rcol += ctmp;
        }
        if nd.trans > FTINY {
            let mut ctmp = mcolor * nd.trans;
            t.mult_ambient(&mut ctmp, r, -pnorm);
            r.rcol += ctmp;
        }
        let fxf = self.ctx.func_xf_at(t, r);
        self.ctx
            .with_spare_context(t, r, Some((pnorm, pdot, mcolor)), |t, r, ev| {
                t.direct(r, &|l, om| {
                    let (cr, ct) = (self.kind == FuncKind::Metal, self.kind == FuncKind::Trans);
                    dirbrdf(&nd, &fxf, ev, l, om, cr, ct, |e, a| self.brdf(e, a))
                });
            });
        true
    }
    fn is_transparent(&self) -> bool {
        false
    }
    fn diffuse_reflectance(&self) -> Color {
        self.color * (1.0 - self.rspec) * (1.0 - self.trans)
    }
}
