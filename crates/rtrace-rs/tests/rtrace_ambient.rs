//! rtrace with -ab > 0 runs the ambient calculation (not the -av constant): irradiance
//! rays in the daylit room against the reference rtrace (scripts/golden-rtrace-ambient.sh).

use std::path::PathBuf;
use std::process::Command;

#[test]
fn rtrace_ab1_irradiance_matches_reference_mean() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let golden = root.join("fixtures/golden/rtrace-rs");
    let rays = std::fs::read(golden.join("ambient_room.rays")).unwrap();
    let expected = std::fs::read_to_string(golden.join("ambient_room.out")).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args("-h -I -ab 1 -aa 0 -ad 4096 sky_jun21_10h.rad skyenv.rad room.rad".split(' '))
        .current_dir(root.join("fixtures/scenes-rpict"))
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child.stdin.take().unwrap().write_all(&rays).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let ours = String::from_utf8(out.stdout).unwrap();
    let first = |s: &str| -> Vec<f64> {
        s.lines()
            .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
            .collect()
    };
    let (a, b) = (first(&ours), first(&expected));
    assert_eq!(a.len(), 40);
    assert_eq!(a.len(), b.len());
    let (sa, sb): (f64, f64) = (a.iter().sum(), b.iter().sum());
    // Issue 7's criterion for sampled results: within 2 % on the mean over many rays
    // (both sides are Monte Carlo estimates with 4096 hemisphere samples per ray).
    assert!((sa / sb - 1.0).abs() < 0.02, "ours {sa} reference {sb}");
    // With only the -av constant (the old behaviour) the sum would be far lower: the
    // indirect light must be there ray by ray too (within 15 %, loose for MC noise).
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 0.15 * y + 0.05, "ours {x} reference {y}");
    }
}

fn scene_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes-rpict")
}

/// The room's 40 reference rays, 20 times over: 800 rays, several work units.
fn many_rays() -> Vec<u8> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let rays = std::fs::read(root.join("fixtures/golden/rtrace-rs/ambient_room.rays")).unwrap();
    rays.repeat(20)
}

fn rtrace_run(args: &str, input: &[u8]) -> Vec<u8> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(args.split(' '))
        .current_dir(scene_dir())
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child.stdin.take().unwrap().write_all(input).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "rtrace {args} failed");
    out.stdout
}

/// The cache's work units, not the threads, decide which ray sees which value: the
/// output is byte-identical for -n 1, 2 and 3 (exact: nothing is random across runs).
#[test]
fn rtrace_ambient_cache_results_do_not_depend_on_n() {
    let rays = many_rays();
    let base = "-h -I -ab 2 -aa 0.2 -ad 128 -as 16 sky_jun21_10h.rad skyenv.rad room.rad";
    let one = rtrace_run(&format!("-n 1 {base}"), &rays);
    assert_eq!(one.iter().filter(|&&b| b == b'\n').count(), 800);
    for n in [2, 3] {
        let other = rtrace_run(&format!("-n {n} {base}"), &rays);
        assert!(one == other, "-n {n} differs from -n 1");
    }
}

/// -af: rtrace writes its new values to the ambient file, and a second run reads them
/// back (Radiance's -af): with every value already cached it makes none, so the file
/// stays the same length, and its results agree with the first run's within 2 %
/// (issue 7's criterion for sampled results; the same values are reused, only the
/// interpolation neighbours differ).
#[test]
fn rtrace_writes_and_reuses_the_ambient_file() {
    let dir = tempfile::tempdir().unwrap();
    let af = dir.path().join("room.amb");
    let rays = many_rays();
    let args = format!(
        "-h -I -ab 1 -aa 0.2 -ad 128 -as 16 -af {} sky_jun21_10h.rad skyenv.rad room.rad",
        af.display()
    );
    let first = rtrace_run(&args, &rays);
    let len1 = std::fs::metadata(&af).unwrap().len();
    let data = std::fs::read(&af).unwrap();
    assert!(data.starts_with(b"#?RADIANCE\n"));
    let values = rtrace_rs::ambient::parse_ambient_file(&data).unwrap().0;
    assert!(values.len() > 10, "only {} values written", values.len());
    let second = rtrace_run(&args, &rays);
    assert_eq!(std::fs::metadata(&af).unwrap().len(), len1);
    let sum = |o: &[u8]| -> f64 {
        String::from_utf8_lossy(o)
            .lines()
            .map(|l| l.split_whitespace().next().unwrap().parse::<f64>().unwrap())
            .sum()
    };
    let (a, b) = (sum(&first), sum(&second));
    assert!((a / b - 1.0).abs() < 0.02, "first {a} second {b}");
}
