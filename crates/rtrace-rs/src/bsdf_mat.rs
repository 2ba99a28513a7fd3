//! The BSDF and aBSDF materials (Radiance m_bsdf.c, as 6.0a renders them): scattering
//! from an XML BSDF file ([`rad_bsdf`]) in a frame made of the surface normal and an up
//! vector from the material's function file. BSDF's thickness hides proxied geometry
//! (view and shadow rays pass, transmitted samples start beneath the surface); aBSDF
//! finds a peak in the transmission ("through" component) and sends it as one ray, so that
//! view and shadow rays see through. The diffuse arguments add to the file's Lambertian
//! parts; the non-diffuse part is sampled (-ss, -st) and evaluated toward the sources.

use crate::geometry::FTINY;
use crate::material::{modifier_of, Modifier};
use crate::patterns::{build_ctx, FuncCtx, FuncEnv};
use crate::ray::{bright, rtype, Color, Ray};
use crate::renderer::{Rng, Tracer};
use crate::scene_input::Primitive;
use glam::DVec3;
use rad_bsdf::{color, Bsdf, Df, Parts, Query, Xy};
use std::cell::RefCell;
use std::f64::consts::PI;
use std::sync::Arc;

/// A BSDF or aBSDF material.
pub struct BsdfMat {
    /// aBSDF (peak extraction, no thickness) rather than BSDF.
    absdf: bool,
    /// Expressions: the thickness (BSDF only), then the up vector's three.
    ctx: FuncCtx,
    sd: Arc<Bsdf>,
    /// Diffuse colours added to the file's: front and back reflection, transmission.
    front: Option<Color>,
    back: Option<Color>,
    trans: Option<Color>,
    /// A BSDF whose thickness argument is not "0" (6.0a's isBSDFproxy()).
    proxy: bool,
    name: String,
}

/// Load (once per file) the BSDF named `name` along RAYPATH, printing what loading noticed
/// (6.0a's over-100 % warnings and ours); 6.0a's messages for what is wrong.
pub fn load_bsdf(env: &mut FuncEnv, name: &str) -> Result<Arc<Bsdf>, String> {
    if let Some(b) = env.bsdfs.get(name) {
        return Ok(b.clone());
    }
    let Some(path) = rad_expr::find_file(name) else {
        return Err(format!("cannot find BSDF file \"{name}\""));
    };
    let b = Bsdf::load(&path, name).map_err(|e| e.to_string())?;
    for w in b.over_unity_warnings().iter().chain(&b.warnings) {
        crate::rtrace::diagnostics::warning(w.clone());
    }
    let b = Arc::new(b);
    env.bsdfs.insert(name.to_string(), b.clone());
    Ok(b)
}

/// RGB of a BSDF value given as CIE XYZ (m_bsdf.c cvt_sdcolor, ccy2rgb); a grey value
/// stays exactly grey.
fn xyz_rgb(v: [f64; 3]) -> Color {
    let tol = 1e-9 * v[1].abs();
    if (v[0] - v[1]).abs() <= tol && (v[2] - v[1]).abs() <= tol {
        Color::splat(v[1])
    } else {
        crate::dispersion::cie_rgb(v)
    }
}

/// RGB of a BSDF value given as CIE Y and chromaticity (None: grey).
fn ccy_rgb(y: f64, xy: Option<Xy>) -> Color {
    match xy {
        Some(c) if c != color::WHITE => crate::dispersion::cie_rgb(color::xyz(c, y)),
        _ => Color::splat(y),
    }
}

/// RGB of a Lambertian part (hemispherical Y and chromaticity) scaled by `f`.
fn lamb_rgb((y, xy): (f64, Xy), f: f64) -> Color {
    ccy_rgb(y * f, Some(xy))
}

impl BsdfMat {
    pub fn build(p: &Primitive, env: &mut FuncEnv) -> Result<BsdfMat, String> {
        let absdf = p.kind == "aBSDF";
        let hasthick = usize::from(!absdf);
        let nf = p.rargs.len();
        if p.sargs.len() < hasthick + 5 || nf > 9 || !nf.is_multiple_of(3) {
            return Err("bad # arguments".into());
        }
        // m_bsdf.c getfunc(m, 5, 0x1d, 1) and getfunc(m, 4, 0xe, 1)
        let ctx = if absdf {
            build_ctx(p, env, 4, &[1, 2, 3], &[])?
        } else {
            build_ctx(p, env, 5, &[0, 2, 3, 4], &[])?
        };
        let sd = load_bsdf(env, &p.sargs[hasthick])?;
        let c =
            |k: usize| (nf >= 3 * (k + 1)).then(|| Color::from_slice(&p.rargs[3 * k..3 * k + 3]));
        Ok(BsdfMat {
            absdf,
            ctx,
            sd,
            front: c(0),
            back: c(1),
            trans: c(2),
            proxy: !absdf && p.sargs[0] != "0",
            name: p.name.clone(),
        })
    }
}

/// One shading's state (m_bsdf.c's BSDFDAT).
struct Shade<'a> {
    sd: &'a Bsdf,
    /// The normal, turned toward the ray's side after the frame is made.
    pnorm: DVec3,
    /// The ray's return direction in the BSDF frame.
    vray: DVec3,
    /// Square roots of the smallest and largest projected solid angle at `vray`.
    sr_vpsa: [f64; 2],
    /// Rows: the frame's x, y, z in world coordinates (world -> local).
    toloc: [DVec3; 3],
    thick: f64,
    cthru: Color,
    cthru_surr: Color,
    rdiff: Color,
    tdiff: Color,
    runsamp: Color,
    tunsamp: Color,
    pcol: Color,
    rod: f64,
    rweight: f64,
    specjitter: f64,
}

impl Shade<'_> {
    fn to_local(&self, v: DVec3) -> Option<DVec3> {
        let l = DVec3::new(
            self.toloc[0].dot(v),
            self.toloc[1].dot(v),
            self.toloc[2].dot(v),
        );
        let n = l.length();
        (n > 0.0).then(|| l / n)
    }

    fn to_world(&self, v: DVec3) -> Option<DVec3> {
        let w = self.toloc[0] * v.x + self.toloc[1] * v.y + self.toloc[2] * v.z;
        let n = w.length();
        (n > 0.0).then(|| w / n)
    }

    /// The transmission component on the side the ray hit.
    fn trans_df(&self) -> Option<&Df> {
        self.sd.transmission(self.rod > 0.0)
    }

    /// The return direction jittered within `sr_psa` (m_bsdf.c bsdf_jitter).
    fn jitter(&self, sr_psa: f64, rng: &mut Rng) -> DVec3 {
        let mut s = sr_psa;
        if self.specjitter < 1.0 {
            s *= self.specjitter;
        }
        if s <= FTINY {
            return self.vray;
        }
        let mut v = self.vray;
        v.x += s * (0.5 - rng.next_f64());
        v.y += s * (0.5 - rng.next_f64());
        v.normalize()
    }

    fn size_min(&self, v1: DVec3, v2: DVec3) -> f64 {
        self.sd.size(v1, Some(v2), Query::Min).map_or(0.0, |p| p[0])
    }

    /// The "through" peak of aBSDF (m_bsdf.c compute_through): the transmitted colour of
    /// the peak around the view direction, and the average BTDF around it.
    fn compute_through(&mut self) {
        const DIRS: [[f32; 2]; 29] = [
            [0.0, 0.0],
            [-0.6, 0.0],
            [0.0, 0.6],
            [0.0, -0.6],
            [0.6, 0.0],
            [-0.6, 0.6],
            [-0.6, -0.6],
            [0.6, 0.6],
            [0.6, -0.6],
            [-1.2, 0.0],
            [0.0, 1.2],
            [0.0, -1.2],
            [1.2, 0.0],
            [-1.2, 1.2],
            [-1.2, -1.2],
            [1.2, 1.2],
            [1.2, -1.2],
            [-1.8, 0.0],
            [0.0, 1.8],
            [0.0, -1.8],
            [1.8, 0.0],
            [-1.8, 1.8],
            [-1.8, -1.8],
            [1.8, 1.8],
            [1.8, -1.8],
            [-2.4, 0.0],
            [0.0, 2.4],
            [0.0, -2.4],
            [2.4, 0.0],
        ];
        let Some(dfp) = self.trans_df() else { return };
        if bright(self.pcol) <= FTINY {
            return;
        }
        let min_psa = dfp.min_proj_sa;
        let srchrad = min_psa.sqrt();
        let mut samp = [(0.0f64, DVec3::ZERO, Color::ZERO); 29];
        for (s, d) in samp.iter_mut().zip(DIRS) {
            let tdir = DVec3::new(
                -self.vray.x + d[0] as f64 * srchrad,
                -self.vray.y + d[1] as f64 * srchrad,
                -self.vray.z,
            )
            .normalize();
            let v = self.sd.eval_xyz(self.vray, tdir);
            *s = (v[1], tdir, xyz_rgb(v));
        }
        samp.sort_by(|a, b| b.0.total_cmp(&a.0));
        if samp[0].0 <= FTINY {
            return;
        }
        let (mut vpeak, mut vsurr) = (Color::ZERO, Color::ZERO);
        let (mut vypeak, mut tomsum, mut tomsurr) = (0.0, 0.0, 0.0);
        let mut ns = 0.0;
        for i in 0..samp.len() {
            if i > 0 && samp[i].0 == samp[i - 1].0 {
                continue; // taken as the same sample
            }
            let tomega = self.size_min(self.vray, samp[i].1);
            let vcol = samp[i].2 * tomega;
            if tomega > 1.5 * min_psa || vypeak > 8.0 * samp[i].0 * ns {
                if i == 0 {
                    return;
                }
                vsurr += vcol;
                tomsurr += tomega;
                continue;
            }
            vpeak += vcol;
            tomsum += tomega;
            vypeak += samp[i].0;
            ns += 1.0;
        }
        // 6.0a: no peak without enough surround, the diffuse transmission taken out of
        // both, and nothing below 0.05 %
        if tomsurr < 0.2 * tomsum {
            return;
        }
        vsurr /= tomsurr;
        let btdiff = lamb_rgb(self.sd.lamb(false, self.vray.z > 0.0), 1.0 / PI);
        vpeak = (vpeak - btdiff * tomsum).max(Color::ZERO);
        vsurr = (vsurr - btdiff).max(Color::ZERO);
        if bright(vpeak) < 0.0005 {
            return;
        }
        self.cthru = self.pcol * vpeak;
        self.cthru_surr = self.pcol * vsurr;
    }

    /// The non-diffuse coefficient toward a source in world direction `ldir` of solid
    /// angle `omega`, None where there is none (m_bsdf.c direct_specular_OK).
    fn direct_specular(&self, ldir: DVec3, omega: f64, rng: &mut Rng) -> Option<Color> {
        let vsrc = self.to_local(ldir)?;
        let sd = self.sd;
        // a source behind the peak: its surround only (the peak went as a ray)
        if (vsrc.z > 0.0) != (self.vray.z > 0.0) && bright(self.cthru) > FTINY {
            let dx = vsrc.x + self.vray.x;
            let dy = vsrc.y + self.vray.y;
            if let Some(dfp) = self.trans_df() {
                let tomega = omega * vsrc.z.abs();
                let m = dfp.min_proj_sa;
                if dx * dx + dy * dy <= (2.5 * 4.0 / PI) * (tomega + m + 2.0 * (tomega * m).sqrt())
                {
                    if bright(self.cthru_surr) <= FTINY {
                        return None;
                    }
                    return Some(self.cthru_surr);
                }
            }
        }
        let lamb = match (vsrc.z > 0.0, self.vray.z > 0.0) {
            (true, true) => {
                sd.rf.as_ref()?;
                sd.lamb(true, true)
            }
            (false, false) => {
                sd.rb.as_ref()?;
                sd.lamb(true, false)
            }
            (false, true) | (true, false) => {
                if sd.tf.is_none() && sd.tb.is_none() {
                    return None;
                }
                sd.lamb(false, vsrc.z <= 0.0)
            }
        };
        let (diff_y, cdiff) = if lamb.0 > FTINY {
            (lamb.0 / PI, lamb_rgb(lamb, 1.0 / PI))
        } else {
            (0.0, Color::ZERO)
        };
        let tomega = self.size_min(self.vray, vsrc);
        let tsr = tomega.sqrt();
        let mut nsamp = 1;
        if tsr > 0.0 {
            nsamp = (4.0 * self.specjitter * self.rweight + 0.5) as i32;
            nsamp += i32::from(nsamp == 0);
        }
        let (mut sum, mut scnt) = (Color::ZERO, 0);
        for _ in 0..nsamp {
            let vjit = self.jitter(tsr, rng);
            let v = sd.eval_xyz(vjit, vsrc);
            if v[1] - diff_y <= FTINY {
                scnt += 1; // a sample of no specular part still counts
                continue;
            }
            if self.size_min(vjit, vsrc) < 0.12 * tomega {
                continue; // a finer cell than the one aimed at: not safe to include
            }
            sum += xyz_rgb(v);
            scnt += 1;
        }
        if scnt == 0 {
            return None;
        }
        let mut c = sum / scnt as f64;
        if diff_y > FTINY {
            c = (c - cdiff).max(Color::ZERO);
        }
        Some(c)
    }

    /// m_bsdf.c dir_bsdf (`refl` and `trans`), dir_brdf (`refl` only), dir_btdf
    /// (`trans` only).
    fn direct(&self, ldir: DVec3, omega: f64, refl: bool, trans: bool, rng: &mut Rng) -> Color {
        let ldot = self.pnorm.dot(ldir);
        if refl && !trans && ldot <= FTINY || trans && !refl && ldot >= -FTINY {
            return Color::ZERO;
        }
        if (-FTINY..=FTINY).contains(&ldot) {
            return Color::ZERO;
        }
        let mut c = Color::ZERO;
        if ldot > 0.0 && bright(self.rdiff) > FTINY {
            c += self.rdiff * (ldot * omega / PI);
        }
        if ldot < 0.0 && bright(self.tdiff) > FTINY {
            c += self.tdiff * (-ldot * omega / PI);
        }
        let Some(mut s) = self.direct_specular(ldir, omega, rng) else {
            return c;
        };
        if ldot < 0.0 {
            s *= self.pcol; // the pattern on transmission only
            c + s * (-ldot * omega)
        } else {
            c + s * (ldot * omega)
        }
    }
}

impl BsdfMat {
    /// m_bsdf.c sample_sdcomp: rays sampled from one component.
    fn sample_component(&self, t: &mut Tracer, r: &mut Ray, nd: &Shade, df: &Df, xmit: bool) {
        let hasthru =
            xmit && r.crtype & (rtype::SPECULAR | rtype::AMBIENT) == 0 && bright(nd.cthru) > FTINY;
        let specjitter = nd.specjitter;
        let mut nstarget = 1i64;
        if specjitter > 1.5 {
            nstarget = (specjitter * r.rweight + 0.5) as i64;
            nstarget += i64::from(nstarget == 0);
        }
        let minweight = t.opts().minweight;
        let mut n = 0i64;
        while n < nstarget {
            let xrand = if nstarget == 1 {
                let x = t.rng.next_f64();
                if specjitter < 1.0 {
                    0.5 + specjitter * (x - 0.5)
                } else {
                    x
                }
            } else {
                (n as f64 + t.rng.next_f64()) / nstarget as f64
            };
            let vinc = nd.jitter(nd.sr_vpsa[0], &mut t.rng);
            let (mut y, vsmp) = {
                let rng = &mut t.rng;
                match df.sample(vinc, xrand.min(0.999999999), &mut || rng.next_f64()) {
                    Ok(s) => s,
                    Err(_) => break,
                }
            };
            if y <= FTINY {
                break;
            }
            if hasthru {
                let dx = vinc.x + vsmp.x;
                let dy = vinc.y + vsmp.y;
                if dx * dx + dy * dy <= nd.sr_vpsa[0] * nd.sr_vpsa[0] {
                    n += 1;
                    continue; // the view sample went as the through ray
                }
            }
            let Some(dir) = nd.to_world(vsmp) else { break };
            if nstarget > 1 {
                y /= nstarget as f64;
            }
            // the sample's colour: its entry's chromaticity at the sampled total
            let mut coef = ccy_rgb(y, df.chroma(vinc, vsmp));
            if xmit {
                coef *= nd.pcol;
            }
            let rt = if xmit {
                rtype::TSPECULAR
            } else {
                rtype::RSPECULAR
            };
            match t.spawn(r, rt, Some(coef)) {
                Ok(mut sr) => {
                    sr.dir = dir;
                    if xmit && nd.thick != 0.0 {
                        sr.org -= r.ron * nd.thick;
                    }
                    t.rayvalue(&mut sr);
                    r.rcol += sr.rcol * sr.rcoef;
                }
                Err(sr) => {
                    if n == 0 && nstarget > 1 {
                        let was = nstarget;
                        nstarget = (nstarget as f64 * sr.rweight / (minweight + 1e-20)) as i64;
                        if nstarget == was {
                            break;
                        }
                        n = 0;
                        continue;
                    }
                }
            }
            n += 1;
        }
    }

    /// m_bsdf.c sample_sdf: the through ray, then the reflection's or the transmission's
    /// non-diffuse part, sampled above -st or kept as an unsampled diffuse amount.
    fn sample_df(&self, t: &mut Tracer, r: &mut Ray, nd: &mut Shade, xmit: bool) {
        let sd = nd.sd;
        let df = if xmit {
            nd.trans_df()
        } else if nd.rod > 0.0 {
            sd.rf.as_ref()
        } else {
            sd.rb.as_ref()
        };
        let Some(df) = df else { return };
        let mut hasthru =
            xmit && r.crtype & (rtype::SPECULAR | rtype::AMBIENT) == 0 && bright(nd.cthru) > FTINY;
        let mut b = 0.0;
        if hasthru {
            match t.spawn(r, rtype::TRANS, Some(nd.cthru)) {
                Ok(mut tr) => {
                    tr.dir = r.dir;
                    t.rayvalue(&mut tr);
                    r.rcol += tr.rcol * tr.rcoef;
                    r.rxt = r.rot + tr.distance();
                    b = bright(nd.cthru);
                }
                Err(_) => hasthru = false,
            }
        }
        let _ = hasthru;
        if df.max_hemi - b <= FTINY {
            b = 0.0;
        } else {
            let vjit = nd.jitter(nd.sr_vpsa[1], &mut t.rng);
            let parts = if xmit { Parts::SPEC_T } else { Parts::SPEC_R };
            b = (sd.direct_hemi(vjit, parts) - b).max(0.0);
        }
        if b <= t.opts().specthresh + FTINY {
            if b > FTINY {
                // (6.0a: no colour from the BSDF here; the pattern on transmission only)
                if xmit {
                    nd.tunsamp = nd.pcol * b;
                } else {
                    nd.runsamp = Color::splat(b);
                }
            }
            return;
        }
        self.sample_component(t, r, nd, df, xmit);
    }
}

impl Modifier for BsdfMat {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        let hitfront = r.rod > 0.0;
        if !hitfront && !t.opts().backvis {
            t.raytrans(r);
            return true;
        }
        let hasthick = !self.absdf;
        let mut ev = [0.0; 4];
        let nexpr = if hasthick { 4 } else { 3 };
        if !self.ctx.eval_all(t, r, &mut ev[..nexpr]) {
            return true;
        }
        let mut thick = if hasthick { ev[0] } else { 0.0 };
        if (-FTINY..=FTINY).contains(&thick) {
            thick = 0.0;
        }
        let shadow = r.crtype & rtype::SHADOW != 0;
        if thick != 0.0
            && (shadow
                || r.crtype & (rtype::SPECULAR | rtype::AMBIENT) == 0
                || (thick > 0.0) != hitfront)
        {
            t.raytrans(r); // the proxy hides itself
            return true;
        }
        if hasthick && shadow {
            return true;
        }
        let sd: &Bsdf = &self.sd;
        if shadow && sd.tf.is_none() && sd.tb.is_none() {
            return true;
        }
        let extra = if hitfront { self.front } else { self.back };
        let mut rdiff = lamb_rgb(sd.lamb(true, hitfront), 1.0) + extra.unwrap_or(Color::ZERO);
        let mut tdiff = lamb_rgb(sd.lamb(false, hitfront), 1.0);
        if let Some(c) = self.trans {
            tdiff += c;
        }
        t.raytexture(r, modifier_of(t, this));
        rdiff *= r.pcol;
        tdiff *= r.pcol;
        let off = usize::from(hasthick);
        // m_bsdf.c: the up vector and thickness to world coordinates through the
        // modifier's forward transform, then the instance's
        let mut up = DVec3::new(ev[off], ev[off + 1], ev[off + 2]);
        if self.ctx.own_xf {
            up = self.ctx.fwd.vector(up);
            thick *= self.ctx.fwd.sca;
        }
        if let Some(x) = crate::patterns::hit_xf(t, r) {
            up = x.fwd().vector(up);
            thick *= x.fwd().scale;
        }
        let (pnorm, _) = r.perturbed_normal();
        // the frame (bsdf.c SDcompXform): z the normal, x = up x z, y = z x x
        let z = pnorm.normalize_or_zero();
        let x = up.cross(z).normalize_or_zero();
        if z == DVec3::ZERO || x == DVec3::ZERO {
            crate::rtrace::diagnostics::warning(format!(
                "{} \"{}\": Illegal orientation vector",
                if self.absdf { "aBSDF" } else { "BSDF" },
                self.name
            ));
            return true;
        }
        let y = z.cross(x);
        let mut nd = Shade {
            sd,
            pnorm,
            vray: DVec3::ZERO,
            sr_vpsa: [0.0; 2],
            toloc: [x, y, z],
            thick,
            cthru: Color::ZERO,
            cthru_surr: Color::ZERO,
            rdiff,
            tdiff,
            runsamp: Color::ZERO,
            tunsamp: Color::ZERO,
            pcol: r.pcol,
            rod: r.rod,
            rweight: r.rweight,
            specjitter: t.opts().specjitter,
        };
        let Some(vray) = nd.to_local(-r.dir) else {
            return true;
        };
        nd.vray = vray;
        if self.absdf {
            nd.compute_through();
            if shadow {
                if let Ok(mut tr) = t.spawn(r, rtype::TRANS, Some(nd.cthru)) {
                    tr.dir = r.dir;
                    t.rayvalue(&mut tr);
                    r.rcol = tr.rcol * tr.rcoef;
                }
                return true;
            }
        }
        let psa = sd.size(vray, None, Query::MinMax).unwrap_or([PI, PI]);
        nd.sr_vpsa = [psa[0].sqrt(), psa[1].sqrt()];
        if !hitfront {
            nd.pnorm = -nd.pnorm;
        }
        self.sample_df(t, r, &mut nd, false);
        self.sample_df(t, r, &mut nd, true);
        let ctmp = nd.rdiff + nd.runsamp;
        if bright(ctmp) > FTINY {
            let mut c = ctmp;
            t.mult_ambient(&mut c, r, nd.pnorm);
            r.rcol += c;
        }
        let ctmp = nd.tdiff + nd.tunsamp;
        if bright(ctmp) > FTINY {
            let mut c = ctmp;
            if thick != 0.0 {
                let save = r.rop;
                r.rop += r.ron * thick;
                t.mult_ambient(&mut c, r, -nd.pnorm);
                r.rop = save;
            } else {
                t.mult_ambient(&mut c, r, -nd.pnorm);
            }
            r.rcol += c;
        }
        let rng = RefCell::new(Rng::new(t.rng.next_f64().to_bits()));
        let nd = &nd;
        if sd.tf.is_none() && sd.tb.is_none() && bright(nd.tdiff) <= FTINY {
            t.direct(r, &|l, om| {
                nd.direct(l, om, true, false, &mut rng.borrow_mut())
            });
        } else if thick == 0.0 {
            t.direct(r, &|l, om| {
                nd.direct(l, om, true, true, &mut rng.borrow_mut())
            });
        } else {
            t.direct(r, &|l, om| {
                nd.direct(l, om, true, false, &mut rng.borrow_mut())
            });
            let save = r.rop;
            r.rop -= r.ron * thick;
            t.direct(r, &|l, om| {
                nd.direct(l, om, false, true, &mut rng.borrow_mut())
            });
            r.rop = save;
        }
        true
    }

    fn is_transparent(&self) -> bool {
        // 6.0a's istransp() (aBSDF) or isBSDFproxy() (a BSDF with a thickness)
        self.absdf || self.proxy
    }

    fn diffuse_reflectance(&self) -> Color {
        lamb_rgb(self.sd.lamb(true, true), 1.0) + self.front.unwrap_or(Color::ZERO)
    }
}
