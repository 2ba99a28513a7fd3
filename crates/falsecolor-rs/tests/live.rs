//! Live cross-check against the reference falsecolor (Radiance's falsecolor.pl from
//! ../radiance-src on the reference binaries of RADIANCE_REF_BIN): random pictures with
//! random option sets, compared pixel by pixel. Skips with a notice when
//! RADIANCE_REF_BIN is unset (or perl / the Radiance source is missing).

use rad_picture::{rgbe_to_float, Picture, RawPicture};
// splitmix64: a deterministic stream, so a failing case can be rerun
use rad_testkit::SplitMix64;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A picture with smooth gradients, a few bright spots and a wide luminance range.
fn random_picture(rng: &mut SplitMix64, w: usize, h: usize) -> Picture {
    let mut p = Picture::new(w, h);
    let decades = 1.0 + 4.0 * rng.uniform();
    let base = 10f64.powf(-2.0 + 3.0 * rng.uniform());
    let tint = [
        0.5 + rng.uniform(),
        0.5 + rng.uniform(),
        0.5 + rng.uniform(),
    ];
    for y in 0..h {
        for x in 0..w {
            let t = (x as f64 / w as f64 + y as f64 / h as f64) / 2.0;
            let noise = 1.0 + 0.3 * rng.uniform();
            let spot = if rng.uniform() < 0.01 { 50.0 } else { 1.0 };
            let l = base * 10f64.powf(decades * t) * noise * spot / 179.0;
            p.set(x, y, tint.map(|c| (l * c) as f32));
        }
    }
    p
}

#[test]
fn random_pictures_and_options_match_the_reference_falsecolor() {
    let Some(bin) =
        rad_testkit::reference_bin("random_pictures_and_options_match_the_reference_falsecolor")
    else {
        return;
    };
    let script = repo().join("../radiance-src/src/px/falsecolor.pl");
    let phisto = repo().join("../radiance-src/src/px/phisto.pl");
    if !script.is_file() || Command::new("perl").arg("-v").output().is_err() {
        eprintln!("SKIP: perl or ../radiance-src/src/px/falsecolor.pl is missing");
        return;
    }
    let dir = std::env::temp_dir().join(format!("falsecolor-live-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // phisto (for -s a) is a Perl script of the source, not a reference binary.
    let wrapper = dir.join("phisto");
    std::fs::write(
        &wrapper,
        format!("#!/bin/sh\nexec perl {} \"$@\"\n", phisto.display()),
    )
    .unwrap();
    Command::new("chmod")
        .arg("+x")
        .arg(&wrapper)
        .status()
        .unwrap();
    let path = format!(
        "{}:{}:{}",
        dir.display(),
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let raypath = format!(".:{}", repo().join("lib").display());

    let mut rng = SplitMix64(20261214);
    let cases = 12;
    for case in 0..cases {
        let (w, h) = (
            40 + (rng.uniform() * 120.0) as usize,
            40 + (rng.uniform() * 120.0) as usize,
        );
        let pic = random_picture(&mut rng, w, h);
        let pic_path = dir.join(format!("in{case}.hdr"));
        pic.write(&pic_path).unwrap();
        let mut args: Vec<String> = vec!["-i".into(), pic_path.display().to_string()];
        let mut push = |a: &[&str]| args.extend(a.iter().map(|s| s.to_string()));
        let pal = *rng.pick(&["def", "spec", "pm3d", "hot", "eco", "tbo"]);
        push(&["-pal", pal]);
        if rng.uniform() < 0.5 {
            push(&["-log", *rng.pick(&["1", "2", "3", "4.5", "5"])]);
        }
        let mode = *rng.pick(&["", "-cl", "-cb", "-cp"]);
        if !mode.is_empty() {
            push(&[mode]);
        }
        push(&["-n", *rng.pick(&["2", "3", "5", "8", "10", "13"])]);
        let scale = *rng.pick(&["a", "1", "37.5", "500", "2000", "1e5"]);
        push(&["-s", scale]);
        if rng.uniform() < 0.4 {
            push(&["-e"]);
        }
        if rng.uniform() < 0.3 {
            push(&[
                "-lw",
                *rng.pick(&["15", "60", "140"]),
                "-lh",
                *rng.pick(&["30", "90", "260"]),
            ]);
        }
        if rng.uniform() < 0.3 {
            push(&[
                "-m",
                *rng.pick(&["1", "100", "683"]),
                "-d",
                *rng.pick(&["0", "1", "4"]),
            ]);
        }
        if rng.uniform() < 0.2 {
            push(&["-l", *rng.pick(&["lux", "W/m2", "x"])]);
        }

        let reference = Command::new("perl")
            .arg(&script)
            .args(&args)
            .env("PATH", &path)
            .env("RAYPATH", &raypath)
            .output()
            .expect("perl runs");
        assert!(reference.status.success(), "{args:?}: reference failed");
        let ours = Command::new(env!("CARGO_BIN_EXE_falsecolor"))
            .args(&args)
            .env("RAYPATH", ".")
            .output()
            .expect("falsecolor runs");
        assert!(
            ours.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&ours.stderr)
        );
        let r = RawPicture::from_bytes(&reference.stdout, "reference").expect("reference picture");
        let o = RawPicture::from_bytes(&ours.stdout, "ours").expect("our picture");
        assert_eq!(
            (o.resolution.xres, o.resolution.yres),
            (r.resolution.xres, r.resolution.yres),
            "{args:?}: size"
        );
        // Tolerance: one RGBE mantissa unit of the coarser exponent (pcomb's float
        // scanline truncated to 8-bit mantissas is the only rounding in the chain).
        let mut differing = 0;
        for (a, b) in o.colrs.iter().zip(&r.colrs) {
            if a == b {
                continue;
            }
            differing += 1;
            let unit = 2f64.powi(a[3].max(b[3]) as i32 - 136);
            let (fa, fb) = (rgbe_to_float(*a), rgbe_to_float(*b));
            for k in 0..3 {
                let d = (fa[k] as f64 - fb[k] as f64).abs() / unit;
                assert!(d <= 1.0, "{args:?}: pixel differs by {d} units");
            }
        }
        eprintln!(
            "{args:?}: {differing} of {} pixels not identical",
            r.colrs.len()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
