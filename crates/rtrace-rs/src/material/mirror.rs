//! mirror (Radiance m_mirror.c): the virtual-source mirror, its alternate material, and the
//! transparency test of a material chain.

use super::*;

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
    pub(super) fn reflect_dir(&self, r: &Ray, nr: &mut Ray, rpure: &mut bool) {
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
pub(super) fn chain_material_transparent(t: &Tracer, m: i32) -> Option<bool> {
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
