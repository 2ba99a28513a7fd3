//! The integrator: evaluates rays the way Radiance's raytrace.c and source.c do. It owns
//! the recursion (materials ask it for child rays, the direct component and the ambient
//! value); `Renderer` is shared by all threads, `Tracer` is one thread's state.

use crate::geometry::{FHUGE, FTINY};
use crate::material::{Modifier, NormalMat};
use crate::options::RenderOptions;
use crate::ray::{bright, intens, rtype, Color, Eval, HitObj, Ray};
use crate::scene::{ObjKind, Scene, Shape, OVOID};
use crate::source::{self, SrcIndex, SrcShapeKind, SDISTANT, SSKIP, SVIRTUAL};
use glam::DVec3;
use std::f64::consts::PI;

/// A small fast random generator (xoshiro256+), one per thread: Radiance's frandom().
#[derive(Debug, Clone)]
pub struct Rng {
    s: [u64; 4],
}

impl Rng {
    pub fn new(seed: u64) -> Rng {
        let mut z = seed.wrapping_add(0x9e3779b97f4a7c15);
        let mut s = [0u64; 4];
        for v in &mut s {
            z = z.wrapping_add(0x9e3779b97f4a7c15);
            let mut x = z;
            x = (x ^ (x >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
            x = (x ^ (x >> 27)).wrapping_mul(0x94d049bb133111eb);
            *v = x ^ (x >> 31);
        }
        Rng { s }
    }

    /// Uniform in [0, 1).
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        let result = self.s[0].wrapping_add(self.s[3]);
        let t = self.s[1] << 17;
        self.s[2] ^= self.s[0];
        self.s[3] ^= self.s[1];
        self.s[1] ^= self.s[2];
        self.s[0] ^= self.s[3];
        self.s[2] ^= t;
        self.s[3] = self.s[3].rotate_left(45);
        (result >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The hook where the ambient (indirect) value is requested: Radiance's multambient().
/// The default, [`ConstantAmbient`], is what Radiance does at `-ab 0`: the coefficient
/// (the material's diffuse reflectance) times the `-av` value. The ambient-cache engine
/// (issue 8) supplies its own implementation.
pub trait AmbientCalc: Send + Sync {
    /// Multiply `aval` (on entry: the material's diffuse coefficient) by the indirect
    /// irradiance/pi at the hit of `r`, for surface normal `nrm`.
    fn mult_ambient(&self, t: &mut Tracer, aval: &mut Color, r: &Ray, nrm: DVec3);

    /// Whether it keeps per-path state that a primary ray's path must start
    /// ([`crate::ambient::engine::AmbientEngine::begin_path`]); the constant ambient
    /// keeps none.
    fn keeps_path_state(&self) -> bool {
        true
    }
}

/// `-ab 0` ambient: `aval *= -av` (Radiance's "dumbamb" branch with no computed values).
#[derive(Debug, Clone, Copy)]
pub struct ConstantAmbient {
    pub ambval: Color,
}

impl AmbientCalc for ConstantAmbient {
    fn mult_ambient(&self, _t: &mut Tracer, aval: &mut Color, _r: &Ray, _nrm: DVec3) {
        *aval *= self.ambval;
    }

    fn keeps_path_state(&self) -> bool {
        false
    }
}

/// Everything shared by the threads of one rendering: the scene, the options, the
/// ambient calculation.
pub struct Renderer {
    pub scene: Scene,
    pub opts: RenderOptions,
    pub ambient: Box<dyn AmbientCalc>,
    /// Radiance's `Lamb`: the white Lambertian used for -i irradiance (colour pi).
    lamb: NormalMat,
    /// How each real source is partitioned (a virtual source is as its real source).
    pub(crate) src_shape: Vec<SrcShapeKind>,
    /// The flat mirror and prism surfaces that relay sources (-dr), in object order.
    pub(crate) relays: Vec<u32>,
    /// Rays carry their transmission ancestry only if some antimatter has a material
    /// first (the caps of m_clip.c are its one use).
    track_ancestry: bool,
    /// The light sources named by mists, whose in-scattering rays carry.
    pub(crate) scatter: crate::mist::ScatterSources,
    /// `-dS+`: every source's shadow cache as 6.0a's initial rays fill it (each tracer
    /// starts from a copy), see [`crate::shadow_cache`].
    pub(crate) obs_init: Option<Vec<Option<crate::shadow_cache::ObsCache>>>,
    /// The modifier names antimatter lists (never cached as blockers).
    pub(crate) obs_clipped: Vec<String>,
    /// What photon maps change in tracing (none without `-ap`).
    pub photon: crate::photon::PhotonRules,
}

/// One contribution candidate in direct().
#[derive(Debug, Clone, Copy, Default)]
struct Contrib {
    sno: usize,
    dir: DVec3,
    coef: Color,
    val: Color,
    brt: f32,
    /// The reference would first ask its shadow cache for this sample (see direct()).
    cached: bool,
}

/// One thread's tracing state: random numbers, source statistics, scratch buffers. Create
/// one per thread with [`Renderer::tracer`]; tracing a ray allocates nothing.
pub struct Tracer<'r> {
    pub ren: &'r Renderer,
    pub rng: Rng,
    /// Per-source (shadow tests, hits) statistics (ntests/nhits in Radiance).
    src_stats: Vec<(u64, u64)>,
    contribs: Vec<Contrib>,
    order: Vec<u32>,
    /// Ray counter (rno).
    pub nrays: u64,
    /// Per-thread state of the expression evaluator for patterns/textures.
    pub expr: crate::patterns::ExprState<'r>,
    /// This thread's light sources (the scene's, with the annual-study sun overridden).
    pub(crate) srcs: Vec<source::SrcRec>,
    /// Light material whose emitted radiance is replaced (the annual-study sun).
    pub(crate) light_override: Option<(i32, Color)>,
    /// Radiance of escaping rays by direction (the annual-study sky), if set.
    pub(crate) sky: Option<std::sync::Arc<dyn Fn(DVec3) -> Color + Send + Sync>>,
    /// Replaces the -av ambient value (the annual-study sky's ambient) if set.
    pub(crate) ambient_override: Option<Color>,
    /// The ray record direct() aims at the sources, kept from call to call: every use
    /// starts with spawn_into, which sets the whole record, so it needs no copy of the
    /// shaded ray first (None while a direct() holds it).
    source_ray: Option<Box<Ray>>,
    /// This tracer's shadow caches (`-dS+`), one per source.
    pub(crate) obs: Option<Vec<Option<crate::shadow_cache::ObsCache>>>,
}

impl Renderer {
    /// Set up rendering of `scene` with `opts` and the `-ab 0` constant ambient.
    pub fn new(scene: Scene, opts: RenderOptions) -> Renderer {
        let ambient = Box::new(ConstantAmbient {
            ambval: DVec3::from_array(opts.ambval),
        });
        Self::with_ambient(scene, opts, ambient)
    }

    /// Set up rendering with a given ambient calculation (the ambient-cache engine).
    pub fn with_ambient(
        scene: Scene,
        opts: RenderOptions,
        ambient: Box<dyn AmbientCalc>,
    ) -> Renderer {
        Self::with_photon_rules(scene, opts, ambient, crate::photon::PhotonRules::default())
    }

    /// Set up rendering with photon maps' rules in force (`ambient` is then usually a
    /// [`crate::photon::PhotonAmbient`]).
    pub fn with_photon_rules(
        scene: Scene,
        opts: RenderOptions,
        ambient: Box<dyn AmbientCalc>,
        photon: crate::photon::PhotonRules,
    ) -> Renderer {
        let src_shape = scene
            .sources
            .iter()
            .map(|s| match &scene.objects[s.so as usize].kind {
                ObjKind::Surface(Shape::Face(_)) => SrcShapeKind::Flat,
                ObjKind::Surface(Shape::Cone(c)) => match c.kind {
                    crate::geometry::ConeKind::Ring => SrcShapeKind::Flat,
                    crate::geometry::ConeKind::Cylinder => SrcShapeKind::Cylinder,
                    _ => SrcShapeKind::Other,
                },
                _ => SrcShapeKind::Other,
            })
            .collect();
        let track_ancestry = scene.objects.iter().any(|o| {
            o.otype == "antimatter"
                && o.src
                    .as_ref()
                    .is_some_and(|p| p.sargs.first().is_some_and(|f| f != "void"))
        });
        // before the virtual source pretests, whose rays may cross a mist already
        let scatter = crate::mist::ScatterSources::new(&scene);
        let mut ren = Renderer {
            scene,
            opts,
            ambient,
            lamb: NormalMat::lambertian(),
            src_shape,
            relays: Vec::new(),
            track_ancestry,
            scatter,
            obs_init: None,
            obs_clipped: Vec::new(),
            photon,
        };
        // sources seen in mirrors (Radiance markvirtuals() after marksources()); 6.0a
        // makes none with photon maps, whose photons carry that light
        if !photon.mapping {
            let warnings = crate::virtuals::mark_virtuals(&mut ren);
            ren.scene.warnings.extend(warnings);
        }
        ren
    }

    /// A per-thread tracer; `seed` decorrelates threads' random numbers.
    pub fn tracer(&self, seed: u64) -> Tracer<'_> {
        Tracer {
            ren: self,
            rng: Rng::new(seed),
            src_stats: vec![(2, 1); self.scene.sources.len()],
            contribs: Vec::with_capacity(self.scene.sources.len() + source::MAXSPART),
            order: Vec::with_capacity(self.scene.sources.len() + source::MAXSPART),
            nrays: 0,
            expr: crate::patterns::ExprState::new(Some(&self.scene.funcs)),
            srcs: self.scene.sources.clone(),
            light_override: None,
            sky: None,
            ambient_override: None,
            source_ray: None,
            obs: self.obs_init.clone(),
        }
    }

    /// A primary ray from `org` along unit `dir` (rmax 0: unlimited), set up with the
    /// medium options.
    pub fn primary_ray(&self, org: DVec3, dir: DVec3, rmax: f64) -> Ray {
        Ray::primary(
            org,
            dir,
            rmax,
            DVec3::from_array(self.opts.cextinction),
            DVec3::from_array(self.opts.salbedo),
            self.opts.seccg,
        )
    }
}

impl<'r> Tracer<'r> {
    #[inline]
    pub fn scene(&self) -> &'r Scene {
        &self.ren.scene
    }

    #[inline]
    pub fn opts(&self) -> &'r RenderOptions {
        &self.ren.opts
    }

    /// Trace one primary ray to a colour (radiance, or irradiance with `-i`); the full
    /// result is left in `r` (hit, normal, distances...).
    pub fn trace_primary(&mut self, r: &mut Ray) -> Color {
        self.rayvalue(r);
        r.rcol
    }

    /// Spawn a child ray of `parent` (Radiance rayorigin()); Err if it must not be traced.
    pub fn spawn(&mut self, parent: &Ray, rt: u16, rc: Option<Color>) -> Result<Ray, Ray> {
        let mut r = parent.clone();
        if self.respawn(&mut r, parent, rt, rc) {
            Ok(r)
        } else {
            Err(r)
        }
    }

    /// [`Tracer::spawn`] into the ray record `r`, which is made a copy of `parent` first
    /// (records reused ray after ray are copied once, not twice); false if it must not
    /// be traced.
    pub fn spawn_into(&mut self, r: &mut Ray, parent: &Ray, rt: u16, rc: Option<Color>) -> bool {
        // (respawn sets the rest of the record, as after r.clone_from(parent))
        r.copy_for_respawn(parent);
        self.respawn(r, parent, rt, rc)
    }

    /// The rest of spawn, on `x`, a copy of `parent`.
    fn respawn(&mut self, x: &mut Ray, parent: &Ray, rt: u16, rc: Option<Color>) -> bool {
        let o = self.opts();
        let mut ok = x.respawn(parent, rt, rc, o.maxdepth, o.minweight, &mut self.rng);
        if ok && self.ren.photon.refuses_child(parent, x) {
            ok = false;
        }
        x.rno = self.nrays;
        // what antimatter caps count: rays that go on through a surface (the
        // reference 6.0a counts every link that is not a reflection)
        if self.ren.track_ancestry && rt & rtype::RAYREFL == 0 {
            if let HitObj::Obj(o) = parent.ro {
                let m = self.scene().objects[o as usize].modifier;
                x.ancestry.push(m, parent.rod > 0.0);
            }
        }
        self.nrays += 1;
        ok
    }

    /// Use `srcs` as this tracer's light sources (the annual study's sun and the virtual
    /// sources made for it), with fresh shadow-test statistics.
    pub(crate) fn set_sources(&mut self, srcs: Vec<source::SrcRec>) {
        self.src_stats = vec![(2, 1); srcs.len()];
        self.srcs = srcs;
    }

    /// Evaluate a ray according to its kind (Radiance rayvalue()).
    pub fn rayvalue(&mut self, r: &mut Ray) {
        match r.eval {
            Eval::Trace => self.raytrace(r),
            Eval::SourceValue => self.srcvalue(r),
            Eval::Irradiance => self.rayirrad(r),
            Eval::Cast => self.raycast(r),
        }
    }

    /// Radiance raytrace().
    pub fn raytrace(&mut self, r: &mut Ray) {
        if self.scene().intersect(r) {
            self.raycont(r);
        } else if r.ro == HitObj::Aft {
            r.ro = HitObj::None;
            r.rot = FHUGE;
        } else if self.sourcehit(r) {
            if let HitObj::Obj(o) = r.ro {
                let m = self.scene().objects[o as usize].modifier;
                self.rayshade(r, m);
            }
        } else if let Some(sky) = &self.sky {
            if r.rsrc < 0 && r.crtype & rtype::SHADOW == 0 {
                r.rcol = sky(r.dir);
            }
        }
        self.rayparticipate(r);
    }

    /// The emitted radiance of light material `m` (its own unless overridden).
    #[inline]
    pub fn light_color(&self, m: i32, own: Color) -> Color {
        match self.light_override {
            Some((lm, c)) if lm == m => c,
            _ => own,
        }
    }

    /// Ray casting only (rtrace with outputs that need no shading).
    fn raycast(&mut self, r: &mut Ray) {
        if !self.scene().intersect(r) {
            if r.ro == HitObj::Aft {
                r.ro = HitObj::None;
                r.rot = FHUGE;
            } else {
                self.sourcehit(r);
            }
        }
    }

    /// rtrace -I: irradiance at the ray origin, facing back along the ray.
    fn rayirrad(&mut self, r: &mut Ray) {
        r.rot = 1e-5;
        r.rxt = 1e-5;
        r.rop = r.org + r.dir * r.rot;
        r.ron = -r.dir;
        r.rod = 1.0;
        r.eval = Eval::Trace;
        let lamb = &self.ren.lamb;
        lamb.shade_normal(self, OVOID, r);
        r.eval = Eval::Irradiance;
    }

    /// Radiance raycont(): shade the hit unless its modifier is clipped (antimatter).
    pub fn raycont(&mut self, r: &mut Ray) {
        let HitObj::Obj(o) = r.ro else { return };
        let m = self.scene().objects[o as usize].modifier;
        if r.clipset.contains(m) || !self.rayshade(r, m) {
            self.raytrans(r);
        }
    }

    /// Radiance raytrans(): continue the ray through the surface unchanged.
    pub fn raytrans(&mut self, r: &mut Ray) {
        let mut tr = match self.spawn(r, rtype::TRANS, None) {
            Ok(t) => t,
            Err(t) => t,
        };
        tr.dir = r.dir;
        if tr.rweight > 0.0 || r.rot < FHUGE * 0.99 {
            // Radiance traces the continuation whatever its weight ("always continue")
            self.rayvalue(&mut tr);
        }
        r.mcol = tr.mcol;
        r.rcol = tr.rcol;
        r.rmt = r.rot + tr.rmt;
        r.rxt = r.rot + tr.rxt;
    }

    /// Radiance rayshade(): run the modifier chain from `m` until a material shades.
    pub fn rayshade(&mut self, r: &mut Ray, mut m: i32) -> bool {
        let tst_irrad = self.opts().do_irrad && r.crtype & !(rtype::PRIMARY | rtype::TRANS) == 0;
        r.rxt = r.rot;
        let scene = self.scene();
        while m != OVOID {
            let obj = &scene.objects[m as usize];
            let ObjKind::Modifier(md) = &obj.kind else {
                return false;
            };
            if tst_irrad && self.raytirrad(md.as_ref(), r) {
                return true;
            }
            if md.shade(self, m, r) {
                return true;
            }
            m = obj.modifier;
        }
        false
    }

    fn raytirrad(&mut self, m: &dyn Modifier, r: &mut Ray) -> bool {
        if (m.is_material() || m.is_mixture()) && !m.is_antimatter() {
            if m.is_transparent() {
                self.raytrans(r);
                return true;
            }
            if m.light_info().is_none() {
                let lamb = &self.ren.lamb;
                return lamb.shade_normal(self, OVOID, r);
            }
        }
        false
    }

    /// Radiance raytexture(): apply the patterns and textures of the chain from `m`.
    pub fn raytexture(&mut self, r: &mut Ray, mut m: i32) {
        let scene = self.scene();
        while m != OVOID {
            let obj = &scene.objects[m as usize];
            let ObjKind::Modifier(md) = &obj.kind else {
                return;
            };
            // a material in a texture chain is Radiance's "conflicting material": ignored
            if !md.is_material() {
                md.shade(self, m, r);
            }
            m = obj.modifier;
        }
    }

    /// Radiance rayparticipate(): extinction and ambient in-scattering of a medium.
    fn rayparticipate(&mut self, r: &mut Ray) {
        if intens(r.cext) <= 1.0 / FHUGE {
            return;
        }
        let mut re = r.cext * r.rot;
        if r.crtype & rtype::SHADOW != 0 {
            re *= Color::ONE - r.albedo;
        }
        let ce = extinction(re);
        r.rcol *= ce;
        if r.crtype & rtype::SHADOW != 0 || intens(r.albedo) <= FTINY {
            return;
        }
        let amb = DVec3::from_array(self.opts().ambval);
        r.rcol += r.albedo * amb * (Color::ONE - ce);
        self.srcscatter(r);
    }

    /// Radiance sourcehit(): does the ray (which hit no surface) see a distant source?
    pub fn sourcehit(&mut self, r: &mut Ray) -> bool {
        let srcs = &self.srcs;
        let (first, last) = if r.rsrc >= 0 {
            (r.rsrc as usize, r.rsrc as usize)
        } else {
            if srcs.is_empty() {
                return false;
            }
            (0, srcs.len() - 1)
        };
        let mut glowsrc: i32 = -1;
        let mut transrc: i32 = -1;
        let mut found = None;
        for i in first..=last.min(srcs.len().saturating_sub(1)) {
            let s = &srcs[i];
            if s.sflags & (SDISTANT | SVIRTUAL) != SDISTANT {
                continue;
            }
            if 2.0 * PI * (1.0 - s.sloc.dot(r.dir)) > s.ss2 {
                continue;
            }
            if i as i32 == r.rsrc {
                found = Some(s.so);
                break;
            }
            if s.sflags & SSKIP != 0 {
                if glowsrc < 0 {
                    glowsrc = i as i32;
                }
                continue;
            }
            if self.transillum(s.so) {
                if transrc < 0 {
                    transrc = i as i32;
                }
                continue;
            }
            found = Some(s.so);
            break;
        }
        let so = match found {
            Some(so) => so,
            None => {
                if transrc >= 0 && r.crtype & (rtype::AMBIENT | rtype::SPECULAR) != 0 {
                    return false;
                }
                if glowsrc >= 0 {
                    srcs[glowsrc as usize].so
                } else {
                    return false;
                }
            }
        };
        r.ro = HitObj::Obj(so);
        true
    }

    fn transillum(&self, so: u32) -> bool {
        let scene = self.scene();
        let m = scene.objects[so as usize].material;
        match scene.modifier(m) {
            None => true,
            Some(md) => md.is_transparent_illum(),
        }
    }

    /// Radiance srcvalue(): a shadow ray aimed at source `rsrc`.
    fn srcvalue(&mut self, r: &mut Ray) {
        if r.rsrc < 0 {
            return;
        }
        let scene = self.scene();
        let Some(sp) = self.srcs.get(r.rsrc as usize) else {
            return;
        };
        let (sflags, so) = (sp.sflags, sp.so);
        // a virtual source is reached through its relay surface
        let hit = if sflags & SVIRTUAL != 0 {
            self.hit_source_object(so, r)
        } else if sflags & SDISTANT != 0 {
            self.sourcehit(r)
        } else {
            self.hit_source_object(so, r)
        };
        if sflags & SVIRTUAL == 0 {
            use std::sync::atomic::Ordering::Relaxed;
            let ctr = &self.srcs[r.rsrc as usize].aim_success;
            if hit {
                // count successes only while no failure has been reported
                let _ = ctr.fetch_update(Relaxed, Relaxed, |v| (v >= 0).then_some(v + 1));
            } else if let Ok(v) = ctr.fetch_update(Relaxed, Relaxed, |v| {
                (v >= 0).then_some(v - source::AIMREQT)
            }) {
                if v - source::AIMREQT < 0 {
                    crate::rtrace::diagnostics::warning(format!(
                        "aiming failure for light source \"{}\"",
                        scene.objects[so as usize].name
                    ));
                }
            }
        }
        if hit {
            if let HitObj::Obj(o) = r.ro {
                let m = scene.objects[o as usize].modifier;
                self.rayshade(r, m);
                self.rayparticipate(r);
            }
        }
    }

    /// Intersect the ray with one object only (for srcvalue's aim at a local source).
    pub(crate) fn hit_source_object(&mut self, so: u32, r: &mut Ray) -> bool {
        let scene = self.scene();
        let ObjKind::Surface(s) = &scene.objects[so as usize].kind else {
            return false;
        };
        match s {
            Shape::Face(f) => {
                let Some((t, rdot)) = f.plane_hit(r.org, r.dir) else {
                    return false;
                };
                if t <= FTINY || t > r.rot + FTINY {
                    return false;
                }
                let p = r.org + r.dir * t;
                if !f.inside(p) {
                    return false;
                }
                r.record_hit(so, t, p, f.norm, rdot);
            }
            Shape::Sphere(sp) => {
                let Some(t) = sp.hit_t(r.org, r.dir) else {
                    return false;
                };
                if t > r.rot + FTINY {
                    return false;
                }
                let hit_p = r.org + r.dir * t;
                let hit_n = sp.normal_at(hit_p);
                r.record_hit(so, t, hit_p, hit_n, -r.dir.dot(hit_n));
            }
            Shape::Cone(c) => {
                let Some((t, n)) = c.hit(r.org, r.dir, r.rot) else {
                    return false;
                };
                r.record_hit(so, t, r.org + r.dir * t, n, -r.dir.dot(n));
            }
            _ => return false,
        }
        r.pert = DVec3::ZERO;
        r.uv = [0.0; 2];
        true
    }

    /// Radiance srcray(): the next shadow ray from `r`'s hit towards a source sample.
    pub(crate) fn srcray(&mut self, sr: &mut Ray, r: &Ray, si: &mut SrcIndex) -> bool {
        self.spawn_into(sr, r, rtype::SHADOW, None);
        self.next_source_ray(sr, si)
    }

    /// The sampling loop of srcray(): aim `sr` (origin set) at the next source sample that
    /// passes the spotlight and proximity tests; false when there are no more.
    pub(crate) fn next_source_ray(&mut self, sr: &mut Ray, si: &mut SrcIndex) -> bool {
        let o = self.opts();
        loop {
            let rng = &mut self.rng;
            let mut jit = || rng.next_f64();
            let shapes = &self.ren.src_shape;
            let srcs = &self.srcs;
            // a virtual source is partitioned as the real source it relays
            let shape = |mut sn: usize| {
                while let Some(b) = srcs[sn].relayed {
                    sn = b;
                }
                shapes[sn]
            };
            let d = source::next_sample(srcs, sr, si, o.srcsizerat, o.dstrsrc, &mut jit, &shape);
            if d == 0.0 {
                return false;
            }
            sr.rsrc = si.sn;
            let srcp = &self.srcs[si.sn as usize];
            if srcp.sflags & SDISTANT != 0 {
                if let Some(sp) = &srcp.spot {
                    if source::spot_out(sr, sp) {
                        continue;
                    }
                }
                return true;
            }
            if srcp.sflags & source::SPROX != 0 && d > srcp.prox {
                continue;
            }
            if let Some(sp) = &srcp.spot {
                if source::spot_out(sr, sp) {
                    continue;
                }
                si.dom *= d * d;
                let d2 = d + sp.flen;
                si.dom /= d2 * d2;
            }
            return true;
        }
    }

    /// Radiance direct(): add the direct component at `r`'s hit. `f(ldir, omega)` is the
    /// material's coefficient for light from unit direction `ldir` over solid angle
    /// `omega`.
    pub fn direct(&mut self, r: &mut Ray, f: &dyn Fn(DVec3, f64) -> Color) {
        let scene = self.scene();
        if self.srcs.is_empty() {
            return;
        }
        let mut cnt = std::mem::take(&mut self.contribs);
        let mut order = std::mem::take(&mut self.order);
        cnt.clear();
        order.clear();
        let mut si = SrcIndex::new();
        // (a nested direct(), while this one holds the record, makes its own)
        let mut sr = match self.source_ray.take() {
            Some(b) => b,
            None => Box::new(r.clone()),
        };
        while self.srcray(&mut sr, r, &mut si) {
            let mut c = Contrib {
                sno: sr.rsrc as usize,
                cached: si.np == 1
                    && self.srcs[sr.rsrc as usize].sflags
                        & (SSKIP | source::SPROX | source::SSPOT | SVIRTUAL)
                        == 0,
                ..Default::default()
            };
            // -dS+: 6.0a asks its shadow cache first; a blocked source gets no
            // coefficient and drops out of the contributions -dt and -dc weigh
            if si.np == 1 && self.obs.is_some() && self.cached_blocked(&sr) {
                order.push(cnt.len() as u32);
                cnt.push(c);
                continue;
            }
            c.coef = f(sr.dir, si.dom);
            c.brt = intens(c.coef) as f32;
            if c.brt > 0.0 {
                c.dir = sr.dir;
                sr.rcoef = c.coef;
                sr.eval = Eval::SourceValue;
                self.rayvalue(&mut sr);
                sr.rcol *= sr.rcoef;
                c.val = sr.rcol;
                c.brt = bright(sr.rcol) as f32;
            }
            order.push(cnt.len() as u32);
            cnt.push(c);
        }
        // sort by brightness, descending (qsort with cntcmp; ties keep no particular order)
        order.sort_by(|&a, &b| {
            cnt[b as usize]
                .brt
                .partial_cmp(&cnt[a as usize].brt)
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        let ncnts = order
            .iter()
            .take_while(|&&i| cnt[i as usize].brt > 0.0)
            .count();
        if ncnts > 0 {
            // accumulate the tail (brightness sums from the dimmest)
            let mut acc = vec_tail(&cnt, &order[..ncnts]);
            let o = self.opts();
            // pow(1, y) is 1: the usual single source needs no pow() per shading.
            let nshadcheck = if ncnts == 1 {
                1
            } else {
                ((ncnts as f64).powf(o.shadcert) + 0.5) as usize
            };
            let ourthresh = o.shadthresh / r.rweight;
            let mut nhits = 0usize;
            let mut hwt = 0.0f64;
            let mut sn = 0usize;
            while sn < ncnts {
                if sn >= 2 {
                    let rem = if sn + nshadcheck >= ncnts {
                        acc[sn]
                    } else {
                        acc[sn] - acc[sn + nshadcheck]
                    };
                    if (rem as f64) < ourthresh * bright(r.rcol) {
                        break;
                    }
                }
                let ci = order[sn] as usize;
                let c = cnt[ci];
                // The source ray record is free by now: the shadow ray reuses it.
                let shadow = &mut sr;
                // 6.0a's direct(): a source behind the surface (thrudir) is tested with a
                // transmitted shadow ray, which keeps the new antimatter clip set and is a
                // link that antimatter counts; one on the ray's side with a reflected one
                let thru = (r.rod > 0.0) != (r.ron.dot(c.dir) > 0.0);
                let st = if thru { rtype::TSHADOW } else { rtype::RSHADOW };
                self.spawn_into(shadow, r, st, None);
                // The reference 6.0a rtrace asks its shadow cache (srcobstr.c, SHADCACHE)
                // before it traces a shadow ray to an unsubdivided source that is no
                // spotlight, virtual or proximity source: the opaque blocker recorded for
                // the ray's cell blocks it at any distance, so such a transmitted shadow
                // ray is in effect not cut short by the -ld distance left (goldens
                // tshadow_ld, tshadow_ld_spot). We keep no cache and leave those rays
                // unlimited, which differs only where a cell at a shadow's edge has no
                // blocker recorded.
                if c.cached {
                    shadow.rmax = 0.0;
                }
                shadow.rcoef = c.coef;
                shadow.dir = c.dir;
                shadow.rsrc = c.sno as i32;
                let st = &mut self.src_stats[c.sno];
                st.0 += 1;
                if st.0 > 0xffff_fff0 {
                    st.0 >>= 1;
                    st.1 >>= 1;
                }
                let so = self.srcs[c.sno].so;
                let mut val = c.val;
                let mut blocked = false;
                let follow = self.srcs[c.sno].sflags & source::SFOLLOW != 0;
                if scene.intersect(shadow) && (shadow.ro != HitObj::Obj(so) || follow) {
                    self.raycont(shadow);
                    if bright(shadow.rcol) <= FTINY {
                        blocked = true;
                        // -dS+: the blocker of a source sampled once joins the cache
                        let alone = |k: usize| cnt[k].sno != c.sno;
                        if self.obs.is_some()
                            && (ci == 0 || alone(ci - 1))
                            && (ci + 1 >= ncnts || alone(ci + 1))
                        {
                            self.note_blocker(shadow);
                        }
                    } else {
                        self.rayparticipate(shadow);
                        val = shadow.rcol * shadow.rcoef;
                        cnt[ci].val = val;
                    }
                }
                if !blocked {
                    r.rcol += val;
                    nhits += 1;
                    self.src_stats[c.sno].1 += 1;
                }
                // The hit rate weighs only the sources left untested; a single source
                // is always tested, so it needs no division.
                if ncnts > 1 {
                    let st = self.src_stats[c.sno];
                    hwt += st.1 as f64 / st.0 as f64;
                }
                sn += 1;
            }
            if sn < ncnts {
                hwt = if hwt > FTINY { nhits as f64 / hwt } else { 0.5 };
            }
            for &ci in &order[sn..ncnts] {
                let c = cnt[ci as usize];
                let st = self.src_stats[c.sno];
                let prob = hwt * st.1 as f64 / st.0 as f64;
                let mut v = c.val;
                if prob < 1.0 {
                    v *= prob;
                }
                r.rcol += v;
            }
            acc.clear();
        }
        self.contribs = cnt;
        self.order = order;
        self.source_ray = Some(sr);
    }

    /// Radiance raymixture(): shade with `fore` and `back` mixed by `coef`; true if the
    /// mixture acted as a material.
    pub fn raymixture(&mut self, r: &mut Ray, fore: i32, back: i32, coef: f64) -> bool {
        let coef = coef.clamp(0.0, 1.0);
        let mut fr = r.clone();
        let mut br = r.clone();
        let mut foremat = false;
        let mut backmat = false;
        if coef > FTINY {
            fr.rweight *= coef;
            fr.rcoef *= coef;
            foremat = self.rayshade(&mut fr, fore);
        }
        if coef < 1.0 - FTINY {
            br.rweight *= 1.0 - coef;
            br.rcoef *= 1.0 - coef;
            backmat = self.rayshade(&mut br, back);
        }
        if backmat != foremat {
            if backmat && coef > FTINY {
                self.raytrans(&mut fr);
            } else if foremat && coef < 1.0 - FTINY {
                self.raytrans(&mut br);
            }
        }
        r.pert = fr.pert * coef + br.pert * (1.0 - coef);
        r.pcol = fr.pcol * coef + br.pcol * (1.0 - coef);
        if !foremat && !backmat {
            return false;
        }
        r.rcol = fr.rcol * coef + br.rcol * (1.0 - coef);
        r.mcol = fr.mcol * coef + br.mcol * (1.0 - coef);
        let mfore = bright(fr.mcol * coef);
        let mback = bright(br.mcol * (1.0 - coef));
        r.rmt = if mfore > mback { fr.rmt } else { br.rmt };
        r.rxt = if bright(fr.rcol * coef) - mfore > bright(br.rcol * (1.0 - coef)) - mback {
            fr.rxt
        } else {
            br.rxt
        };
        true
    }

    /// The ambient hook (multambient()).
    pub fn mult_ambient(&mut self, aval: &mut Color, r: &Ray, nrm: DVec3) {
        if let Some(a) = self.ambient_override {
            *aval *= a;
            return;
        }
        let amb = &self.ren.ambient;
        amb.mult_ambient(self, aval, r, nrm);
    }
}

/// Tail sums of brightness in sorted order (cntord[sn].brt after Radiance's accumulation).
fn vec_tail(cnt: &[Contrib], order: &[u32]) -> TailSums {
    let mut t = TailSums {
        v: [0.0; 64],
        heap: Vec::new(),
        n: order.len(),
    };
    let store: &mut [f32] = if order.len() <= 64 {
        &mut t.v[..order.len()]
    } else {
        t.heap = vec![0.0; order.len()];
        &mut t.heap[..]
    };
    let mut acc = 0.0f32;
    for (k, &i) in order.iter().enumerate().rev() {
        acc += cnt[i as usize].brt;
        store[k] = acc;
    }
    t
}

/// Tail sums without heap allocation for up to 64 contributions.
struct TailSums {
    v: [f32; 64],
    heap: Vec<f32>,
    n: usize,
}

impl TailSums {
    fn clear(&mut self) {
        self.n = 0;
    }
}

impl std::ops::Index<usize> for TailSums {
    type Output = f32;
    fn index(&self, i: usize) -> &f32 {
        if self.heap.is_empty() {
            &self.v[i]
        } else {
            &self.heap[i]
        }
    }
}

/// The transmission exp(-x) per channel of an optical depth `x` (extinction coefficient
/// times distance), with rayparticipate()'s cut-offs: 1 at x <= FTINY, 0 beyond 92.
pub(crate) fn extinction(x: Color) -> Color {
    let f = |x: f64| {
        if x <= FTINY {
            1.0
        } else if x > 92.0 {
            0.0
        } else {
            (-x).exp()
        }
    };
    Color::new(f(x.x), f(x.y), f(x.z))
}
