//! The annual-study records with virtual sources: for every sun, re-shading the stored
//! first hits gives the same values as tracing the full rays in a scene built with that
//! sun, prism1/prism2 panels and mirrors included (their virtual sources made anew for the
//! sun, as markvirtuals() makes them with -dr/-dp), also for a mirror that sees only some
//! of the suns; and, live, the same values as the reference rtrace for two suns.

mod common;

use glam::DVec3;
use rtrace_rs::annual::{self, SunSky, ViewRecords};
use rtrace_rs::options::RenderOptions;
use rtrace_rs::renderer::Renderer;
use rtrace_rs::scene::Scene;
use rtrace_rs::scene_input::{self, Primitive};
use std::path::{Path, PathBuf};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes")
}

/// A mirror on the west side leaning over the floor (normal (0.8, 0, -0.6)): it faces
/// low eastern suns only, not the zenith sun the annual scene starts with.
const SIDE_MIRROR: &str = "void mirror sidemir 0 0 3 .85 .85 .85\n\
     sidemir polygon sidemirror 0 0 12  -5 3 1  -2.75 3 4  -2.75 -3 4  -5 -3 1\n";

/// prisms.rad (two prism panels, a fixed prism, a floor mirror, a lamp) without its sun,
/// plus [`SIDE_MIRROR`].
fn base_scene() -> Vec<Primitive> {
    // prisms.cal is found along RAYPATH (the reference finds it in the same directory)
    std::env::set_var("RAYPATH", scenes_dir());
    let mut prims =
        scene_input::load_files(&[scenes_dir().join("prisms.rad").to_string_lossy().into()])
            .unwrap();
    assert_eq!(
        (prims[0].name.as_str(), prims[1].name.as_str()),
        ("solar", "sun")
    );
    prims.drain(..2);
    prims.extend(scene_input::parse_str(SIDE_MIRROR, "side mirror").unwrap());
    prims
}

/// The sun of `ss` as gensky writes it: `solar` light and `sun` source, last in the scene
/// (where annual::scene_with_sun puts its own).
fn sun_text(ss: &SunSky) -> String {
    let (d, c) = (ss.sun_dir, ss.sun_radiance);
    format!(
        "void light solar 0 0 3 {} {} {}\nsolar source sun 0 0 4 {} {} {} {}\n",
        c.x, c.y, c.z, d.x, d.y, d.z, ss.sun_angle
    )
}

fn opts(extra: &[&str]) -> RenderOptions {
    let mut o = RenderOptions::default();
    let mut w: Vec<String> = ["-dj", "0", "-ds", "0", "-dt", "0", "-dc", "1", "-ss", "0"]
        .iter()
        .chain(["-lr", "8"].iter())
        .chain(extra)
        .map(|s| s.to_string())
        .collect();
    while !w.is_empty() {
        let used = o.parse_option(&w).unwrap().unwrap();
        w.drain(..=used);
    }
    o
}

fn sun(dir: [f64; 3]) -> SunSky {
    SunSky {
        sun_dir: DVec3::from_array(dir).normalize(),
        sun_radiance: DVec3::splat(6e6),
        sun_angle: 0.533,
        sky: None,
        ambient: None,
    }
}

/// The suns: the fixture's, two low eastern ones the side mirror sees, a western one it
/// does not, and one behind the prism panels' plane from the north.
const SUNS: [[f64; 3]; 5] = [
    [0.3, -0.5, 0.8],
    [0.9, 0.1, 0.3],
    [0.85, -0.35, 0.4],
    [-0.6, -0.7, 0.35],
    [-0.1, 0.9, 0.25],
];

/// A parallel view straight down on the room (floor, panels, mirrors), and its records.
fn records(ren: &Renderer, n: usize) -> ViewRecords {
    let mut view = rad_picture::View::default();
    let words: Vec<String> = "-vtl -vp 0 -1 20 -vd 0 0 -1 -vu 0 1 0 -vh 13 -vv 13"
        .split_whitespace()
        .map(String::from)
        .collect();
    let mut i = 0;
    while i < words.len() {
        i += view.parse_option(&words[i..]).unwrap().unwrap();
    }
    view.setup().unwrap();
    annual::trace_view(ren, &view, 28, 28, n)
}

/// Full tracing of every record's ray in `full`: the colour of each record.
fn trace_all(full: &Renderer, rec: &ViewRecords) -> Vec<DVec3> {
    let mut t = full.tracer(1);
    rec.records
        .iter()
        .map(|r| {
            let mut ray = full.primary_ray(r.org, r.dir, 0.0);
            t.trace_primary(&mut ray)
        })
        .collect()
}

/// The records shaded one by one for `ss` (annual::set_sun, then shade_record).
fn reshade_all(ren: &Renderer, rec: &ViewRecords, ss: &SunSky) -> Vec<DVec3> {
    let mut t = ren.tracer(1);
    annual::set_sun(&mut t, ss);
    rec.records
        .iter()
        .map(|r| annual::shade_record(&mut t, r))
        .collect()
}

/// The full scene with sun `ss`, rendered with `o`.
fn full_renderer(base: &[Primitive], ss: &SunSky, o: RenderOptions) -> Renderer {
    let mut prims = base.to_vec();
    prims.extend(scene_input::parse_str(&sun_text(ss), "sun").unwrap());
    Renderer::new(Scene::build(&prims).unwrap(), o)
}

/// How many images of the sun itself (not of its relayed images, nor of the lamp) relay
/// surface `relay` makes in `ren`.
fn sun_images(ren: &Renderer, relay: u32) -> usize {
    let srcs = &ren.scene.sources;
    srcs.iter()
        .filter(|s| {
            s.so == relay
                && s.relayed.is_some_and(|k| {
                    srcs[k].relayed.is_none() && srcs[k].sflags & rtrace_rs::source::SDISTANT != 0
                })
        })
        .count()
}

fn worst_relative(a: &[DVec3], b: &[DVec3]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (*x - *y).abs().max_element() / x.abs().max_element().max(1e-30))
        .fold(0.0, f64::max)
}

#[test]
fn reshading_for_any_sun_gives_the_virtual_sources_of_a_scene_built_with_it() {
    let base = base_scene();
    let annual_ren = Renderer::new(annual::scene_with_sun(&base).unwrap(), opts(&[]));
    let side = annual_ren
        .scene
        .objects
        .iter()
        .position(|o| o.name == "sidemirror")
        .unwrap() as u32;
    // the zenith sun the annual scene starts with is behind the side mirror
    assert_eq!(
        sun_images(&annual_ren, side),
        0,
        "the side mirror projects the zenith sun"
    );
    let rec = records(&annual_ren, 2);
    let mut side_suns = 0;
    for dir in SUNS {
        let ss = sun(dir);
        let full = full_renderer(&base, &ss, opts(&[]));
        let nvirt = sun_images(&full, side);
        side_suns += (nvirt > 0) as usize;
        let traced = trace_all(&full, &rec);
        // per pixel (annual::shade, rows in parallel) and per record (set_sun)
        let shaded = annual::shade(&annual_ren, &rec, &ss);
        let per = rec.samples;
        let traced_px: Vec<DVec3> = traced
            .chunks(per)
            .map(|c| c.iter().sum::<DVec3>() / per as f64)
            .collect();
        // The same arithmetic in the same order: equal to rounding (1e-9 relative).
        let w = worst_relative(&traced_px, &shaded);
        assert!(w <= 1e-9, "sun {dir:?}: worst relative difference {w}");
        let w = worst_relative(&traced, &reshade_all(&annual_ren, &rec, &ss));
        assert!(
            w <= 1e-9,
            "sun {dir:?}: records: worst relative difference {w}"
        );
        // the comparison has teeth: without virtual sources (-dr 0) this view differs
        let plain = trace_all(&full_renderer(&base, &ss, opts(&["-dr", "0"])), &rec);
        let lit = plain
            .iter()
            .zip(&traced)
            .filter(|(p, t)| (**t - **p).max_element() > 0.01 * t.max_element())
            .count();
        eprintln!(
            "sun {dir:?}: {} sources ({nvirt} sun image in the side mirror), {lit} of {} records \
             lit by virtual sources",
            full.scene.sources.len(),
            traced.len()
        );
        assert!(lit > 0, "sun {dir:?}: no record lit by a virtual source");
    }
    // some suns are seen by the side mirror and some are not
    assert!(
        side_suns > 0 && side_suns < SUNS.len(),
        "{side_suns} suns in the side mirror"
    );
}

/// Run `prog` in fixtures/scenes with RAYPATH `.` and the reference library.
fn pipe(prog: &Path, args: &[&str], input: &[u8]) -> Vec<u8> {
    let lib = std::env::var("RADIANCE_REF_LIB").unwrap_or_default();
    common::pipe_in(&scenes_dir(), Some(&format!(".:{lib}")), prog, args, input)
}

#[test]
fn reshading_with_virtual_sources_matches_reference_rtrace_live() {
    let Some(bin) =
        rad_testkit::reference_bin("reshading_with_virtual_sources_matches_reference_rtrace_live")
    else {
        return;
    };
    let base = base_scene();
    let annual_ren = Renderer::new(annual::scene_with_sun(&base).unwrap(), opts(&[]));
    let rec = records(&annual_ren, 1);
    let rays: String = rec
        .records
        .iter()
        .map(|r| {
            format!(
                "{} {} {} {} {} {}\n",
                r.org.x, r.org.y, r.org.z, r.dir.x, r.dir.y, r.dir.z
            )
        })
        .collect();
    let dir = tempfile::tempdir().unwrap();
    // the fixture's sun and one the side mirror sees
    for d in [SUNS[0], SUNS[1]] {
        let ss = sun(d);
        let rad = dir.path().join("full.rad");
        let text = std::fs::read_to_string(scenes_dir().join("prisms.rad")).unwrap();
        let body: String = text
            .lines()
            .filter(|l| !l.starts_with("void light solar") && !l.starts_with("solar source"))
            .map(|l| format!("{l}\n"))
            .collect();
        std::fs::write(&rad, format!("{body}{SIDE_MIRROR}{}", sun_text(&ss))).unwrap();
        let rads = rad.to_string_lossy().into_owned();
        let oct = dir.path().join("full.oct");
        std::fs::write(&oct, pipe(&bin.join("oconv"), &[&rads], b"")).unwrap();
        let octs = oct.to_string_lossy().into_owned();
        let args = [
            "-h-", "-ab", "0", "-dj", "0", "-ds", "0", "-dt", "0", "-dc", "1", "-ss", "0", "-lr",
            "8", "-ov", &octs,
        ];
        let out = String::from_utf8(pipe(&bin.join("rtrace"), &args, rays.as_bytes())).unwrap();
        let reference: Vec<DVec3> = out
            .lines()
            .map(|l| {
                let v: Vec<f64> = l.split_whitespace().map(|w| w.parse().unwrap()).collect();
                DVec3::new(v[0], v[1], v[2])
            })
            .collect();
        assert_eq!(reference.len(), rec.records.len());
        let ours = reshade_all(&annual_ren, &rec, &ss);
        // Tolerance: the 0.5 % or 1e-6 absolute at deterministic settings
        let bad = reference
            .iter()
            .zip(&ours)
            .filter(|(a, b)| {
                let d = (**a - **b).abs();
                !(d.cmple(DVec3::splat(1e-6)) | d.cmple(a.abs() * 0.005)).all()
            })
            .count();
        let lit = reference.iter().filter(|c| c.max_element() > 0.0).count();
        eprintln!(
            "sun {d:?}: {bad} of {} records differ ({lit} lit)",
            ours.len()
        );
        assert!(lit > 100, "sun {d:?}: only {lit} lit records");
        assert_eq!(bad, 0, "sun {d:?}: {bad} records differ from the reference");
    }
}
