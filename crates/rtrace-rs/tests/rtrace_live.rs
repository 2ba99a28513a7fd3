//! Live cross-check against the reference rtrace on random rays (runs only when
//! RADIANCE_REF_BIN is set, see ../shared/tools/radiance-ref; otherwise it prints a notice
//! and returns).

mod common;
use common::repo;

use std::path::Path;

fn pipe(prog: &Path, args: &[&str], input: &[u8]) -> Vec<u8> {
    common::pipe_in(&repo(), None, prog, args, input)
}

#[test]
fn random_rays_match_reference_rtrace_live() {
    let Some(bin) = rad_testkit::reference_bin("random_rays_match_reference_rtrace_live") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let oct = dir.path().join("prims.oct");
    let o = pipe(&bin.join("oconv"), &["fixtures/scenes/prims.rad"], b"");
    std::fs::write(&oct, o).unwrap();
    // 2000 rays from random points above the floor in random downward-ish directions
    let mut lcg = rad_testkit::Lcg(12345u64);
    let mut rnd = || lcg.unit();
    let mut rays = String::new();
    for _ in 0..2000 {
        let o = [rnd() * 16.0 - 8.0, rnd() * 16.0 - 8.0, rnd() * 5.0 + 0.2];
        let d = [rnd() * 2.0 - 1.0, rnd() * 2.0 - 1.0, rnd() * 1.6 - 1.0];
        rays += &format!("{} {} {} {} {} {}\n", o[0], o[1], o[2], d[0], d[1], d[2]);
    }
    let opts = [
        "-h-", "-ab", "0", "-dj", "0", "-ds", "0", "-dt", "0", "-dc", "1", "-ss", "0", "-lr", "8",
        "-av", ".1", ".1", ".1", "-ov",
    ];
    let mut ref_args: Vec<&str> = opts.to_vec();
    let octs = oct.to_string_lossy().into_owned();
    ref_args.push(&octs);
    let reference = pipe(&bin.join("rtrace"), &ref_args, rays.as_bytes());
    let mut our_args: Vec<&str> = opts.to_vec();
    our_args.push("fixtures/scenes/prims.rad");
    let ours = pipe(
        Path::new(env!("CARGO_BIN_EXE_rtrace")),
        &our_args,
        rays.as_bytes(),
    );
    let parse = |b: &[u8]| -> Vec<f64> {
        String::from_utf8_lossy(b)
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect()
    };
    let (a, r) = (parse(&ours), parse(&reference));
    assert_eq!(a.len(), 6000);
    // 0.5 % or 1e-6 absolute, the deterministic tolerance of the issue; allow a handful of
    // rays that graze an edge, where a last-bit difference of the hit test may flip the
    // hit (none expected on this scene)
    let bad = a
        .chunks(3)
        .zip(r.chunks(3))
        .filter(|(x, y)| {
            x.iter()
                .zip(y.iter())
                .any(|(p, q)| (p - q).abs() > 1e-6 && (p - q).abs() > 0.005 * q.abs())
        })
        .count();
    eprintln!("{bad} of 2000 random rays differ from the reference");
    assert!(bad <= 2, "{bad} of 2000 random rays differ");
}
