//! Live cross-check against the reference evalglare on random synthetic pictures (random
//! sizes, view types, bright patches and sun-like spots, option sets). Skipped with a notice
//! when RADIANCE_REF_BIN is unset. Tolerance as in the goldens: 0.1 % relative or 1e-4
//! absolute per printed number, identical words and line counts, identical checkfile pixels.
//! Run it with `eval "$(../shared/tools/radiance-ref)"` from the repository root first.

mod common;
use common::{compare_output, split_picture};
use rad_testkit::Rng;
use std::io::Write;
use std::process::Command;

fn write_picture(path: &std::path::Path, view: &str, w: usize, h: usize, rng: &mut Rng) {
    let mut pixels = vec![[0f32; 3]; w * h];
    let base = 50.0 + 400.0 * rng.uniform();
    for (i, p) in pixels.iter_mut().enumerate() {
        let y = (i / w) as f64 / h as f64;
        let v = (base * (0.5 + y) * (0.8 + 0.4 * rng.uniform())) / 179.0;
        *p = [v as f32; 3];
    }
    // Bright rectangles (windows, facades) and small discs (sun reflections).
    for k in 0..(2 + (rng.uniform() * 4.0) as usize) {
        let lum = if k % 2 == 0 {
            2500.0 + 30000.0 * rng.uniform()
        } else {
            1e5 + 5e6 * rng.uniform()
        };
        let cx = rng.uniform() * w as f64;
        let cy = rng.uniform() * h as f64;
        let (rw, rh) = if k % 2 == 0 {
            (
                3.0 + rng.uniform() * w as f64 / 4.0,
                3.0 + rng.uniform() * h as f64 / 4.0,
            )
        } else {
            let r = 1.0 + rng.uniform() * 4.0;
            (r, r)
        };
        for y in 0..h {
            for x in 0..w {
                let dx = (x as f64 - cx) / rw;
                let dy = (y as f64 - cy) / rh;
                let inside = if k % 2 == 0 {
                    dx.abs() < 1.0 && dy.abs() < 1.0
                } else {
                    dx * dx + dy * dy < 1.0
                };
                if inside {
                    // Per-pixel variation: a uniform patch on the pixel grid puts source
                    // centres exactly on pixel edges, ties that the reference (a fast-math
                    // build) and this crate may break differently.
                    let l = lum * (0.9 + 0.2 * rng.uniform());
                    pixels[y * w + x] = [(l / 179.0) as f32; 3];
                }
            }
        }
    }
    let mut f = std::fs::File::create(path).unwrap();
    write!(
        f,
        "#?RADIANCE\nVIEW= {view}\nFORMAT=32-bit_rle_rgbe\n\n-Y {h} +X {w}\n"
    )
    .unwrap();
    for p in &pixels {
        f.write_all(&evalglare_rs::io::setcolr(
            p[0] as f64,
            p[1] as f64,
            p[2] as f64,
        ))
        .unwrap();
    }
}

#[test]
fn random_pictures_match_reference_evalglare() {
    let Some(bin) = rad_testkit::reference_bin("the live comparison with evalglare") else {
        return;
    };
    let reference = bin.join("evalglare");
    let ours = env!("CARGO_BIN_EXE_evalglare");
    let dir = tempfile::tempdir().unwrap();
    let views = [
        "-vta -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180",
        // -vth is left out: pixels whose corners lie exactly on the fisheye circle (lattice
        // points such as (0.3, 0.4)) are counted or not depending on the reference's
        // fast-math rounding, which this crate does not reproduce in every case.
        "-vta -vp 0 0 0 -vd 0.3 1 -0.1 -vu 0 0 1 -vh 180 -vv 180",
        "-vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 70 -vv 55",
        "-vta -vp 0 0 0 -vd 1 0 0.2 -vu 0 0 1 -vh 160 -vv 120",
    ];
    let option_sets: [&[&str]; 6] = [
        &["-d"],
        &["-d", "-s"],
        &["-d", "-b", "4"],
        &["-d", "-B", "0.25", "-r", "0.3"],
        &["-d", "-L", "40", "40", "0.3", "0.8"],
        &["-d", "-x", "-q", "1"],
    ];
    let mut rng = Rng(0x9E3779B97F4A7C15);
    let mut failures = Vec::new();
    for case in 0..30 {
        let view = views[case % views.len()];
        let w = 60 + (rng.uniform() * 90.0) as usize;
        let h = if view.contains("-vtv") { w * 3 / 4 } else { w };
        let pic = dir.path().join(format!("p{case}.hdr"));
        write_picture(&pic, view, w, h, &mut rng);
        if let Some(keep) = std::env::var_os("EVALGLARE_KEEP_PICTURES") {
            let _ = std::fs::copy(
                &pic,
                std::path::Path::new(&keep).join(format!("p{case}.hdr")),
            );
        }
        let opts = option_sets[case % option_sets.len()];
        let run = |exe: &std::path::Path, check: &std::path::Path| {
            let out = Command::new(exe)
                .args(opts)
                .arg("-c")
                .arg(check)
                .arg(&pic)
                .output()
                .unwrap();
            String::from_utf8_lossy(&out.stdout).into_owned()
        };
        let rc = dir.path().join(format!("r{case}.hdr"));
        let oc = dir.path().join(format!("o{case}.hdr"));
        let r = run(&reference, &rc);
        let o = run(std::path::Path::new(ours), &oc);
        if let Err(e) = compare_output(&o, &r) {
            failures.push(format!("case {case} {view} {opts:?}: {e}"));
            continue;
        }
        let (_, rp) = split_picture(&std::fs::read(&rc).unwrap());
        let (_, op) = split_picture(&std::fs::read(&oc).unwrap());
        if rp != op {
            failures.push(format!("case {case}: checkfile pixels differ"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
