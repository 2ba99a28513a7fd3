//! Materials, patterns, textures and mixtures: each is a value behind the one narrow
//! [`Modifier`] interface. A material reads the hit from the ray and asks the integrator
//! ([`Tracer`]) for child rays, the direct component and the ambient value; it never
//! touches geometry or the BVH. The formulas are those of Radiance's normal.c (plastic,
//! metal, trans), aniso.c (plastic2, metal2, trans2), ashikhmin.c (ashik2), m_mirror.c,
//! glass.c, dielectric.c, m_clip.c (antimatter) and source.c's m_light (light, illum,
//! glow, spotlight). [`build`] also makes the modifiers of the neighbouring modules:
//! function and data patterns ([`crate::patterns`], [`crate::datapatterns`]), the
//! m_brdf.c materials ([`crate::brdf`]), text ([`crate::text`]) and mist ([`crate::mist`]).

use crate::geometry::FTINY;
use crate::ray::{bright, intens, rtype, Color, HitObj, Ray};
use crate::renderer::Tracer;
use crate::scene::{ObjKind, OVOID};
use crate::scene_input::Primitive;
use crate::source::{LightKind, SVIRTUAL};
use glam::DVec3;
use std::f64::consts::PI;

/// A scene modifier (material, pattern, texture, mixture): Radiance's `ofun[].funp`.
pub trait Modifier: Send + Sync {
    /// Shade `r` as object `this` (its index, for the modifier chain). A material returns
    /// true when it has shaded the ray; patterns and textures modify `r.pcol`/`r.pert` and
    /// return false.
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool;
    /// A material (ends a modifier chain).
    fn is_material(&self) -> bool {
        true
    }
    fn is_mixture(&self) -> bool {
        false
    }
    fn is_antimatter(&self) -> bool {
        false
    }
    /// Radiance istransp(): lets light through (for coincident-surface priority and -i).
    fn is_transparent(&self) -> bool {
        false
    }
    /// For light-source materials: the kind and the emitted radiance.
    fn light_info(&self) -> Option<(LightKind, Color)> {
        None
    }
    /// An illum with no alternate material (source.c transillum()).
    fn is_transparent_illum(&self) -> bool {
        false
    }
    /// For prism1/prism2: the light-redirecting material, whose projections make
    /// virtual sources (Radiance's VSMATERIAL of m_direct.c).
    fn director(&self) -> Option<&crate::prism::Director> {
        None
    }
    /// Diffuse reflectance seen by the annual-study records (0 if not meaningful).
    fn diffuse_reflectance(&self) -> Color {
        Color::ZERO
    }
}

fn nargs(p: &Primitive, n: usize) -> Result<(), String> {
    if p.rargs.len() != n {
        Err(format!(
            "bad number of real arguments ({} given, {} expected)",
            p.rargs.len(),
            n
        ))
    } else {
        Ok(())
    }
}

fn col(a: &[f64]) -> Color {
    DVec3::new(a[0], a[1], a[2])
}

/// The orientation vector of plastic2, metal2, trans2 and ashik2: three expressions in the
/// modifier's function context, turned by its forward transform (aniso.c getacoords()).
/// Numbers are evaluated once.
pub enum Orientation {
    Fixed(DVec3),
    Func(Box<crate::patterns::FuncCtx>),
}

impl Orientation {
    fn build(p: &Primitive, env: &mut crate::patterns::FuncEnv) -> Result<Orientation, String> {
        if p.sargs.len() < 4 {
            return Err(format!(
                "bad # arguments ({} string arguments given, at least 4 expected)",
                p.sargs.len()
            ));
        }
        let ctx = crate::patterns::build_ctx(p, env, 3, &[0, 1, 2], &[])?;
        let nums: Vec<f64> = p.sargs[..3]
            .iter()
            .filter_map(rad_cli::cnum::flt_value)
            .collect();
        Ok(if nums.len() == 3 {
            Orientation::Fixed(ctx.fwd.vector(DVec3::new(nums[0], nums[1], nums[2])))
        } else {
            Orientation::Func(Box::new(ctx))
        })
    }

    /// The vector at the hit of `r` (zero after an evaluation error, as getacoords() does).
    fn at(&self, t: &mut Tracer, r: &Ray) -> DVec3 {
        match self {
            Orientation::Fixed(v) => *v,
            Orientation::Func(ctx) => {
                let mut u = [0.0; 3];
                if ctx.eval_all(t, r, &mut u) {
                    ctx.fwd.vector(DVec3::from_array(u))
                } else {
                    DVec3::ZERO
                }
            }
        }
    }
}

/// Look for a .cal file along RAYPATH (and the current directory).
pub fn find_cal(name: &str) -> Option<std::path::PathBuf> {
    let p = std::path::Path::new(name);
    if p.is_absolute() || name.starts_with("./") {
        return p.exists().then(|| p.to_path_buf());
    }
    let rp = std::env::var("RAYPATH").unwrap_or_else(|_| ".".into());
    for d in rp.split(':') {
        let c = std::path::Path::new(if d.is_empty() { "." } else { d }).join(name);
        if c.exists() {
            return Some(c);
        }
    }
    None
}

/// Build the modifier for a primitive; `lookup` finds earlier modifiers by name
/// (Radiance lastmod()).
pub fn build(
    p: &Primitive,
    lookup: &dyn Fn(&str) -> Option<i32>,
    funcs: &mut crate::patterns::FuncEnv,
) -> Result<Box<dyn Modifier>, String> {
    if let Some(m) = crate::patterns::build(p, funcs, lookup) {
        return m;
    }
    if let Some(m) = crate::brdf::build(p, funcs) {
        return m;
    }
    if let Some(m) = crate::text::build(p, lookup) {
        return m;
    }
    if p.kind == "mist" {
        return crate::mist::Mist::build(p).map(|m| Box::new(m) as Box<dyn Modifier>);
    }
    let alt = |name: &str| -> Result<i32, String> {
        if name == "void" {
            return Ok(OVOID);
        }
        lookup(name).ok_or_else(|| format!("unknown modifier \"{name}\""))
    };
    Ok(match p.kind.as_str() {
        "plastic" | "metal" => {
            nargs(p, 5)?;
            Box::new(NormalMat {
                kind: if p.kind == "metal" {
                    NormalKind::Metal
                } else {
                    NormalKind::Plastic
                },
                color: col(&p.rargs),
                spec: p.rargs[3],
                rough: p.rargs[4],
                trans: 0.0,
                tspec: 0.0,
            })
        }
        "trans" => {
            nargs(p, 7)?;
            Box::new(NormalMat {
                kind: NormalKind::Trans,
                color: col(&p.rargs),
                spec: p.rargs[3],
                rough: p.rargs[4],
                trans: p.rargs[5],
                tspec: p.rargs[6],
            })
        }
        "plastic2" | "metal2" | "trans2" => {
            let n = if p.kind == "trans2" { 8 } else { 6 };
            nargs(p, n)?;
            if p.rargs[4] <= FTINY || p.rargs[5] <= FTINY {
                return Err("roughness too small".into());
            }
            Box::new(AnisoMat {
                kind: match p.kind.as_str() {
                    "plastic2" => NormalKind::Plastic,
                    "metal2" => NormalKind::Metal,
                    _ => NormalKind::Trans,
                },
                orient: Orientation::build(p, funcs)?,
                color: col(&p.rargs),
                spec: p.rargs[3],
                ualpha: p.rargs[4],
                valpha: p.rargs[5],
                trans: if n == 8 { p.rargs[6] } else { 0.0 },
                tspec: if n == 8 { p.rargs[7] } else { 0.0 },
            })
        }
        "ashik2" => {
            nargs(p, 8)?;
            Box::new(Ashik2 {
                orient: Orientation::build(p, funcs)?,
                dcolor: col(&p.rargs),
                scolor: col(&p.rargs[3..]),
                upow: p.rargs[6],
                vpow: p.rargs[7],
                lobe: LobeByIncidence::from_funcfile(&p.sargs[3])?,
            })
        }
        "mirror" => {
            if p.rargs.len() != 3 || p.sargs.len() > 1 {
                return Err("bad number of arguments".into());
            }
            // 6.0a's m_mirror.c looks the alternate up when shading (lastmod()): a name
            // that is no earlier modifier is no error, the mirror just goes unshaded
            let alt = p.sargs.first().map(|s| match alt(s) {
                Ok(OVOID) => MirrorAlt::Void,
                Ok(m) => MirrorAlt::Modifier(m),
                Err(_) => MirrorAlt::Missing,
            });
            Box::new(Mirror {
                color: col(&p.rargs),
                alt,
            })
        }
        "glass" => {
            if p.rargs.len() != 3 && p.rargs.len() != 4 {
                return Err("bad arguments".into());
            }
            Box::new(Glass {
                color: col(&p.rargs),
                rindex: p.rargs.get(3).copied().unwrap_or(1.52),
            })
        }
        "dielectric" | "interface" => {
            let n = if p.kind == "dielectric" { 5 } else { 8 };
            nargs(p, n)?;
            Box::new(Dielectric {
                interface: n == 8,
                a: p.rargs.clone(),
            })
        }
        "light" | "illum" | "glow" | "spotlight" => {
            let n = match p.kind.as_str() {
                "glow" => 4,
                "spotlight" => 7,
                _ => 3,
            };
            nargs(p, n)?;
            let kind = match p.kind.as_str() {
                "light" => LightKind::Light,
                "illum" => LightKind::Illum,
                "glow" => LightKind::Glow { radius: p.rargs[3] },
                _ => LightKind::Spot {
                    angle: p.rargs[3],
                    aim: DVec3::new(p.rargs[4], p.rargs[5], p.rargs[6]),
                },
            };
            let alt_mat = if kind == LightKind::Illum {
                match p.sargs.first() {
                    Some(s) if s != "void" => Some(alt(s)?),
                    _ => None,
                }
            } else {
                None
            };
            let spot = match kind {
                LightKind::Spot { angle, aim } => {
                    let fl = aim.length();
                    if angle <= FTINY || fl == 0.0 {
                        return Err("bad spotlight angle or direction".into());
                    }
                    Some(crate::source::Spot {
                        aim: aim / fl,
                        siz: 2.0 * PI * (1.0 - (PI / 360.0 * angle).cos()),
                        flen: fl,
                    })
                }
                _ => None,
            };
            Box::new(Light {
                kind,
                color: col(&p.rargs),
                alt: alt_mat,
                spot,
            })
        }
        "antimatter" => {
            if p.sargs.is_empty() {
                return Err("bad # arguments".into());
            }
            let mut mods = Vec::new();
            for s in &p.sargs {
                if s == "void" {
                    continue;
                }
                match lookup(s) {
                    Some(m) => {
                        if !mods.contains(&m) {
                            mods.push(m)
                        }
                    }
                    None => return Err(format!("unknown modifier \"{s}\"")),
                }
            }
            let first = if p.sargs[0] == "void" {
                OVOID
            } else {
                alt(&p.sargs[0])?
            };
            Box::new(Antimatter { mods, first })
        }
        "prism1" | "prism2" => Box::new(crate::prism::Director::build(p, funcs)?),
        "BSDF" | "aBSDF" => Box::new(crate::bsdf_mat::BsdfMat::build(p, funcs)?),
        other => return Err(format!("unknown object type \"{other}\"")),
    })
}

// ---------------------------------------------------------------------------------------
// plastic, metal, trans (normal.c)

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalKind {
    Plastic,
    Metal,
    Trans,
}

/// plastic, metal and trans: Ward's isotropic Gaussian model as in Radiance normal.c.
#[derive(Debug, Clone)]
pub struct NormalMat {
    pub kind: NormalKind,
    pub color: Color,
    pub spec: f64,
    pub rough: f64,
    pub trans: f64,
    pub tspec: f64,
}

const SP_REFL: u32 = 0o1;
const SP_TRAN: u32 = 0o2;
const SP_PURE: u32 = 0o4;
const SP_FLAT: u32 = 0o10;
const SP_RBLT: u32 = 0o20;
const SP_TBLT: u32 = 0o40;

/// Radiance's Fresnel estimate FRESNE.
#[inline]
fn fresne(ci: f64) -> f64 {
    (-5.85 * ci).exp() - 0.00202943064
}
const FRESTHRESH: f64 = 0.017999;
/// Whether dirnorm() reduces the diffuse part by the Fresnel estimate per source.
const FRESNEL_PER_SOURCE: bool = true;

/// The state of one normal-material shading (NORMDAT).
struct NormDat {
    specfl: u32,
    mcolor: Color,
    scolor: Color,
    prdir: DVec3,
    alpha2: f64,
    rdiff: f64,
    rspec: f64,
    trans: f64,
    tdiff: f64,
    tspec: f64,
    pnorm: DVec3,
    pdot: f64,
    rdir: DVec3,
    /// 1 - -dj: the share of a source's solid angle that widens the highlight on flat
    /// surfaces (6.0a's normal.c; jittered shadow rays already spread the rest).
    srcblur: f64,
    /// 6.0a's ambRayInPmap: the specular part of this hit is in the photon map.
    spec_in_pmap: bool,
}

impl NormDat {
    /// Radiance dirnorm().
    fn dir(&self, ldir: DVec3, omega: f64) -> Color {
        let mut cval = Color::ZERO;
        let ldot = self.pnorm.dot(ldir);
        if if ldot < 0.0 {
            self.trans <= FTINY
        } else {
            self.trans >= 1.0 - FTINY
        } {
            return cval;
        }
        let mut lrdiff = self.rdiff;
        let mut ltdiff = self.tdiff;
        if FRESNEL_PER_SOURCE
            && self.specfl & SP_PURE != 0
            && self.rspec >= FRESTHRESH
            && (lrdiff > FTINY || ltdiff > FTINY)
        {
            let d = 1.0 - fresne(ldot.abs());
            lrdiff *= d;
            ltdiff *= d;
        }
        if ldot > FTINY && lrdiff > FTINY {
            cval += self.mcolor * (ldot * omega * lrdiff * (1.0 / PI));
        }
        if ldot < -FTINY && ltdiff > FTINY {
            cval += self.mcolor * (-ldot * omega * ltdiff * (1.0 / PI));
        }
        if self.spec_in_pmap {
            return cval;
        }
        if ldot > FTINY && self.specfl & (SP_REFL | SP_PURE) == SP_REFL {
            let mut dtmp = self.alpha2;
            if self.specfl & SP_FLAT != 0 {
                dtmp += self.srcblur * omega * (0.25 / PI);
            }
            let vtmp = ldir - self.rdir;
            let mut d2 = vtmp.dot(self.pnorm);
            d2 *= d2;
            let d3 = vtmp.dot(vtmp);
            let d4 = (d3 - d2) / d2;
            let dtmp = (-d4 / dtmp).exp() * d3 / (PI * d2 * d2 * dtmp);
            if dtmp > FTINY {
                cval += self.scolor * (dtmp * ldot * omega);
            }
        }
        if ldot < -FTINY && self.specfl & (SP_TRAN | SP_PURE) == SP_TRAN {
            let dtmp = self.alpha2 + omega * (1.0 / PI);
            let dtmp = ((2.0 * self.prdir.dot(ldir) - 2.0) / dtmp).exp() / (PI * dtmp);
            if dtmp > FTINY {
                cval += self.mcolor * (dtmp * self.tspec * omega * (-ldot / self.pdot).sqrt());
            }
        }
        cval
    }
}

pub(crate) fn is_flat_hit(t: &Tracer, r: &Ray) -> bool {
    match r.ro {
        HitObj::Obj(o) => match &t.scene().objects[o as usize].kind {
            ObjKind::Surface(s) => s.is_flat(),
            _ => false,
        },
        _ => false,
    }
}

/// Whether the hit surface's own modifier is named "Phong": 6.0a's usesPhongSmoothing(),
/// the texfunc that gensurf -s, genrev, obj2rad and mgf2rad write for normal smoothing;
/// such a perturbation does not bend transmitted rays (normal.c, aniso.c, glass.c, m_brdf.c).
pub(crate) fn uses_phong_smoothing(t: &Tracer, r: &Ray) -> bool {
    match r.ro {
        HitObj::Obj(o) => {
            let objs = &t.scene().objects;
            let m = objs[o as usize].modifier;
            m >= 0 && objs[m as usize].name == "Phong"
        }
        _ => false,
    }
}

/// The common start of the opaque materials (normal.c, aniso.c, ashikhmin.c, m_brdf.c's
/// m_brdf2): a back-side hit without -bv passes the ray on and returns false; otherwise
/// the textures are applied and a back-side hit is turned to face the ray.
pub(crate) fn texture_facing(t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
    let omod = modifier_of(t, this);
    if r.rod < 0.0 {
        if !t.opts().backvis {
            t.raytrans(r);
            return false;
        }
        t.raytexture(r, omod);
        r.flip_surface();
    } else {
        t.raytexture(r, omod);
    }
    true
}

/// The modifier of object `this` (OVOID for none).
pub(crate) fn modifier_of(t: &Tracer, this: i32) -> i32 {
    if this < 0 {
        OVOID
    } else {
        t.scene().objects[this as usize].modifier
    }
}

/// One sample of a Gaussian lobe around `axis` (Radiance gaussamp/agaussamp's loop body):
/// returns the half-vector offset scale `d` and the angle for uniform numbers.
fn specjitter_rv1(specjitter: f64, rv1: f64) -> f64 {
    if (0.0..1.0).contains(&specjitter) {
        1.0 - specjitter * rv1
    } else {
        rv1
    }
}

impl NormalMat {
    /// Radiance's `Lamb` (plastic with colour pi, no specular) used for irradiance.
    pub fn lambertian() -> NormalMat {
        NormalMat {
            kind: NormalKind::Plastic,
            color: Color::splat(PI),
            spec: 0.0,
            rough: 0.0,
            trans: 0.0,
            tspec: 0.0,
        }
    }

    /// Radiance m_normal().
    pub fn shade_normal(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        if r.crtype & rtype::SHADOW != 0 && self.kind != NormalKind::Trans {
            return true;
        }
        let opts = t.opts();
        if !texture_facing(t, this, r) {
            return true;
        }
        let mut nd = NormDat {
            specfl: 0,
            mcolor: self.color,
            scolor: Color::ZERO,
            prdir: DVec3::ZERO,
            alpha2: self.rough * self.rough,
            rdiff: 0.0,
            rspec: self.spec,
            trans: 0.0,
            tdiff: 0.0,
            tspec: 0.0,
            pnorm: r.ron,
            pdot: r.rod,
            rdir: r.dir,
            srcblur: 1.0 - opts.dstrsrc,
            spec_in_pmap: t.ren.photon.amb_ray_in_pmap(r),
        };
        if nd.alpha2 <= FTINY {
            nd.specfl |= SP_PURE;
        }
        let hastexture = r.pert.dot(r.pert) > FTINY * FTINY;
        if hastexture {
            let (n, d) = r.perturbed_normal();
            nd.pnorm = n;
            nd.pdot = d;
        }
        // 6.0a's normal.c: a perturbed flat surface is not flat for the highlight
        if !hastexture && is_flat_hit(t, r) {
            nd.specfl |= SP_FLAT;
        }
        if nd.pdot < 0.001 {
            nd.pdot = 0.001;
        }
        nd.mcolor *= r.pcol;
        let fest;
        if nd.specfl & SP_PURE != 0 && nd.rspec >= FRESTHRESH {
            fest = fresne(nd.pdot);
            nd.rspec += fest * (1.0 - nd.rspec);
        } else {
            fest = 0.0;
        }
        if self.kind == NormalKind::Trans {
            nd.trans = self.trans * (1.0 - nd.rspec);
            nd.tspec = nd.trans * self.tspec;
            nd.tdiff = nd.trans - nd.tspec;
            if nd.tspec > FTINY {
                nd.specfl |= SP_TRAN;
                if nd.specfl & SP_PURE == 0 && opts.specthresh >= nd.tspec - FTINY {
                    nd.specfl |= SP_TBLT;
                }
                if !hastexture
                    || r.crtype & (rtype::SHADOW | rtype::AMBIENT) != 0
                    || uses_phong_smoothing(t, r)
                {
                    nd.prdir = r.dir;
                } else {
                    let pr = r.dir - r.pert;
                    nd.prdir = if pr.dot(r.ron) < -FTINY {
                        pr.normalize()
                    } else {
                        r.dir
                    };
                }
            }
        }
        nd.rdiff = 1.0 - nd.trans - nd.rspec;
        if nd.specfl & (SP_TRAN | SP_PURE | SP_TBLT) == (SP_TRAN | SP_PURE) {
            let coef = nd.mcolor * nd.tspec;
            if let Ok(mut lr) = t.spawn(r, rtype::TRANS, Some(coef)) {
                lr.dir = nd.prdir;
                t.rayvalue(&mut lr);
                lr.rcol *= lr.rcoef;
                r.rcol += lr.rcol;
                if nd.tspec >= 1.0 - FTINY {
                    r.mcol = lr.mcol * lr.rcoef;
                    r.rmt = r.rot + lr.rmt;
                    r.rxt = r.rot + lr.rxt;
                } else if nd.tspec > nd.tdiff + nd.rdiff {
                    r.rxt = r.rot + lr.distance();
                }
            }
        }
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        let mut vrefl = DVec3::ZERO;
        if nd.rspec > FTINY {
            nd.specfl |= SP_REFL;
            if self.kind != NormalKind::Metal {
                nd.scolor = Color::splat(nd.rspec);
            } else if fest > FTINY {
                let d = self.spec * (1.0 - fest);
                nd.scolor = Color::splat(fest) + nd.mcolor * d;
            } else {
                nd.scolor = nd.mcolor * nd.rspec;
            }
            if nd.specfl & SP_PURE == 0 && opts.specthresh >= nd.rspec - FTINY {
                nd.specfl |= SP_RBLT;
            }
            vrefl = r.dir + nd.pnorm * (2.0 * nd.pdot);
            if hastexture && vrefl.dot(r.ron) <= FTINY {
                vrefl = r.dir + r.ron * (2.0 * r.rod);
            }
        }
        if nd.specfl & (SP_REFL | SP_PURE | SP_RBLT) == (SP_REFL | SP_PURE) {
            if let Ok(mut lr) = t.spawn(r, rtype::REFLECTED, Some(nd.scolor)) {
                lr.dir = vrefl;
                t.rayvalue(&mut lr);
                lr.rcol *= lr.rcoef;
                r.mcol = lr.rcol;
                r.rcol += lr.rcol;
                r.rmt = r.rot;
                // 6.0a adds the mirror distance only for ambient rays on flat surfaces
                if nd.specfl & SP_FLAT != 0 && r.crtype & rtype::AMBIENT != 0 {
                    r.rmt += lr.distance();
                }
            }
        }
        if nd.specfl & SP_PURE != 0 && nd.rdiff <= FTINY && nd.tdiff <= FTINY {
            return true;
        }
        if nd.specfl & SP_PURE == 0 {
            gaussamp(t, r, &nd);
        }
        if nd.rdiff > FTINY {
            let mut ctmp = nd.mcolor * nd.rdiff;
            if nd.specfl & SP_RBLT != 0 {
                ctmp += nd.scolor;
            }
            let n = if hastexture { nd.pnorm } else { r.ron };
            t.mult_ambient(&mut ctmp, r, n);
            r.rcol += ctmp;
        }
        if nd.tdiff > FTINY {
            let mut ctmp = nd.mcolor
                * if nd.specfl & SP_TBLT != 0 {
                    nd.trans
                } else {
                    nd.tdiff
                };
            // (6.0a's normal.c: the hemisphere behind, by the reversed normal; the
            // ambient code sends transmitted ambient rays there)
            t.mult_ambient(&mut ctmp, r, -nd.pnorm);
            r.rcol += ctmp;
        }
        t.direct(r, &|l, om| nd.dir(l, om));
        true
    }
}

/// Ward's Gaussian lobe as gaussamp() (isotropic) and agaussamp() (anisotropic) sample
/// it: the perturbed normal, the tangent frame and the two roughnesses.
struct GaussLobe {
    pnorm: DVec3,
    u: DVec3,
    v: DVec3,
    ualpha: f64,
    valpha: f64,
    /// gaussamp's isotropic formulas with the squared roughness `alpha2` (no renormalised
    /// angle), instead of agaussamp's with `ualpha` and `valpha`.
    iso: Option<f64>,
}

impl GaussLobe {
    /// The offset of a sampled half vector from the normal, `d * (cos u + sin v)`, and `d`,
    /// for uniform numbers `rv0` and (after -ss jitter) `rv1`.
    fn offset(&self, rv0: f64, rv1: f64) -> (DVec3, f64) {
        let phi = 2.0 * PI * rv0;
        let (cosp, sinp, d) = if let Some(alpha2) = self.iso {
            let d = if rv1 <= FTINY {
                1.0
            } else {
                (alpha2 * -rv1.ln()).sqrt()
            };
            (phi.cos(), phi.sin(), d)
        } else {
            let cosp = phi.cos() * self.ualpha;
            let sinp = phi.sin() * self.valpha;
            let dn = 1.0 / (cosp * cosp + sinp * sinp).sqrt();
            let (cosp, sinp) = (cosp * dn, sinp * dn);
            let d = if rv1 <= FTINY {
                1.0
            } else {
                (-rv1.ln()
                    / (cosp * cosp / (self.ualpha * self.ualpha)
                        + sinp * sinp / (self.valpha * self.valpha)))
                    .sqrt()
            };
            (cosp, sinp, d)
        };
        (d * (cosp * self.u + sinp * self.v), d)
    }
}

/// Radiance gaussamp()/agaussamp(): one (or -ss many) sampled specular rays for rough
/// surfaces, reflected with coefficient `refl` and transmitted around `prdir` with `trans`.
fn gauss_sample(
    t: &mut Tracer,
    r: &mut Ray,
    lobe: &GaussLobe,
    refl: Option<Color>,
    trans: Option<(Color, DVec3)>,
) {
    let specjitter = t.opts().specjitter;
    if let Some(scolor) = refl {
        if let Ok(mut sr) = t.spawn(r, rtype::RSPECULAR, Some(scolor)) {
            let (nstarget, mut scol) = multi_target(t, r, &mut sr, specjitter);
            let mut nstaken = 0;
            let mut ntrials = 0;
            while nstaken < nstarget && ntrials < 10 * nstarget {
                ntrials += 1;
                let rv0 = t.rng.next_f64();
                let rv1 = specjitter_rv1(specjitter, t.rng.next_f64());
                let (off, d) = lobe.offset(rv0, rv1);
                let h = lobe.pnorm + off;
                let dd = -2.0 * h.dot(r.dir) / (1.0 + d * d);
                sr.dir = r.dir + h * dd;
                let dn = sr.dir.dot(r.ron);
                if dn <= FTINY {
                    continue;
                }
                if nstarget > 1 {
                    if nstaken > 0 {
                        sr.clear();
                    }
                    t.rayvalue(&mut sr);
                    scol += sr.rcol * (2.0 / (1.0 + r.rod / dn));
                } else {
                    t.rayvalue(&mut sr);
                    r.rcol += sr.rcol * sr.rcoef;
                }
                nstaken += 1;
            }
            if nstarget > 1 {
                r.rcol += scol * sr.rcoef * (nstarget as f64 / ntrials.max(1) as f64);
            }
        }
    }
    if let Some((coef, prdir)) = trans {
        if let Ok(mut sr) = t.spawn(r, rtype::TSPECULAR, Some(coef)) {
            let (nstarget, _) = multi_target(t, r, &mut sr, specjitter);
            let mut nstaken = 0;
            let mut ntrials = 0;
            while nstaken < nstarget && ntrials < 10 * nstarget {
                ntrials += 1;
                let rv0 = t.rng.next_f64();
                let rv1 = specjitter_rv1(specjitter, t.rng.next_f64());
                sr.dir = prdir + lobe.offset(rv0, rv1).0;
                if sr.dir.dot(r.ron) >= -FTINY {
                    continue;
                }
                sr.dir = sr.dir.normalize();
                if nstaken > 0 {
                    sr.clear();
                }
                t.rayvalue(&mut sr);
                r.rcol += sr.rcol * sr.rcoef;
                nstaken += 1;
            }
        }
    }
}

/// Radiance gaussamp(): the isotropic lobe of plastic, metal and trans.
fn gaussamp(t: &mut Tracer, r: &mut Ray, nd: &NormDat) {
    let refl = nd.specfl & (SP_REFL | SP_RBLT) == SP_REFL;
    let tran = nd.specfl & (SP_TRAN | SP_TBLT) == SP_TRAN;
    if !refl && !tran {
        return;
    }
    let u = crate::source::perpendicular(nd.pnorm);
    let lobe = GaussLobe {
        pnorm: nd.pnorm,
        u,
        v: nd.pnorm.cross(u),
        ualpha: 0.0,
        valpha: 0.0,
        iso: Some(nd.alpha2),
    };
    gauss_sample(
        t,
        r,
        &lobe,
        refl.then_some(nd.scolor),
        tran.then_some((nd.mcolor * nd.tspec, nd.prdir)),
    );
}

/// -ss > 1.5: number of specular samples and their weight split (gaussamp's nstarget).
fn multi_target(t: &Tracer, r: &Ray, sr: &mut Ray, specjitter: f64) -> (usize, Color) {
    let mut nstarget = 1usize;
    if specjitter > 1.5 {
        let mut n = (specjitter * r.rweight + 0.5) as i64;
        let minweight = t.opts().minweight;
        if sr.rweight <= minweight * n as f64 {
            n = (sr.rweight / minweight) as i64;
        }
        if n > 1 {
            let d = 1.0 / n as f64;
            sr.rcoef *= d;
            sr.rweight *= d;
            nstarget = n as usize;
        }
    }
    (nstarget, Color::ZERO)
}

impl Modifier for NormalMat {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        self.shade_normal(t, this, r)
    }
    fn is_transparent(&self) -> bool {
        self.kind == NormalKind::Trans
    }
    fn diffuse_reflectance(&self) -> Color {
        self.color * (1.0 - self.spec) * (1.0 - self.trans)
    }
}

// ---------------------------------------------------------------------------------------
// plastic2, metal2, trans2 (aniso.c)

/// plastic2, metal2, trans2: Ward's anisotropic Gaussian model (aniso.c).
pub struct AnisoMat {
    pub kind: NormalKind,
    pub orient: Orientation,
    pub color: Color,
    pub spec: f64,
    pub ualpha: f64,
    pub valpha: f64,
    pub trans: f64,
    pub tspec: f64,
}

struct AnisoDat {
    specfl: u32,
    mcolor: Color,
    scolor: Color,
    u: DVec3,
    v: DVec3,
    prdir: DVec3,
    ualpha: f64,
    valpha: f64,
    rdiff: f64,
    trans: f64,
    tdiff: f64,
    tspec: f64,
    pnorm: DVec3,
    pdot: f64,
    rdir: DVec3,
    /// 1 - -dj, as in [`NormDat`] (6.0a's aniso.c).
    srcblur: f64,
}

impl AnisoDat {
    /// Radiance diraniso().
    fn dir(&self, ldir: DVec3, omega: f64) -> Color {
        let mut cval = Color::ZERO;
        let ldot = self.pnorm.dot(ldir);
        if if ldot < 0.0 {
            self.trans <= FTINY
        } else {
            self.trans >= 1.0 - FTINY
        } {
            return cval;
        }
        if ldot > FTINY && self.rdiff > FTINY {
            cval += self.mcolor * (ldot * omega * self.rdiff / PI);
        }
        if ldot < -FTINY && self.tdiff > FTINY {
            cval += self.mcolor * (-ldot * omega * self.tdiff / PI);
        }
        if ldot > FTINY && self.specfl & SP_REFL != 0 {
            let (mut au2, mut av2) = if self.specfl & SP_FLAT != 0 {
                let a = self.srcblur * omega * 0.25 / PI;
                (a, a)
            } else {
                (0.0, 0.0)
            };
            au2 += self.ualpha * self.ualpha;
            av2 += self.valpha * self.valpha;
            let h = ldir - self.rdir;
            let mut d1 = self.u.dot(h);
            d1 *= d1 / au2;
            let mut d2 = self.v.dot(h);
            d2 *= d2 / av2;
            let mut d = self.pnorm.dot(h);
            d *= d;
            let d1 = (d1 + d2) / d;
            let d = (-d1).exp() * h.dot(h) / (PI * d * d * (au2 * av2).sqrt());
            if d > FTINY {
                cval += self.scolor * (d * ldot * omega);
            }
        }
        if ldot < -FTINY && self.specfl & SP_TRAN != 0 {
            let au2 = omega / PI + self.ualpha * self.ualpha;
            let av2 = omega / PI + self.valpha * self.valpha;
            let h = ldir - self.prdir;
            let mut d = h.dot(h);
            if d > FTINY * FTINY {
                let d1 = h.dot(self.pnorm);
                d = 1.0 - d1 * d1 / d;
                if d > FTINY * FTINY {
                    let mut e1 = h.dot(self.u);
                    e1 *= e1 / au2;
                    let mut e2 = h.dot(self.v);
                    e2 *= e2 / av2;
                    d = (e1 + e2) / d;
                }
            } else {
                d = 0.0;
            }
            let d = (-d).exp() / PI * (-ldot / (self.pdot * au2 * av2)).sqrt();
            if d > FTINY {
                cval += self.mcolor * (d * self.tspec * omega);
            }
        }
        cval
    }
}

impl Modifier for AnisoMat {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        let opts = t.opts();
        if !texture_facing(t, this, r) {
            return true;
        }
        let (pnorm, mut pdot) = r.perturbed_normal();
        if pdot < 0.001 {
            pdot = 0.001;
        }
        let mcolor = self.color * r.pcol;
        let mut nd = AnisoDat {
            specfl: 0,
            mcolor,
            scolor: Color::ZERO,
            u: DVec3::ZERO,
            v: DVec3::ZERO,
            prdir: DVec3::ZERO,
            ualpha: self.ualpha,
            valpha: self.valpha,
            rdiff: 0.0,
            trans: 0.0,
            tdiff: 0.0,
            tspec: 0.0,
            pnorm,
            pdot,
            rdir: r.dir,
            srcblur: 1.0 - opts.dstrsrc,
        };
        let rspec = self.spec;
        if rspec > FTINY {
            nd.specfl |= SP_REFL;
            nd.scolor = if self.kind == NormalKind::Metal {
                mcolor
            } else {
                Color::ONE
            } * rspec;
            if opts.specthresh >= rspec - FTINY {
                nd.specfl |= SP_RBLT;
            }
        }
        if self.kind == NormalKind::Trans {
            nd.trans = self.trans * (1.0 - rspec);
            nd.tspec = nd.trans * self.tspec;
            nd.tdiff = nd.trans - nd.tspec;
            if nd.tspec > FTINY {
                nd.specfl |= SP_TRAN;
                if opts.specthresh >= nd.tspec - FTINY {
                    nd.specfl |= SP_TBLT;
                }
                if r.pert.dot(r.pert) <= FTINY * FTINY || uses_phong_smoothing(t, r) {
                    nd.prdir = r.dir;
                } else {
                    let pr = r.dir - r.pert;
                    nd.prdir = if pr.dot(r.ron) < -FTINY {
                        pr.normalize()
                    } else {
                        r.dir
                    };
                }
            }
        }
        nd.rdiff = 1.0 - nd.trans - rspec;
        // 6.0a's aniso.c: a perturbed flat surface is not flat for the highlight
        if is_flat_hit(t, r) && r.pert.dot(r.pert) <= FTINY * FTINY {
            nd.specfl |= SP_FLAT;
        }
        // getacoords()
        let vv = nd.pnorm.cross(self.orient.at(t, r));
        if vv.length() == 0.0 {
            nd.u = crate::source::perpendicular(nd.pnorm);
            nd.v = nd.pnorm.cross(nd.u);
            let a = (0.5 * (nd.ualpha * nd.ualpha + nd.valpha * nd.valpha)).sqrt();
            nd.ualpha = a;
            nd.valpha = a;
        } else {
            nd.v = vv.normalize();
            nd.u = nd.v.cross(nd.pnorm);
        }
        if nd.specfl & (SP_REFL | SP_TRAN) != 0 {
            agaussamp(t, r, &nd);
        }
        if nd.rdiff > FTINY {
            let mut ctmp = nd.mcolor * nd.rdiff;
            if nd.specfl & SP_RBLT != 0 {
                ctmp += nd.scolor;
            }
            t.mult_ambient(&mut ctmp, r, nd.pnorm);
            r.rcol += ctmp;
        }
        if nd.tdiff > FTINY {
            let mut ctmp = nd.mcolor
                * if nd.specfl & SP_TBLT != 0 {
                    nd.trans
                } else {
                    nd.tdiff
                };
            t.mult_ambient(&mut ctmp, r, -nd.pnorm);
            r.rcol += ctmp;
        }
        t.direct(r, &|l, om| nd.dir(l, om));
        true
    }
    fn is_transparent(&self) -> bool {
        self.kind == NormalKind::Trans
    }
    fn diffuse_reflectance(&self) -> Color {
        self.color * (1.0 - self.spec) * (1.0 - self.trans)
    }
}

/// Radiance agaussamp(): the anisotropic lobe of plastic2, metal2 and trans2.
fn agaussamp(t: &mut Tracer, r: &mut Ray, nd: &AnisoDat) {
    let lobe = GaussLobe {
        pnorm: nd.pnorm,
        u: nd.u,
        v: nd.v,
        ualpha: nd.ualpha,
        valpha: nd.valpha,
        iso: None,
    };
    let refl = nd.specfl & (SP_REFL | SP_RBLT) == SP_REFL;
    let tran = nd.specfl & (SP_TRAN | SP_TBLT) == SP_TRAN;
    gauss_sample(
        t,
        r,
        &lobe,
        refl.then_some(nd.scolor),
        tran.then_some((nd.mcolor * nd.tspec, nd.prdir)),
    );
}

// ---------------------------------------------------------------------------------------
// ashik2 (ashikhmin.c)

/// ashik2: the Ashikhmin-Shirley anisotropic model as in Radiance's ashikhmin.c, with its
/// Schlick Fresnel term on the specular colour and on the diffuse part.
pub struct Ashik2 {
    pub orient: Orientation,
    pub dcolor: Color,
    pub scolor: Color,
    pub upow: f64,
    pub vpow: f64,
    /// This project's addition: the lobe width's dependence on incidence, from four
    /// variables of the function file (which Radiance's ashik2 loads and ignores).
    pub lobe: Option<LobeByIncidence>,
}

/// An ashik2 lobe whose exponents follow the angle of incidence, as the seed paper
/// measured its PV cover (Table 1: exponent 3500 at 12 degrees, 175 at 76 degrees). Given
/// by four variables of the material's function file (its fourth string argument):
/// `ashik2_lobe_theta1`, `ashik2_lobe_n1`, `ashik2_lobe_theta2`, `ashik2_lobe_n2`
/// (degrees, exponents). Radiance's ashik2 loads that file and ignores them (it refuses
/// any integer or extra real argument), so the scene stays valid for the reference. The
/// material's exponents hold at theta1 and scale as (cos theta / cos theta1)^p, p =
/// ln(n2 / n1) / ln(cos theta2 / cos theta1), so that n1 at theta1 becomes n2 at theta2
/// (a half beam spread growing about as 1/cos theta, the projected roughness).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LobeByIncidence {
    pub reference_cos: f64,
    pub cos_exponent: f64,
}

impl LobeByIncidence {
    /// Names of the function-file variables, in the order theta1, n1, theta2, n2.
    pub const VARIABLES: [&'static str; 4] = [
        "ashik2_lobe_theta1",
        "ashik2_lobe_n1",
        "ashik2_lobe_theta2",
        "ashik2_lobe_n2",
    ];

    /// The lobe through (theta1, n1) and (theta2, n2): both angles in [0, 90) degrees
    /// and distinct, both exponents positive.
    pub fn new(theta1: f64, n1: f64, theta2: f64, n2: f64) -> Result<LobeByIncidence, String> {
        let ok = |t: f64| (0.0..90.0).contains(&t);
        let positive = |n: f64| n.is_finite() && n > 0.0;
        if !ok(theta1) || !ok(theta2) || theta1 == theta2 || !positive(n1) || !positive(n2) {
            return Err(format!(
                "bad lobe ({} {theta1} {} {n1} {} {theta2} {} {n2}): angles in [0, 90) \
                 degrees and distinct, exponents positive expected",
                Self::VARIABLES[0],
                Self::VARIABLES[1],
                Self::VARIABLES[2],
                Self::VARIABLES[3]
            ));
        }
        let (c1, c2) = (theta1.to_radians().cos(), theta2.to_radians().cos());
        Ok(LobeByIncidence {
            reference_cos: c1,
            cos_exponent: (n2 / n1).ln() / (c2 / c1).ln(),
        })
    }

    /// The lobe the function file defines (None when it defines none of the four
    /// variables, or is `.`); an error when it defines some but not all, or bad values.
    pub fn from_funcfile(file: &str) -> Result<Option<LobeByIncidence>, String> {
        if file == "." {
            return Ok(None);
        }
        let mut prog = rad_expr::Program::new();
        if prog.load_file(file).is_err() {
            // the orientation's own loading reports a missing or broken file
            return Ok(None);
        }
        let defined: Vec<bool> = Self::VARIABLES
            .iter()
            .map(|v| prog.is_var_defined(v))
            .collect();
        if !defined.iter().any(|&d| d) {
            return Ok(None);
        }
        let mut ev = rad_expr::Evaluator::new(&prog);
        let mut v = [0.0; 4];
        for (k, name) in Self::VARIABLES.iter().enumerate() {
            v[k] = ev
                .eval_var_named(name)
                .map_err(|e| format!("{file}: {name}: {e}"))?;
        }
        Self::new(v[0], v[1], v[2], v[3])
            .map(Some)
            .map_err(|e| format!("{file}: {e}"))
    }

    /// The factor on the exponents at an incidence of cosine `pdot`.
    pub fn scale(&self, pdot: f64) -> f64 {
        (pdot / self.reference_cos).powf(self.cos_exponent)
    }
}

#[inline]
fn schlick_fres(dprod: f64) -> f64 {
    let pf = 1.0 - dprod;
    pf * pf * pf * pf * pf
}

/// One ashik2 shading state (ASHIKDAT).
pub struct AshikDat {
    pub specfl: u32,
    pub mcolor: Color,
    pub scolor: Color,
    pub u: DVec3,
    pub v: DVec3,
    pub upow: f64,
    pub vpow: f64,
    pub pnorm: DVec3,
    pub pdot: f64,
    pub rdir: DVec3,
}

const SPA_REFL: u32 = 0o1;
const SPA_FLAT: u32 = 0o2;
const SPA_RBLT: u32 = 0o10;

impl AshikDat {
    /// Radiance dirashik().
    pub fn dir(&self, ldir: DVec3, omega: f64) -> Color {
        let ldot = self.pnorm.dot(ldir);
        if ldot <= FTINY {
            return Color::ZERO;
        }
        let mut cval = self.mcolor * (ldot * omega * (1.0 / PI) * (1.0 - schlick_fres(ldot)));
        if self.specfl & SPA_REFL == 0 {
            return cval;
        }
        let h = (ldir - self.rdir).normalize();
        let mut d1 = self.u.dot(h);
        d1 = d1 * d1 * self.upow;
        let mut d2 = self.v.dot(h);
        d2 = d2 * d2 * self.vpow;
        let nh = self.pnorm.dot(h);
        let mut d = nh.powf((d1 + d2) / (1.0 - nh * nh));
        d *= ((self.upow + 1.0) * (self.vpow + 1.0)).sqrt();
        d /= 8.0 * PI * ldir.dot(h) * ldot.max(self.pdot);
        if d > FTINY {
            cval += self.scolor * (d * ldot * omega);
        }
        cval
    }
}

impl Ashik2 {
    /// The shading state at the hit (after textures and the back-side flip): the part of
    /// m_ashikhmin() before sampling, shared with the annual-study records.
    /// `orient` is the orientation vector at the hit ([`Orientation`]).
    pub fn setup(&self, r: &Ray, orient: DVec3, specthresh: f64, flat: bool) -> AshikDat {
        let (pnorm, mut pdot) = r.perturbed_normal();
        if pdot < 0.001 {
            pdot = 0.001;
        }
        let mut nd = AshikDat {
            specfl: 0,
            mcolor: self.dcolor * r.pcol,
            scolor: self.scolor,
            u: DVec3::ZERO,
            v: DVec3::ZERO,
            upow: self.upow,
            vpow: self.vpow,
            pnorm,
            pdot,
            rdir: r.dir,
        };
        if let Some(lobe) = &self.lobe {
            let s = lobe.scale(nd.pdot);
            nd.upow *= s;
            nd.vpow *= s;
        }
        if bright(nd.scolor) > FTINY {
            nd.specfl |= SPA_REFL;
            if specthresh >= bright(nd.scolor) - FTINY {
                nd.specfl |= SPA_RBLT;
            }
            let fres = schlick_fres(nd.pdot);
            nd.scolor += (Color::ONE - nd.scolor) * fres;
        }
        if flat {
            nd.specfl |= SPA_FLAT;
        }
        let vv = nd.pnorm.cross(orient);
        if vv.length() == 0.0 {
            nd.u = crate::source::perpendicular(nd.pnorm);
            nd.v = nd.pnorm.cross(nd.u);
            let p = 2.0 / (1.0 / (nd.upow + 1e-5) + 1.0 / (nd.vpow + 1e-5));
            nd.upow = p;
            nd.vpow = p;
        } else {
            nd.v = vv.normalize();
            nd.u = nd.v.cross(nd.pnorm);
        }
        nd
    }

    /// Whether the specular lobe is below -st (then it goes to the ambient term).
    pub fn below_threshold(nd: &AshikDat) -> bool {
        nd.specfl & SPA_RBLT != 0
    }
}

impl Modifier for Ashik2 {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        let opts = t.opts();
        if !texture_facing(t, this, r) {
            return true;
        }
        let flat = is_flat_hit(t, r);
        let orient = self.orient.at(t, r);
        let nd = self.setup(r, orient, opts.specthresh, flat);
        if nd.specfl & (SPA_REFL | SPA_RBLT) == SPA_REFL {
            ashiksamp(t, r, &nd);
        }
        if bright(nd.mcolor) > FTINY {
            let mut ctmp = nd.mcolor;
            if nd.specfl & SPA_RBLT != 0 {
                ctmp += nd.scolor;
            }
            t.mult_ambient(&mut ctmp, r, nd.pnorm);
            r.rcol += ctmp;
        }
        t.direct(r, &|l, om| nd.dir(l, om));
        true
    }
    fn diffuse_reflectance(&self) -> Color {
        self.dcolor
    }
}

/// Radiance ashiksamp(): sample the Ashikhmin-Shirley lobe.
fn ashiksamp(t: &mut Tracer, r: &mut Ray, nd: &AshikDat) {
    let Ok(mut sr) = t.spawn(r, rtype::RSPECULAR, Some(nd.scolor)) else {
        return;
    };
    let specjitter = t.opts().specjitter;
    let (nstarget, _) = multi_target(t, r, &mut sr, specjitter);
    let mut nstaken = 0;
    let mut ntrials = 0;
    while nstaken < nstarget && ntrials < 10 * nstarget {
        ntrials += 1;
        let rv0 = t.rng.next_f64();
        let rv1 = t.rng.next_f64();
        let phi = 2.0 * PI * rv0;
        let mut cosph = (nd.vpow + 1.0).sqrt() * phi.cos();
        let mut sinph = (nd.upow + 1.0).sqrt() * phi.sin();
        let d = 1.0 / (cosph * cosph + sinph * sinph).sqrt();
        cosph *= d;
        sinph *= d;
        let costh = rv1.powf(1.0 / (nd.upow * cosph * cosph + nd.vpow * sinph * sinph + 1.0));
        if costh <= FTINY {
            continue;
        }
        let sinth = (1.0 - costh * costh).sqrt();
        let h = cosph * sinth * nd.u + sinph * sinth * nd.v + costh * nd.pnorm;
        if nstaken > 0 {
            sr.clear();
        }
        let dd = -2.0 * h.dot(r.dir);
        sr.dir = r.dir + h * dd;
        if sr.dir.dot(r.ron) <= FTINY {
            continue;
        }
        t.rayvalue(&mut sr);
        r.rcol += sr.rcol * sr.rcoef;
        nstaken += 1;
    }
}

// ---------------------------------------------------------------------------------------
// mirror (m_mirror.c)

/// mirror: perfect specular reflection (its virtual sources, -dr, are not made here).
#[derive(Debug, Clone)]
pub struct Mirror {
    pub color: Color,
    /// The material used instead for rays outside the direct calculation (the string
    /// argument), if any.
    pub alt: Option<MirrorAlt>,
}

/// A mirror's alternate material.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MirrorAlt {
    /// `void`: pass the ray on.
    Void,
    /// A modifier defined before the mirror.
    Modifier(i32),
    /// A name that is no modifier defined before the mirror (Radiance lastmod() finds
    /// none).
    Missing,
}

impl Mirror {
    /// An ordinary mirror reflection: along the textured normal where it perturbs, else
    /// (or if that would penetrate) the pure reflection.
    fn reflect_dir(&self, r: &Ray, nr: &mut Ray, rpure: &mut bool) {
        if r.crtype & rtype::AMBIENT == 0 && r.pert.dot(r.pert) > FTINY * FTINY {
            let (pn, pd) = r.perturbed_normal();
            nr.dir = r.dir + pn * (2.0 * pd);
            *rpure = false;
        }
        if *rpure || nr.dir.dot(r.ron) <= FTINY {
            nr.dir = r.dir + r.ron * (2.0 * r.rod);
        }
    }
}

/// Radiance findmaterial() from modifier `m`: whether the first material along its
/// modifier chain lets light through (istransp()), or None if the chain has no material
/// (textures and patterns only; a mixture that ends the chain counts as its material).
fn chain_material_transparent(t: &Tracer, m: i32) -> Option<bool> {
    let scene = t.scene();
    let mut k = m;
    for _ in 0..=scene.objects.len() {
        if k < 0 {
            break;
        }
        let next = scene.objects[k as usize].modifier;
        if let Some(x) = scene.modifier(k) {
            if x.is_material() || (x.is_mixture() && next < 0) {
                return Some(x.is_transparent());
            }
        }
        k = next;
    }
    None
}

impl Modifier for Mirror {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        // the tracer's sources (the annual study's differ from the scene's)
        let rsrc_so = (r.rsrc >= 0)
            .then(|| t.srcs.get(r.rsrc as usize).map(|s| HitObj::Obj(s.so)))
            .flatten();
        if let Some(alt) = self.alt {
            if r.rsrc < 0 || rsrc_so != Some(r.ro) {
                // Ambient and specular rays at the front would count the relayed sources
                // twice; 6.0a's m_mirror.c still hands them to a transparent alternate.
                let pass_ok = r.rod < 0.0 || r.crtype & (rtype::AMBIENT | rtype::SPECULAR) == 0;
                match alt {
                    MirrorAlt::Void => {
                        if pass_ok {
                            t.raytrans(r);
                            return true;
                        }
                    }
                    // 6.0a: no alternate found, or none with a material, leaves the ray
                    // unshaded by the mirror (the rest of its modifier chain, then
                    // raytrans() as if the surface were not there)
                    MirrorAlt::Missing => return false,
                    MirrorAlt::Modifier(m) => {
                        if pass_ok {
                            return t.rayshade(r, m);
                        }
                        match chain_material_transparent(t, m) {
                            None => return false,
                            Some(true) => return t.rayshade(r, m),
                            Some(false) => {}
                        }
                    }
                }
            }
        }
        if r.rsrc >= 0 && rsrc_so != Some(r.ro) {
            return true;
        }
        if r.rod < 0.0 {
            if !t.opts().backvis {
                t.raytrans(r);
            }
            return true;
        }
        let omod = modifier_of(t, this);
        t.raytexture(r, omod);
        let mcolor = self.color * r.pcol;
        let mut rpure = true;
        let mut nr;
        if r.rsrc >= 0 {
            // relaying a virtual source: the pure reflection, aimed at the source it
            // relays (limits and textures do not apply)
            nr = match t.spawn(r, rtype::REFLECTED, Some(mcolor)) {
                Ok(x) | Err(x) => x,
            };
            nr.dir = r.dir + r.ron * (2.0 * r.rod);
            nr.rsrc = t.srcs[r.rsrc as usize].relayed.map_or(-1, |s| s as i32);
        } else {
            let Ok(x) = t.spawn(r, rtype::REFLECTED, Some(mcolor)) else {
                return true;
            };
            nr = x;
            self.reflect_dir(r, &mut nr, &mut rpure);
        }
        t.rayvalue(&mut nr);
        nr.rcol *= nr.rcoef;
        r.mcol = nr.rcol;
        r.rcol += nr.rcol;
        r.rmt = r.rot;
        if rpure && is_flat_hit(t, r) {
            r.rmt += nr.distance();
        }
        true
    }
}

// ---------------------------------------------------------------------------------------
// glass (glass.c)

/// glass: thin glass with multiple internal reflections (glass.c).
#[derive(Debug, Clone)]
pub struct Glass {
    pub color: Color,
    pub rindex: f64,
}

impl Modifier for Glass {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        // 6.0a's m_glass: refraction below an ambient ray is in the photon map
        if t.ren.photon.amb_ray_in_pmap(r) {
            return true;
        }
        if !t.opts().backvis && r.rod <= 0.0 {
            t.raytrans(r);
            return true;
        }
        let mut mcolor = self.color;
        let hastrans = intens(mcolor) > 1e-15;
        if hastrans {
            mcolor = mcolor.max(Color::splat(1e-15));
        } else if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        let omod = modifier_of(t, this);
        t.raytexture(r, omod);
        if r.rod < 0.0 {
            r.flip_surface();
        }
        let hastexture = r.pert.dot(r.pert) > FTINY * FTINY;
        let (pnorm, pdot) = if hastexture {
            r.perturbed_normal()
        } else {
            (r.ron, r.rod)
        };
        let n = self.rindex;
        let cos2 = ((1.0 - 1.0 / (n * n)) + pdot * pdot / (n * n)).sqrt();
        if hastrans {
            mcolor = Color::new(
                mcolor.x.powf(1.0 / cos2),
                mcolor.y.powf(1.0 / cos2),
                mcolor.z.powf(1.0 / cos2),
            );
        }
        let mut r1e = (pdot - n * cos2) / (pdot + n * cos2);
        r1e *= r1e;
        let mut r1m = (1.0 / pdot - n / cos2) / (1.0 / pdot + n / cos2);
        r1m *= r1m;
        if hastrans {
            let tr = |d: f64| {
                0.5 * (1.0 - r1e) * (1.0 - r1e) * d / (1.0 - r1e * r1e * d * d)
                    + 0.5 * (1.0 - r1m) * (1.0 - r1m) * d / (1.0 - r1m * r1m * d * d)
            };
            let trans = Color::new(tr(mcolor.x), tr(mcolor.y), tr(mcolor.z)) * r.pcol;
            if let Ok(mut p) = t.spawn(r, rtype::TRANS, Some(trans)) {
                if r.crtype & (rtype::SHADOW | rtype::AMBIENT) == 0
                    && hastexture
                    && !uses_phong_smoothing(t, r)
                {
                    let d = r.dir + r.pert * (2.0 * (1.0 - n));
                    p.dir = if d.length() == 0.0 {
                        r.dir
                    } else {
                        d.normalize()
                    };
                } else {
                    p.dir = r.dir;
                }
                t.rayvalue(&mut p);
                p.rcol *= p.rcoef;
                r.rcol += p.rcol;
                if !hastexture || r.crtype & (rtype::SHADOW | rtype::AMBIENT) != 0 {
                    r.rxt = r.rot + p.distance();
                }
            }
        }
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        let rf = |d: f64| {
            let d = d * d;
            0.5 * r1e * (1.0 + (1.0 - 2.0 * r1e) * d) / (1.0 - r1e * r1e * d)
                + 0.5 * r1m * (1.0 + (1.0 - 2.0 * r1m) * d) / (1.0 - r1m * r1m * d)
        };
        let refl = Color::new(rf(mcolor.x), rf(mcolor.y), rf(mcolor.z));
        if let Ok(mut p) = t.spawn(r, rtype::REFLECTED, Some(refl)) {
            p.dir = r.dir + pnorm * (2.0 * pdot);
            t.rayvalue(&mut p);
            p.rcol *= p.rcoef;
            r.mcol = p.rcol;
            r.rcol += p.rcol;
            r.rmt = r.rot;
            if is_flat_hit(t, r) && (!hastexture || r.crtype & rtype::AMBIENT != 0) {
                r.rmt += p.distance();
            }
        }
        true
    }
    fn is_transparent(&self) -> bool {
        true
    }
}

// ---------------------------------------------------------------------------------------
// dielectric, interface (dielectric.c)

/// dielectric and interface: refraction with Fresnel reflection and absorption in the
/// medium (dielectric.c); with `-dH+` a dielectric's Hartmann constant disperses the light
/// sources seen through it ([`crate::dispersion`]).
#[derive(Debug, Clone)]
pub struct Dielectric {
    pub interface: bool,
    pub a: Vec<f64>,
}

fn mylog(x: f64) -> f64 {
    if x < 1e-40 {
        -100.0
    } else if x >= 1.0 {
        0.0
    } else {
        x.ln()
    }
}

impl Modifier for Dielectric {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        // 6.0a's m_dielectric, as m_glass
        if t.ren.photon.amb_ray_in_pmap(r) {
            return true;
        }
        let a = &self.a;
        let omod = modifier_of(t, this);
        t.raytexture(r, omod);
        let mut hastexture: i32 = (r.pert.dot(r.pert) > FTINY * FTINY) as i32;
        let (mut dnorm, mut cos1) = if hastexture != 0 {
            r.perturbed_normal()
        } else {
            (r.ron, r.rod)
        };
        let flatsurface = is_flat_hit(t, r) && (hastexture == 0 || r.crtype & rtype::AMBIENT != 0);
        let mut nratio = if self.interface {
            a[3] / a[7]
        } else {
            a[3] + a[4] / 500.0
        };
        let ctrans;
        let talb;
        let ext = |c: [f64; 3], p: Color| {
            Color::new(-mylog(c[0] * p.x), -mylog(c[1] * p.y), -mylog(c[2] * p.z))
        };
        if cos1 < 0.0 {
            hastexture = -hastexture;
            cos1 = -cos1;
            dnorm = -dnorm;
            r.cext = ext([a[0], a[1], a[2]], r.pcol);
            r.albedo = Color::ZERO;
            r.gecc = 0.0;
            if self.interface {
                ctrans = ext([a[4], a[5], a[6]], r.pcol);
                talb = Color::ZERO;
            } else {
                ctrans = DVec3::from_array(t.opts().cextinction);
                talb = DVec3::from_array(t.opts().salbedo);
            }
        } else {
            nratio = 1.0 / nratio;
            ctrans = ext([a[0], a[1], a[2]], r.pcol);
            talb = Color::ZERO;
            if self.interface {
                r.cext = ext([a[4], a[5], a[6]], r.pcol);
                r.albedo = Color::ZERO;
                r.gecc = 0.0;
            }
        }
        let d2 = 1.0 - nratio * nratio * (1.0 - cos1 * cos1);
        let refl;
        if d2 < FTINY {
            refl = 1.0;
        } else {
            let cos2 = d2.sqrt();
            let mut d1 = (cos1 - nratio * cos2) / (cos1 + nratio * cos2);
            let mut rr = d1 * d1;
            d1 = (1.0 / cos1 - nratio / cos2) / (1.0 / cos1 + nratio / cos2);
            rr += d1 * d1;
            rr *= 0.5;
            refl = rr;
            let trans = (1.0 - rr) * nratio * nratio;
            if let Ok(mut p) = t.spawn(r, rtype::REFRACTED, Some(Color::splat(trans))) {
                let mut d1 = nratio * cos1 - cos2;
                p.dir = r.dir * nratio + dnorm * d1;
                if hastexture != 0 && p.dir.dot(r.ron) * hastexture as f64 >= -FTINY {
                    d1 *= hastexture as f64;
                    p.dir = (r.dir * nratio + r.ron * d1).normalize();
                }
                // the exit ray of a dispersing dielectric shows the sources it disperses
                // instead (Radiance dielectric.c built with DISPERSE; our -dH+)
                let dispersed = !self.interface
                    && r.rod <= 0.0
                    && r.crtype & rtype::SHADOW == 0
                    && t.opts().disperse
                    && t.opts().directvis
                    && a[4] != 0.0
                    && crate::dispersion::disperse(t, r, a[3], a[4], p.dir, trans, ctrans, talb);
                if !dispersed {
                    p.cext = ctrans;
                    p.albedo = talb;
                    t.rayvalue(&mut p);
                    p.rcol *= p.rcoef;
                    r.rcol += p.rcol;
                    if flatsurface || (1.0 - FTINY..=1.0 + FTINY).contains(&nratio) {
                        r.rxt = r.rot + p.distance();
                    }
                }
            }
        }
        if r.crtype & rtype::SHADOW == 0 {
            if let Ok(mut p) = t.spawn(r, rtype::REFLECTED, Some(Color::splat(refl))) {
                p.dir = r.dir + dnorm * (2.0 * cos1);
                if hastexture != 0 && p.dir.dot(r.ron) * hastexture as f64 <= FTINY {
                    p.dir = r.dir + r.ron * (2.0 * r.rod);
                }
                t.rayvalue(&mut p);
                p.rcol *= p.rcoef;
                r.mcol = p.rcol;
                r.rcol += p.rcol;
                r.rmt = r.rot;
                if flatsurface {
                    r.rmt += p.distance();
                }
            }
        }
        true
    }
    fn is_transparent(&self) -> bool {
        true
    }
}

// ---------------------------------------------------------------------------------------
// light, illum, glow, spotlight (source.c m_light)

/// light, illum, glow and spotlight (Radiance m_light()).
#[derive(Debug, Clone)]
pub struct Light {
    pub kind: LightKind,
    pub color: Color,
    /// illum's alternate material.
    pub alt: Option<i32>,
    pub spot: Option<crate::source::Spot>,
}

impl Light {
    fn distglow(&self, d: f64) -> bool {
        matches!(self.kind, LightKind::Glow { radius } if radius >= -FTINY && d > radius)
    }
}

impl Modifier for Light {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        let scene = t.scene();
        // badcomponent: ambient and specular rays must not count sources; with photon
        // maps neither do shadow and ambient rays through glass (6.0a's srcRayInPmap)
        if t.ren.photon.src_ray_in_pmap(r)
            || r.crtype & (rtype::AMBIENT | rtype::SPECULAR) != 0
                && !(r.crtype & rtype::SHADOW != 0 || r.rod < 0.0 || self.distglow(r.rot))
        {
            r.rcoef = Color::ZERO;
            return true;
        }
        // the tracer's sources (the annual study's differ from the scene's): object, flags
        let src = if r.rsrc >= 0 {
            t.srcs.get(r.rsrc as usize).map(|s| (s.so, s.sflags))
        } else {
            None
        };
        let is_illum = self.kind == LightKind::Illum;
        if let Some((so, sflags)) = src {
            if HitObj::Obj(so) != r.ro {
                // wrongsource unless an illum that may pass
                let weak = {
                    let m = scene.objects[so as usize].material;
                    scene.modifier(m).is_some_and(|md| {
                        matches!(
                            md.light_info(),
                            Some((LightKind::Illum, _)) | Some((LightKind::Glow { .. }, _))
                        )
                    })
                };
                let illumblock = sflags & SVIRTUAL == 0 && r.rod > 0.0 && weak;
                if !is_illum || illumblock {
                    r.rcoef = Color::ZERO;
                    return true;
                }
            }
        }
        // passillum
        if is_illum
            && (r.rsrc < 0
                || src.is_none_or(|(so, sflags)| HitObj::Obj(so) != r.ro || sflags & SVIRTUAL != 0))
        {
            if let Some(alt) = self.alt {
                return t.rayshade(r, alt);
            }
            t.raytrans(r);
            return true;
        }
        // srcignore (-dv)
        if !(t.opts().directvis || r.crtype & rtype::SHADOW != 0 || self.distglow(r.primary_dist()))
        {
            r.rcoef = Color::ZERO;
            return true;
        }
        if r.rod < 0.0 {
            // 6.0a: with -bv- the back of a source lets the ray through (it was black)
            if !t.opts().backvis {
                t.raytrans(r);
            }
            return true;
        }
        if let Some(sp) = &self.spot {
            if crate::source::spot_out(r, sp) {
                return true;
            }
        }
        let omod = modifier_of(t, this);
        t.raytexture(r, omod);
        r.rcol = t.light_color(this, self.color) * r.pcol;
        true
    }
    fn light_info(&self) -> Option<(LightKind, Color)> {
        Some((self.kind, self.color))
    }
    fn is_transparent_illum(&self) -> bool {
        self.kind == LightKind::Illum && self.alt.is_none()
    }
}

// ---------------------------------------------------------------------------------------
// antimatter (m_clip.c)

/// antimatter: surfaces of the listed modifiers are invisible inside it (m_clip.c). With a
/// non-void first modifier, a ray inside a clipped object (by its ancestry, see
/// [`crate::ray::Ancestry`]) sees the cut surface ("cap") in that material.
#[derive(Debug, Clone)]
pub struct Antimatter {
    pub mods: Vec<i32>,
    pub first: i32,
}

impl Modifier for Antimatter {
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        let mut cset = r.clipset;
        let entering = r.rod > 0.0;
        for &m in self.mods.iter().rev() {
            if entering {
                cset.insert(m);
            } else {
                cset.remove(m);
            }
        }
        r.newcset = cset;
        // a material first: inside the cut object (more front-side entries than exits
        // along the ray's ancestry), the cut face shows that material
        if self.first != OVOID && r.ancestry.inside_count(&self.mods) > 0 {
            r.flip_surface();
            return t.rayshade(r, self.first);
        }
        t.raytrans(r);
        true
    }
    fn is_antimatter(&self) -> bool {
        true
    }
}
