//! Shared by the rtrace golden tests (tests/rtrace_reference.rs, rtrace_mat2.rs,
//! rtrace_mesh.rs): a golden's reference command read back from its .cmd file, our rtrace
//! run on the same scene and rays, and the record-by-record comparison.
#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// Tolerance: 0.5 % or 1e-6 absolute, issue 7's requirement for deterministic settings
/// (-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -ss 0; -lr 8 avoids the reference's Russian roulette).
pub const DET_TOL: f64 = 0.005;

pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// What a golden's .cmd records: "oconv SCENES > NAME.oct; rtrace -h- OPTS NAME.oct < RAYS".
pub struct GoldenCmd {
    pub scenes: Vec<String>,
    /// rtrace's options, without the octree.
    pub opts: Vec<String>,
    pub rays: String,
}

/// The command of golden `name` in fixtures/golden/`dir`.
pub fn golden_cmd(dir: &str, name: &str) -> GoldenCmd {
    let g = repo().join("fixtures/golden").join(dir);
    let cmd = std::fs::read_to_string(g.join(format!("{name}.cmd"))).unwrap();
    let (oconv, rt) = cmd.trim().split_once("; ").unwrap();
    let scenes = oconv
        .trim_start_matches("oconv ")
        .split(" > ")
        .next()
        .unwrap()
        .split_whitespace()
        .map(String::from)
        .collect();
    let (rtargs, rays) = rt.split_once(" < ").unwrap();
    let mut opts: Vec<String> = rtargs
        .split_whitespace()
        .skip(1)
        .map(String::from)
        .collect();
    opts.pop(); // the octree
    GoldenCmd {
        scenes,
        opts,
        rays: rays.to_string(),
    }
}

/// The reference's output of golden `name` in fixtures/golden/`dir`.
pub fn golden_out(dir: &str, name: &str) -> String {
    let g = repo().join("fixtures/golden").join(dir);
    std::fs::read_to_string(g.join(format!("{name}.out"))).unwrap()
}

/// Run our rtrace from the repository root with `raypath`, rays on stdin.
pub fn run_rtrace<S: AsRef<std::ffi::OsStr>>(args: &[S], input: &[u8], raypath: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .current_dir(repo())
        .env("RAYPATH", raypath)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // rtrace may exit on a bad scene before reading its rays: a broken pipe is fine here
    let _ = child.stdin.take().unwrap().write_all(input);
    child.wait_with_output().unwrap()
}

/// Our rtrace on golden `name` of fixtures/golden/`dir` (its options, then `extra`, then
/// its scene files); returns (ours, reference).
pub fn run_golden_in(dir: &str, name: &str, extra: &[&str], raypath: &str) -> (String, String) {
    let g = golden_cmd(dir, name);
    let mut args: Vec<String> = g.opts.clone();
    args.extend(extra.iter().map(|s| s.to_string()));
    args.extend(g.scenes.iter().cloned());
    let input = std::fs::read(repo().join(&g.rays)).unwrap();
    let out = run_rtrace(&args, &input, raypath);
    assert!(
        out.status.success(),
        "rtrace failed for {name}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        String::from_utf8(out.stdout).unwrap(),
        golden_out(dir, name),
    )
}

/// Compare record by record: numbers within `rel` relative or 1e-6 absolute, words equal.
/// Returns the number of records that differ (the first few are printed).
pub fn count_mismatches(ours: &str, reference: &str, rel: f64) -> usize {
    let a: Vec<&str> = reference.lines().collect();
    let b: Vec<&str> = ours.lines().collect();
    assert_eq!(a.len(), b.len(), "record count");
    let mut bad = 0;
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        let ok = x.split('\t').zip(y.split('\t')).all(|(u, v)| {
            match (u.parse::<f64>(), v.parse::<f64>()) {
                (Ok(p), Ok(q)) => (p - q).abs() <= 1e-6 || (p - q).abs() <= rel * p.abs(),
                _ => u == v,
            }
        });
        if !ok {
            bad += 1;
            if bad <= 8 {
                eprintln!("record {}: reference {x}\n           ours      {y}", i + 1);
            }
        }
    }
    bad
}

/// The first three numbers of each record of rtrace output (the colour of `-ov`).
pub fn record_colors(out: &str) -> Vec<[f64; 3]> {
    out.lines()
        .map(|l| {
            let v: Vec<f64> = l.split('\t').filter_map(|w| w.parse().ok()).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

/// Radiance's luminance weights of a colour (bright() in color.h, RGB primaries).
pub fn luminance(c: [f64; 3]) -> f64 {
    0.265 * c[0] + 0.670 * c[1] + 0.065 * c[2]
}

/// Mean and standard error of the mean of `v` (at least two values).
pub fn mean_se(v: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = v.clone().count() as f64;
    let m = v.clone().sum::<f64>() / n;
    let var = v.map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// Mean and standard error of the luminance of each group of `n` consecutive records
/// (golden files that repeat each ray `n` times where the reference samples at random).
pub fn luminance_group_stats(out: &str, n: usize) -> Vec<(f64, f64)> {
    record_colors(out)
        .chunks(n)
        .map(|g| mean_se(g.iter().map(|&c| luminance(c))))
        .collect()
}

/// Run `prog` in `dir` (with RAYPATH set to `raypath` if given, else inherited) on
/// `input`, fed from a thread since the output can outgrow a pipe buffer; its standard
/// output. For the live cross-checks that run the reference and ours on the same rays.
pub fn pipe_in(
    dir: &Path,
    raypath: Option<&str>,
    prog: &Path,
    args: &[&str],
    input: &[u8],
) -> Vec<u8> {
    let mut cmd = Command::new(prog);
    cmd.current_dir(dir)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    if let Some(rp) = raypath {
        cmd.env("RAYPATH", rp);
    }
    let mut c = cmd.spawn().unwrap();
    let mut stdin = c.stdin.take().unwrap();
    let input = input.to_vec();
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = c.wait_with_output().unwrap().stdout;
    let _ = feeder.join();
    out
}
