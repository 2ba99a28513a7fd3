//! rtrace and oconv as programs: the header and formats of the reference rtrace, reading
//! a reference-oconv octree, our oconv's frozen scene, flush records for zero directions,
//! and clear errors (no panics) on bad input.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run(prog: &str, args: &[&str], input: &[u8]) -> Output {
    let mut c = Command::new(prog)
        .current_dir(repo())
        .env(
            "RAYPATH",
            format!(".:fixtures/scenes:{}", repo().join("lib").display()),
        )
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // a program that stops early (fatal error) closes its input: not a test failure
    let _ = c.stdin.take().unwrap().write_all(input);
    c.wait_with_output().unwrap()
}

fn rtrace(args: &[&str], input: &[u8]) -> Output {
    run(env!("CARGO_BIN_EXE_rtrace"), args, input)
}

fn golden(name: &str) -> Vec<u8> {
    std::fs::read(repo().join("fixtures/golden/rtrace-rs").join(name)).unwrap()
}

fn five_rays() -> Vec<u8> {
    let t = std::fs::read_to_string(repo().join("fixtures/scenes/prims.rays")).unwrap();
    t.lines()
        .take(5)
        .map(|l| format!("{l}\n"))
        .collect::<String>()
        .into_bytes()
}

/// Header lines, without the ones that hold the date and the program identity.
fn header_lines(out: &[u8]) -> Vec<String> {
    let text = String::from_utf8_lossy(out);
    text.split("\n\n")
        .next()
        .unwrap()
        .lines()
        .filter(|l| {
            !l.starts_with("CAPDATE=") && !l.starts_with("GMT=") && !l.starts_with("SOFTWARE=")
        })
        // the FORMAT line is padded to align binary data; its padding depends on the
        // length of the SOFTWARE line, which differs
        .map(|l| l.trim_end().to_string())
        .collect()
}

#[test]
fn header_and_values_from_a_reference_octree_match_reference_rtrace() {
    let out = rtrace(
        &[
            "-h+",
            "-ab",
            "0",
            "-ov",
            "fixtures/golden/rtrace-rs/prims.oct",
        ],
        &five_rays(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reference = golden("header_ov.out");
    assert_eq!(header_lines(&out.stdout), header_lines(&reference));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("\nSOFTWARE= RADIANCE"), "SOFTWARE= line");
    assert!(
        text.contains("\nCAPDATE= ") && text.contains("\nGMT= "),
        "date lines"
    );
    // the records after the header: within 0.5 % or 1e-6 (deterministic -ab 0 tolerance)
    let body = |b: &[u8]| -> Vec<f64> {
        let t = String::from_utf8_lossy(b)
            .split_once("\n\n")
            .unwrap()
            .1
            .to_string();
        t.split_whitespace().map(|x| x.parse().unwrap()).collect()
    };
    let (a, r) = (body(&out.stdout), body(&reference));
    assert_eq!(a.len(), r.len());
    for (x, y) in a.iter().zip(&r) {
        assert!(
            (x - y).abs() <= 1e-6 || (x - y).abs() <= 0.005 * y.abs(),
            "{x} vs {y}"
        );
    }
}

#[test]
fn binary_float_output_matches_reference() {
    let out = rtrace(
        &[
            "-h+",
            "-ab",
            "0",
            "-faf",
            "-oodL",
            "fixtures/golden/rtrace-rs/prims.oct",
        ],
        &five_rays(),
    );
    assert!(out.status.success());
    let reference = golden("header_ff.out");
    assert_eq!(header_lines(&out.stdout), header_lines(&reference));
    let body = |b: &[u8]| -> Vec<f32> {
        let i = b.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
        b[i..]
            .chunks(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect()
    };
    let hlen = out.stdout.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    assert_eq!(
        hlen % 8,
        0,
        "binary data aligned to 8 bytes as the reference aligns them"
    );
    let (a, r) = (body(&out.stdout), body(&reference));
    assert_eq!(a.len(), 5 * 7);
    // float32 output of the same geometry: equal to 1e-6 relative (float rounding)
    for (x, y) in a.iter().zip(&r) {
        assert!((x - y).abs() <= 1e-6 * y.abs().max(1.0), "{x} vs {y}");
    }
}

#[test]
fn zero_direction_rays_print_empty_records_like_reference() {
    let rays = golden("zero_dir.rays");
    let out = rtrace(
        &[
            "-h-",
            "-x",
            "3",
            "-y",
            "2",
            "-oodvL",
            "fixtures/golden/rtrace-rs/prims.oct",
        ],
        &rays,
    );
    assert!(out.status.success());
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&golden("zero_dir.out"))
    );
}

#[test]
fn our_oconv_scene_traces_like_the_rad_file() {
    let dir = tempfile::tempdir().unwrap();
    let oct = dir.path().join("prims.oct");
    let o = run(
        env!("CARGO_BIN_EXE_oconv"),
        &["fixtures/scenes/prims.rad"],
        b"",
    );
    assert!(o.status.success());
    std::fs::write(&oct, &o.stdout).unwrap();
    let a = rtrace(
        &["-h+", "-ab", "0", "-ov", oct.to_str().unwrap()],
        &five_rays(),
    );
    let b = rtrace(
        &["-h-", "-ab", "0", "-ov", "fixtures/scenes/prims.rad"],
        &five_rays(),
    );
    assert!(a.status.success() && b.status.success());
    let text = String::from_utf8_lossy(&a.stdout);
    assert!(
        text.starts_with("#?RADIANCE\noconv fixtures/scenes/prims.rad\nrtrace -h+"),
        "{text}"
    );
    assert_eq!(
        text.split_once("\n\n").unwrap().1,
        String::from_utf8_lossy(&b.stdout)
    );
}

fn write_scene(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

fn fails_with(scene: &str, what: &str) {
    let out = rtrace(&["-h-", scene], b"0 0 1 0 0 -1\n");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("rtrace: fatal - ") && err.contains(what),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_scenes_give_clear_errors() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    fails_with(
        &write_scene(
            p,
            "u.rad",
            "void plastic a 0 0 5 1 1 1 0 0\nb polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n",
        ),
        "u.rad:2: undefined modifier \"b\"",
    );
    fails_with(
        &write_scene(
            p,
            "n.rad",
            "void plastic a 0 0 5 1 1 1 0 0\na polygon q 0 0 9 0 0 0 nan 0 0 2 0 0\n",
        ),
        "n.rad:2:25: polygon \"q\": bad real argument 4 \"nan\"",
    );
    fails_with(
        &write_scene(
            p,
            "c.rad",
            "void brightfunc f 2 x nosuch.cal 0 0\nf plastic a 0 0 5 1 1 1 0 0\n",
        ),
        "cannot find function file \"nosuch.cal\"",
    );
    fails_with(
        &write_scene(p, "t.rad", "void plastic a 0 0 5 1 1 1\n"),
        "t.rad:2:1: unexpected end of file: plastic \"a\" declares 5 real arguments, found 3",
    );
    fails_with(
        &write_scene(p, "r.rad", "void plastic a 0 0 3 1 1 1\n"),
        "r.rad:1: plastic \"a\": bad number of real arguments",
    );
    fails_with(
        &write_scene(p, "k.rad", "void nosuchtype a 0 0 0\n"),
        "k.rad:1:6: unknown type \"nosuchtype\"",
    );
    let missing = p.join("missing.rad");
    fails_with(missing.to_str().unwrap(), "cannot open");
}

#[test]
fn degenerate_polygons_and_alias_loops_warn_and_go_on() {
    let d = tempfile::tempdir().unwrap();
    let s = write_scene(
        d.path(),
        "z.rad",
        "void plastic a 0 0 5 1 1 1 0 0\na alias a a\na polygon zero 0 0 9 0 0 0 1 0 0 2 0 0\na polygon p 0 0 12 -1 -1 0 1 -1 0 1 1 0 -1 1 0\n",
    );
    let out = rtrace(&["-h-", "-ov", "-av", "1", "1", "1", &s], b"0 0 1 0 0 -1\n");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("polygon \"zero\": zero area"), "{err}");
    // a white plastic under -av 1 returns 1 (diffuse reflectance 1 times the ambient value)
    let v: Vec<f64> = String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(v, vec![1.0, 1.0, 1.0]);
}

/// A vertex far beyond the f32 range (found by fuzz/fuzz_targets/render.rs, which made
/// the BVH build panic): the scene loads and a ray finds the huge polygon's near part,
/// the same white-plastic value as in the test above (1 under -av 1, by hand). The
/// reference prints 0 here: its octree cube, 2e76 across, cannot resolve the scene.
#[test]
fn coordinates_beyond_f32_range_trace() {
    let d = tempfile::tempdir().unwrap();
    let s = write_scene(
        d.path(),
        "huge.rad",
        "void plastic a 0 0 5 1 1 1 0 0\na polygon g 0 0 12 -20 -20 0 20 -20 0 20 20 0 -2.07e76 20 0\n",
    );
    let out = rtrace(&["-h-", "-ov", "-av", "1", "1", "1", &s], b"0 0 1 0 0 -1\n");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let v: Vec<f64> = String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(v, vec![1.0, 1.0, 1.0]);
}

/// Option values are checked as Radiance's badarg does (isfltd/isintd, then atof/atoi):
/// the reference rtrace refuses `-av inf inf inf` and `-ab 2x` and accepts `-ab +0`.
#[test]
fn option_values_are_checked_like_badarg() {
    let scene = repo().join("fixtures/scenes/prims.rad");
    let scene = scene.to_str().unwrap();
    for bad in [
        &["-av", "inf", "inf", "inf"][..],
        &["-ab", "2x"],
        &["-dj", "1e400"],
    ] {
        let mut args = vec!["-h-"];
        args.extend_from_slice(bad);
        args.push(scene);
        let out = rtrace(&args, b"0 0 1 0 0 -1\n");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("command line error"), "{bad:?}: {err}");
    }
    let out = rtrace(&["-h-", "-ab", "+0", scene], b"0 0 1 0 0 -1\n");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A dispersive dielectric (non-zero Hartmann constant) loads silently, as in the
/// reference 6.0a rtrace (whose build has no dispersion; ours is the -dH+ option).
#[test]
fn dispersive_dielectric_loads_without_warning_like_reference() {
    let d = tempfile::tempdir().unwrap();
    let s = write_scene(
        d.path(),
        "g.rad",
        "void dielectric g 0 0 5 .9 .9 .9 1.5 60\ng sphere ball 0 0 4 0 0 0 1\n",
    );
    let out = rtrace(&["-h-", "-ov", &s], b"0 -5 0 0 1 0\n");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    // the reference's only message here: the scene has no light source
    assert_eq!(
        err.trim(),
        "rtrace: warning - no light sources found",
        "{err}"
    );
}

/// A white square and a float ray stream (-ffa) of one ray and four floats of a second.
fn truncated_float_rays(dir: &Path) -> (String, Vec<u8>) {
    let s = write_scene(
        dir,
        "s.rad",
        "void plastic a 0 0 5 1 1 1 0 0\na polygon p 0 0 12 -1 -1 0 1 -1 0 1 1 0 -1 1 0\n",
    );
    let mut input = Vec::new();
    for x in [0f32, 0., 1., 0., 0., -1., 0., 0., 1., 0.] {
        input.extend_from_slice(&x.to_le_bytes());
    }
    (s, input)
}

#[test]
fn truncated_binary_rays_warn_and_keep_complete_records() {
    let d = tempfile::tempdir().unwrap();
    let (s, input) = truncated_float_rays(d.path());
    let out = rtrace(&["-h-", "-ffa", "-av", "1", "1", "1", &s], &input);
    assert!(out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 1);
    assert!(String::from_utf8_lossy(&out.stderr).contains("unexpected EOF on input"));
}

#[test]
fn defaults_listing_matches_reference() {
    let out = rtrace(&["-defaults"], b"");
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&golden("defaults.out"))
    );
    let out = rtrace(
        &[
            "-ab",
            "2",
            "-av",
            ".5",
            ".5",
            ".5",
            "-dj",
            ".7",
            "-I+",
            "-n",
            "3",
            "-defaults",
        ],
        b"",
    );
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&golden("defaults_set.out"))
    );
}

/// -w- silences warnings (the truncated-input one above), -w+ keeps them.
#[test]
fn warnings_off_with_w_minus() {
    let d = tempfile::tempdir().unwrap();
    let (s, input) = truncated_float_rays(d.path());
    let quiet = rtrace(&["-w-", "-h-", "-ffa", "-av", "1", "1", "1", &s], &input);
    assert!(quiet.status.success());
    assert_eq!(String::from_utf8_lossy(&quiet.stdout).lines().count(), 1);
    assert!(
        quiet.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&quiet.stderr)
    );
    let loud = rtrace(&["-w+", "-h-", "-ffa", "-av", "1", "1", "1", &s], &input);
    assert!(String::from_utf8_lossy(&loud.stderr).contains("unexpected EOF on input"));
}

/// -e: the messages go to the end of that file, after Radiance's banner (a line of
/// stars, `*** PID` and the command line, an empty line), not to the standard error.
#[test]
fn error_file_takes_the_messages() {
    let d = tempfile::tempdir().unwrap();
    let ef = d.path().join("errors.txt");
    std::fs::write(&ef, "earlier\n").unwrap();
    let efs = ef.to_str().unwrap();
    let out = rtrace(&["-e", efs, "-h-", "no_such_scene.rad"], b"");
    assert_eq!(out.status.code(), Some(1));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&ef).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "earlier", "appended, not overwritten");
    assert_eq!(lines[1], "**************");
    assert!(lines[2].starts_with("*** PID "), "{text}");
    assert!(
        lines[2].ends_with(&format!("-e {efs} -h- no_such_scene.rad")),
        "{text}"
    );
    assert_eq!(lines[3], "");
    assert!(lines[4].starts_with("rtrace: fatal - ") && lines[4].contains("no_such_scene.rad"));
}

#[test]
fn glows_left_to_the_ambient_calculation_count_as_sources_like_reference() {
    // Radiance marksources() counts a zero-radius glow on a surface and a distant glow
    // (neither sampled as a source) as found when -ab > 0, so it warns "no light sources
    // found" for them only at -ab 0. Expected warnings as the reference rtrace 6.0a printed
    // them for these two scenes (oconv g.rad > g.oct; echo '0 0 0.5 0 0 -1' | rtrace -h-
    // -ab N -aa 0 -ad 16 g.oct): a warning at -ab 0, none at -ab 1, for both.
    let dir = tempfile::tempdir().unwrap();
    let floor = "void plastic w 0 0 5 .5 .5 .5 0 0\n\
                 w polygon f 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n";
    let scenes = [
        "void glow g 0 0 4 1 1 1 0\ng polygon p 0 0 12 0 0 1 1 0 1 1 1 1 0 1 1\n",
        "void glow g 0 0 4 1 1 1 5\ng source sky 0 0 4 0 0 1 180\n",
    ];
    for (k, s) in scenes.iter().enumerate() {
        let rad = write_scene(dir.path(), &format!("g{k}.rad"), &format!("{s}{floor}"));
        for (ab, warned) in [("0", true), ("1", false)] {
            let out = rtrace(
                &["-h-", "-ab", ab, "-aa", "0", "-ad", "16", &rad],
                b"0 0 0.5 0 0 -1\n",
            );
            assert!(out.status.success());
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(
                err.contains("warning - no light sources found"),
                warned,
                "scene {k} -ab {ab}: {err}"
            );
        }
    }
}
