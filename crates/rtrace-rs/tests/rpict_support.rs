//! Shared helpers of the rpict tests: loading the golden scenes, rendering them with the
//! library, pfilt's one-pass Gaussian reduction and radcompare's criterion (Radiance's
//! test/renders/Makefile: `pfilt -1 -r 1 -x 128 -y 128 -pa 1`, then
//! `radcompare -rel 0.007 -rms 0.1 -max 1.5`).
#![allow(dead_code)]

use rad_picture::Picture;
use rtrace_rs::ambient::engine::{AmbientEngine, AmbientHook};
use rtrace_rs::renderer::Renderer;
use rtrace_rs::rpict::{parse_args, render_picture, Command, RpictOptions};
use rtrace_rs::scene::Scene;
use std::path::PathBuf;

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn golden_dir() -> PathBuf {
    repo().join("fixtures/golden/rpict")
}

/// The scene files of a golden's octree (see scripts/golden-rpict.sh).
pub fn scene_files(oct: &str) -> Vec<String> {
    let dir = repo().join("fixtures/scenes-rpict");
    let names: &[&str] = match oct {
        "materials.oct" => &["materials.rad"],
        "room.oct" => &["sky_jun21_10h.rad", "skyenv.rad", "room.rad"],
        "pv.oct" => &["sky_jun21_10h.rad", "skyenv.rad", "pv_array.rad"],
        "room_u.oct" => &["sun_jun21_10h.rad", "skyenv_uniform.rad", "room.rad"],
        "pv_u.oct" => &["sun_jun21_10h.rad", "skyenv_uniform.rad", "pv_array.rad"],
        "pv_edge0.oct" => &["sun_edge0.rad", "skyenv_uniform.rad", "pv_array.rad"],
        "pv_edge3.oct" => &["sun_edge3.rad", "skyenv_uniform.rad", "pv_array.rad"],
        "pv_edge6.oct" => &["sun_edge6.rad", "skyenv_uniform.rad", "pv_array.rad"],
        other => panic!("unknown golden octree {other}"),
    };
    names
        .iter()
        .map(|n| dir.join(n).to_string_lossy().into_owned())
        .collect()
}

/// A golden: its reference picture, reduced reference picture, octree and options.
pub struct Golden {
    pub name: String,
    pub reference: Picture,
    pub reduced: Picture,
    pub oct: String,
    pub options: Vec<String>,
}

pub fn golden(name: &str) -> Golden {
    let dir = golden_dir();
    let cmd = std::fs::read_to_string(dir.join(format!("{name}.cmd"))).expect("golden .cmd");
    let field = |k: &str| {
        cmd.lines()
            .find_map(|l| l.strip_prefix(k))
            .unwrap_or_else(|| panic!("{name}.cmd lacks {k}"))
            .trim()
            .to_string()
    };
    Golden {
        name: name.to_string(),
        reference: Picture::read(&dir.join(format!("{name}.hdr"))).expect("golden picture"),
        reduced: Picture::read(&dir.join(format!("{name}_128.hdr"))).expect("reduced golden"),
        oct: field("scene:"),
        options: field("options:")
            .split_whitespace()
            .map(String::from)
            .collect(),
    }
}

/// Render a golden's scene with its options through the library, as our rpict would.
pub fn render(g: &Golden, extra: &[&str]) -> Picture {
    let mut argv = g.options.clone();
    argv.extend(extra.iter().map(|s| s.to_string()));
    argv.push("scene.oct".into());
    let Command::Render(o) = parse_args(&argv).expect("options parse") else {
        panic!("not a render command")
    };
    render_with(&o, &scene_files(&g.oct))
}

pub fn render_with(o: &RpictOptions, files: &[String]) -> Picture {
    // skybright.cal and the other .cal files of the workspace library, wherever the
    // target directory is (every test sets the same value).
    std::env::set_var("RADIANCE_RS_LIB", repo().join("lib"));
    let prims = rtrace_rs::scene_input::load_files(files).expect("scene loads");
    let scene = Scene::build(&prims).expect("scene builds");
    let engine = if o.render.ambounce > 0 {
        Some(AmbientEngine::new(&o.render, &scene, "test").expect("ambient"))
    } else {
        None
    };
    let ren = match &engine {
        Some(e) => {
            Renderer::with_ambient(scene, o.render.clone(), Box::new(AmbientHook(e.clone())))
        }
        None => Renderer::new(scene, o.render.clone()),
    };
    render_picture(&ren, engine.as_ref(), o).expect("render")
}

/// pfilt -1 -r 1 -x ncols -y nrows (rad-picture's port of pf3.c dogauss), rows top first.
pub fn pfilt_gauss(p: &Picture, ncols: usize, nrows: usize) -> Vec<[f32; 3]> {
    rad_picture::compare::pfilt_gauss(p, ncols, nrows, 1.0).pixels
}

/// radcompare's statistics between a reference and a test picture of the same size
/// (rad-picture's radcompare with no -max limit, so every pixel counts): per pixel, for
/// the channel mean and for the reference's largest channel,
/// |a - b| / max((|a| + |b|) / 2, rel); returns (max, rms).
pub fn radcompare(reference: &[[f32; 3]], test: &[[f32; 3]], rel: f64) -> (f64, f64) {
    use rad_picture::compare::{Comparer, Limits};
    assert_eq!(reference.len(), test.len());
    let mut c = Comparer::new(Limits {
        rel_min: rel,
        max_lim: -1.0,
        ..Limits::default()
    });
    for (a, b) in reference.iter().zip(test) {
        c.color_check(*a, *b);
    }
    (c.max_diff, c.rms())
}

/// Radiance's render-test criterion on two full pictures: both reduced as by `pfilt -1
/// -r 1 -x 128 -y 128 -pa 1` (our port, checked against the reference pfilt), then
/// rad-picture's radcompare (the library behind its `radcompare` program) with
/// `-rel 0.007 -rms 0.1 -max 1.5`. Returns whether it
/// passes, and the (max, rms) of the differences for the report.
pub fn render_test(reference: &Picture, test: &Picture) -> (bool, f64, f64) {
    use rad_picture::compare::{Comparer, Limits};
    let (w, h) = reduced_size(reference.width, reference.height);
    let a = pfilt_gauss(reference, w, h);
    let b = pfilt_gauss(test, w, h);
    let mut c = Comparer::new(Limits {
        rel_min: 0.007,
        rms_lim: 0.1,
        max_lim: 1.5,
        ..Limits::default()
    });
    let ok =
        a.iter().zip(&b).all(|(p, q)| c.color_check(*p, *q)) && c.good_rms("reference", "ours");
    let (max, rms) = radcompare(&a, &b, 0.007);
    (ok, max, rms)
}

/// (max, rms) of radcompare's differences after the 128-pixel reduction (our pfilt port).
pub fn render_test_stats(reference: &Picture, test: &Picture) -> (f64, f64) {
    let (w, h) = reduced_size(reference.width, reference.height);
    let a = pfilt_gauss(reference, w, h);
    let b = pfilt_gauss(test, w, h);
    radcompare(&a, &b, 0.007)
}

/// pfilt -x 128 -y 128 -pa 1: the largest size within 128 x 128 keeping the aspect.
pub fn reduced_size(w: usize, h: usize) -> (usize, usize) {
    if w >= h {
        (128, ((128 * h) as f64 / w as f64 + 0.5) as usize)
    } else {
        (((128 * w) as f64 / h as f64 + 0.5) as usize, 128)
    }
}

/// Luminance (cd/m2) of a Radiance RGB value.
pub fn luminance(c: [f32; 3]) -> f64 {
    179.0 * (0.265 * c[0] as f64 + 0.670 * c[1] as f64 + 0.065 * c[2] as f64)
}

/// Solid angle (sr) of the pixels over `threshold` cd/m2 in a picture of `view`.
pub fn solid_angle_over(p: &Picture, threshold: f64) -> f64 {
    let mut view = p.header.view.clone().expect("picture has a VIEW");
    view.setup().expect("view sets up");
    let mut omega = 0.0;
    for y in 0..p.height {
        for x in 0..p.width {
            if luminance(p.get(x, y)) > threshold {
                omega += rad_picture::pixel_solid_angle(&view, p.width, p.height, x, y);
            }
        }
    }
    omega
}
