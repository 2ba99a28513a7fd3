//! The rpict program: its header against the reference's, bad input (message and exit
//! status, no panic), and pictures identical for any number of threads.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scenes() -> PathBuf {
    repo().join("fixtures/scenes-rpict")
}

fn rpict(args: &[&str], dir: &Path, threads: Option<&str>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rpict"));
    c.args(args).current_dir(dir);
    if let Some(t) = threads {
        c.env("RAYON_NUM_THREADS", t);
    }
    c.output().expect("rpict runs")
}

/// A scratch directory with a copy of the rpict scenes.
fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rpict-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for e in std::fs::read_dir(scenes()).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, d.join(p.file_name().unwrap())).unwrap();
    }
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn assert_fatal(o: &Output, words: &[&str]) {
    let e = stderr(o);
    assert!(!o.status.success(), "should fail: {e}");
    assert_eq!(
        o.status.code(),
        Some(1),
        "exit status 1, not a panic or signal: {e}"
    );
    assert!(e.contains("rpict: fatal - "), "Radiance-style message: {e}");
    for w in words {
        assert!(e.contains(w), "message names {w}: {e}");
    }
    assert!(!e.contains("panicked"), "{e}");
}

fn header_lines(data: &[u8]) -> Vec<String> {
    let end = data
        .windows(2)
        .position(|w| w == b"\n\n")
        .expect("header end");
    String::from_utf8_lossy(&data[..end])
        .lines()
        .map(String::from)
        .collect()
}

#[test]
fn header_has_the_reference_form() {
    // The golden's header (reference rpict 6.0a) against ours for the same options:
    // the same keys in the same order, the same VIEW= and the same resolution line.
    let g = std::fs::read(repo().join("fixtures/golden/rpict/materials_ab0.hdr")).unwrap();
    let opts = "-vp 0 -3 2 -vd 0 1 -0.3 -vu 0 0 1 -vh 60 -vv 45 -x 256 -y 256 -ps 1 -pj 0 -dj 0 -ds 0 -ss 0 -dr 0";
    let mut args: Vec<&str> = opts.split_whitespace().collect();
    args.push("materials.rad");
    let o = rpict(&args, &scenes(), None);
    assert!(o.status.success(), "{}", stderr(&o));
    let (ours, theirs) = (header_lines(&o.stdout), header_lines(&g));
    let key = |l: &str| l.split_once('=').map(|(k, _)| k.to_string() + "=");
    let keys = |h: &[String]| h.iter().filter_map(|l| key(l)).collect::<Vec<_>>();
    assert_eq!(keys(&ours), keys(&theirs));
    let find = |h: &[String], k: &str| h.iter().find(|l| l.starts_with(k)).cloned();
    assert_eq!(find(&ours, "VIEW="), find(&theirs, "VIEW="));
    assert_eq!(find(&ours, "PRIMARIES="), find(&theirs, "PRIMARIES="));
    assert_eq!(find(&ours, "FORMAT="), find(&theirs, "FORMAT="));
    assert_eq!(ours[0], "#?RADIANCE");
    assert_eq!(
        ours.iter()
            .find(|l| l.starts_with("rpict "))
            .map(String::as_str),
        Some(format!("rpict {opts}").as_str()),
        "the command line as printargs records it (without the octree)"
    );
    let res = |d: &[u8]| {
        let s = d.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
        let e = s + d[s..].iter().position(|&c| c == b'\n').unwrap();
        String::from_utf8_lossy(&d[s..e]).into_owned()
    };
    assert_eq!(res(&o.stdout), res(&g));
}

#[test]
fn perspective_with_zero_horizontal_size_is_refused() {
    let o = rpict(
        &["-vh", "0", "-x", "8", "-y", "8", "materials.rad"],
        &scenes(),
        None,
    );
    assert_fatal(&o, &["horizontal"]);
}

#[test]
fn perspective_wider_than_180_degrees_is_refused() {
    let o = rpict(
        &["-vv", "190", "-x", "8", "-y", "8", "materials.rad"],
        &scenes(),
        None,
    );
    assert_fatal(&o, &["vertical"]);
}

#[test]
fn zero_resolution_is_refused() {
    let o = rpict(&["-x", "0", "-y", "8", "materials.rad"], &scenes(), None);
    assert_fatal(&o, &["empty output picture"]);
}

#[test]
fn unreadable_octree_is_refused() {
    let o = rpict(&["-x", "8", "-y", "8", "no_such.oct"], &scenes(), None);
    assert_fatal(&o, &["no_such.oct"]);
    let d = scratch("bad");
    std::fs::write(d.join("bad.oct"), b"\x00\x01garbage that is no scene\n").unwrap();
    let o = rpict(&["-x", "8", "-y", "8", "bad.oct"], &d, None);
    assert_fatal(&o, &["bad.oct"]);
}

#[test]
fn scene_without_light_sources_warns_and_renders_black_at_ab_0_av_0() {
    let d = scratch("dark");
    std::fs::write(
        d.join("dark.rad"),
        "void plastic grey 0 0 5 .5 .5 .5 0 0\ngrey sphere ball 0 0 4 0 3 0 1\n",
    )
    .unwrap();
    // The reference 6.0a (rpict -x 8 -y 8 -vp 0 0 0 -vd 0 1 0 dark.oct) prints exactly
    // this warning, exits 0 and writes a black picture.
    let o = rpict(
        &[
            "-x", "8", "-y", "8", "-vp", "0", "0", "0", "-vd", "0", "1", "0", "dark.rad",
        ],
        &d,
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o), "rpict: warning - no light sources found\n");
    let pic = rad_picture::picture::Picture::from_bytes(&o.stdout, "dark.hdr").unwrap();
    for y in 0..8 {
        for x in 0..8 {
            assert_eq!(pic.get(x, y), [0.0; 3], "pixel {x} {y}");
        }
    }
    // With an ambient value the reference's warning is all (the scene is lit by -av).
    let o = rpict(
        &["-x", "8", "-y", "8", "-av", "1", "1", "1", "dark.rad"],
        &d,
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("warning - no light sources found"));
}

#[test]
fn bad_option_is_a_command_line_error() {
    let o = rpict(&["-qq", "materials.rad"], &scenes(), None);
    assert_fatal(&o, &["command line error at '-qq'"]);
    let o = rpict(&["-ab"], &scenes(), None);
    assert_fatal(&o, &["-ab"]);
}

fn pixels(data: &[u8]) -> Vec<u8> {
    let s = data.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    data[s..].to_vec()
}

#[test]
fn picture_is_identical_for_one_and_two_threads() {
    // The ambient cache is filled in passes whose work units do not depend on the
    // thread count, and every random number derives from the pixel: byte-identical.
    for extra in [
        &["-ab", "1", "-aa", "0.2", "-ad", "64", "-as", "16"][..],
        &["-ab", "1", "-aa", "0", "-ad", "32", "-as", "0"][..],
    ] {
        let mut args = vec![
            "-vp", "0", "-3", "2", "-vd", "0", "1", "-0.3", "-x", "48", "-y", "48",
        ];
        args.extend_from_slice(extra);
        args.push("materials.rad");
        let one = rpict(&args, &scenes(), Some("1"));
        let two = rpict(&args, &scenes(), Some("2"));
        assert!(
            one.status.success() && two.status.success(),
            "{}",
            stderr(&two)
        );
        assert!(
            pixels(&one.stdout) == pixels(&two.stdout),
            "{extra:?}: pictures differ"
        );
    }
}

#[test]
fn output_file_and_recovery_complete_an_interrupted_picture() {
    let d = scratch("recover");
    let base = [
        "-vp", "0", "-3", "2", "-vd", "0", "1", "-0.3", "-x", "32", "-y", "32", "-ps", "1", "-pj",
        "0",
    ];
    let mut args = base.to_vec();
    args.extend(["-o", "full.hdr", "materials.rad"]);
    let o = rpict(&args, &d, None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "-o leaves stdout empty");
    let full = std::fs::read(d.join("full.hdr")).unwrap();
    // A picture cut after some scanlines, as a killed rpict leaves it.
    let hdr_end = full.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    let res_end = hdr_end + full[hdr_end..].iter().position(|&c| c == b'\n').unwrap() + 1;
    let cut = res_end + (full.len() - res_end) / 3;
    std::fs::write(d.join("part.hdr"), &full[..cut]).unwrap();
    let mut args = base.to_vec();
    args.extend(["-ro", "part.hdr", "materials.rad"]);
    let o = rpict(&args, &d, None);
    assert!(o.status.success(), "{}", stderr(&o));
    let done = std::fs::read(d.join("part.hdr")).unwrap();
    assert_eq!(
        pixels(&done),
        pixels(&full),
        "recovered picture equals the full one"
    );
}

#[test]
fn view_file_may_be_a_picture() {
    // Radiance's viewfile() takes the VIEW= of a picture header: the golden's view
    // comes back identical in our header.
    let g = repo().join("fixtures/golden/rpict/pv_vta_ab0.hdr");
    let g = g.to_string_lossy().into_owned();
    let o = rpict(
        &["-vf", &g, "-x", "8", "-y", "8", "materials.rad"],
        &scenes(),
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let view = |h: &[String]| h.iter().find(|l| l.starts_with("VIEW=")).cloned();
    let golden = std::fs::read(&g).unwrap();
    assert_eq!(view(&header_lines(&o.stdout)), view(&header_lines(&golden)));
}

#[test]
fn persist_mode_is_refused_clearly() {
    for p in ["-P", "-PP"] {
        let o = rpict(&[p, "pfile", "materials.rad"], &scenes(), None);
        assert_fatal(&o, &["persist mode", p, "not supported"]);
    }
}

/// -e takes rpict's messages (here a fatal one) after Radiance's banner; -w- silences
/// warnings (here "no light sources found" for a scene lit by -av only).
#[test]
fn error_file_and_warnings_switch() {
    let d = scratch("errfile");
    let ef = d.join("errors.txt");
    let o = rpict(
        &["-e", "errors.txt", "-x", "8", "-y", "8", "nothing.oct"],
        &d,
        None,
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&ef).unwrap();
    assert!(text.starts_with("**************\n*** PID "), "{text}");
    assert!(
        text.contains("rpict: fatal - ") && text.contains("nothing.oct"),
        "{text}"
    );
    std::fs::write(
        d.join("dark.rad"),
        "void plastic a 0 0 5 .5 .5 .5 0 0\na sphere s 0 0 4 0 3 0 1\n",
    )
    .unwrap();
    let args = [
        "-vp", "0", "0", "0", "-vd", "0", "1", "0", "-x", "8", "-y", "8", "-av", "1", "1", "1",
    ];
    let mut loud = args.to_vec();
    loud.push("dark.rad");
    let o = rpict(&loud, &d, None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no light sources found"),
        "{}",
        stderr(&o)
    );
    let mut quiet = vec!["-w-"];
    quiet.extend_from_slice(&args);
    quiet.push("dark.rad");
    let o = rpict(&quiet, &d, None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

/// -pm with a view sequence (-S): each frame blurs between the previous view and its
/// own (Radiance rpict pixvalue), so a frame after a camera move differs from the same
/// view rendered alone, and without a move (same view twice) -pm changes nothing.
#[test]
fn motion_blur_uses_the_previous_view_of_a_sequence() {
    let d = scratch("mblur");
    let base = [
        "-vp", "0", "-3", "2", "-vd", "0", "1", "-0.3", "-x", "32", "-y", "32", "-ps", "1", "-pj",
        "0",
    ];
    let run_seq = |views: &str, pm: &str, pat: &str| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_rpict"));
        c.args(base)
            .args(["-pm", pm, "-S", "1", "-o", pat, "materials.rad"]);
        c.current_dir(&d).stdin(std::process::Stdio::piped());
        let mut ch = c.spawn().unwrap();
        use std::io::Write;
        ch.stdin
            .take()
            .unwrap()
            .write_all(views.as_bytes())
            .unwrap();
        assert!(ch.wait().unwrap().success());
    };
    let moved = "VIEW= -vp 0 -3 2 -vd 0 1 -0.3\nVIEW= -vp 1 -3 2 -vd 0 1 -0.3\n";
    run_seq(moved, "0", "sharp%d.hdr");
    run_seq(moved, "1", "blur%d.hdr");
    // Mean relative difference of two frames' pixel values. Blending two identical rays
    // is exact up to rounding (Radiance blends even then), hence a tolerance, 1e-4,
    // far below the blur's effect (several per cent where the image moves).
    let diff = |a: &str, b: &str| {
        let pa = rad_picture::Picture::read(&d.join(a)).unwrap();
        let pb = rad_picture::Picture::read(&d.join(b)).unwrap();
        let mut s = 0.0;
        let mut n = 0.0f64;
        for y in 0..32 {
            for x in 0..32 {
                let (ca, cb) = (pa.get(x, y), pb.get(x, y));
                for k in 0..3 {
                    let m = (ca[k].abs() + cb[k].abs()) as f64 * 0.5;
                    if m > 1e-6 {
                        s += (ca[k] - cb[k]).abs() as f64 / m;
                        n += 1.0;
                    }
                }
            }
        }
        s / n.max(1.0)
    };
    assert!(
        diff("sharp1.hdr", "blur1.hdr") < 1e-4,
        "no move before frame 1"
    );
    assert!(diff("sharp2.hdr", "blur2.hdr") > 0.01, "frame 2 is blurred");
    let still = "VIEW= -vp 1 -3 2 -vd 0 1 -0.3\nVIEW= -vp 1 -3 2 -vd 0 1 -0.3\n";
    run_seq(still, "1", "still%d.hdr");
    assert!(
        diff("still2.hdr", "sharp2.hdr") < 1e-4,
        "same view twice: nothing to blur"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// rpict -defaults lists the same options, values and words as the reference rpict
/// (fixtures/golden/rpict/defaults*.out, scripts/golden-rpict.sh), also after options
/// changed some of them (-w-, -u+, -ab, -x, -pm). Exact text.
#[test]
fn defaults_listing_matches_reference() {
    let golden = repo().join("fixtures/golden/rpict");
    for (args, file) in [
        (&["-defaults"][..], "defaults.out"),
        (
            &[
                "-w-",
                "-u+",
                "-ab",
                "2",
                "-x",
                "100",
                "-pm",
                "0.5",
                "-defaults",
            ][..],
            "defaults_changed.out",
        ),
    ] {
        let o = rpict(args, &scenes(), None);
        assert!(o.status.success(), "{}", stderr(&o));
        let want = std::fs::read_to_string(golden.join(file)).unwrap();
        assert_eq!(String::from_utf8_lossy(&o.stdout), want, "{file}");
    }
}
