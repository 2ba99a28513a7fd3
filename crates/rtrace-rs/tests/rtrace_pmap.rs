//! rtrace -ap against 6.0a's rtrace on the photon maps its mkpmap wrote
//! (scripts/golden-pmap.sh, fixtures/golden/pmap): the photon irradiance looked up at the
//! first hit (-ab -1 with global and precomputed maps, -ab 0 with caustic maps) ray for
//! ray, final gathering (-ab 1 with global and caustic maps) within the noise of both, and
//! the messages for damaged maps and bad options.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Run our rtrace in the repository root with `opts` and the rays on standard input.
fn rtrace(opts: &[&str], rays: &[u8]) -> (Vec<u8>, String, i32) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args(opts)
        .current_dir(root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // a refused map or option ends rtrace before it reads its rays (a broken pipe)
    let _ = child.stdin.take().unwrap().write_all(rays);
    let out = child.wait_with_output().unwrap();
    (
        out.stdout,
        String::from_utf8_lossy(&out.stderr).into_owned(),
        out.status.code().unwrap_or(-1),
    )
}

fn golden_lines(name: &str) -> Vec<String> {
    std::fs::read_to_string(root().join("fixtures/golden/pmap").join(name))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(String::from)
        .collect()
}

fn floats(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// Our `-faf -opnv` values against the golden's A columns, per ray.
fn compare_first_hits(scene: &str, map: &str, opts: &str) {
    let rays = std::fs::read(root().join(format!("fixtures/pmap/rays_{scene}.txt"))).unwrap();
    let mut args: Vec<&str> = "-h- -dt 0 -dj 0 -av 0 0 0".split(' ').collect();
    args.extend(opts.split(' '));
    args.extend(["-faf", "-opnv"]);
    let scene_file = format!("fixtures/pmap/{scene}.rad");
    args.push(&scene_file);
    let (out, err, rc) = rtrace(&args, &rays);
    assert_eq!(rc, 0, "{err}");
    let ours = floats(&out);
    let golden = golden_lines(&format!("{scene}_{map}.txt"));
    assert_eq!(ours.len(), golden.len() * 9);
    let (mut compared, mut marginal, mut worst) = (0, 0, 0f64);
    for (i, line) in golden.iter().enumerate() {
        let w: Vec<&str> = line.split_whitespace().collect();
        let theirs: Vec<f64> = w[1..10].iter().map(|x| x.parse().unwrap()).collect();
        let o = &ours[9 * i..9 * i + 9];
        for k in 0..6 {
            assert!((o[k] as f64 - theirs[k]).abs() < 1e-5, "ray {i}: hit {o:?}");
        }
        // the glossy metal reflects a sampled ray (-ss 1): random in both renderers
        if w[0] == "brushed" {
            continue;
        }
        // 6.0a's glass differs from ours in single-precision rounding (its Fresnel terms
        // in float): 2.3e-4 at worst on these rays; every other surface within 4 float
        // ulps (6.0a's values are single precision)
        let tol = if w[0] == "gl" {
            5e-4
        } else {
            4.0 * f32::EPSILON as f64
        };
        let err = (0..3)
            .map(|c| (o[6 + c] as f64 - theirs[6 + c]).abs() / theirs[6 + c].abs().max(1e-3))
            .fold(0f64, f64::max);
        if err > tol {
            // 6.0a accepts a photon within 1.1 degrees of perpendicular at random
            // (pmapkdt.c's normal test); rtrace-rs's random numbers are not its: at most
            // two such rays a file, each within 1e-3
            marginal += 1;
            assert!(
                err < 1e-3 && marginal <= 2,
                "{scene} {map} ray {i} ({}): ours {:?}, 6.0a {:?}",
                w[0],
                &o[6..9],
                &theirs[6..9]
            );
        } else {
            worst = worst.max(err);
        }
        compared += 1;
    }
    eprintln!("{scene} {map}: {compared} rays, worst {worst:e}, {marginal} marginal");
    assert!(compared > 150);
}

#[test]
fn global_map_at_first_hit_matches_reference_rtrace() {
    compare_first_hits("room", "gpm", "-ab -1 -ap fixtures/pmap/room.gpm 50");
    compare_first_hits("varied", "gpm", "-ab -1 -ap fixtures/pmap/varied.gpm 50");
}

#[test]
fn caustic_map_at_first_hit_matches_reference_rtrace() {
    compare_first_hits("room", "cpm", "-ap fixtures/pmap/room.cpm 50 -ab 0");
    compare_first_hits("varied", "cpm", "-ap fixtures/pmap/varied.cpm 30 -ab 0");
}

#[test]
fn precomputed_map_at_first_hit_matches_reference_rtrace() {
    compare_first_hits("varied", "ppm", "-ab -1 -ap fixtures/pmap/varied.ppm 1");
}

/// Per ray and channel: mean and standard error of 20 samples.
fn means(values: &[f64]) -> Vec<(f64, f64)> {
    values
        .chunks(60)
        .flat_map(|ray| {
            (0..3).map(move |c| {
                let v: Vec<f64> = ray.iter().skip(c).step_by(3).copied().collect();
                let n = v.len() as f64;
                let m = v.iter().sum::<f64>() / n;
                let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
                (m, (var / n).sqrt())
            })
        })
        .collect()
}

#[test]
fn final_gathering_matches_reference_rtrace_within_noise() {
    for scene in ["room", "varied"] {
        let rays: String =
            std::fs::read_to_string(root().join(format!("fixtures/pmap/rays_{scene}.txt")))
                .unwrap()
                .lines()
                .take(40)
                .flat_map(|l| std::iter::repeat_n(format!("{l}\n"), 20))
                .collect();
        let gpm = format!("fixtures/pmap/{scene}.gpm");
        let cpm = format!("fixtures/pmap/{scene}.cpm");
        let rad = format!("fixtures/pmap/{scene}.rad");
        let opts = [
            "-h-", "-ab", "1", "-aa", "0", "-ad", "128", "-as", "0", "-ap", &gpm, "50", "-ap",
            &cpm, "50", &rad,
        ];
        let (out, err, rc) = rtrace(&opts, rays.as_bytes());
        assert_eq!(rc, 0, "{err}");
        let parse =
            |t: &str| -> Vec<f64> { t.split_whitespace().map(|x| x.parse().unwrap()).collect() };
        let ours = means(&parse(&String::from_utf8_lossy(&out)));
        let theirs = means(&parse(&golden_lines(&format!("{scene}_ab1.txt")).join(" ")));
        assert_eq!(ours.len(), 120);
        let mut worst = 0f64;
        for (i, ((mo, so), (mt, st))) in ours.iter().zip(&theirs).enumerate() {
            // both are means of 20 independent samples: 4.5 standard errors of the
            // difference, plus 0.5 % for what sampling cannot resolve (as the BSDF tests)
            let tol = 4.5 * so.hypot(*st) + 0.005 * mt.abs();
            worst = worst.max((mo - mt).abs() / tol);
            assert!(
                (mo - mt).abs() <= tol,
                "{scene} ray {} channel {}: ours {mo} +- {so}, 6.0a {mt} +- {st}",
                i / 3,
                i % 3
            );
        }
        eprintln!("{scene}: worst difference {worst:.2} of its tolerance");
    }
}

#[test]
fn damaged_maps_and_bad_options_are_refused_as_reference_rtrace_does() {
    let dir = std::env::temp_dir().join(format!("rtrace-pmap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = dir.join("text.gpm");
    std::fs::write(&text, b"hello\n").unwrap();
    let good = std::fs::read(root().join("fixtures/pmap/room.gpm")).unwrap();
    let cut = dir.join("cut.gpm");
    std::fs::write(&cut, &good[..good.len() / 2]).unwrap();
    let ray = b"1 1 1 0 0 -1\n";
    let rad = "fixtures/pmap/room.rad";
    let text50 = format!("{} 50", text.display());
    let cut50 = format!("{} 50", cut.display());
    let cases: [(&str, &str, i32, String); 6] = [
        (
            "-ap",
            "missing.gpm 50",
            2,
            "rtrace: system - can't open photon map file missing.gpm: No such file or directory"
                .into(),
        ),
        (
            "-ap",
            &text50,
            1,
            format!(
                "rtrace: fatal - photon map file {} has unknown format Radiance_*_Photon_Map",
                text.display()
            ),
        ),
        (
            "-ap",
            &cut50,
            2,
            format!(
                "rtrace: system - error reading photon map file {}",
                cut.display()
            ),
        ),
        (
            "-ap",
            "fixtures/pmap/room.gpm 0",
            1,
            "rtrace: fatal - command line error at '-ap'".into(),
        ),
        (
            "-am",
            "0",
            1,
            "rtrace: fatal - invalid max photon search radius".into(),
        ),
        (
            "-ap",
            "fixtures/pmap/room.gpm 20 50",
            1,
            "rtrace: fatal - fixtures/pmap/room.gpm: bias compensation".into(),
        ),
    ];
    for (opt, val, code, msg) in &cases {
        let mut args = vec!["-h", "-ab", "1", *opt];
        args.extend(val.split(' '));
        args.push(rad);
        let (_, err, rc) = rtrace(&args, ray);
        assert_eq!(rc, *code, "{opt} {val}: {err}");
        assert!(
            err.starts_with(msg.as_str()),
            "{opt} {val}: {err:?}, expected {msg:?}"
        );
    }
    // 6.0a's warnings: no bandwidth; a second map of a type replaces the first
    let (_, err, rc) = rtrace(
        &[
            "-h",
            "-ap",
            "fixtures/pmap/room.gpm",
            "-ap",
            "fixtures/pmap/room.gpm",
            "30",
            rad,
        ],
        ray,
    );
    assert_eq!(rc, 0, "{err}");
    assert_eq!(
        err,
        "rtrace: warning - missing photon lookup bandwidth, defaulting to 40\n\
         rtrace: warning - multiple global photon maps, dropping previous\n"
    );
    std::fs::remove_dir_all(dir).unwrap();
}
