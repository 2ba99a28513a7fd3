//! rtrace against the reference Radiance rtrace: the committed goldens of
//! scripts/golden-rtrace-rs.sh (each with the exact reference command in its .cmd file)
//! are reproduced by our rtrace binary on the same scenes and rays.

mod common;

use common::{count_mismatches, repo, run_golden_in, DET_TOL};
use std::process::Command;

/// Run our rtrace with the options and rays of golden `name`; returns (ours, reference).
fn run_golden(name: &str) -> (String, String) {
    run_golden_with(name, &[])
}

/// As run_golden, with `extra` options after the golden's own.
fn run_golden_with(name: &str, extra: &[&str]) -> (String, String) {
    let raypath = format!(".:fixtures/scenes:{}", repo().join("lib").display());
    run_golden_in("rtrace-rs", name, extra, &raypath)
}

#[test]
fn every_primitive_matches_reference_radiance() {
    let (o, r) = run_golden("prims_det");
    assert_eq!(count_mismatches(&o, &r, DET_TOL), 0);
}

#[test]
fn geometry_outputs_match_reference_radiance() {
    // -oLpNnsmMcw: distances, points, normals, names, local coordinates, weights
    let (o, r) = run_golden("prims_geom");
    assert_eq!(count_mismatches(&o, &r, DET_TOL), 0);
}

#[test]
fn irradiance_modes_match_reference_radiance() {
    for name in ["prims_irrad", "prims_i"] {
        let (o, r) = run_golden(name);
        assert_eq!(count_mismatches(&o, &r, DET_TOL), 0, "{name}");
    }
}

#[test]
fn every_material_matches_reference_radiance() {
    // -ovrx: value, mirrored and unmirrored parts
    let (o, r) = run_golden("mats_det");
    assert_eq!(count_mismatches(&o, &r, DET_TOL), 0);
}

#[test]
fn source_subdivision_without_jitter_matches_reference() {
    // -ds 0.2 -dj 0: partitioned sources sampled at partition centres (deterministic)
    let (o, r) = run_golden("mats_ds");
    assert_eq!(count_mismatches(&o, &r, DET_TOL), 0);
}

#[test]
fn ray_distances_match_reference_radiance() {
    // -olRX: effective, mirrored and unmirrored distances
    let (o, r) = run_golden("mats_dist");
    assert_eq!(count_mismatches(&o, &r, DET_TOL), 0);
}

#[test]
fn pv_panel_under_gensky_sun_matches_reference() {
    let (o, r) = run_golden("pv_det");
    assert_eq!(count_mismatches(&o, &r, DET_TOL), 0);
}

/// Virtual sources (-dr/-dp): the sun, a lamp and a spotlight relayed by mirrors onto the
/// floor and walls, through glass and past a blocker; the same deterministic tolerance.
#[test]
fn virtual_sources_in_mirrors_match_reference_radiance() {
    for name in [
        "virt_dr1_I",
        "virt_dr2",
        "virt_dr3_I",
        "virt_dp0_I",
        "virt_ds_I",
        "mats_relay",
    ] {
        let (ours, reference) = run_golden(name);
        assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0, "{name}");
    }
}

/// The relays matter in these goldens: the reference's -dr 0 answer (no virtual sources)
/// differs from its -dr 1 answer on many rays, so the test above can fail.
#[test]
fn virtual_source_goldens_depend_on_the_relays() {
    let (ours_dr0, _) = run_golden_with("virt_dr1_I", &["-dr", "0"]);
    let reference =
        std::fs::read_to_string(repo().join("fixtures/golden/rtrace-rs/virt_dr1_I.out")).unwrap();
    let differ = count_mismatches(&ours_dr0, &reference, DET_TOL);
    // by a live count with the reference (-dr 0 against -dr 1): 189 of 600 rays differ
    assert!(differ > 100, "only {differ} rays depend on the relays");
}

/// Light-redirecting prism1/prism2 panels (m_direct.c) under the sun and a lamp, and a
/// floor mirror relaying one panel's sun: their redirections of view rays and of shadow
/// rays aimed at their virtual sources, with expressions from a .cal file (DxA DyA DzA, a
/// function transform) and constant ones; the same deterministic tolerance.
#[test]
fn prism_redirections_match_reference_radiance() {
    for name in [
        "prism_dr1_I",
        "prism_dr2",
        "prism_dr2_I",
        "prism_dp0_I",
        "prism_ds_I",
        "prism_pass_dr1_I",
        "prism_pass_dr2_I",
    ] {
        let (ours, reference) = run_golden(name);
        assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0, "{name}");
    }
}

/// The prisms' virtual sources matter in these goldens: without relays (-dr 0) the
/// floor under the panels gets none of the redirected light, and with one relay (-dr 1)
/// the wall lit by the floor mirror's image of a panel's sun gets none of that.
#[test]
fn prism_goldens_depend_on_the_virtual_sources() {
    let golden = |n: &str| {
        std::fs::read_to_string(repo().join(format!("fixtures/golden/rtrace-rs/{n}.out"))).unwrap()
    };
    let (ours_dr0, _) = run_golden_with("prism_dr1_I", &["-dr", "0"]);
    let differ = count_mismatches(&ours_dr0, &golden("prism_dr1_I"), DET_TOL);
    // by a live count with the reference (-dr 0 against -dr 1): 119 of 340 rays differ
    assert!(differ > 90, "only {differ} rays depend on the relays");
    let (ours_dr1, _) = run_golden_with("prism_dr2_I", &["-dr", "1"]);
    let differ = count_mismatches(&ours_dr1, &golden("prism_dr2_I"), DET_TOL);
    // by a live count with the reference (-dr 1 against -dr 2): 37 of 340 rays differ
    assert!(differ > 25, "only {differ} rays depend on the second relay");
    // a pass-through prism doubles the sun's image in the floor mirror at -dr 2 (Radiance's
    // makevsrc() no-op answer): by a live count with the reference, 10 of 100 rays differ
    let (ours_dr1, _) = run_golden_with("prism_pass_dr2_I", &["-dr", "1"]);
    let differ = count_mismatches(&ours_dr1, &golden("prism_pass_dr2_I"), DET_TOL);
    assert!(differ >= 8, "only {differ} rays see the doubled image");
}

#[test]
fn jittered_sources_match_reference_mean() {
    // -dj 0.7 -ds 0.1: 24 rays repeated 400 times; per-ray means within 2 % (the issue's
    // tolerance for sampled sources; 400 samples bring the noise of the mean well below).
    let (o, r) = run_golden("mats_jitter");
    let mean = |s: &str| -> Vec<f64> {
        let v: Vec<f64> = s
            .lines()
            .map(|l| {
                let c: Vec<f64> = l.split('\t').filter_map(|x| x.parse().ok()).collect();
                0.265 * c[0] + 0.670 * c[1] + 0.065 * c[2]
            })
            .collect();
        v.chunks(400)
            .map(|c| c.iter().sum::<f64>() / c.len() as f64)
            .collect()
    };
    let (a, b) = (mean(&r), mean(&o));
    assert_eq!(a.len(), 24);
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!(
            (x - y).abs() <= 0.02 * x.abs() + 1e-6,
            "ray {i}: reference mean {x}, ours {y}"
        );
    }
}

/// Bad prism arguments are clear errors naming the primitive, not panics: too few string
/// arguments for prism2 (9 are the least: four expressions twice and the file) and a
/// function file that is not there.
#[test]
fn bad_prism_arguments_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    for (tag, mat) in [
        ("few", "void prism2 bad 5 c dx dy dz prisms.cal 0 0"),
        (
            "nofile",
            "void prism1 bad 5 c dx dy dz no_such_file.cal 0 0",
        ),
    ] {
        let scene = dir.path().join(format!("{tag}.rad"));
        std::fs::write(
            &scene,
            format!("{mat}\nbad polygon p 0 0 9  0 0 0  1 0 0  0 1 0\n"),
        )
        .unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
            .current_dir(repo())
            .env("RAYPATH", ".:fixtures/scenes")
            .arg(&scene)
            .stdin(std::process::Stdio::null())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{tag}: rtrace accepted it");
        assert!(
            err.contains("fatal") && err.contains("\"bad\""),
            "{tag}: {err}"
        );
    }
}

/// Thin light sources at small -ds (scripts/golden-rtrace-thin.sh): a plus-shaped light
/// polygon, whose sampling square (Radiance setflatss()) has no partition centre on its
/// thin arms at -ds .05 and below, so both give it no direct light there, and crossing
/// thin quads and cylinders, partitioned along their length. At -u- (6.0a's orientation
/// of the square is random at its default -u+, see the script) every record matches.
#[test]
fn thin_crossing_lights_at_small_ds_match_reference() {
    for name in ["thin_ds05", "thin_ds02", "thin_ds01"] {
        let (o, r) = run_golden(name);
        assert_eq!(count_mismatches(&o, &r, DET_TOL), 0, "{name}");
    }
}

/// 6.0a's shadow cache behind `-dS+` (scripts/golden-rtrace-shadcache.sh): at -dc .5
/// -dt .03 the reference skips shadow tests its cache decides, so ours differs without
/// the cache (13 of 304 records by more than DET_TOL when measured) and less with it
/// (8 of 304). The bounds are those counts: the option must not make it worse, and the
/// cache must keep the records it brought to the reference's.
#[test]
fn shadow_cache_option_follows_reference_at_half_certainty() {
    let (o, r) = run_golden("mats_dc05");
    let without = count_mismatches(&o, &r, DET_TOL);
    let (o, r) = run_golden_with("mats_dc05", &["-dS+"]);
    let with = count_mismatches(&o, &r, DET_TOL);
    eprintln!("records differing: {without} without the cache, {with} with -dS+");
    assert!(
        with <= 8 && with < without,
        "{with} with -dS+, {without} without"
    );
}
