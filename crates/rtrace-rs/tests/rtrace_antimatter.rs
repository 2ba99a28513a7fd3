//! Antimatter with a cap material against the reference Radiance 6.0a: the mirror scene of
//! Radiance's test suite (a portal cut through a wall by antimatter whose cap is the wall's
//! material, a glass pane in it, a dielectric cube with a bubble), frozen by
//! scripts/golden-antimatter.sh. Rays that refract through the cube many times and then go
//! through the portal must still pass it: an antimatter's cap shows only for rays whose
//! ancestors went into the cut surface and did not come out (m_clip.c).

mod common;

use common::{count_mismatches, repo};
use std::process::{Command, Stdio};

#[test]
fn rays_through_a_dielectric_then_an_antimatter_portal_match_reference_radiance() {
    let dir = repo().join("fixtures/scenes-antimatter");
    let golden = repo().join("fixtures/golden/antimatter/mirror_portal.out");
    let cmd = std::fs::read_to_string(repo().join("fixtures/golden/antimatter/mirror_portal.cmd"))
        .unwrap();
    // "rtrace -h OPTS mirror_portal.rad < mirror_portal.rays"
    let (args, rays) = cmd.trim().split_once(" < ").unwrap();
    let args: Vec<&str> = args.split_whitespace().skip(1).collect();
    let out = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .current_dir(&dir)
        .env("RAYPATH", ".")
        .args(&args)
        .stdin(std::fs::File::open(dir.join(rays)).unwrap())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let ours = String::from_utf8(out.stdout).unwrap();
    let reference = std::fs::read_to_string(golden).unwrap();
    // -ab 0, no jitter: 6.0a's values to float printing (9e-7 seen); 0.1 % leaves room for
    // the order of floating point operations. Before the fix, one of the 1004 rays (a
    // refraction chain through the cube, then the portal) saw the cap: 60 % off.
    assert_eq!(count_mismatches(&ours, &reference, 0.001), 0);
}
