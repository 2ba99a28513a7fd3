//! 6.0a's shadow (obstructor) cache, srcobstr.c with SHADCACHE 20, behind our option
//! `-dS+`: for each light source a grid of cells over the directions (or, for a distant
//! source, the positions) its shadow rays come from, each remembering one opaque surface
//! that blocked a ray of that cell. direct() asks the cell before it counts an
//! unsubdivided source: a ray that meets the remembered blocker is blocked without a
//! shadow test, and the source drops out of the contributions that -dt and -dc weigh.
//!
//! The cells are first filled by rays cast from each source into the scene (as 6.0a does
//! when it marks the sources), then by the shadow rays found blocked while rendering, so
//! the results depend on the order the rays are traced in: each tracer (thread) keeps its
//! own cache, as each 6.0a process does, and only `-n 1` follows a single 6.0a process.
//! Off by default, where every shadow ray is tested and results do not depend on order.

use crate::geometry::FHUGE;
use crate::ray::{HitObj, Ray};
use crate::renderer::{Renderer, Tracer};
use crate::scene::ObjKind;
use crate::source::{SrcRec, SDISTANT, SFLAT, SPROX, SSKIP, SSPOT, SVIRTUAL};
use glam::DVec3;

/// Cells per side (source.h SHADCACHE).
const SHADCACHE: usize = 20;
/// Sources past this index get a cache but no initial rays (srcobstr.c MAX2SHADE).
const MAX2SHADE: usize = 200;
const FTINY: f64 = 1e-6;

#[derive(Debug, Clone)]
enum Grid {
    /// A distant source: cells on the scene cube's face the source looks at, `ax` its
    /// axis, `o` the cell origin, `e1` `e2` the inverse extents along the other axes.
    Distant {
        ax: usize,
        o: DVec3,
        e1: f64,
        e2: f64,
    },
    /// A flat source: cells over directions about its normal, `u` `v` in its plane.
    Flat { u: DVec3, v: DVec3 },
    /// Any other local source: cells over the six faces of a cube of directions.
    Sphere,
}

/// One source's cells: the blocker each remembers (an object index, or -1).
#[derive(Debug, Clone)]
pub struct ObsCache {
    grid: Grid,
    obs: Vec<i32>,
}

/// Whether 6.0a keeps a cache for the source (srcobstructp: not for glows and other
/// proximity sources, spotlights, virtual or skipped sources).
fn cacheable(s: &SrcRec) -> bool {
    s.sflags & (SSKIP | SPROX | SSPOT | SVIRTUAL) == 0
}

impl ObsCache {
    /// The empty cache of source `s` in a scene of octree cube `(cuorg, cusize)`.
    fn new(s: &SrcRec, (cuorg, cusize): (DVec3, f64)) -> ObsCache {
        let s2 = SHADCACHE * SHADCACHE;
        if s.sflags & SDISTANT != 0 {
            let mut ax = 0;
            let mut amax = 0.0;
            for a in (0..3).rev() {
                if s.sloc[a].abs() > amax {
                    amax = s.sloc[a].abs();
                    ax = a;
                }
            }
            let (ax1, ax2) = ((ax + 1) % 3, (ax + 2) % 3);
            let mut o = cuorg;
            if s.sloc[ax] > 0.0 {
                o[ax] += cusize;
            }
            if s.sloc[ax1] < 0.0 {
                o[ax1] += cusize * s.sloc[ax1] / amax;
            }
            if s.sloc[ax2] < 0.0 {
                o[ax2] += cusize * s.sloc[ax2] / amax;
            }
            let e1 = 1.0 / (cusize * (1.0 + s.sloc[ax1].abs() / amax));
            let e2 = 1.0 / (cusize * (1.0 + s.sloc[ax2].abs() / amax));
            ObsCache {
                grid: Grid::Distant { ax, o, e1, e2 },
                obs: vec![-1; 4 * s2],
            }
        } else if s.sflags & SFLAT != 0 {
            let mut u = s.ss[0];
            rad_picture::view::normalize(&mut u);
            let v = s.snorm().cross(u);
            let n = s2 * 3 + (SHADCACHE & 1) * SHADCACHE * 4;
            ObsCache {
                grid: Grid::Flat { u, v },
                obs: vec![-1; n],
            }
        } else {
            ObsCache {
                grid: Grid::Sphere,
                obs: vec![-1; s2 * 6],
            }
        }
    }

    /// The cell of a ray from `org` along `dir` (towards source `s`), if it has one
    /// (srcobstructp's index).
    fn cell(&self, s: &SrcRec, org: DVec3, dir: DVec3) -> Option<usize> {
        let sc = SHADCACHE as f64;
        let n = SHADCACHE as i64;
        // C's (int) conversion truncates towards zero
        let trunc = |x: f64| x as i64;
        let ondx = match &self.grid {
            Grid::Distant { ax, o, e1, e2 } => {
                let (ax, ax1, ax2) = (*ax, (*ax + 1) % 3, (*ax + 2) % 3);
                let t = (o[ax] - org[ax]) / s.sloc[ax];
                if t <= FTINY {
                    return None;
                }
                let i = 2 * n * trunc(2.0 * sc * e1 * (org[ax1] + t * s.sloc[ax1] - o[ax1]));
                let i = i + trunc(2.0 * sc * e2 * (org[ax2] + t * s.sloc[ax2] - o[ax2]));
                if i < 0 || i >= 4 * n * n {
                    return None;
                }
                i
            }
            Grid::Flat { u, v } => {
                let sd = [-dir.dot(*u), -dir.dot(*v), -dir.dot(s.snorm())];
                if sd[2] < 0.0 {
                    return None;
                }
                let (sd0m, sd1m) = (sd[0].abs(), sd[1].abs());
                let half = sc * (0.5 - FTINY);
                let h = (n + 1) >> 1;
                let i = if sd[2] >= sd0m && sd[2] >= sd1m {
                    n * trunc(half * (1.0 + sd[0] / sd[2])) + trunc(half * (1.0 + sd[1] / sd[2]))
                } else if sd0m >= sd1m {
                    let mut i = n * n;
                    if sd[0] < 0.0 {
                        i += h * n;
                    }
                    i + n * trunc(half * (1.0 - sd[2] / sd0m)) + trunc(half * (1.0 + sd[1] / sd0m))
                } else {
                    let mut i = n * n + h * n * 2;
                    if sd[1] < 0.0 {
                        i += h * n;
                    }
                    i + n * trunc(half * (1.0 - sd[2] / sd1m)) + trunc(half * (1.0 + sd[0] / sd1m))
                };
                if i < 0 || i as usize >= self.obs.len() {
                    return None;
                }
                i
            }
            Grid::Sphere => {
                let mut ax = 0;
                let mut amax = 0.0;
                for a in (0..3).rev() {
                    if dir[a].abs() > amax {
                        amax = dir[a].abs();
                        ax = a;
                    }
                }
                let (ax1, ax2) = ((ax + 1) % 3, (ax + 2) % 3);
                let half = sc * (0.5 - FTINY);
                let mut i = 2 * n * n * ax as i64;
                if dir[ax] < 0.0 {
                    i += n * n;
                }
                i += n * trunc(half * (1.0 + dir[ax1] / amax));
                i += trunc(half * (1.0 + dir[ax2] / amax));
                if i < 0 || i as usize >= self.obs.len() {
                    return None;
                }
                i
            }
        };
        Some(ondx as usize)
    }
}

/// The bounding cube of the octree file `octname` (6.0a's cells for a distant source lie
/// on it), or of `prims` as oconv would make it where the scene is not an octree.
pub fn octree_cube(
    octname: &str,
    prims: &[crate::scene_input::Primitive],
) -> Result<(DVec3, f64), String> {
    let prefix = std::fs::read(octname)
        .ok()
        .and_then(|d| crate::octree_file::read_prefix(&d));
    match prefix {
        Some(p) => Ok((p.cuorg, p.cusize)),
        None => crate::octree_file::scene_cube(prims, None),
    }
}

impl Renderer {
    /// Turn on 6.0a's shadow cache (`-dS+`) for a scene of octree cube `cube`: every
    /// source's cells, filled by 6.0a's initial rays (initobscache()), from the face of the
    /// cube a distant source looks at, from just in front of a flat source, from around
    /// any other, each ray's first reliable blocker kept. Each tracer made afterwards
    /// starts from a copy.
    pub fn enable_shadow_cache(&mut self, cube: (DVec3, f64)) {
        // markclip(): the modifiers antimatter names may be clipped, so never blockers
        self.obs_clipped = self
            .scene
            .objects
            .iter()
            .filter(|o| o.otype == "antimatter")
            .filter_map(|o| o.src.as_ref())
            .flat_map(|p| p.sargs.iter().cloned())
            .collect();
        let srcs = &self.scene.sources;
        let mut caches: Vec<Option<ObsCache>> = srcs
            .iter()
            .map(|s| cacheable(s).then(|| ObsCache::new(s, cube)))
            .collect();
        for (sn, s) in srcs.iter().enumerate().take(MAX2SHADE) {
            let Some(mut c) = caches[sn].take() else {
                continue;
            };
            for (org, dir) in initial_rays(s, &c) {
                self.cast_shadow(sn, &mut c, org, dir);
            }
            caches[sn] = Some(c);
        }
        self.obs_init = Some(caches);
    }

    /// castshadow(): follow a ray from a source into the scene past surfaces that are no
    /// reliable blockers, and remember the first that is.
    fn cast_shadow(&self, sn: usize, c: &mut ObsCache, org: DVec3, dir: DVec3) {
        let mut rt = self.primary_ray(org, dir, 0.0);
        while self.scene.intersect(&mut rt) {
            // as if aimed at the source from one unit before the hit
            if self.record_blocker(c, sn, &rt, rt.rop - rt.dir, -rt.dir) {
                return;
            }
            let next = rt.rop + rt.dir * FTINY;
            rt = self.primary_ray(next, dir, 0.0);
        }
    }

    /// srcblocker(): remember `r`'s hit as the blocker of the cell of a ray from `org`
    /// along `dir` towards source `sn`, if it is a reliable one: a top-level surface
    /// (not in an instance or mesh), not the source itself, not under a modifier that
    /// antimatter may clip, of an opaque material type.
    fn record_blocker(&self, c: &mut ObsCache, sn: usize, r: &Ray, org: DVec3, dir: DVec3) -> bool {
        let scene = &self.scene;
        let HitObj::Obj(o) = r.ro else {
            return false;
        };
        if o as usize >= scene.scene_objects || scene.sources[sn].so == o {
            return false;
        }
        let obj = &scene.objects[o as usize];
        if !matches!(obj.kind, ObjKind::Surface(_)) || obj.material < 0 {
            return false;
        }
        if obj.modifier >= 0 {
            let m = &scene.objects[obj.modifier as usize].name;
            if self.obs_clipped.iter().any(|c| c == m) {
                return false;
            }
        }
        // only materials 6.0a counts as reliable blockers (initotypes.c T_OPAQUE)
        let mat = &scene.objects[obj.material as usize].otype;
        if !rad_parse::ObjType::from_name(mat).is_some_and(|t| t.is_opaque()) {
            return false;
        }
        match c.cell(&scene.sources[sn], org, dir) {
            Some(i) => {
                c.obs[i] = o as i32;
                true
            }
            None => false,
        }
    }
}

impl Tracer<'_> {
    /// srcblocked(): does the blocker remembered for the cell of shadow ray `r` (aimed at
    /// an unsubdivided source) block it, for a local source in front of the source?
    pub(crate) fn cached_blocked(&mut self, r: &Ray) -> bool {
        let sn = r.rsrc as usize;
        let Some(Some(c)) = self.obs.as_ref().map(|v| v.get(sn)) else {
            return false;
        };
        let Some(c) = c else {
            return false;
        };
        let s = &self.ren.scene.sources[sn];
        let obs = match c.cell(s, r.org, r.dir) {
            Some(i) if c.obs[i] >= 0 => c.obs[i] as u32,
            _ => return false,
        };
        let (distant, so) = (s.sflags & SDISTANT != 0, s.so);
        let mut t = r.clone();
        t.rot = FHUGE;
        t.ro = HitObj::None;
        if !self.hit_source_object(obs, &mut t) {
            return false;
        }
        distant || !self.hit_source_object(so, &mut t)
    }

    /// srcblocker() after a shadow test found `r` blocked: remember its first hit.
    pub(crate) fn note_blocker(&mut self, r: &Ray) {
        let ren = self.ren;
        let sn = r.rsrc as usize;
        if let Some(Some(c)) = self.obs.as_mut().and_then(|v| v.get_mut(sn)) {
            ren.record_blocker(c, sn, r, r.org, r.dir);
        }
    }
}

/// The rays initobscache() casts from source `s` into the scene (origin, direction).
fn initial_rays(s: &SrcRec, c: &ObsCache) -> Vec<(DVec3, DVec3)> {
    let n = SHADCACHE;
    let sc = n as f64;
    let mut rays = Vec::new();
    let norm = |mut v: DVec3| {
        rad_picture::view::normalize(&mut v);
        v
    };
    match &c.grid {
        Grid::Distant { ax, o, e1, e2 } => {
            let (ax1, ax2) = ((*ax + 1) % 3, (*ax + 2) % 3);
            let rdir = -s.sloc;
            for i in (0..2 * n).rev() {
                for j in (0..2 * n).rev() {
                    let mut org = *o;
                    org[ax1] += (i as f64 + 0.5) / (2.0 * sc * e1);
                    org[ax2] += (j as f64 + 0.5) / (2.0 * sc * e2);
                    rays.push((org, rdir));
                }
            }
        }
        Grid::Flat { u, v } => {
            let nrm = s.snorm();
            let org = s.sloc + nrm * (0.01 * s.srad);
            for i in (0..n).rev() {
                for j in (0..n).rev() {
                    let d1 = 2.0 / sc * (i as f64 + 0.5) - 1.0;
                    let d2 = 2.0 / sc * (j as f64 + 0.5) - 1.0;
                    rays.push((org, norm(nrm + *u * d1 + *v * d2)));
                }
            }
            for k in (0..2).rev() {
                for i in (0..n).rev() {
                    for j in (0..n >> 1).rev() {
                        let d = 2.0 / sc * (i as f64 + 0.5) - 1.0;
                        let side = if k == 1 { *u + *v * d } else { *v + *u * d };
                        let d = 1.0 - 2.0 / sc * (j as f64 + 0.5);
                        let rdir = norm(side + nrm * d);
                        rays.push((org, rdir));
                        let d = 2.0 * rdir.dot(nrm);
                        rays.push((org, nrm * d - rdir));
                    }
                }
            }
        }
        Grid::Sphere => {
            for k in (0..6).rev() {
                let (ax, ax1, ax2) = (k % 3, (k + 1) % 3, (k + 2) % 3);
                for i in (0..n).rev() {
                    for j in (0..n).rev() {
                        let mut rdir = DVec3::ZERO;
                        rdir[ax] = if k < 3 { 1.0 } else { -1.0 };
                        rdir[ax1] = 2.0 / sc * (i as f64 + 0.5) - 1.0;
                        rdir[ax2] = 2.0 / sc * (j as f64 + 0.5) - 1.0;
                        let rdir = norm(rdir);
                        rays.push((s.sloc + rdir * (1.05 * s.srad), rdir));
                    }
                }
            }
        }
    }
    rays
}
