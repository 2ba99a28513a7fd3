//! rtrace against the reference Radiance rtrace for the materials, patterns and textures
//! of fixtures/scenes-mat2 (BRTDfunc, plasfunc, metfunc, transfunc, plasdata, metdata,
//! transdata, brightdata, colordata, colorpict, texdata, full transforms): the goldens of
//! scripts/golden-rtrace-mat2.sh, each with the exact reference command in its .cmd file.
//! Bad input (missing or malformed files, wrong argument counts) must fail with a message
//! naming the file and line, never a panic.

mod common;

use common::{count_mismatches, luminance_group_stats, repo, run_golden_in, DET_TOL};
use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

/// RAYPATH for our rtrace: the scene directory, then fixtures/scenes for Radiance's
/// rayinit.cal (copied there unchanged), then the repository's lib.
fn raypath(root: &Path) -> String {
    format!(
        ".:fixtures/scenes-mat2:fixtures/scenes:{}",
        root.join("lib").display()
    )
}

fn run_rtrace(args: &[&str], input: &[u8]) -> Output {
    common::run_rtrace(args, input, &raypath(&repo()))
}

/// Run our rtrace with the options and rays of golden `name`; returns (ours, reference).
fn run_golden(name: &str) -> (String, String) {
    run_golden_in("rtrace-mat2", name, &[], &raypath(&repo()))
}

#[test]
fn func_and_data_materials_and_patterns_match_reference_radiance() {
    let (ours, reference) = run_golden("mat2_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

#[test]
fn func_and_data_materials_ray_lengths_match_reference_radiance() {
    let (ours, reference) = run_golden("mat2_refl");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

#[test]
fn func_and_data_materials_without_back_faces_match_reference_radiance() {
    let (ours, reference) = run_golden("mat2_back");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// Run our rtrace on a scene written to a temporary directory (with extra files); returns
/// (success, stderr).
fn run_bad_scene(scene: &str, files: &[(&str, &str)]) -> (bool, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.rad"), scene).unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let root = repo();
    let mut child = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .current_dir(dir.path())
        .env(
            "RAYPATH",
            format!(
                ".:{}:{}",
                root.join("fixtures/scenes").display(),
                root.join("lib").display()
            ),
        )
        .args(["-h-", "-ab", "0", "-ov", "bad.rad"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // rtrace may exit on the scene error before it reads its input: a broken pipe is fine
    let _ = child.stdin.take().unwrap().write_all(b"0 0 -5 0 0 1\n");
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!err.contains("panicked"), "rtrace panicked: {err}");
    (out.status.success(), err)
}

const LIGHT: &str = "void light l 0 0 3 10 10 10\nl sphere ls 0 0 4 0 0 5 .5\n";

#[test]
fn missing_function_file_is_an_error_naming_the_scene_line() {
    let scene = format!("{LIGHT}void plasfunc pf 2 f nosuch.cal\n0\n5 .5 .5 .5 .1 2\n");
    let (ok, err) = run_bad_scene(&scene, &[]);
    assert!(!ok);
    assert!(err.contains("bad.rad:3"), "{err}");
    assert!(err.contains("nosuch.cal"), "{err}");
}

#[test]
fn missing_data_file_is_an_error_naming_the_scene_line() {
    let scene = format!("{LIGHT}void brightdata b 4 noop nosuch.dat . Px\n0\n0\n");
    let (ok, err) = run_bad_scene(&scene, &[]);
    assert!(!ok);
    assert!(err.contains("bad.rad:3"), "{err}");
    assert!(err.contains("nosuch.dat"), "{err}");
}

#[test]
fn malformed_data_file_is_an_error_naming_the_data_file_line() {
    let scene = format!("{LIGHT}void brightdata b 4 noop bad.dat . Px\n0\n0\n");
    // the fourth line has a word that is no number
    let (ok, err) = run_bad_scene(&scene, &[("bad.dat", "1\n0 1 3\n.2 .4\nx\n")]);
    assert!(!ok);
    assert!(err.contains("bad.dat:4"), "{err}");
    // too few values: unexpected end of file
    let (ok, err) = run_bad_scene(&scene, &[("bad.dat", "1\n0 1 3\n.2 .4\n")]);
    assert!(!ok);
    assert!(err.contains("bad.dat:") && err.contains("EOF"), "{err}");
    // a dimension with one point
    let (ok, err) = run_bad_scene(&scene, &[("bad.dat", "# one point\n1\n0 1 1\n.2\n")]);
    assert!(!ok);
    assert!(err.contains("bad.dat:3"), "{err}");
}

#[test]
fn wrong_argument_counts_are_errors_naming_the_scene_line() {
    let cases = [
        // BRTDfunc needs 10 string and 9 real arguments
        "void BRTDfunc b 6 0 0 0 0 0 0\n0\n9 0 0 0 0 0 0 0 0 0\n",
        "void BRTDfunc b 10 0 0 0 0 0 0 0 0 0 .\n0\n3 .1 .1 .1\n",
        // transfunc needs 6 real arguments
        "void transfunc t 2 f .\n0\n4 .5 .5 .5 .1\n",
        // colordata needs 8 string arguments
        "void colordata c 4 noop noop noop a.dat\n0\n0\n",
        // texfunc with a bad transform
        "void texfunc t 5 0 0 0 . -rx\n0\n0\n",
    ];
    for c in cases {
        let (ok, err) = run_bad_scene(&format!("{LIGHT}{c}"), &[]);
        assert!(!ok, "accepted: {c}");
        assert!(err.contains("bad.rad:3"), "{c}: {err}");
    }
}

#[test]
fn orientation_expressions_and_transforms_match_reference_radiance() {
    let (ours, reference) = run_golden("aniso_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
    let (ours, reference) = run_golden("aniso_refl");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

#[test]
fn text_patterns_and_mixtures_match_reference_radiance() {
    let (ours, reference) = run_golden("text_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

#[test]
fn mist_and_data_mixtures_match_reference_radiance() {
    let (ours, reference) = run_golden("mist_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
    let (ours, reference) = run_golden("mist_refl");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

#[test]
fn antimatter_with_void_first_modifier_matches_reference_radiance() {
    let (ours, reference) = run_golden("anti_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// Antimatter whose first modifier is a material shades the cut surface ("cap") with it
/// when the ray is inside a clipped object (m_clip.c walks the ray's ancestors counting
/// transmissions through surfaces of clipped modifiers; ours carries that count on the
/// ray, crate::ray::Ancestry). Same deterministic tolerance as the other goldens.
#[test]
fn antimatter_caps_with_first_material_match_reference_radiance() {
    let (ours, reference) = run_golden("anti_first_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// Live cross-check (runs only with RADIANCE_REF_BIN set): random rays from random eye
/// points toward the objects of the mat2, mist and text scenes, traced by the reference
/// oconv + rtrace and by ours, agree within the deterministic tolerance.
#[test]
fn random_rays_match_live_reference_rtrace() {
    let Some(bin) = rad_testkit::reference_bin("random_rays_match_live_reference_rtrace") else {
        return;
    };
    let lib = std::env::var("RADIANCE_REF_LIB").unwrap_or_default();
    let root = repo();
    let tmp = tempfile::tempdir().unwrap();
    // the live checks' LCG: the rays differ per scene, never per run
    let mut lcg = rad_testkit::Lcg(0x2545_f491_4f6c_dd1d);
    let mut rnd = move || lcg.unit();
    let opts = [
        "-h-", "-ab", "0", "-dj", "0", "-ds", "0", "-dt", "0", "-dc", "1", "-ss", "0", "-lr", "8",
        "-av", ".05", ".05", ".05", "-ov",
    ];
    for scene in ["mat2.rad", "mist.rad", "text.rad", "aniso.rad"] {
        let mut rays = String::new();
        for _ in 0..300 {
            let eye = [-12.0 + 24.0 * rnd(), -12.0 + 4.0 * rnd(), 0.5 + 4.0 * rnd()];
            let target = [-11.0 + 22.0 * rnd(), -4.5 + 5.5 * rnd(), 2.2 * rnd()];
            let d: Vec<f64> = (0..3).map(|i| target[i] - eye[i]).collect();
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            rays += &format!(
                "{} {} {} {} {} {}\n",
                eye[0],
                eye[1],
                eye[2],
                d[0] / n,
                d[1] / n,
                d[2] / n
            );
        }
        let rp = format!(".:fixtures/scenes-mat2:{lib}:lib");
        let oct = tmp.path().join("s.oct");
        let o = Command::new(bin.join("oconv"))
            .current_dir(&root)
            .env("RAYPATH", &rp)
            .arg(format!("fixtures/scenes-mat2/{scene}"))
            .output()
            .unwrap();
        assert!(o.status.success(), "reference oconv failed on {scene}");
        std::fs::write(&oct, &o.stdout).unwrap();
        let mut child = Command::new(bin.join("rtrace"))
            .current_dir(&root)
            .env("RAYPATH", &rp)
            .args(opts)
            .arg(&oct)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        child
            .stdin
            .take()
            .unwrap()
            .write_all(rays.as_bytes())
            .unwrap();
        let reference = String::from_utf8(child.wait_with_output().unwrap().stdout).unwrap();
        let mut args: Vec<String> = opts.iter().map(|s| s.to_string()).collect();
        args.push(format!("fixtures/scenes-mat2/{scene}"));
        let argv: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = run_rtrace(&argv, rays.as_bytes());
        assert!(out.status.success(), "our rtrace failed on {scene}");
        let ours = String::from_utf8(out.stdout).unwrap();
        let bad = count_mismatches(&ours, &reference, DET_TOL);
        eprintln!("{scene}: {bad} of 300 random rays differ");
        assert_eq!(bad, 0, "{scene}");
    }
}

/// Per-ray means of the luminance-weighted values of `out`, in groups of `n` records.
fn group_means(out: &str, n: usize) -> Vec<f64> {
    luminance_group_stats(out, n)
        .into_iter()
        .map(|(m, _)| m)
        .collect()
}

#[test]
fn jittered_source_highlight_follows_reference_mean() {
    // -dj 0.5 on flat rough plastic, metal and plastic2: 6.0a widens the highlight by only
    // (1 - dj) of the source's solid angle. 9 rays repeated 800 times; the reference's
    // standard error of the mean is <= 1.3 % here (measured with 2000 repeats: <= 0.8 %),
    // so 4 % per ray, while the full-solid-angle widening of older Radiance is 21-32 % low.
    let (o, r) = run_golden("srcblur_jitter");
    let (a, b) = (group_means(&r, 800), group_means(&o, 800));
    assert_eq!(a.len(), 9);
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!(
            (x - y).abs() <= 0.04 * x.abs(),
            "ray {i}: reference mean {x}, ours {y}"
        );
    }
}

#[test]
fn phong_named_textures_and_perturbed_flat_highlights_match_reference_radiance() {
    // Deterministic options (-dj 0 -ss 0): DET_TOL as the other goldens. Before 6.0a's
    // rules the Phong squares' transmitted rays were bent (up to 11 % off) and the tilted
    // flat highlights were widened by the source (up to 4x off).
    let (ours, reference) = run_golden("phong_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

#[test]
fn backs_of_light_sources_match_reference_radiance() {
    // Deterministic (-ab 0, no sampling): DET_TOL. With -bv- 6.0a passes rays through the
    // backs of light, glow and spotlight (they were black); with -bv+ they stay black.
    for name in ["backlight_bvoff", "backlight_bvon"] {
        let (ours, reference) = run_golden(name);
        assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0, "{name}");
    }
}

#[test]
fn mirror_with_transparent_alternate_matches_reference_radiance() {
    // -ab 1 -ad 4000 -aa 0: the reference's values vary by ~1e-4 between runs (its random
    // ambient sampling), so 0.1 %; treating ambient rays at the front as a mirror, as
    // before 6.0a, makes the floor before the trans-alternate mirror 1.0-1.3 % dark.
    let (ours, reference) = run_golden("mirralt_amb");
    assert_eq!(count_mismatches(&ours, &reference, 1e-3), 0);
}

#[test]
fn textured_trans_back_ambient_follows_reference_mean() {
    // -ab 1 -ad 256 on a rippled trans slab, 3 rays repeated 300 times: the standard
    // error of the reference's mean is <= 0.04 % here, so 0.5 % per ray.
    let (o, r) = run_golden("textrans_amb");
    let (a, b) = (group_means(&r, 300), group_means(&o, 300));
    assert_eq!(a.len(), 3);
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!(
            (x - y).abs() <= 0.005 * x.abs(),
            "ray {i}: reference mean {x}, ours {y}"
        );
    }
}

/// 6.0a's transmitted specular rays (TSPECULAR) do not count towards -lr: through eight
/// stacked trans panes at -lr 3 and -lr -5 (goldens panes_lr3, panes_lrneg5 by the reference
/// rtrace; the older counting, which took them for reflections, differed on every ray).
#[test]
fn transmitted_specular_rays_do_not_count_towards_the_reflection_limit() {
    for name in ["panes_lr3", "panes_lrneg5"] {
        let (ours, reference) = run_golden(name);
        assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0, "{name}");
    }
}
