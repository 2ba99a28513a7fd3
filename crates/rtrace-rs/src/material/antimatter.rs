//! antimatter (Radiance m_clip.c): the material that cuts other materials out of a volume.

use super::*;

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
