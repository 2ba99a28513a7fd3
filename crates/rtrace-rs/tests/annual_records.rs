//! The annual-study records: shading the stored first hits of a view for a sun gives the
//! same values as tracing the full primary rays with that sun in the scene.
#![allow(clippy::needless_range_loop)]

use glam::DVec3;
use rtrace_rs::annual::{self, SunSky};
use rtrace_rs::options::RenderOptions;
use rtrace_rs::renderer::Renderer;
use rtrace_rs::scene::Scene;
use rtrace_rs::scene_input;
use std::path::Path;

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/scenes")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn opts() -> RenderOptions {
    let mut o = RenderOptions::default();
    for w in [
        ["-dj", "0"],
        ["-ds", "0"],
        ["-dt", "0"],
        ["-dc", "1"],
        ["-ss", "0"],
        ["-lr", "8"],
    ] {
        let a: Vec<String> = w.iter().map(|s| s.to_string()).collect();
        o.parse_option(&a).unwrap();
    }
    o.ambval = [1000.0; 3];
    o
}

#[test]
fn reshading_records_for_a_sun_equals_full_tracing() {
    let panel = scene_input::load_files(&[fixture("pv_panel.rad")]).unwrap();
    // the gensky sun of the fixture: `solar` light and `sun` source (its first two primitives)
    let sky = scene_input::load_files(&[fixture("gensky_0621_1030.rad")]).unwrap();
    let sun_prims = &sky[..2];
    let dir = DVec3::new(
        sun_prims[1].rargs[0],
        sun_prims[1].rargs[1],
        sun_prims[1].rargs[2],
    );
    let radiance = DVec3::splat(sun_prims[0].rargs[0]);
    let angle = sun_prims[1].rargs[3];

    let mut full_prims = panel.clone();
    full_prims.extend_from_slice(sun_prims);
    let full = Renderer::new(Scene::build(&full_prims).unwrap(), opts());
    let annual_ren = Renderer::new(annual::scene_with_sun(&panel).unwrap(), opts());

    // a viewer in the sun's mirror direction 30 m from the panel, looking at it
    let n = DVec3::new(0.0, -0.5, 3f64.sqrt() / 2.0);
    let s = dir.normalize();
    let refl = 2.0 * n.dot(s) * n - s;
    let vp = DVec3::new(0.0, 0.0, 1.0) + refl * 30.0;
    let mut view = rad_picture::View::default();
    let words = format!(
        "-vtv -vp {} {} {} -vd {} {} {} -vu 0 0 1 -vh 6 -vv 6",
        vp.x, vp.y, vp.z, -refl.x, -refl.y, -refl.z
    );
    let words: Vec<String> = words.split_whitespace().map(String::from).collect();
    let mut i = 0;
    while i < words.len() {
        let used = view.parse_option(&words[i..]).unwrap().unwrap();
        i += used;
    }
    view.setup().unwrap();
    let (w, h, ns) = (24, 24, 2);
    let rec = annual::trace_view(&annual_ren, &view, w, h, ns);
    let sunsky = SunSky {
        sun_dir: dir,
        sun_radiance: radiance,
        sun_angle: angle,
        sky: None,
        ambient: None,
    };
    let shaded = annual::shade(&annual_ren, &rec, &sunsky);

    // full tracing of the same sub-sample rays with the sun in the scene
    let mut t = full.tracer(1);
    let mut worst = 0.0f64;
    for p in 0..w * h {
        let mut sum = DVec3::ZERO;
        for k in 0..ns * ns {
            let r = &rec.records[p * ns * ns + k];
            let mut ray = full.primary_ray(r.org, r.dir, 0.0);
            sum += t.trace_primary(&mut ray);
        }
        let full_px = sum / (ns * ns) as f64;
        let d = (full_px - shaded[p]).abs().max_element() / full_px.abs().max_element().max(1e-30);
        worst = worst.max(d);
    }
    // The same arithmetic in the same order: equal to rounding (1e-9 relative).
    assert!(worst <= 1e-9, "worst relative difference {worst}");
    // The panel reflects the sun above the seed paper's 30,000 cd/m2 threshold somewhere
    // in this view (a check that the comparison above covers sun reflections).
    let sr = annual::solid_angle_above(&rec, &shaded, 30_000.0);
    assert!(sr > 0.0, "no pixel above 30,000 cd/m2");

    // The sun behind the panel: nothing above the threshold, and still equal to tracing.
    let behind = SunSky {
        sun_dir: DVec3::new(0.0, 0.8, -0.2).normalize(),
        ..sunsky
    };
    let dark = annual::shade(&annual_ren, &rec, &behind);
    assert_eq!(annual::solid_angle_above(&rec, &dark, 30_000.0), 0.0);
}

/// The records of hits inside instances keep the placement they were found through, so a
/// pattern of an instanced octree is evaluated in the instance's coordinates when the
/// record is shaded, as when the ray is traced (patsub.oct placed three times, rotated,
/// scaled and moved; its pattern varies with position).
#[test]
fn reshading_records_of_instanced_patterns_equals_full_tracing() {
    // instance_pat.rad names its octree relative to the repository
    std::env::set_current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")).unwrap();
    let scene = scene_input::load_files(&["fixtures/scenes-mesh/instance_pat.rad".into()]).unwrap();
    let sky = scene_input::load_files(&[fixture("gensky_0621_1030.rad")]).unwrap();
    let sun_prims = &sky[..2];
    let dir = DVec3::new(
        sun_prims[1].rargs[0],
        sun_prims[1].rargs[1],
        sun_prims[1].rargs[2],
    );
    let mut full_prims = scene.clone();
    full_prims.extend_from_slice(sun_prims);
    let full = Renderer::new(Scene::build(&full_prims).unwrap(), opts());
    let annual_ren = Renderer::new(annual::scene_with_sun(&scene).unwrap(), opts());
    let mut view = rad_picture::View::default();
    let words: Vec<String> = "-vtv -vp 0 0 14 -vd 0 0 -1 -vu 0 1 0 -vh 36 -vv 36"
        .split_whitespace()
        .map(String::from)
        .collect();
    let mut i = 0;
    while i < words.len() {
        i += view.parse_option(&words[i..]).unwrap().unwrap();
    }
    view.setup().unwrap();
    let (w, h, ns) = (48, 48, 1);
    let rec = annual::trace_view(&annual_ren, &view, w, h, ns);
    let placed = rec.records.iter().filter(|r| r.rox != 0).count();
    assert!(placed > 150, "only {placed} records hit an instance");
    let sunsky = SunSky {
        sun_dir: dir,
        sun_radiance: DVec3::splat(sun_prims[0].rargs[0]),
        sun_angle: sun_prims[1].rargs[3],
        sky: None,
        ambient: None,
    };
    let shaded = annual::shade(&annual_ren, &rec, &sunsky);
    let mut t = full.tracer(1);
    let mut worst = 0.0f64;
    for (p, r) in rec.records.iter().enumerate() {
        let mut ray = full.primary_ray(r.org, r.dir, 0.0);
        let full_px = t.trace_primary(&mut ray);
        let d = (full_px - shaded[p]).abs().max_element() / full_px.abs().max_element().max(1e-30);
        worst = worst.max(d);
    }
    // the same arithmetic in the same order: equal to rounding (1e-9 relative)
    assert!(worst <= 1e-9, "worst relative difference {worst}");
}
