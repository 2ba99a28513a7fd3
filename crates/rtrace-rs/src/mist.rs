//! mist (Radiance m_mist.c): a boundary of a participating medium. A ray entering it
//! adds the mist's extinction (times the pattern colour) and sets its scattering albedo
//! and eccentricity; a ray leaving it takes them off again (never below the global `-me`,
//! with `-ma`/`-mg` restored). The medium's effect along the ray is the renderer's
//! rayparticipate(). In-scattering from light sources named in the string arguments needs
//! a per-ray source list (Radiance RAY slights) the ray record does not have, so a mist
//! naming sources is refused rather than rendered without it.

use crate::material::{modifier_of, Modifier};
use crate::ray::{rtype, Color, Ray};
use crate::renderer::Tracer;
use crate::scene_input::Primitive;

/// mist.
pub struct Mist {
    /// Extinction (red green blue), if given.
    ext: Option<Color>,
    albedo: Option<Color>,
    gecc: Option<f64>,
}

impl Mist {
    pub fn build(p: &Primitive) -> Result<Mist, String> {
        let a = &p.rargs;
        if a.len() > 7 {
            return Err(format!(
                "bad arguments ({} real arguments, at most 7)",
                a.len()
            ));
        }
        if !p.sargs.is_empty() {
            return Err(format!(
                "mist with light sources ({}) is not supported yet by this rtrace (their in-scattering needs per-ray source lists)",
                p.sargs.join(" ")
            ));
        }
        let c = |i: usize| Color::new(a[i], a[i + 1], a[i + 2]);
        Ok(Mist {
            ext: (a.len() > 2).then(|| c(0)),
            albedo: (a.len() > 5).then(|| c(3)),
            gecc: a.get(6).copied(),
        })
    }
}

impl Modifier for Mist {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        let mext = match self.ext {
            Some(e) => {
                let omod = modifier_of(t, this);
                t.raytexture(r, omod);
                e * r.pcol
            }
            None => Color::ZERO,
        };
        let Ok(mut p) = t.spawn(r, rtype::TRANS, None) else {
            return true;
        };
        p.dir = r.dir;
        if r.rod > 0.0 {
            p.cext += mext;
            if let Some(al) = self.albedo {
                p.albedo = al;
            }
            if let Some(g) = self.gecc {
                p.gecc = g;
            }
        } else {
            let o = t.opts();
            p.cext = (r.cext - mext).max(Color::from_array(o.cextinction));
            if self.albedo.is_some() {
                p.albedo = Color::from_array(o.salbedo);
            }
            if self.gecc.is_some() {
                p.gecc = o.seccg;
            }
        }
        t.rayvalue(&mut p);
        r.rcol = p.rcol;
        r.mcol = p.mcol;
        r.rmt = r.rot + p.rmt;
        r.rxt = r.rot + p.rxt;
        true
    }
    fn is_transparent(&self) -> bool {
        true
    }
}
