//! Error part of scripts/bench-rpict.sh: our and the reference's pictures against a
//! converged reference render. Live-only: reads the pictures the script made from
//! $RPICT_BENCH_DIR and prints the errors (skips with a notice when it is unset).

#[path = "rpict_support.rs"]
mod support;

use rad_picture::Picture;
use support::*;

/// RMS and mean of the relative luminance difference per reduced pixel (those under
/// 30,000 cd/m2 in the converged picture), and
/// radcompare's (max, rms), of `test` against the converged picture.
fn errors(test: &Picture, converged: &Picture) -> (f64, f64, f64, f64) {
    let (w, h) = (converged.width, converged.height);
    let a: Vec<[f32; 3]> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| converged.get(x, y))
        .collect();
    let b = pfilt_gauss(test, w, h);
    let (mut s2, mut s1, mut n) = (0.0, 0.0, 0usize);
    for (p, q) in a.iter().zip(&b) {
        let (la, lb) = (luminance(*p), luminance(*q));
        // Glare sources (the sun and its reflections) are judged by their solid angle.
        if la <= 0.0 || la > 30000.0 {
            continue;
        }
        let d = (lb - la) / la;
        s2 += d * d;
        s1 += d;
        n += 1;
    }
    let (max, rms) = radcompare(&a, &b, 0.007);
    ((s2 / n as f64).sqrt(), s1 / n as f64, max, rms)
}

#[test]
#[ignore = "run by scripts/bench-rpict.sh"]
fn bench_errors_against_converged_reference() {
    let Ok(dir) = std::env::var("RPICT_BENCH_DIR") else {
        eprintln!("RPICT_BENCH_DIR unset: skipping (run scripts/bench-rpict.sh)");
        return;
    };
    let dir = std::path::PathBuf::from(dir);
    let read = |n: &str| Picture::read(&dir.join(n)).unwrap_or_else(|e| panic!("{n}: {e}"));
    for case in ["ab0", "ab2"] {
        // A run of only some CASES leaves the other pictures out: say so, go on.
        if !["ref", "ours"]
            .iter()
            .all(|who| dir.join(format!("{who}_{case}.hdr")).exists())
        {
            println!("{case}: no pictures of this case in {}", dir.display());
            continue;
        }
        let conv = read(&format!("converged_{case}.hdr"));
        for who in ["ref", "ours"] {
            let p = read(&format!("{who}_{case}.hdr"));
            let (rms, mean, max, rc_rms) = errors(&p, &conv);
            let mut p = p;
            if p.header.view.is_none() {
                p.header.view = conv.header.view.clone();
            }
            let omega = solid_angle_over(&p, 30000.0);
            println!(
                "{case} {who:4}: luminance error vs converged (128 px): rms {:.2} %, mean {:+.2} %; radcompare max {max:.3} rms {rc_rms:.4}; solid angle > 30,000 cd/m2 {omega:.4e} sr",
                100.0 * rms,
                100.0 * mean
            );
        }
    }
}
