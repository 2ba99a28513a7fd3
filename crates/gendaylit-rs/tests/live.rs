//! Live cross-check against the reference gendaylit (RADIANCE_REF_BIN): fresh random
//! command lines over every input form, compared character for character. Skipped, with
//! a notice, when RADIANCE_REF_BIN is unset. GENDAYLIT_LIVE_N sets the count (300),
//! GENDAYLIT_LIVE_SEED the stream.

use std::os::unix::process::CommandExt;
use std::process::Command;

use gendaylit_rs::cli;
use rad_testkit::{reference_bin, Rng};

/// A number in [lo, hi) printed with 0 to 3 decimals, as users write them.
fn num(r: &mut Rng, lo: f64, hi: f64) -> String {
    let digits = (r.uniform() * 4.0) as usize;
    format!("{:.*}", digits, r.range(lo, hi))
}

fn random_args(r: &mut Rng) -> Vec<String> {
    let mut a: Vec<String> = Vec::new();
    if r.uniform() < 0.15 {
        a.extend(["-ang".into(), num(r, -5.0, 92.0), num(r, -180.0, 180.0)]);
    } else {
        a.push(format!("{}", 1 + (r.uniform() * 12.0) as i32));
        a.push(format!("{}", 1 + (r.uniform() * 28.0) as i32));
        let h = num(r, 3.0, 21.0);
        a.push(if r.uniform() < 0.25 {
            format!("+{h}")
        } else {
            h
        });
    }
    let form = (r.uniform() * 5.0) as u32;
    match form {
        0 => a.extend(["-W".into(), num(r, -20.0, 1050.0), num(r, -5.0, 450.0)]),
        1 => a.extend(["-L".into(), num(r, 0.0, 115000.0), num(r, 0.0, 55000.0)]),
        2 => a.extend(["-G".into(), num(r, 0.0, 950.0), num(r, 0.0, 450.0)]),
        3 => a.extend(["-E".into(), num(r, 0.0, 1150.0)]),
        _ => a.extend(["-P".into(), num(r, 0.9, 12.1), num(r, 0.0, 0.65)]),
    }
    let lon = r.range(-180.0, 180.0);
    a.extend([
        "-a".into(),
        num(r, -66.0, 66.0),
        "-o".into(),
        format!("{lon:.2}"),
    ]);
    a.extend(["-m".into(), format!("{}", 15.0 * (lon / 15.0).round())]);
    if r.uniform() < 0.3 {
        a.extend([
            "-y".into(),
            format!("{}", 1950 + (r.uniform() * 100.0) as i32),
        ]);
    }
    if r.uniform() < 0.3 {
        a.extend(["-O".into(), format!("{}", (r.uniform() * 3.0) as i32)]);
    }
    if r.uniform() < 0.2 {
        a.extend(["-i".into(), num(r, 5.0, 120.0)]);
    }
    if r.uniform() < 0.2 {
        a.extend(["-d".into(), num(r, -45.0, 45.0)]);
    }
    for (opt, p) in [("-s", 0.08), ("-w", 0.08), ("-C", 0.08)] {
        if r.uniform() < p {
            a.push(opt.into());
        }
    }
    a
}

#[test]
fn gendaylit_matches_live_reference_on_random_command_lines() {
    let Some(bin) = reference_bin("the live cross-check against the reference gendaylit") else {
        return;
    };
    let n: usize = std::env::var("GENDAYLIT_LIVE_N")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let seed: u64 = std::env::var("GENDAYLIT_LIVE_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x9e37_79b9_7f4a_7c15);
    let mut r = Rng(seed | 1);
    let mut failures = Vec::new();
    for _ in 0..n {
        let args = random_args(&mut r);
        let out = Command::new(bin.join("gendaylit"))
            .arg0("gendaylit")
            .args(&args)
            .output()
            .expect("run the reference gendaylit");
        let got = cli::run("gendaylit", &args);
        let status = out.status.code().unwrap_or(-1);
        if got.status != status
            || got.stdout.as_bytes() != out.stdout.as_slice()
            || got.stderr.as_bytes() != out.stderr.as_slice()
        {
            failures.push(format!(
                "gendaylit {}\n--- reference\n{}{}--- ours\n{}{}",
                args.join(" "),
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr),
                got.stdout,
                got.stderr
            ));
        }
    }
    eprintln!(
        "{} of {n} live random gendaylit runs identical",
        n - failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} differ:\n{}",
        failures.len(),
        failures[..failures.len().min(3)].join("\n")
    );
}
