//! glass (Radiance glass.c): thin glass with multiple internal reflections.

use super::*;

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
