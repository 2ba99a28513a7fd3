//! rpict with virtual light sources: the mirror scene rendered at rpict's default -dr 1
//! against the reference rpict's picture (scripts/golden-rtrace-rs.sh, virt_rpict.*).

use rad_picture::{luminance, Picture};
use std::path::PathBuf;
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Fraction of pixels whose luminance differs by more than `rel` relative (1e-3 cd/m2
/// absolute for black pixels).
fn fraction_off(a: &Picture, b: &Picture, rel: f64) -> f64 {
    assert_eq!((a.width, a.height), (b.width, b.height));
    let off = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .filter(|(p, q)| {
            let (x, y) = (luminance(**p), luminance(**q));
            (x - y).abs() > 1e-3 && (x - y).abs() > rel * x.abs().max(y.abs())
        })
        .count();
    off as f64 / a.pixels.len() as f64
}

#[test]
fn mirror_relays_in_rpict_match_reference_picture() {
    let root = repo();
    let g = root.join("fixtures/golden/rtrace-rs");
    let cmd = std::fs::read_to_string(g.join("virt_rpict.cmd")).unwrap();
    // "oconv SCENE > mirrors.oct; rpict OPTIONS mirrors.oct"
    let (oconv, rp) = cmd.trim().split_once("; ").unwrap();
    let scene = oconv.split_whitespace().nth(1).unwrap();
    let mut opts: Vec<&str> = rp.split_whitespace().skip(1).collect();
    opts.pop();
    let out = Command::new(env!("CARGO_BIN_EXE_rpict"))
        .current_dir(&root)
        .args(&opts)
        .arg(scene)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let ours = Picture::read_from(&out.stdout[..], "rpict output").unwrap();
    let reference = Picture::read(&g.join("virt_rpict.hdr")).unwrap();
    let without = Picture::read(&g.join("virt_rpict_dr0.hdr")).unwrap();
    // -ab 0 -ps 1 -pj 0 -dj 0 has no random sampling, but rpict's default -dt 0.05 leaves
    // dim sources untested and weighs them by each source's shadow-test history, which
    // follows the order pixels are traced in (one scan in Radiance, strips per thread
    // here): a few pixels may differ slightly. Measured: 2 of 31,040 pixels off by 1.1 %.
    let f = fraction_off(&ours, &reference, 0.01);
    assert!(
        f < 1e-3,
        "{:.4} % of pixels differ by more than 1 %",
        100.0 * f
    );
    let f5 = fraction_off(&ours, &reference, 0.05);
    assert!(
        f5 == 0.0,
        "{:.4} % of pixels differ by more than 5 %",
        100.0 * f5
    );
    // and the relays are visible: the reference's -dr 0 picture differs on over 2 % of
    // the pixels (3.3 % by this count when the golden was made)
    let d = fraction_off(&without, &reference, 0.05);
    assert!(d > 0.02, "relays change only {:.4} % of pixels", 100.0 * d);
}
