//! The ambient calculation plugged into the renderer: [`AmbientEngine`] implements the
//! renderer's ambient hook over [`super::Ambient`], with the per-work-unit cache overlay
//! and Radiance's ambient recursion level kept in thread-local state (a work unit runs
//! on one thread from start to end).
//!
//! Protocol for deterministic rendering (rpict): for each pass, each work unit calls
//! [`AmbientEngine::begin_unit`], then [`AmbientEngine::begin_path`] before each primary
//! ray, and [`AmbientEngine::end_unit`] at its end; the caller then hands the units'
//! overlays to [`AmbientEngine::merge`] in work-unit order (rpict's strips, rtrace's
//! units of rays). Callers that do not follow the protocol still get a working cache:
//! each thread then keeps its own overlay, never shared (results then depend on how
//! rays fall on threads).

use crate::ambient::{mix, AmbientSample, AmbientTracer, Rgb};
use crate::ambient::{Ambient, AmbientError, AmbientHit, AmbientList, AmbientLocal, AmbientParams};
use crate::options::RenderOptions;
use crate::ray::{rtype, Color, HitObj, Ray};
use crate::renderer::{AmbientCalc, Rng, Tracer};
use crate::scene::Scene;
use glam::DVec3;
use std::cell::RefCell;
use std::sync::{Arc, RwLock};

/// oconv's margin around the scene's bounding box (oconv.c OMARGIN).
const OMARGIN: f64 = 1e-5;

struct UnitState {
    shared: Option<Arc<Ambient>>,
    local: Option<Box<AmbientLocal>>,
    /// Radiance's static `rdepth` in multambient: hemispheres in progress.
    level: u32,
    path_seed: u64,
    path_rno0: u64,
    /// The path's place in the order of filling (AmbientHit::order).
    path_order: u64,
    in_unit: bool,
}

impl Default for UnitState {
    fn default() -> Self {
        UnitState {
            shared: None,
            local: None,
            level: 0,
            path_seed: 0,
            path_rno0: 0,
            // A path started outside begin_path_at may use every value.
            path_order: u64::MAX,
            in_unit: false,
        }
    }
}

thread_local! {
    static UNIT: RefCell<UnitState> = RefCell::new(UnitState::default());
}

/// The ambient engine shared by all threads of a rendering.
pub struct AmbientEngine {
    shared: RwLock<Arc<Ambient>>,
    /// The first order number of the next frame (rpict -S sequences: the values of
    /// earlier frames come before every pixel of a later one).
    next_order: std::sync::atomic::AtomicU64,
}

/// The renderer-side handle (the renderer owns a `Box<dyn AmbientCalc>`; rpict keeps the
/// `Arc` to run the pass protocol).
pub struct AmbientHook(pub Arc<AmbientEngine>);

/// The scene cube as oconv makes it from the bounding box (cube origin, size).
pub fn scene_cube(scene: &Scene) -> (DVec3, f64) {
    let (lo, hi) = scene.bbox;
    if !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z) {
        return (DVec3::ZERO, 1.0);
    }
    let lo = lo - DVec3::splat(OMARGIN);
    let hi = hi + DVec3::splat(OMARGIN);
    let size = (hi - lo).max_element();
    ((hi + lo - DVec3::splat(size)) * 0.5, size)
}

/// The ambient parameters of a set of rendering options.
pub fn ambient_params(o: &RenderOptions) -> AmbientParams {
    AmbientParams {
        value: o.ambval,
        value_weight: o.ambvwt,
        bounces: o.ambounce,
        accuracy: o.ambacc,
        resolution: o.ambres,
        divisions: o.ambdiv,
        super_samples: o.ambssamp,
        list: match o.ambincl {
            None => AmbientList::All,
            Some(true) => AmbientList::Include(o.amblist.clone()),
            Some(false) => AmbientList::Exclude(o.amblist.clone()),
        },
        file: o.ambfile.clone(),
        min_weight: o.minweight,
    }
}

impl AmbientEngine {
    /// Set up the ambient calculation of `scene` with the options' -a* values;
    /// `header_command` goes into a new ambient file's header (the octree name).
    pub fn new(
        opts: &RenderOptions,
        scene: &Scene,
        header_command: &str,
    ) -> Result<Arc<AmbientEngine>, AmbientError> {
        let (org, size) = scene_cube(scene);
        // Radiance 6.0a's initambfile records these settings too, before the octree.
        let g = crate::ambient::fmt_g;
        let header = format!(
            "-dr {} -ds {} -dt {} -dc {} -ss {} -st {} -lr {} -lw {} -cw 380 780 -cs 3 {header_command}",
            opts.directrelay,
            g(opts.srcsizerat),
            g(opts.shadthresh),
            g(opts.shadcert),
            g(opts.specjitter),
            g(opts.specthresh),
            opts.maxdepth,
            g(opts.minweight),
        );
        let amb = Ambient::new(ambient_params(opts), org, size, header.trim_end())?;
        Ok(Arc::new(AmbientEngine {
            shared: RwLock::new(Arc::new(amb)),
            next_order: std::sync::atomic::AtomicU64::new(1),
        }))
    }

    fn snapshot(&self) -> Arc<Ambient> {
        match self.shared.read() {
            Ok(g) => g.clone(),
            Err(p) => p.into_inner().clone(),
        }
    }

    /// Whether the calculation caches values (the pass protocol matters only then).
    pub fn caches(&self) -> bool {
        self.snapshot().caches()
    }

    /// Values in the shared cache.
    pub fn cached_values(&self) -> usize {
        self.snapshot().cached_values()
    }

    /// Start a work unit on this thread: it sees the shared cache as of now plus its
    /// own new values.
    pub fn begin_unit(&self) {
        let snap = self.snapshot();
        UNIT.with(|u| {
            let mut u = u.borrow_mut();
            u.shared = Some(snap);
            u.local = Some(Box::default());
            u.level = 0;
            u.in_unit = true;
        });
    }

    /// End this thread's work unit and return its new values.
    pub fn end_unit(&self) -> AmbientLocal {
        UNIT.with(|u| {
            let mut u = u.borrow_mut();
            u.in_unit = false;
            u.shared = None;
            u.local.take().map(|b| *b).unwrap_or_default()
        })
    }

    /// Start a primary ray's path: its random numbers come from `seed` alone, and the
    /// tracer's own generator is reseeded from it, so a pixel's value never depends on
    /// which thread renders it or what it rendered before.
    /// The path may use every value in the cache.
    pub fn begin_path(t: &mut Tracer, seed: u64) {
        Self::begin_path_at(t, seed, u64::MAX);
    }

    /// [`Self::begin_path`] for a path at `order` in the reference's order of filling
    /// (rpict: [`Self::frame_orders`]' base plus the pixel's place in scan order): the
    /// path uses only values made by paths at or before it.
    pub fn begin_path_at(t: &mut Tracer, seed: u64, order: u64) {
        Self::seed_path_rng(t, seed);
        let rno0 = t.nrays;
        UNIT.with(|u| {
            let mut u = u.borrow_mut();
            u.path_seed = seed;
            u.path_rno0 = rno0;
            u.path_order = order;
            u.level = 0;
        });
    }

    /// Reserve `n` order numbers for a frame's pixels; returns the first. Frames
    /// rendered later get later numbers.
    pub fn frame_orders(&self, n: u64) -> u64 {
        self.next_order
            .fetch_add(n.max(1), std::sync::atomic::Ordering::Relaxed)
    }

    /// The tracer's generator reseeded for the path from `seed` (what [`Self::begin_path`]
    /// does besides starting the engine's path state).
    #[inline]
    pub fn seed_path_rng(t: &mut Tracer, seed: u64) {
        t.rng = Rng::new(mix(seed, 0x7261_6e64));
    }

    /// Add work units' values to the shared cache, in the given order.
    pub fn merge(&self, locals: Vec<AmbientLocal>) -> Result<(), AmbientError> {
        if locals.iter().all(|l| l.is_empty()) {
            return Ok(());
        }
        let mut g = match self.shared.write() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        let amb = unique(&mut g);
        for l in locals {
            amb.merge(l)?;
        }
        Ok(())
    }

    /// Flush the ambient file.
    pub fn sync(&self) -> Result<(), AmbientError> {
        let g = match self.shared.write() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        g.sync()
    }
}

/// The shared cache for mutation between passes. No unit holds a snapshot then, so the
/// `Arc` is unique; if a caller kept one (outside the protocol), the state is copied and
/// that caller's snapshot stays valid.
fn unique(this: &mut Arc<Ambient>) -> &mut Ambient {
    if Arc::get_mut(this).is_none() {
        let copy = this.clone_state();
        *this = Arc::new(copy);
    }
    Arc::get_mut(this).expect("a freshly made Arc is unique")
}

struct Bridge<'a, 'b, 'r> {
    t: &'a mut Tracer<'r>,
    ray: &'b Ray,
    /// The ambient ray type: 6.0a's TAMBIENT for the hemisphere behind the surface,
    /// RAMBIENT for the one on the ray's side.
    atyp: u16,
    local: Box<AmbientLocal>,
}

impl AmbientTracer for Bridge<'_, '_, '_> {
    fn trace_ambient(
        &mut self,
        _parent: &AmbientHit,
        dir: DVec3,
        weight_coef: Rgb,
        child_level: u32,
        _child_seed: u64,
    ) -> Option<AmbientSample> {
        let Ok(mut ar) = self
            .t
            .spawn(self.ray, self.atyp, Some(Color::from_array(weight_coef)))
        else {
            return None;
        };
        ar.dir = dir;
        ar.clear();
        // Hand the overlay back for the nested shading, at the child's level.
        let local = std::mem::take(&mut self.local);
        let prev = UNIT.with(|u| {
            let mut u = u.borrow_mut();
            u.local = Some(local);
            std::mem::replace(&mut u.level, child_level)
        });
        self.t.rayvalue(&mut ar);
        self.local = UNIT.with(|u| {
            let mut u = u.borrow_mut();
            u.level = prev;
            u.local.take().unwrap_or_default()
        });
        Some(AmbientSample {
            colour: ar.rcol.to_array(),
            distance: ar.distance(),
        })
    }

    fn occluded(&self, org: DVec3, dir: DVec3, dist: f64) -> bool {
        let scene = self.t.scene();
        let mut r = self.t.ren.primary_ray(org, dir, dist);
        r.clipset = self.ray.clipset;
        r.crtype |= rtype::SHADOW;
        for _ in 0..64 {
            if !scene.intersect(&mut r) {
                return false;
            }
            let HitObj::Obj(_) = r.ro else {
                return false;
            };
            let m = scene.material_of(r.ro);
            let transparent = scene.modifier(m).is_some_and(|x| x.is_transparent());
            let omod = match r.ro {
                HitObj::Obj(o) => scene.objects[o as usize].modifier,
                _ => -1,
            };
            if !transparent && !r.clipset.contains(omod) {
                return true;
            }
            let left = r.rmax - r.rot;
            if left <= 1e-6 {
                return false;
            }
            let o = r.rop;
            r = self.t.ren.primary_ray(o, dir, left);
            r.clipset = self.ray.clipset;
        }
        true
    }

    fn ambient_local(&mut self) -> &mut AmbientLocal {
        &mut self.local
    }

    fn ambient_local_ref(&self) -> &AmbientLocal {
        &self.local
    }
}

impl AmbientCalc for AmbientHook {
    fn mult_ambient(&self, t: &mut Tracer, aval: &mut Color, r: &Ray, nrm: DVec3) {
        let engine = &self.0;
        let (shared, local, level, seed, order) = UNIT.with(|u| {
            let mut u = u.borrow_mut();
            if u.shared.is_none() || !u.in_unit {
                // Outside the pass protocol: a private, never-merged overlay per thread.
                if u.shared.is_none() {
                    u.shared = Some(engine.snapshot());
                }
            }
            let local = u.local.take().unwrap_or_default();
            let seed = mix(u.path_seed, r.rno.wrapping_sub(u.path_rno0));
            (u.shared.clone(), local, u.level, seed, u.path_order)
        });
        let Some(shared) = shared else {
            return;
        };
        let scene = t.scene();
        let modifier = match r.ro {
            HitObj::Obj(o) => {
                let m = scene.objects[o as usize].modifier;
                (m >= 0).then(|| scene.objects[m as usize].name.as_str())
            }
            _ => None,
        };
        // 6.0a's multambient(): a normal against the surface's asks for the hemisphere
        // behind it (samp_hemi's backside), sampled around the reversed normal with
        // transmitted ambient rays
        let backside = nrm.dot(r.ron) < 0.0;
        let hit = AmbientHit {
            point: r.rop,
            normal: if backside { -r.ron } else { r.ron },
            weight: r.rweight,
            ambient_level: level,
            seed,
            modifier,
            order,
        };
        let mut bridge = Bridge {
            t,
            ray: r,
            atyp: if backside {
                rtype::TAMBIENT
            } else {
                rtype::RAMBIENT
            },
            local,
        };
        let mut a = aval.to_array();
        shared.multambient(&mut bridge, &mut a, &hit, nrm);
        let local = bridge.local;
        UNIT.with(|u| u.borrow_mut().local = Some(local));
        *aval = Color::from_array(a);
    }
}
