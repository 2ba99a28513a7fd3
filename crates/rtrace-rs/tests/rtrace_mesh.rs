//! Meshes (.rtm from the reference obj2mesh) and octree instances against the reference
//! rtrace: the goldens of scripts/golden-rtrace-mesh.sh (exact commands in the .cmd files)
//! reproduced by our rtrace on the .rad scenes and on the scene compiled by our oconv;
//! damaged mesh files give clear errors.

mod common;

use common::{count_mismatches, golden_cmd, repo, DET_TOL};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Run our rtrace with `args` from the repository root, rays on stdin.
fn rtrace(args: &[String], input: &[u8]) -> std::process::Output {
    common::run_rtrace(args, input, &format!(".:{}", repo().join("lib").display()))
}

/// Our rtrace on the golden's .rad scene (`via_oconv`: on the scene our oconv compiled);
/// returns what it printed on stderr.
fn check_golden(name: &str, via_oconv: bool) -> String {
    let common::GoldenCmd {
        scenes,
        mut opts,
        rays,
    } = golden_cmd("rtrace-mesh", name);
    let root = repo();
    let dir = tempfile::tempdir().unwrap();
    if via_oconv {
        let oct = dir.path().join(format!("{name}.oct"));
        let out = Command::new(env!("CARGO_BIN_EXE_oconv"))
            .current_dir(&root)
            .env("RAYPATH", ".")
            .args(&scenes)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::write(&oct, &out.stdout).unwrap();
        opts.push(oct.to_string_lossy().into_owned());
    } else {
        opts.extend(scenes);
    }
    let input = std::fs::read(root.join(&rays)).unwrap();
    let out = rtrace(&opts, &input);
    assert!(
        out.status.success(),
        "rtrace failed for {name}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reference = common::golden_out("rtrace-mesh", name);
    let ours = String::from_utf8(out.stdout).unwrap();
    assert!(reference.lines().count() > 100, "golden has its records");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0, "{name}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The golden's records (as [`check_golden`]) and the reference's warnings (its .err, each
/// once), except "aiming failure": Radiance's srcvalue() counts aim misses of the -dp
/// pretest samples and warns, which rtrace-rs does not reproduce.
fn check_golden_and_warnings(name: &str, via_oconv: bool) {
    let err = check_golden(name, via_oconv);
    let wanted = |t: &str| {
        let mut v: Vec<String> = t
            .lines()
            .filter(|l| !l.contains("aiming failure"))
            .map(String::from)
            .collect();
        v.sort();
        v.dedup();
        v
    };
    let g = repo()
        .join("fixtures/golden/rtrace-mesh")
        .join(format!("{name}.err"));
    let reference = std::fs::read_to_string(g).unwrap();
    assert_eq!(wanted(&err), wanted(&reference), "{name}: warnings");
}

#[test]
fn smooth_mesh_normals_and_uv_pattern_match_reference() {
    check_golden("smooth", false);
}

#[test]
fn flat_mesh_with_transform_matches_reference() {
    check_golden("flat_xf", false);
}

#[test]
fn mesh_triangle_materials_match_reference() {
    check_golden("twomat", false);
}

#[test]
fn mesh_materials_see_mesh_coordinates_under_a_transform_as_reference() {
    check_golden("patmesh", false);
}

#[test]
fn octree_instances_match_reference() {
    check_golden("instance", false);
}

#[test]
fn instanced_patterns_see_instance_coordinates_as_reference() {
    check_golden("instance_pat", false);
}

#[test]
fn nested_instances_compose_transforms_for_patterns_as_reference() {
    check_golden("instance_nested", false);
}

#[test]
fn text_patterns_in_instances_and_meshes_see_their_coordinates_as_reference() {
    check_golden("instance_text", false);
}

#[test]
fn relays_inside_instances_and_meshes_project_no_virtual_sources_as_reference() {
    // mirrors and prism1 panels in an instanced octree or a mesh reflect and redirect the
    // rays that hit them, but only the scene's own ones make virtual sources (-dr 1, 2);
    // lights in them glow without being sources (the goldens of instance_relays.rad)
    for dr in 0..=2 {
        check_golden_and_warnings(&format!("instance_relays_dr{dr}"), false);
        check_golden_and_warnings(&format!("instance_relays_I_dr{dr}"), false);
    }
}

#[test]
fn lights_only_inside_instances_and_meshes_are_no_sources_as_reference() {
    // the reference warns "no light sources found" (its .err) and makes no virtual sources
    check_golden_and_warnings("instance_lights", false);
}

#[test]
fn text_spacings_beyond_font_c_shorts_wrap_as_reference() {
    // spacing arguments whose inter-character spacing overflows font.c's short arrays, or
    // (1e10) text.c's int: the layout the reference makes of them
    check_golden_and_warnings("text_spacing", false);
}

#[test]
fn meshes_through_our_oconv_match_reference() {
    check_golden("smooth", true);
    check_golden("twomat", true);
    check_golden("patmesh", true);
    check_golden("instance", true);
    check_golden("instance_pat", true);
    check_golden("instance_nested", true);
    check_golden("instance_text", true);
    check_golden_and_warnings("instance_relays_dr2", true);
    check_golden_and_warnings("instance_relays_I_dr1", true);
}

/// rtrace on a scene whose mesh file is `rtm` bytes: (success, stderr).
fn run_with_mesh_bytes(rtm: &[u8]) -> (bool, String) {
    let dir = tempfile::tempdir().unwrap();
    let m = dir.path().join("bad.rtm");
    std::fs::write(&m, rtm).unwrap();
    let rad = dir.path().join("bad.rad");
    std::fs::write(
        &rad,
        format!(
            "void plastic grey 0 0 5 .5 .5 .5 0 0\ngrey mesh m 1 {} 0 0\n",
            m.display()
        ),
    )
    .unwrap();
    let out = rtrace(
        &["-h-".to_string(), rad.to_string_lossy().into_owned()],
        b"0 0 1 0 0 -1\n",
    );
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn truncated_mesh_file_is_a_fatal_error() {
    let good = std::fs::read(repo().join("fixtures/scenes-mesh/smooth.rtm")).unwrap();
    // every cut through the binary part (header kept) must be refused without a panic
    let body = good.iter().position(|&c| c == 0x01).unwrap_or(40);
    for cut in [body + 3, body + 60, good.len() / 2, good.len() - 1] {
        let (ok, err) = run_with_mesh_bytes(&good[..cut]);
        assert!(!ok, "cut at {cut} accepted");
        assert!(
            err.starts_with("rtrace: fatal - ")
                && err.contains("bad.rtm")
                && !err.contains("panick"),
            "cut at {cut}: {err}"
        );
    }
}

#[test]
fn wrong_magic_mesh_file_is_a_fatal_error() {
    let (ok, err) = run_with_mesh_bytes(b"#?RADIANCE\nFORMAT=Radiance_octree\n\n\x01\x1b");
    assert!(!ok);
    assert!(
        err.contains("bad.rtm") && err.contains("wrong format"),
        "{err}"
    );
    let (ok, err) = run_with_mesh_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    assert!(!ok);
    assert!(err.contains("bad.rtm") && err.contains("magic"), "{err}");
}

/// Our oconv on a one-mesh scene in `dir` whose mesh file is a copy of `rtm`.
fn oconv_mesh_scene(dir: &Path, rtm: &str) -> PathBuf {
    let m = dir.join("m.rtm");
    std::fs::copy(repo().join("fixtures/scenes-mesh").join(rtm), &m).unwrap();
    let rad = dir.join("m.rad");
    std::fs::write(
        &rad,
        format!(
            "void plastic grey 0 0 5 .5 .5 .5 0 0\ngrey mesh m 1 {} 0 0\n",
            m.display()
        ),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_oconv"))
        .arg(&rad)
        .output()
        .unwrap();
    assert!(out.status.success());
    let oct = dir.join("m.oct");
    std::fs::write(&oct, &out.stdout).unwrap();
    oct
}

#[test]
fn truncated_frozen_octree_of_our_oconv_is_a_fatal_error() {
    let dir = tempfile::tempdir().unwrap();
    let oct = oconv_mesh_scene(dir.path(), "smooth.rtm");
    let rad = dir.path().join("m.rad");
    let out = Command::new(env!("CARGO_BIN_EXE_oconv"))
        .arg("-f")
        .arg(&rad)
        .output()
        .unwrap();
    assert!(out.status.success());
    let data = out.stdout;
    // cut in the tree, in the type list and in the objects (readoct: "truncated octree")
    let body = data.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    for cut in [body + 40, data.len() - 200, data.len() - 30, data.len() - 1] {
        std::fs::write(&oct, &data[..cut]).unwrap();
        let out = rtrace(
            &["-h-".to_string(), oct.to_string_lossy().into_owned()],
            b"1 1 3 0 0 -1\n",
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "cut at {cut} accepted");
        assert!(
            err.starts_with("rtrace: fatal - ") && err.contains("truncated"),
            "cut at {cut}: {err}"
        );
    }
}

#[test]
fn changed_mesh_file_is_read_again_not_taken_from_a_stale_cache() {
    let dir = tempfile::tempdir().unwrap();
    let oct = oconv_mesh_scene(dir.path(), "flat.rtm");
    let ray = b"1.1 0.9 3 0 0 -1\n";
    let args = [
        "-h-".to_string(),
        "-oc".to_string(),
        oct.to_string_lossy().into_owned(),
    ];
    let uv = |out: std::process::Output| -> Vec<f64> {
        String::from_utf8(out.stdout)
            .unwrap()
            .split_whitespace()
            .map(|w| w.parse().unwrap())
            .collect()
    };
    // flat.rtm has no uv: Radiance reports (0, 0)
    assert_eq!(uv(rtrace(&args, ray)), vec![0.0, 0.0]);
    // replace it by smooth.rtm (same grid, with uv): the cache is stale and must not be used
    std::fs::copy(
        repo().join("fixtures/scenes-mesh/smooth.rtm"),
        dir.path().join("m.rtm"),
    )
    .unwrap();
    let after = uv(rtrace(&args, ray));
    // smooth.obj's uv is (x/2, y/2) by construction: (0.55, 0.45) at (1.1, 0.9), within
    // its 1e-5 quantization (obj2mesh stores uv in 32 bits over the uv range)
    assert!(
        (after[0] - 0.55).abs() < 1e-4 && (after[1] - 0.45).abs() < 1e-4,
        "{after:?}"
    );
}

#[test]
fn damaged_instance_octree_is_a_fatal_error() {
    let good = std::fs::read(repo().join("fixtures/scenes-mesh/subf.oct")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let oct = dir.path().join("sub.oct");
    let rad = dir.path().join("i.rad");
    std::fs::write(&rad, format!("void instance i 1 {} 0 0\n", oct.display())).unwrap();
    let body = good.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    for (bytes, what) in [
        (&good[..body + 10], "truncated"),
        (&good[..good.len() - 3], "truncated"),
        (
            &b"#?RADIANCE\nFORMAT=Radiance_tmesh\n\n"[..],
            "wrong format",
        ),
    ] {
        std::fs::write(&oct, bytes).unwrap();
        let out = rtrace(
            &["-h-".to_string(), rad.to_string_lossy().into_owned()],
            b"0 0 1 0 0 -1\n",
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success());
        assert!(
            err.starts_with("rtrace: fatal - ") && err.contains("sub.oct") && err.contains(what),
            "{err}"
        );
    }
}
