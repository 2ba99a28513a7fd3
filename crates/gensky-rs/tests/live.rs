//! Live cross-checks against the reference Radiance (RADIANCE_REF_BIN): fresh random gensky
//! command lines, and the project's lib/skybright.cal evaluated by the reference rcalc.
//! Skipped, with a notice, when RADIANCE_REF_BIN is unset.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

use gensky_rs::{cli, SkyFunction};
use glam::DVec3;
use rad_testkit::{reference_bin, Rng};

fn random_args(r: &mut Rng) -> Vec<String> {
    let mut a = Vec::new();
    if r.uniform() < 0.1 {
        a.push("-ang".to_string());
        a.push(format!("{:.2}", r.range(-10.0, 95.0)));
        a.push(format!("{:.1}", r.range(-180.0, 180.0)));
    } else {
        a.push(format!("{}", 1 + (r.uniform() * 12.0) as i32));
        a.push(format!("{}", 1 + (r.uniform() * 28.0) as i32));
        let h = r.range(0.0, 24.0);
        let word = match (r.uniform() * 4.0) as i32 {
            0 => format!("+{h:.3}"),
            1 => format!(
                "{}:{:02}{}",
                h as i32,
                (r.uniform() * 60.0) as i32,
                r.pick(&["", "EST", "CET", "jst", "NZDT"])
            ),
            _ => format!("{h:.2}"),
        };
        a.push(word);
    }
    a.push(r.pick(&["+s", "-s", "+i", "-i", "-c", "-u"]).to_string());
    a.extend(["-a".to_string(), format!("{:.3}", r.range(-66.0, 66.0))]);
    let lon = r.range(-180.0, 180.0);
    a.extend(["-o".to_string(), format!("{lon:.2}")]);
    a.extend(["-m".to_string(), format!("{}", 15.0 * (lon / 15.0).round())]);
    if r.uniform() < 0.4 {
        a.extend([
            "-y".to_string(),
            format!("{}", 1950 + (r.uniform() * 101.0) as i32),
        ]);
    }
    for (opt, hi) in [
        ("-t", 8.0),
        ("-g", 1.0),
        ("-b", 30.0),
        ("-B", 300.0),
        ("-r", 9e6),
        ("-R", 900.0),
    ] {
        if r.uniform() < 0.15 {
            a.extend([opt.to_string(), format!("{:.3}", r.range(0.0, hi))]);
        }
    }
    a
}

#[test]
fn gensky_matches_live_reference_on_fresh_random_command_lines() {
    let Some(bin) = reference_bin("the live cross-check against the reference Radiance") else {
        return;
    };
    let mut r = Rng(0x9e37_79b9_7f4a_7c15 ^ 4);
    for _ in 0..300 {
        let args = random_args(&mut r);
        let reference = Command::new(bin.join("gensky"))
            .args(&args)
            .output()
            .expect("run reference gensky");
        // The reference prints its own name as invoked (full path stripped to "gensky").
        let words: Vec<&[u8]> = args.iter().map(|a| a.as_bytes()).collect();
        let ours = cli::run(b"gensky", &words);
        assert_eq!(
            String::from_utf8_lossy(&ours.stdout),
            String::from_utf8_lossy(&reference.stdout),
            "gensky {args:?}"
        );
        assert_eq!(
            String::from_utf8_lossy(&ours.stderr),
            String::from_utf8_lossy(&reference.stderr),
            "gensky {args:?}"
        );
        assert_eq!(
            Some(ours.status),
            reference.status.code(),
            "gensky {args:?}"
        );
    }
}

#[test]
fn project_skybright_cal_matches_native_through_reference_rcalc() {
    let Some(bin) = reference_bin("the live cross-check against the reference Radiance") else {
        return;
    };
    let mut r = Rng(0x1234_5678_9abc_def1);
    let mut rows = Vec::new();
    for i in 0..1200 {
        let alt = r.range(0.0, 87.0_f64).to_radians();
        let az = r.range(-180.0, 180.0_f64).to_radians();
        let sun = [-az.sin() * alt.cos(), -az.cos() * alt.cos(), alt.sin()];
        let code = [1.0, 2.0, 3.0, 4.0][i % 4];
        let args = [
            code,
            r.range(0.0, 20.0),
            r.range(0.0, 30.0),
            r.range(0.2, 3.0),
            sun[0],
            sun[1],
            sun[2],
        ];
        let z = if i % 3 == 0 {
            r.range(-0.03, 0.03)
        } else {
            r.range(-1.0, 1.0)
        };
        let phi = r.range(0.0, std::f64::consts::TAU);
        let s = (1.0 - z * z).sqrt();
        rows.push((args, [s * phi.cos(), s * phi.sin(), z]));
    }
    let input: String = rows
        .iter()
        .map(|(a, d)| {
            let w: Vec<String> = a.iter().chain(d.iter()).map(|x| format!("{x:e}")).collect();
            w.join(" ") + "\n"
        })
        .collect();
    let cal = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../lib/skybright.cal");
    let mut child = Command::new(bin.join("rcalc"))
        .args(["-od", "-f"])
        .arg(&cal)
        .args([
            "-e",
            "A1=$1;A2=$2;A3=$3;A4=$4;A5=$5;A6=$6;A7=$7;Dx=$8;Dy=$9;Dz=$10;$1=skybr",
        ])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("run reference rcalc");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(input.as_bytes())
        .expect("feed rcalc");
    let out = child.wait_with_output().expect("rcalc output");
    assert!(out.status.success(), "rcalc failed");
    let values: Vec<f64> = out
        .stdout
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect();
    assert_eq!(values.len(), rows.len());
    for ((args, d), reference) in rows.iter().zip(values) {
        let n = if args[0] == 2.0 || args[0] == 3.0 {
            3
        } else {
            7
        };
        // The printed %e arguments are what rcalc read: use the same rounded values.
        let a: Vec<f64> = args
            .iter()
            .map(|x| format!("{x:e}").parse().expect("f64"))
            .collect();
        let dd: Vec<f64> = d
            .iter()
            .map(|x| format!("{x:e}").parse().expect("f64"))
            .collect();
        let ours = SkyFunction::from_args(&a[..n])
            .expect("args")
            .brightness(DVec3::new(dd[0], dd[1], dd[2]));
        let rel = if ours == reference {
            0.0
        } else {
            (ours - reference).abs() / reference.abs().max(1e-300)
        };
        // Same formulas as the file, regrouped (hoisted per-sky factors, powi): a few ulps.
        assert!(
            rel < 1e-13,
            "skybr{:?} at {dd:?}: native {ours} rcalc {reference}",
            &a[..n]
        );
    }
}
