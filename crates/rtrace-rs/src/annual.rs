//! The annual-study API: trace a view's primary rays once into per-pixel records (hit
//! point, normal, modifier, material, pixel solid angle, sub-pixel samples), then shade
//! those records for any sun and sky without tracing the primary rays again. Shading a
//! record starts at its stored hit exactly as Radiance's raytrace() continues after
//! localhit(), so only the shadow rays towards the sun (skipped where the material's
//! coefficient for the sun is zero, e.g. the sun behind the surface) and the specular
//! rays of mirror-like materials are traced per sun position. The sun's images in mirrors
//! and prism1/prism2 surfaces (virtual sources, -dr/-dp) are made anew for every sun, as a
//! scene built with that sun has them ([`sun_sources`]).
//!
//! ```no_run
//! use rtrace_rs::{annual, options::RenderOptions, scene_input};
//! let (prims, _) = scene_input::load_scene_arg("site.rad").unwrap();
//! let scene = annual::scene_with_sun(&prims).unwrap();
//! let ren = rtrace_rs::renderer::Renderer::new(scene, RenderOptions::default());
//! let mut view = rad_picture::View::default();
//! view.setup().unwrap();
//! let rec = annual::trace_view(&ren, &view, 64, 64, 1);
//! let sun = annual::SunSky { sun_dir: glam::DVec3::new(0.3, -0.4, 0.8).normalize(),
//!     sun_radiance: glam::DVec3::splat(7e6), sun_angle: 0.533, sky: None, ambient: None };
//! let rgb = annual::shade(&ren, &rec, &sun);
//! let sr = annual::solid_angle_above(&rec, &rgb, 30_000.0);
//! # let _ = sr;
//! ```

use crate::ray::{rtype, Color, HitObj, Ray};
use crate::renderer::Renderer;
use crate::scene::{Scene, SceneError};
use crate::scene_input::{Location, Primitive};
use glam::DVec3;
use rayon::prelude::*;
use std::sync::Arc;

/// Name of the light material of the sun this module adds to a scene.
pub const SUN_MATERIAL: &str = "rtrace_rs_annual_sun";

/// Build a scene from `prims` plus a distant sun source whose direction and radiance
/// [`shade`] sets per evaluation (the scene must not contain its own sun).
pub fn scene_with_sun(prims: &[Primitive]) -> Result<Scene, SceneError> {
    let loc = Location {
        file: Arc::from("annual sun"),
        line: 1,
    };
    let mut all = prims.to_vec();
    all.push(Primitive {
        modifier: "void".into(),
        kind: "light".into(),
        name: SUN_MATERIAL.into(),
        sargs: vec![],
        iargs: vec![],
        rargs: vec![1.0, 1.0, 1.0],
        loc: loc.clone(),
    });
    all.push(Primitive {
        modifier: SUN_MATERIAL.into(),
        kind: "source".into(),
        name: "rtrace_rs_annual_sun_disk".into(),
        sargs: vec![],
        iargs: vec![],
        rargs: vec![0.0, 0.0, 1.0, 0.533],
        loc,
    });
    Scene::build(&all)
}

/// A sun and sky to shade the records with.
#[derive(Clone)]
pub struct SunSky {
    /// Unit direction towards the sun.
    pub sun_dir: DVec3,
    /// Radiance of the solar disk (Radiance RGB, W/sr/m2), as gensky's `solar` light.
    pub sun_radiance: Color,
    /// Full angle of the solar disk in degrees (gensky: 0.5; 0.533 the true sun).
    pub sun_angle: f64,
    /// Radiance of the sky by direction for rays that leave the scene (None: black).
    pub sky: Option<Arc<dyn Fn(DVec3) -> Color + Send + Sync>>,
    /// Ambient value replacing -av (the indirect light at -ab 0), if given.
    pub ambient: Option<Color>,
}

/// One primary (sub-)sample: its ray and where it first hit.
#[derive(Debug, Clone, Copy)]
pub struct HitRecord {
    pub org: DVec3,
    pub dir: DVec3,
    /// Hit object (surface) index, u32::MAX if the ray left the scene, u32::MAX-1 if the
    /// view gave no ray for this sample.
    pub obj: u32,
    pub rot: f64,
    pub rop: DVec3,
    pub ron: DVec3,
    pub rod: f64,
    pub uv: [f64; 2],
    /// Modifier and material (findmaterial) of the hit object (-1 none).
    pub modifier: i32,
    pub material: i32,
    /// The instance placement the hit was found through (the ray's `rox`, 0 for none):
    /// patterns and textures of an instanced octree or a mesh are evaluated in its
    /// coordinates when the record is shaded, as when the ray is traced.
    pub rox: u32,
}

/// The records of one view.
#[derive(Debug, Clone)]
pub struct ViewRecords {
    pub width: usize,
    pub height: usize,
    /// Sub-samples per pixel (n x n stratified).
    pub samples: usize,
    /// `width*height*samples` records, pixel-major, rows from the top.
    pub records: Vec<HitRecord>,
    /// Solid angle of each pixel (steradians), rows from the top.
    pub solid_angle: Vec<f64>,
}

const NO_HIT: u32 = u32::MAX;
const NO_RAY: u32 = u32::MAX - 1;

/// Trace the primary rays of `view` (already `setup()`) at `width x height` with `n x n`
/// sub-samples per pixel, recording the first hits (no shading).
pub fn trace_view(
    ren: &Renderer,
    view: &rad_picture::View,
    width: usize,
    height: usize,
    n: usize,
) -> ViewRecords {
    let n = n.max(1);
    let per = n * n;
    let records: Vec<HitRecord> = (0..height)
        .into_par_iter()
        .flat_map_iter(|row| {
            let mut out = Vec::with_capacity(width * per);
            for col in 0..width {
                for k in 0..per {
                    out.push(trace_record(ren, view, width, height, n, col, row, k));
                }
            }
            out
        })
        .collect();
    let mut solid_angle = vec![0.0; width * height];
    for row in 0..height {
        for col in 0..width {
            solid_angle[row * width + col] =
                rad_picture::pixel_solid_angle(view, width, height, col, row);
        }
    }
    ViewRecords {
        width,
        height,
        samples: per,
        records,
        solid_angle,
    }
}

/// The record of sub-sample `k` (of `n x n`) of pixel (`col`, `row`) of [`trace_view`]:
/// the same ray and the same hit every time (tracing a primary ray is deterministic), so
/// a caller that keeps no records can trace a pixel again when it needs it.
#[allow(clippy::too_many_arguments)]
pub fn trace_record(
    ren: &Renderer,
    view: &rad_picture::View,
    width: usize,
    height: usize,
    n: usize,
    col: usize,
    row: usize,
    k: usize,
) -> HitRecord {
    let n = n.max(1);
    let scene = &ren.scene;
    let (sx, sy) = ((k % n) as f64 + 0.5, (k / n) as f64 + 0.5);
    let x = (col as f64 + sx / n as f64) / width as f64;
    let y = 1.0 - (row as f64 + sy / n as f64) / height as f64;
    match view.ray(x, y) {
        None => HitRecord {
            org: DVec3::ZERO,
            dir: DVec3::ZERO,
            obj: NO_RAY,
            rot: 0.0,
            rop: DVec3::ZERO,
            ron: DVec3::ZERO,
            rod: 0.0,
            uv: [0.0; 2],
            modifier: -1,
            material: -1,
            rox: 0,
        },
        Some((o, d)) => {
            let mut r = ren.primary_ray(o, d, 0.0);
            let hit = scene.intersect(&mut r);
            let obj = match (hit, r.ro) {
                (true, HitObj::Obj(i)) => i,
                _ => NO_HIT,
            };
            let (modifier, material) = if obj < NO_RAY {
                let ob = &scene.objects[obj as usize];
                (ob.modifier, ob.material)
            } else {
                (-1, -1)
            };
            HitRecord {
                org: o,
                dir: d,
                obj,
                rot: r.rot,
                rop: r.rop,
                ron: r.ron,
                rod: r.rod,
                uv: r.uv,
                modifier,
                material,
                rox: r.rox,
            }
        }
    }
}

fn sun_index(ren: &Renderer) -> Option<(usize, i32)> {
    let scene = &ren.scene;
    scene.sources.iter().enumerate().find_map(|(i, s)| {
        let o = &scene.objects[s.so as usize];
        let m = o.modifier;
        (s.relayed.is_none() && m >= 0 && scene.objects[m as usize].name == SUN_MATERIAL)
            .then_some((i, m))
    })
}

/// The light sources of the annual scene for one sun: the sun's record moved and sized,
/// and the virtual sources (mirrors, prism1/prism2, `-dr` relays deep, pretested with
/// `-dp`) made anew for it, the same as a scene built with that sun would have them.
/// Make it once per sun and hand it to every tracer with [`apply_sun`].
pub struct SunSources {
    srcs: Vec<crate::source::SrcRec>,
    light_override: Option<(i32, Color)>,
}

impl SunSources {
    /// The light sources: the real ones, then the virtual ones.
    pub fn sources(&self) -> &[crate::source::SrcRec] {
        &self.srcs
    }
}

/// The sources of `ren`'s annual scene (made by [`scene_with_sun`]) with the sun of `ss`.
pub fn sun_sources(ren: &Renderer, ss: &SunSky) -> SunSources {
    let scene = &ren.scene;
    let Some((si, m)) = sun_index(ren) else {
        return SunSources {
            srcs: scene.sources.clone(),
            light_override: None,
        };
    };
    // the real sources come first, the virtual ones after them (markvirtuals())
    let nreal = scene
        .sources
        .iter()
        .take_while(|s| s.relayed.is_none())
        .count();
    let mut real = scene.sources[..nreal].to_vec();
    let src = &mut real[si];
    let dir = ss.sun_dir.normalize();
    src.sloc = dir;
    let theta = std::f64::consts::PI / 360.0 * ss.sun_angle;
    src.ss2 = 2.0 * std::f64::consts::PI * (1.0 - theta.cos());
    src.srad = (src.ss2 / std::f64::consts::PI).sqrt();
    let u = crate::source::perpendicular(dir) * (0.5 * src.ss2.sqrt());
    src.ss[0] = u;
    src.ss[1] = dir.cross(u);
    src.ss[2] = DVec3::ZERO;
    let light_override = Some((m, ss.sun_radiance));
    SunSources {
        srcs: crate::virtuals::virtual_sources_for(ren, real, light_override),
        light_override,
    }
}

/// Prepare a tracer with the sources of one sun (from [`sun_sources`]), and the sky and
/// ambient of `ss`.
pub fn apply_sun(t: &mut crate::renderer::Tracer, sun: &SunSources, ss: &SunSky) {
    t.set_sources(sun.srcs.clone());
    t.light_override = sun.light_override;
    t.sky = ss.sky.clone();
    t.ambient_override = ss.ambient;
}

/// Point a tracer's annual sun at `ss` (direction, size, radiance, the virtual sources
/// made for it), sky and ambient: [`sun_sources`] then [`apply_sun`].
pub fn set_sun(t: &mut crate::renderer::Tracer, ss: &SunSky) {
    let sun = sun_sources(t.ren, ss);
    apply_sun(t, &sun, ss);
}

/// Shade one record with a prepared tracer (Radiance's raytrace() after localhit()).
pub fn shade_record(t: &mut crate::renderer::Tracer, rec: &HitRecord) -> Color {
    if rec.obj == NO_RAY {
        return Color::ZERO;
    }
    let mut r: Ray = t.ren.primary_ray(rec.org, rec.dir, 0.0);
    if rec.obj == NO_HIT {
        // the miss path of raytrace(): distant sources, then the sky
        t.raytrace(&mut r);
        return r.rcol;
    }
    r.record_hit(rec.obj, rec.rot, rec.rop, rec.ron, rec.rod);
    r.uv = rec.uv;
    r.rox = rec.rox;
    let _ = rtype::PRIMARY;
    t.raycont(&mut r);
    r.rcol
}

/// The random seed of record `k` of pixel `p`: every record starts its own random
/// sequence, so its colour does not depend on which other records the same tracer shaded
/// before it (shading a few pixels of a step gives them the colours shading all would).
#[inline]
pub fn record_seed(p: usize, k: usize) -> u64 {
    ((p as u64) << 8 | k as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x5851_f42d_4c95_7f2d
}

/// Shade the records of pixel `p` with a prepared tracer (each from its own
/// [`record_seed`]); the mean of the sub-samples.
pub fn shade_pixel(t: &mut crate::renderer::Tracer, rec: &ViewRecords, p: usize) -> Color {
    let per = rec.samples;
    shade_pixel_records(t, &rec.records[p * per..(p + 1) * per], p)
}

/// [`shade_pixel`] of pixel `p` whose records (its sub-samples) the caller holds.
pub fn shade_pixel_records(
    t: &mut crate::renderer::Tracer,
    records: &[HitRecord],
    p: usize,
) -> Color {
    let mut sum = Color::ZERO;
    for (k, r) in records.iter().enumerate() {
        t.rng = crate::renderer::Rng::new(record_seed(p, k));
        sum += shade_record(t, r);
    }
    sum / records.len().max(1) as f64
}

/// A tracer's sources for a probe without any light source (see [`probe_record`]).
pub fn no_sources() -> SunSources {
    SunSources {
        srcs: Vec::new(),
        light_override: None,
    }
}

/// Shade record `k` of pixel `p` as [`shade_pixel`] does (same seed), with a tracer
/// prepared by the caller (normally with [`no_sources`] and a sky of its choosing); the
/// colour and the number of rays spawned on the way (Radiance's ray counter), so that a
/// caller can tell a record whose every spawned ray left the scene (each one then met the
/// sky function) from one whose rays hit surfaces.
pub fn probe_record(
    t: &mut crate::renderer::Tracer,
    rec: &ViewRecords,
    p: usize,
    k: usize,
) -> (Color, u64) {
    probe_hit(t, &rec.records[p * rec.samples + k], p, k)
}

/// [`probe_record`] of record `k` of pixel `p` that the caller holds.
pub fn probe_hit(
    t: &mut crate::renderer::Tracer,
    rec: &HitRecord,
    p: usize,
    k: usize,
) -> (Color, u64) {
    t.rng = crate::renderer::Rng::new(record_seed(p, k));
    let n0 = t.nrays;
    let c = shade_record(t, rec);
    (c, t.nrays - n0)
}

/// Shade all records for one sun and sky; returns the pixel colours (mean of the
/// sub-samples), rows from the top.
pub fn shade(ren: &Renderer, rec: &ViewRecords, ss: &SunSky) -> Vec<Color> {
    let w = rec.width;
    let sun = sun_sources(ren, ss);
    (0..rec.height)
        .into_par_iter()
        .flat_map_iter(|row| {
            let mut t = ren.tracer(row as u64 + 1);
            apply_sun(&mut t, &sun, ss);
            let mut out = Vec::with_capacity(w);
            for col in 0..w {
                out.push(shade_pixel(&mut t, rec, row * w + col));
            }
            out
        })
        .collect()
}

/// Total solid angle (sr) of the pixels whose luminance exceeds `threshold` cd/m2
/// (the seed paper's glare measure, 30,000 cd/m2).
pub fn solid_angle_above(rec: &ViewRecords, rgb: &[Color], threshold: f64) -> f64 {
    rgb.iter()
        .zip(&rec.solid_angle)
        .filter(|(c, _)| rad_picture::luminance([c.x as f32, c.y as f32, c.z as f32]) > threshold)
        .map(|(_, s)| s)
        .sum()
}
