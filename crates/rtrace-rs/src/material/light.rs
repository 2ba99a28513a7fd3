//! light, illum, glow and spotlight (Radiance source.c m_light): emitting materials as rays
//! see them.

use super::*;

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
    pub(super) fn distglow(&self, d: f64) -> bool {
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
