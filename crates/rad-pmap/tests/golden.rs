//! The density estimates against 6.0a's rtrace on the photon maps its mkpmap wrote
//! (scripts/golden-pmap.sh): at each ray's first hit on a plastic surface, the photon part
//! of 6.0a's value (A - D: with the photon map, minus with every photon out of reach) is
//! the material's diffuse coefficient times our estimate at the hit point and normal 6.0a
//! printed (as single-precision floats, the precision of its lookup).

use rad_pmap::{Lookup, LookupParams, PhotonMap};
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    rad_testkit::repo_root().join("fixtures/pmap").join(name)
}

fn golden(name: &str) -> PathBuf {
    rad_testkit::repo_root()
        .join("fixtures/golden/pmap")
        .join(name)
}

fn load(name: &str) -> PhotonMap {
    let p = fixture(name);
    rad_pmap::load(p.to_str().unwrap()).unwrap_or_else(|e| panic!("{e}"))
}

/// The diffuse coefficient of the plastics of fixtures/pmap (color times 1 - specularity).
fn diffuse(modifier: &str) -> Option<[f64; 3]> {
    match modifier {
        "wall" => Some([0.6; 3]),
        "floorm" => Some([0.7, 0.5, 0.3]),
        "white" => Some([0.75; 3]),
        "green" => Some([0.2, 0.6, 0.25]),
        "red" => Some([0.7 * 0.96, 0.15 * 0.96, 0.1 * 0.96]),
        _ => None,
    }
}

struct Record {
    modifier: String,
    pos: [f64; 3],
    norm: [f64; 3],
    with_map: [f64; 3],
    direct: [f64; 3],
}

fn records(name: &str) -> Vec<Record> {
    let text = std::fs::read_to_string(golden(name)).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            let v: Vec<f64> = w[1..].iter().map(|x| x.parse().unwrap()).collect();
            Record {
                modifier: w[0].to_string(),
                pos: [v[0], v[1], v[2]],
                norm: [v[3], v[4], v[5]],
                with_map: [v[6], v[7], v[8]],
                direct: [v[9], v[10], v[11]],
            }
        })
        .collect()
}

/// Compare every plastic hit of golden `name`; returns (hits compared, worst error over
/// the value).
fn compare(name: &str, map: &PhotonMap, bandwidth: u32, precomputed: bool) -> (usize, f64) {
    let mut lookup = Lookup::new(
        map,
        LookupParams {
            bandwidth,
            max_dist_fix: 0.0,
        },
    );
    let (mut n, mut worst, mut marginal) = (0, 0f64, 0);
    for r in records(name) {
        let Some(rho) = diffuse(&r.modifier) else {
            continue;
        };
        // 6.0a rejects a photon whose normal is within 1.1 degrees of perpendicular to
        // the query's with a random threshold (pmapkdt.c: dot <= 0.02 * 127 * frandom()).
        // Where such a photon is among the nearest (rare: a tilted face beside a
        // perpendicular one), 6.0a's value is one of those its random numbers can give:
        // ours with 256 random sequences must give it.
        let mut estimate = |seed: u64| {
            let mut state = seed;
            let mut rand = || {
                if seed == 0 {
                    return 0.5;
                }
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            if precomputed {
                lookup.precomputed(map, r.pos, Some(r.norm), &mut rand)
            } else {
                lookup.density(map, r.pos, Some(r.norm), false, &mut rand)
            }
        };
        let theirs: Vec<f64> = (0..3).map(|c| r.with_map[c] - r.direct[c]).collect();
        // 6.0a adds its photon part to the direct part in single precision: its A is
        // rounded to half an ulp of A (2^-24 A); printed exactly (9 digits of a float)
        let error = |e: &[f32; 3]| {
            (0..3)
                .map(|c| {
                    let ours = (rho[c] as f32 * e[c]) as f64;
                    (ours - theirs[c]).abs() / r.with_map[c].max(1e-30)
                })
                .fold(0f64, f64::max)
        };
        let first = estimate(0);
        let mut err = error(&first);
        if (1..=8).any(|s| estimate(s) != first) {
            marginal += 1;
            err = (1..=256).map(|s| error(&estimate(s))).fold(err, f64::min);
        }
        worst = worst.max(err);
        assert!(
            err <= 4.0 * f32::EPSILON as f64,
            "{name}: {} at {:?}: ours {first:?}, 6.0a {theirs:?} (A {:?}, D {:?})",
            r.modifier,
            r.pos,
            r.with_map,
            r.direct
        );
        n += 1;
    }
    eprintln!("{name}: {marginal} hits with a photon near perpendicular");
    (n, worst)
}

#[test]
fn global_density_matches_reference_rtrace_on_room() {
    let map = load("room.gpm");
    let (n, worst) = compare("room_gpm.txt", &map, 50, false);
    eprintln!("room global: {n} hits, worst {worst:e}");
    assert!(n > 100);
}

#[test]
fn caustic_density_matches_reference_rtrace_on_room() {
    let map = load("room.cpm");
    let (n, worst) = compare("room_cpm.txt", &map, 50, false);
    eprintln!("room caustic: {n} hits, worst {worst:e}");
    assert!(n > 100);
}

#[test]
fn global_density_matches_reference_rtrace_on_varied_scene() {
    let map = load("varied.gpm");
    let (n, worst) = compare("varied_gpm.txt", &map, 50, false);
    eprintln!("varied global: {n} hits, worst {worst:e}");
    assert!(n > 100);
}

#[test]
fn caustic_density_matches_reference_rtrace_on_varied_scene() {
    let map = load("varied.cpm");
    let (n, worst) = compare("varied_cpm.txt", &map, 30, false);
    eprintln!("varied caustic: {n} hits, worst {worst:e}");
    assert!(n > 100);
}

#[test]
fn precomputed_irradiance_matches_reference_rtrace_on_varied_scene() {
    let map = load("varied.ppm");
    let (n, worst) = compare("varied_ppm.txt", &map, 1, true);
    eprintln!("varied precomputed: {n} hits, worst {worst:e}");
    assert!(n > 100);
}
