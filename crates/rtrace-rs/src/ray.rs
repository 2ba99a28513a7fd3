//! The ray record (Radiance's `RAY`): origin, direction, hit, returned colours, and the few
//! facts about its ancestry the shading rules need. Colours are `DVec3` (r, g, b).

use crate::geometry::{FHUGE, FTINY};
use glam::DVec3;

/// An RGB colour or coefficient.
pub type Color = DVec3;

/// Radiance's `bright()`: luminance weights of its RGB primaries (CIE_rf, CIE_gf, CIE_bf),
/// defined once in rad-picture.
#[inline]
pub fn bright(c: Color) -> f64 {
    let w = rad_picture::RGB_TO_Y;
    w[0] * c.x + w[1] * c.y + w[2] * c.z
}

/// Radiance's `intens()`: the largest component.
#[inline]
pub fn intens(c: Color) -> f64 {
    c.x.max(c.y).max(c.z)
}

/// Ray type flags, with the values of Radiance 6.0a's ray.h. 6.0a splits shadow, ambient
/// and specular rays into a reflected (R*) and a transmitted (T*) kind: only the reflected
/// kinds are reflections (RAYREFL), which count towards -lr and start afresh in
/// rayorigin(); a transmitted one, like TRANS, keeps its parent's source index, remaining
/// -ld distance and new antimatter clip set.
pub mod rtype {
    pub const PRIMARY: u16 = 0o1;
    /// Shadow ray reflected off the surface (6.0a's RSHADOW): the source lies on the
    /// side the ray came from.
    pub const RSHADOW: u16 = 0o2;
    pub const REFLECTED: u16 = 0o4;
    pub const REFRACTED: u16 = 0o10;
    pub const TRANS: u16 = 0o20;
    /// Diffuse interreflection on the side the ray came from (6.0a's RAMBIENT).
    pub const RAMBIENT: u16 = 0o40;
    /// Reflected specular (6.0a's RSPECULAR).
    pub const RSPECULAR: u16 = 0o100;
    /// Shadow ray through the surface (6.0a's TSHADOW): the source lies behind it.
    pub const TSHADOW: u16 = 0o200;
    /// Diffuse interreflection from behind the surface (6.0a's TAMBIENT).
    pub const TAMBIENT: u16 = 0o400;
    /// Transmitted specular (6.0a's TSPECULAR).
    pub const TSPECULAR: u16 = 0o1000;
    /// Either shadow kind, for tests of a ray's history (6.0a's SHADOW); spawning a ray
    /// of this type, as srcray() does, makes a reflected one.
    pub const SHADOW: u16 = RSHADOW | TSHADOW;
    /// Either ambient kind (6.0a's AMBIENT).
    pub const AMBIENT: u16 = RAMBIENT | TAMBIENT;
    /// Either specular kind (6.0a's SPECULAR).
    pub const SPECULAR: u16 = RSPECULAR | TSPECULAR;
    /// Reflected ray types (RAYREFL).
    pub const RAYREFL: u16 = RSHADOW | REFLECTED | RAMBIENT | RSPECULAR;
}

/// What evaluating a ray means (Radiance's `revf`), inherited by its children.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Eval {
    /// raytrace(): find the hit, shade it.
    Trace,
    /// srcvalue(): aimed at light source `rsrc`.
    SourceValue,
    /// rtrace -I: irradiance at the ray origin.
    Irradiance,
    /// Ray casting only (rtrace outputs needing no shading).
    Cast,
}

/// What a ray hit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HitObj {
    None,
    /// The aft clipping plane (-ld).
    Aft,
    /// Scene object index (surface, or distant source).
    Obj(u32),
}

/// The clip set for antimatter: modifiers currently clipped (small, inline).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ClipSet {
    pub n: u8,
    pub mods: [i32; 8],
}

impl ClipSet {
    pub fn contains(&self, m: i32) -> bool {
        self.mods[..self.n as usize].contains(&m)
    }
    pub fn insert(&mut self, m: i32) {
        if !self.contains(m) && (self.n as usize) < self.mods.len() {
            self.mods[self.n as usize] = m;
            self.n += 1;
        }
    }
    pub fn remove(&mut self, m: i32) {
        if let Some(i) = self.mods[..self.n as usize].iter().position(|&x| x == m) {
            self.mods[i] = self.mods[self.n as usize - 1];
            self.n -= 1;
        }
    }
}

/// The surfaces a ray's ancestors went through (not reflected off): per modifier, the
/// front-side entries minus the back-side exits. Radiance's antimatter with a material
/// first (m_clip.c) walks the ray tree's parent chain and sums these for its modifiers; a
/// ray here carries the sums instead, an entry and its exit through the same modifier
/// cancelling, so that a long chain (a ray refracted through a dielectric cube many
/// times, the mirror scene of Radiance's test suite) does not push out the entry of the
/// wall it went through. More than 8 modifiers with a balance at once keep the first 8.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Ancestry {
    n: u8,
    /// Modifier index of each balance.
    mods: [i32; 8],
    /// Entries minus exits through that modifier.
    net: [i16; 8],
}

impl Ancestry {
    pub fn push(&mut self, modifier: i32, entering: bool) {
        let d = if entering { 1 } else { -1 };
        let n = self.n as usize;
        if let Some(k) = self.mods[..n].iter().position(|&m| m == modifier) {
            self.net[k] += d;
            if self.net[k] == 0 {
                // the last balance takes the freed place; its old slot is cleared
                self.mods[k] = self.mods[n - 1];
                self.net[k] = self.net[n - 1];
                self.mods[n - 1] = 0;
                self.net[n - 1] = 0;
                self.n -= 1;
            }
        } else if n < self.mods.len() {
            self.mods[n] = modifier;
            self.net[n] = d;
            self.n += 1;
        }
    }
    /// Front-side entries minus back-side exits through surfaces of `mods`.
    pub fn inside_count(&self, mods: &[i32]) -> i32 {
        let n = self.n as usize;
        self.mods[..n]
            .iter()
            .zip(&self.net[..n])
            .filter(|(m, _)| mods.contains(m))
            .map(|(_, &c)| c as i32)
            .sum()
    }
}

/// Where a ray in a medium came in (what Radiance's dielectric.c finds by walking up the
/// ray tree to the last REFRACTED ray's parent): that parent's direction and surface
/// normal, and whether it had itself been refracted already.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefractionEntry {
    pub dir: DVec3,
    pub normal: DVec3,
    pub nested: bool,
}

/// One ray and its result.
#[derive(Debug, Clone)]
pub struct Ray {
    pub org: DVec3,
    pub dir: DVec3,
    /// Maximum distance (aft clipping), 0 for none.
    pub rmax: f64,
    /// Distance to the hit.
    pub rot: f64,
    /// Hit point.
    pub rop: DVec3,
    /// Hit surface normal (possibly flipped towards the ray).
    pub ron: DVec3,
    /// -dir . ron
    pub rod: f64,
    /// Local (u, v) coordinates.
    pub uv: [f64; 2],
    /// Surface normal perturbation from textures.
    pub pert: DVec3,
    /// Returned mirrored ray length.
    pub rmt: f64,
    /// Returned unmirrored ray length.
    pub rxt: f64,
    pub ro: HitObj,
    /// The instance transform the hit was placed with (Radiance's r->rox): a placement
    /// number of [`crate::scene::Scene::ray_xf`], 0 for none. Set by the intersection,
    /// read by the patterns, textures and materials that see it.
    pub rox: u32,
    /// Source aimed for (-1 none).
    pub rsrc: i32,
    pub rweight: f64,
    pub rcoef: Color,
    /// Pattern colour.
    pub pcol: Color,
    /// Mirrored colour contribution.
    pub mcol: Color,
    /// Returned radiance.
    pub rcol: Color,
    pub cext: Color,
    pub albedo: Color,
    pub gecc: f64,
    /// The light sources whose in-scattering the medium around the ray carries (Radiance
    /// RAY slights, set by mist): bits of [`crate::mist::ScatterSources`]' slots.
    pub slights: u64,
    /// Times the surface orientation was reversed (a short in Radiance; only its
    /// parity is used).
    pub rflips: u16,
    pub rlvl: i32,
    pub rtype: u16,
    pub crtype: u16,
    pub eval: Eval,
    pub clipset: ClipSet,
    pub newcset: ClipSet,
    pub ancestry: Ancestry,
    /// Sum of `rot` of the ancestors counted by raydist(r, PRIMARY), excluding this ray.
    pub parent_primary_dist: f64,
    /// Number of ancestors.
    pub depth: u32,
    /// The ray refracted into the medium this ray travels in (dielectric dispersion,
    /// [`crate::dispersion`]): set on each REFRACTED ray, inherited by its children.
    pub refraction_entry: Option<RefractionEntry>,
    /// Unique ray number (rno).
    pub rno: u64,
}

impl Ray {
    /// Record a surface hit: object, distance, point, normal and the cosine term `rod`,
    /// the five fields Radiance's intersection routines set together, and no instance
    /// transform (o_face, o_sphere and o_cone clear r->rox; instances set theirs after).
    #[inline]
    pub fn record_hit(&mut self, obj: u32, t: f64, point: DVec3, normal: DVec3, rod: f64) {
        self.ro = HitObj::Obj(obj);
        self.rox = 0;
        self.rot = t;
        self.rop = point;
        self.ron = normal;
        self.rod = rod;
    }

    /// A primary ray (rayorigin with no parent, unit coefficient).
    pub fn primary(
        org: DVec3,
        dir: DVec3,
        rmax: f64,
        opts_cext: Color,
        opts_albedo: Color,
        gecc: f64,
    ) -> Ray {
        let mut r = Ray {
            org,
            dir,
            rmax,
            rot: FHUGE,
            rop: org,
            ron: -dir,
            rod: 1.0,
            uv: [0.0; 2],
            pert: DVec3::ZERO,
            rmt: FHUGE,
            rxt: FHUGE,
            ro: HitObj::None,
            rox: 0,
            rsrc: -1,
            rweight: 1.0,
            rcoef: Color::ONE,
            pcol: Color::ONE,
            mcol: Color::ZERO,
            rcol: Color::ZERO,
            cext: opts_cext,
            albedo: opts_albedo,
            gecc,
            slights: 0,
            rflips: 0,
            rlvl: 0,
            rtype: rtype::PRIMARY,
            crtype: rtype::PRIMARY,
            eval: Eval::Trace,
            clipset: ClipSet::default(),
            newcset: ClipSet::default(),
            ancestry: Ancestry::default(),
            parent_primary_dist: 0.0,
            depth: 0,
            rno: 0,
            refraction_entry: None,
        };
        r.clear();
        r
    }

    /// Radiance rayclear(): forget any hit and result.
    pub fn clear(&mut self) {
        self.newcset = self.clipset;
        self.ro = HitObj::None;
        self.rox = 0;
        self.rot = FHUGE;
        self.rmt = FHUGE;
        self.rxt = FHUGE;
        self.rop = self.org;
        self.ron = -self.dir;
        self.rod = 1.0;
        self.pert = DVec3::ZERO;
        self.rflips = 0;
        self.uv = [0.0; 2];
        self.pcol = Color::ONE;
        self.mcol = Color::ZERO;
        self.rcol = Color::ZERO;
    }

    /// Radiance rayorigin() for a spawned ray of type `rt` with coefficient `rc` (None: 1).
    /// `Err(ray)` is a ray that must not be traced (expired weight or depth, or an illegal
    /// continuation); its fields are valid but its value stays zero.
    pub fn spawn(
        parent: &Ray,
        rt: u16,
        rc: Option<Color>,
        maxdepth: i32,
        minweight: f64,
        rng: &mut crate::renderer::Rng,
    ) -> Result<Ray, Ray> {
        let mut r = parent.clone();
        if r.respawn(parent, rt, rc, maxdepth, minweight, rng) {
            Ok(r)
        } else {
            Err(r)
        }
    }

    /// Copy into `self` the fields of `parent` that [`Ray::respawn`] keeps: with
    /// `respawn` after it, the same ray as `clone_from(parent)` then `respawn`, without
    /// copying the half of the record (hit, result, colours) that `respawn` and its
    /// rayclear set anyway. `rno` is left for the caller (the tracer numbers its rays).
    /// Every field is named, so that a new one has to be placed here.
    pub fn copy_for_respawn(&mut self, parent: &Ray) {
        let Ray {
            org,
            dir,
            rmax,
            rot: _,
            rop: _,
            ron: _,
            rod: _,
            uv: _,
            pert: _,
            rmt: _,
            rxt: _,
            ro: _,
            rox: _,
            rsrc,
            rweight,
            rcoef: _,
            pcol: _,
            mcol: _,
            rcol: _,
            cext,
            albedo,
            gecc,
            slights,
            rflips: _,
            rlvl,
            rtype: _,
            crtype,
            eval,
            clipset,
            newcset: _,
            ancestry,
            parent_primary_dist,
            depth,
            refraction_entry,
            rno: _,
        } = parent;
        self.org = *org;
        self.dir = *dir;
        self.rmax = *rmax;
        self.rsrc = *rsrc;
        self.rweight = *rweight;
        self.cext = *cext;
        self.albedo = *albedo;
        self.gecc = *gecc;
        self.slights = *slights;
        self.rlvl = *rlvl;
        self.crtype = *crtype;
        self.eval = *eval;
        self.clipset = *clipset;
        self.ancestry = *ancestry;
        self.parent_primary_dist = *parent_primary_dist;
        self.depth = *depth;
        self.refraction_entry = *refraction_entry;
    }

    /// [`Ray::spawn`] in place: `self` holds a copy of `parent` (a ray record reused for
    /// one child after another, as direct() does for its shadow rays, saves copying the
    /// record twice); false for a ray that must not be traced.
    pub fn respawn(
        &mut self,
        parent: &Ray,
        rt: u16,
        rc: Option<Color>,
        maxdepth: i32,
        minweight: f64,
        rng: &mut crate::renderer::Rng,
    ) -> bool {
        let (rw, rcoef) = match rc {
            None => (1.0, Color::ONE),
            Some(c) => (intens(c).min(1.0), c),
        };
        let r = self;
        r.rcoef = rcoef;
        r.rtype = rt;
        if rt == rtype::REFRACTED {
            r.refraction_entry = Some(RefractionEntry {
                dir: parent.dir,
                normal: parent.ron,
                nested: parent.crtype & rtype::REFRACTED != 0,
            });
        }
        if parent.rot >= FHUGE * 0.99 {
            r.rweight = 0.0;
            r.clear();
            return false;
        }
        r.rlvl = parent.rlvl;
        if rt & rtype::RAYREFL != 0 {
            r.rlvl += 1;
            r.rsrc = -1;
            r.clipset = parent.clipset;
            r.rmax = 0.0;
        } else {
            r.rsrc = parent.rsrc;
            r.clipset = parent.newcset;
            r.rmax = if parent.rmax <= FTINY {
                0.0
            } else {
                parent.rmax - parent.rot
            };
        }
        r.crtype = parent.crtype | rt;
        r.org = parent.rop;
        r.rweight = parent.rweight * rw;
        r.depth = parent.depth + 1;
        r.parent_primary_dist = if parent.crtype & rtype::PRIMARY != 0 {
            parent.parent_primary_dist + parent.rot
        } else {
            0.0
        };
        let re = parent.cext.min_element() * parent.rot;
        if re > 0.1 {
            if re > 92.0 {
                r.rweight = 0.0;
            } else {
                r.rweight *= (-re).exp();
            }
        }
        r.clear();
        if r.rweight <= 0.0 {
            return false;
        }
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        if maxdepth <= 0 && rc.is_some() {
            if (maxdepth < 0) && (r.rlvl > -maxdepth) {
                return false;
            }
            if r.rweight >= minweight {
                return true;
            }
            if rng.next_f64() > r.rweight / minweight {
                return false;
            }
            let promote = minweight / r.rweight;
            r.rcoef *= promote;
            r.rweight = minweight;
            return true;
        }
        r.rweight >= minweight && r.rlvl <= maxdepth.abs()
    }

    /// Radiance flipsurface().
    pub fn flip_surface(&mut self) {
        self.rod = -self.rod;
        self.ron = -self.ron;
        self.pert = -self.pert;
        self.rflips = self.rflips.wrapping_add(1);
    }

    /// Radiance raynormal(): the perturbed normal and its dot product with -dir.
    pub fn perturbed_normal(&self) -> (DVec3, f64) {
        let n = self.ron + self.pert;
        let len = n.length();
        if len == 0.0 {
            return (self.ron, self.rod);
        }
        let mut n = n / len;
        let mut newdot = -n.dot(self.dir);
        if (newdot > 0.0) != (self.rod > 0.0) {
            n += self.dir * (2.0 * newdot);
            newdot = -newdot;
        }
        (n, newdot)
    }

    /// Radiance raydistance(): the mirrored length if the mirrored colour dominates.
    pub fn distance(&self) -> f64 {
        if bright(self.mcol) > 0.5 * bright(self.rcol) {
            self.rmt
        } else {
            self.rxt
        }
    }

    /// raydist(r, PRIMARY): the path length back to the eye (every descendant of a primary
    /// ray carries PRIMARY in its cumulative type).
    pub fn primary_dist(&self) -> f64 {
        if self.crtype & rtype::PRIMARY != 0 {
            self.parent_primary_dist + self.rot
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::renderer::Rng;

    /// A ray with every field set to something of its own (no two alike).
    fn odd_ray(k: f64) -> Ray {
        let v = |a: f64| DVec3::new(0.1 * a + k, -0.2 * a + k, 0.3 * a - k);
        let mut r = Ray::primary(v(1.0), v(2.0).normalize(), 7.0 + k, v(3.0), v(4.0), 0.2);
        r.rot = 3.5 + k;
        r.rop = v(5.0);
        r.ron = v(6.0);
        r.rod = 0.4;
        r.uv = [0.6, 0.7 + k];
        r.pert = v(7.0);
        r.rmt = 8.0;
        r.rxt = 9.0;
        r.ro = HitObj::Obj(3);
        r.rsrc = 2;
        r.rweight = 0.5;
        r.rcoef = v(8.0);
        r.pcol = v(9.0);
        r.mcol = v(10.0);
        r.rcol = v(11.0);
        r.rflips = 1;
        r.rlvl = 2;
        r.crtype = rtype::PRIMARY | rtype::TRANS;
        r.clipset.n = 1;
        r.clipset.mods[0] = 4;
        r.newcset.n = 2;
        r.ancestry.push(5, true);
        r.parent_primary_dist = 1.25;
        r.depth = 3;
        r.refraction_entry = Some(RefractionEntry {
            dir: v(12.0),
            normal: v(13.0),
            nested: false,
        });
        r.slights = 0b101;
        r.rno = 17;
        r
    }

    #[test]
    fn antimatter_balance_survives_long_chains() {
        // a ray that went into a capped wall (modifier 3) and then through a dielectric's
        // faces (modifier 9) twenty times is still inside the wall; leaving it through
        // its back ends that
        let mut a = Ancestry::default();
        a.push(3, true);
        for k in 0..20 {
            a.push(9, k % 2 == 0);
        }
        assert_eq!(a.inside_count(&[3]), 1);
        assert_eq!(a.inside_count(&[9]), 0);
        a.push(3, false);
        assert_eq!(a.inside_count(&[3]), 0);
        assert_eq!(a, Ancestry::default());
    }

    #[test]
    fn transmitted_kinds_inherit_what_reflected_kinds_reset() {
        // Radiance 6.0a's rayorigin(): a reflected child (RAYREFL) counts one more
        // reflection and starts with no source, no distance limit and the parent's clip
        // set; a transmitted one keeps the parent's level and source, the distance it has
        // left (rmax 7 - rot 3.5 here) and the new clip set.
        let mut parent = odd_ray(0.0);
        parent.newcset.mods[..2].copy_from_slice(&[6, 7]);
        for (rt, reflected) in [
            (rtype::RSHADOW, true),
            (rtype::SHADOW, true),
            (rtype::RAMBIENT, true),
            (rtype::RSPECULAR, true),
            (rtype::TSHADOW, false),
            (rtype::TAMBIENT, false),
            (rtype::TSPECULAR, false),
        ] {
            let mut r = parent.clone();
            r.respawn(&parent, rt, None, 6, 0.01, &mut Rng::new(1));
            assert_eq!(r.crtype, parent.crtype | rt, "type {rt:o}");
            if reflected {
                assert_eq!((r.rlvl, r.rsrc, r.rmax), (3, -1, 0.0), "type {rt:o}");
                assert_eq!(r.clipset, parent.clipset, "type {rt:o}");
            } else {
                assert_eq!((r.rlvl, r.rsrc, r.rmax), (2, 2, 3.5), "type {rt:o}");
                assert_eq!(r.clipset, parent.newcset, "type {rt:o}");
            }
        }
        assert_eq!(rtype::RAYREFL & (rtype::TSHADOW | rtype::TAMBIENT), 0);
    }

    #[test]
    fn copy_for_respawn_then_respawn_is_clone_then_respawn() {
        // Every spawned type, through the early exit of a parent that hit nothing too:
        // the records must agree field for field (compared as their Debug text).
        for rt in [
            rtype::SHADOW,
            rtype::RSHADOW,
            rtype::TSHADOW,
            rtype::REFLECTED,
            rtype::REFRACTED,
            rtype::TRANS,
            rtype::RAMBIENT,
            rtype::TAMBIENT,
            rtype::RSPECULAR,
            rtype::TSPECULAR,
        ] {
            for missed in [false, true] {
                let mut parent = odd_ray(0.0);
                if missed {
                    parent.rot = FHUGE;
                }
                let rc = Some(DVec3::new(0.3, 0.2, 0.1));
                let mut a = odd_ray(1.0);
                a.clone_from(&parent);
                let ok_a = a.respawn(&parent, rt, rc, 6, 0.01, &mut Rng::new(1));
                let mut b = odd_ray(2.0);
                b.copy_for_respawn(&parent);
                let ok_b = b.respawn(&parent, rt, rc, 6, 0.01, &mut Rng::new(1));
                b.rno = a.rno;
                assert_eq!(ok_a, ok_b, "type {rt} missed {missed}");
                assert_eq!(
                    format!("{a:?}"),
                    format!("{b:?}"),
                    "type {rt} missed {missed}"
                );
            }
        }
    }
}
