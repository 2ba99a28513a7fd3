//! ashik2 (Radiance ashikhmin.c): the Ashikhmin-Shirley anisotropic model, Schlick's
//! Fresnel term, its sampling, and this project's lobe exponents that follow the angle of
//! incidence.

use super::normal::multi_target;
use super::*;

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
pub(super) fn schlick_fres(dprod: f64) -> f64 {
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

pub(super) const SPA_REFL: u32 = 0o1;
pub(super) const SPA_FLAT: u32 = 0o2;
pub(super) const SPA_RBLT: u32 = 0o10;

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
pub(super) fn ashiksamp(t: &mut Tracer, r: &mut Ray, nd: &AshikDat) {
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
