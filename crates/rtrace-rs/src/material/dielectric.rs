//! dielectric and interface (Radiance dielectric.c): refraction by Snell's law with Fresnel
//! reflection and absorption.

use super::*;

/// dielectric and interface: refraction with Fresnel reflection and absorption in the
/// medium (dielectric.c); with `-dH+` a dielectric's Hartmann constant disperses the light
/// sources seen through it ([`crate::dispersion`]).
#[derive(Debug, Clone)]
pub struct Dielectric {
    pub interface: bool,
    pub a: Vec<f64>,
}

pub(super) fn mylog(x: f64) -> f64 {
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
