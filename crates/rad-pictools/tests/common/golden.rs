//! The golden harness of the picture tools (pcomb, pfilt, total, vwrays, genbox): runs
//! every case of fixtures/golden/<tool>/manifest.tsv (made by scripts/golden-<tool>.sh
//! from the reference Radiance 6.0a, see scripts/lib/golden-tool.sh) with our binary
//! under the tool's own name in the repository root, stdout to a file, and compares
//! stdout (without the CAPDATE=/GMT= lines of the time of the run) byte for byte or by
//! its FNV-1a hash, stderr, and the exit status. Included by each crate's golden test.

// each including test uses a part of it
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn fnv1a64(data: &[u8]) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    for &b in data {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    format!("fnv1a64 {h:016x} {}", data.len())
}

/// Remove the header lines that hold the time of the run (fputnow's CAPDATE= and GMT=,
/// also when echoed with a tab), as the golden script does.
pub fn untimed(data: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(data.len());
    let mut pos = 0;
    let mut dropped = 0;
    while pos < data.len() {
        let end = data[pos..]
            .iter()
            .position(|&c| c == b'\n')
            .map(|i| pos + i + 1)
            .unwrap_or(data.len());
        let line = &data[pos..end];
        let body = line
            .iter()
            .position(|&c| c != b'\t')
            .map(|i| &line[i..])
            .unwrap_or(line);
        let timed = (body.starts_with(b"CAPDATE= ") || body.starts_with(b"GMT= "))
            && body[..body.len() - 1]
                .iter()
                .skip_while(|&&c| c != b' ')
                .all(|c| c.is_ascii_digit() || *c == b':' || *c == b' ');
        if timed && dropped < 8 && line.ends_with(b"\n") {
            dropped += 1;
        } else {
            out.extend_from_slice(line);
        }
        pos = end;
    }
    out
}

/// One run of our binary.
pub struct Run {
    pub stdout: Vec<u8>,
    pub stderr: Vec<u8>,
    pub status: i32,
}

/// Run `exe` as `tool` with `args` in the repository root; `stdin` is a file, "-" for
/// none, or "|cmd" for a shell command's output.
pub fn run(exe: &str, tool: &str, args: &[String], stdin: &str) -> Run {
    use std::os::unix::process::CommandExt;
    let root = repo_root();
    let out = tempfile::NamedTempFile::new().unwrap();
    let mut cmd = Command::new(exe);
    cmd.arg0(tool)
        .args(args)
        .current_dir(&root)
        .stdout(out.reopen().unwrap())
        .stderr(Stdio::piped());
    let mut feeder = None;
    if stdin == "-" {
        cmd.stdin(Stdio::null());
    } else if let Some(sh) = stdin.strip_prefix('|') {
        let mut c = Command::new("bash")
            .arg("-c")
            .arg(sh)
            .current_dir(&root)
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        cmd.stdin(Stdio::from(c.stdout.take().unwrap()));
        feeder = Some(c);
    } else {
        cmd.stdin(Stdio::from(std::fs::File::open(root.join(stdin)).unwrap()));
    }
    // Our tools find their .cal files on RAYPATH as the reference did on its own.
    cmd.env(
        "RAYPATH",
        format!(".:{}", root.join("fixtures/cal").display()),
    );
    let res = cmd.output().unwrap();
    if let Some(mut c) = feeder {
        let _ = c.wait();
    }
    Run {
        stdout: std::fs::read(out.path()).unwrap(),
        stderr: res.stderr,
        status: res.status.code().unwrap_or(-1),
    }
}

/// How a case's stderr may differ from the reference's: `Exact`, or `Superset` where we
/// add lines (a syntax error's `file:line:col` before Radiance's caret lines).
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Stderr {
    Exact,
    Superset,
    /// Not compared (a known difference, named where the rule is given).
    Ignored,
}

/// Check every case of `fixtures/golden/<dir>`; `stderr_rule` says per case name how
/// stderr is compared. Returns the number of cases; panics listing the failures.
pub fn check_goldens(
    dir: &str,
    exe_of: &dyn Fn(&str) -> &'static str,
    stderr_rule: &dyn Fn(&str) -> Stderr,
) -> usize {
    let gdir = repo_root().join("fixtures/golden").join(dir);
    let manifest = std::fs::read_to_string(gdir.join("manifest.tsv")).unwrap();
    let mut failures = Vec::new();
    let mut count = 0;
    for line in manifest.lines() {
        let f: Vec<&str> = line.split('\t').collect();
        let (name, tool, stdin, kind, rc) = (f[0], f[1], f[2], f[3], f[4]);
        let args: Vec<String> = f[5..].iter().map(|s| s.to_string()).collect();
        let expected = std::fs::read(gdir.join(format!("{name}.out"))).unwrap();
        let expected_err = std::fs::read(gdir.join(format!("{name}.err"))).unwrap_or_default();
        let r = run(exe_of(tool), tool, &args, stdin);
        count += 1;
        let got = untimed(&r.stdout);
        let same = if kind == "hash" {
            fnv1a64(&got) == String::from_utf8_lossy(&expected).trim()
        } else {
            got == expected
        };
        if !same {
            let at = got
                .iter()
                .zip(&expected)
                .position(|(a, b)| a != b)
                .unwrap_or(got.len().min(expected.len()));
            failures.push(format!(
                "{name}: stdout differs at byte {at} ({} vs {} bytes)",
                got.len(),
                expected.len()
            ));
        }
        let err_ok = match stderr_rule(name) {
            Stderr::Exact => r.stderr == expected_err,
            Stderr::Ignored => true,
            Stderr::Superset => {
                let ours = String::from_utf8_lossy(&r.stderr);
                let mut lines = ours.lines();
                String::from_utf8_lossy(&expected_err)
                    .lines()
                    .all(|want| lines.any(|l| l == want))
            }
        };
        if !err_ok {
            let short = |b: &[u8]| {
                String::from_utf8_lossy(b)
                    .chars()
                    .take(300)
                    .collect::<String>()
            };
            failures.push(format!(
                "{name}: stderr {:?}, the reference's {:?}",
                short(&r.stderr),
                short(&expected_err)
            ));
        }
        if r.status.to_string() != rc {
            failures.push(format!("{name}: exit status {} against {rc}", r.status));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {count} cases differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
    count
}
