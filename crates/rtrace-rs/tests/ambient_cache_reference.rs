//! Our irradiance cache against the reference Radiance 6.0a's on the PV array scene
//! (goldens from scripts/golden-rtrace-ambient.sh; issue 8): lookups and extrapolation of
//! a reference-made cache, the statistics of independently made values (radii,
//! gradients, irradiance), and the mean of pure Monte Carlo hemisphere sampling.

use rtrace_rs::ambient::{parse_ambient_file, AmbientValue};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn golden(name: &str) -> PathBuf {
    root().join("fixtures/golden/rtrace-rs").join(name)
}

const SCENE: &str = "sky_jun21_10h.rad skyenv.rad pv_array.rad";

/// Run our rtrace in fixtures/scenes-rpict on the scene with `opts`, `input` on stdin.
fn rtrace(opts: &str, input: &[u8]) -> String {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(opts.split_whitespace())
        .args(SCENE.split(' '))
        .current_dir(root().join("fixtures/scenes-rpict"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let data = input.to_vec();
    let feeder = std::thread::spawn(move || stdin.write_all(&data));
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap().unwrap();
    assert!(out.status.success(), "rtrace {opts} failed");
    String::from_utf8(out.stdout).unwrap()
}

fn values(path: &Path) -> Vec<AmbientValue> {
    let data = std::fs::read(path).unwrap();
    let (vals, len) = parse_ambient_file(&data).unwrap();
    assert_eq!(len, data.len(), "{} has a bad tail", path.display());
    vals
}

fn points() -> Vec<u8> {
    std::fs::read(golden("amb_pv.pts")).unwrap()
}

/// The second (green) column of rtrace's output, one number per ray.
fn greens(out: &str) -> Vec<f64> {
    out.lines()
        .map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap())
        .collect()
}

/// Reading the reference's cache, our rtrace finds a value for every point where the
/// reference did (it adds none, as the reference did not) and extrapolates the same
/// irradiance: the output is then pure lookup, free of sampling noise.
#[test]
fn reference_cache_gives_reference_irradiance() {
    let dir = tempfile::tempdir().unwrap();
    let amb = dir.path().join("c.amb");
    std::fs::copy(golden("amb_pv_cache.amb"), &amb).unwrap();
    let before = values(&amb).len();
    assert!(before > 200, "golden cache has {before} values");
    let out = rtrace(
        &format!("-h -I -ab 1 -aa 0.1 -ad 512 -as 128 -af {}", amb.display()),
        &points(),
    );
    assert_eq!(
        values(&amb).len(),
        before,
        "we made values the reference did not"
    );
    let ours = greens(&out);
    let theirs = greens(&std::fs::read_to_string(golden("amb_pv_cache.out")).unwrap());
    assert_eq!(ours.len(), 600);
    assert_eq!(ours.len(), theirs.len());
    for (k, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        // Both print 7 significant digits; the same cache gives the same sums up to
        // float rounding (observed: 1e-6 relative at most over 65536 view rays).
        assert!(
            (a - b).abs() <= 1e-5 * b.abs() + 1e-6,
            "point {k}: ours {a} reference {b}"
        );
    }
}

/// Statistics of one set of independent values: medians of the radii and gradient
/// lengths, mean green irradiance on the ground and on the panels.
#[derive(Debug)]
struct ValueStats {
    r0: f64,
    r1: f64,
    pos_grad: f64,
    dir_grad: f64,
    ground: f64,
    panels: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn stats(vals: &[AmbientValue]) -> ValueStats {
    let mean = |v: Vec<f64>| v.iter().sum::<f64>() / v.len() as f64;
    let up = |a: &AmbientValue| rtrace_rs::ambient::decodedir(a.ndir).z > 0.99;
    ValueStats {
        r0: median(vals.iter().map(|a| a.rad[0]).collect()),
        r1: median(vals.iter().map(|a| a.rad[1]).collect()),
        pos_grad: median(vals.iter().map(|a| a.gpos[0].hypot(a.gpos[1])).collect()),
        dir_grad: median(vals.iter().map(|a| a.gdir[0].hypot(a.gdir[1])).collect()),
        ground: mean(vals.iter().filter(|a| up(a)).map(|a| a.val[1]).collect()),
        panels: mean(vals.iter().filter(|a| !up(a)).map(|a| a.val[1]).collect()),
    }
}

/// A statistic's name, how to read it, and its relative tolerance.
type Check = (&'static str, fn(&ValueStats) -> f64, f64);

fn check_independent_values(super_samples: u32) {
    let dir = tempfile::tempdir().unwrap();
    let amb = dir.path().join("o.amb");
    rtrace(
        &format!(
            "-h -I -ab 1 -aa 0.005 -ad 512 -as {super_samples} -af {}",
            amb.display()
        ),
        &points(),
    );
    let ours = stats(&values(&amb));
    let refs: Vec<ValueStats> = (1..=3)
        .map(|k| {
            stats(&values(&golden(&format!(
                "amb_pv_indep_as{super_samples}_{k}.amb"
            ))))
        })
        .collect();
    let avg = |f: fn(&ValueStats) -> f64| refs.iter().map(f).sum::<f64>() / 3.0;
    // Tolerances: 4 standard deviations of one reference run, measured over 8 runs
    // (-u+ seeds) on these 600 points, -as 0: median r0 0.8 %, r1 1.1 %, |pos. grad|
    // 3.6 %, |dir. grad| 1.2 %, mean irradiance 0.06 %. (Before following 6.0a's
    // super-sampling, our -as 128 radii were 3.7 % larger than the reference's.)
    let checks: [Check; 6] = [
        ("median r0", |s| s.r0, 0.035),
        ("median r1", |s| s.r1, 0.045),
        ("median |pos. gradient|", |s| s.pos_grad, 0.15),
        ("median |dir. gradient|", |s| s.dir_grad, 0.05),
        ("mean ground irradiance", |s| s.ground, 0.0025),
        ("mean panel irradiance", |s| s.panels, 0.0025),
    ];
    for (what, f, tol) in checks {
        let (a, b) = (f(&ours), avg(f));
        assert!(
            (a / b - 1.0).abs() <= tol,
            "-as {super_samples} {what}: ours {a} reference {b} (tolerance {tol})"
        );
    }
}

#[test]
fn independent_values_match_reference_statistics() {
    check_independent_values(0);
}

#[test]
fn super_sampled_values_match_reference_statistics() {
    check_independent_values(128);
}

/// Pure Monte Carlo: the mean irradiance over 6000 rays matches the reference's. Radiance
/// 5.x's way of keeping first samples apart (resampling a colliding one anywhere in its
/// division) made our indirect part 0.27 % low here; 6.0a's trade-in lot does not.
fn check_mc_mean(super_samples: u32) {
    let pts = points();
    let rays = pts.repeat(10);
    let mean = |v: Vec<f64>| v.iter().sum::<f64>() / v.len() as f64;
    let ours = mean(greens(&rtrace(
        &format!("-h -I -ab 1 -aa 0 -ad 64 -as {super_samples}"),
        &rays,
    )));
    let theirs = mean(greens(
        &std::fs::read_to_string(golden(&format!("amb_pv_mc_as{super_samples}.out"))).unwrap(),
    ));
    // The direct part is the same in both (no sampling): compare the indirect part.
    let direct = mean(greens(&rtrace("-h -I -ab 0", &pts)));
    let (a, b) = (ours - direct, theirs - direct);
    assert!(b > 30.0, "indirect part {b}");
    // One reference run's mean scatters by 0.05 % of the indirect part (sd over 5 runs,
    // -as 0); ours and the golden are one run each: 0.2 % is 3 combined sd.
    assert!(
        (a / b - 1.0).abs() <= 0.002,
        "-as {super_samples}: indirect ours {a} reference {b}"
    );
}

#[test]
fn monte_carlo_mean_matches_reference() {
    check_mc_mean(0);
}

#[test]
fn super_sampled_monte_carlo_mean_matches_reference() {
    check_mc_mean(32);
}
