//! rtrace against the reference Radiance 6.0a rtrace for its split of shadow and ambient
//! rays into reflected and transmitted kinds (RSHADOW/TSHADOW, RAMBIENT/TAMBIENT) and
//! for m_mirror's alternate material that is not found: the goldens of
//! scripts/golden-rtrace-tshadow.sh (scenes fixtures/scenes/tshadow_*.rad, tambient.rad,
//! mirror_alt.rad), each with the exact reference command in its .cmd file, and a live
//! cross-check on random rays when RADIANCE_REF_BIN is set.

mod common;

use common::{count_mismatches, luminance_group_stats, repo, run_golden_in, DET_TOL};
use std::path::Path;

const DIR: &str = "rtrace-tshadow";

fn raypath() -> String {
    ".:fixtures/scenes".to_string()
}

fn run_golden(name: &str) -> (String, String) {
    run_golden_in(DIR, name, &[], &raypath())
}

/// Golden `name` has groups of `n` repeats of a ray whose value is random (ambient
/// sampling, seeded from the clock in the reference): the group means of ours and the
/// reference must agree within four standard errors of their difference (the two
/// estimates are independent; 4 sigma leaves a false alarm at ~6e-5 per group), plus
/// 1e-6 for groups that are black in both.
fn assert_means_agree(name: &str, n: usize, groups: usize) {
    let (ours, reference) = run_golden(name);
    let (a, b) = (
        luminance_group_stats(&reference, n),
        luminance_group_stats(&ours, n),
    );
    assert_eq!(a.len(), groups, "{name}: groups");
    assert_eq!(b.len(), groups, "{name}: groups");
    for (i, ((mr, sr), (mo, so))) in a.iter().zip(&b).enumerate() {
        let tol = 4.0 * (sr * sr + so * so).sqrt() + 1e-6;
        assert!(
            (mr - mo).abs() <= tol,
            "{name} group {i}: reference mean {mr} (se {sr}), ours {mo} (se {so})"
        );
    }
}

/// 6.0a's transmitted shadow rays through antimatter that cuts trans and trans2 slabs
/// (and is shaded with its own material where a ray from inside a slab meets it): the
/// shadow ray through the cut face sees the new clip set, and antimatter counts it as a
/// link through a surface. 400 rays; with shadow rays as reflections (before 6.0a's
/// split) 144 differed, with the parent's clip set instead of the new one 29.
#[test]
fn transmitted_shadow_rays_carry_the_new_clip_set_through_antimatter() {
    let (ours, reference) = run_golden("tshadow_anti");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// -ld with transmitted shadow rays to a distant source and a sphere lamp: the reference
/// does not stop them at the distance the primary ray has left, although 6.0a's
/// rayorigin() hands it on: direct() first asks its shadow cache (srcobstr.c,
/// SHADCACHE), which blocks a source when the cell's recorded blocker lies across the
/// unlimited ray. We keep no such cache and leave these shadow rays unlimited, which is
/// the same away from the cache cells at a shadow's edge (there a cell may have no
/// blocker recorded and the limited ray gets through; 6 of 300 unfiltered random rays):
/// the golden's 300 rays keep 0.5 from every blocker edge. Limited as rayorigin() has
/// it, 120 of them differ.
#[test]
fn transmitted_shadow_rays_to_cached_sources_ignore_the_distance_limit() {
    let (ours, reference) = run_golden("tshadow_ld");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// -ld with transmitted shadow rays to a spotlight and a proximity source (a glow with a
/// radius), which the shadow cache leaves out: they stop at the distance left, so a
/// blocker beyond it casts no shadow (300 rays; as reflections, which start unlimited,
/// 97 differed).
#[test]
fn transmitted_shadow_rays_to_uncached_sources_keep_the_distance_limit() {
    let (ours, reference) = run_golden("tshadow_ld_spot");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// 6.0a's transmitted ambient rays (the hemisphere behind trans, trans2 and, from its
/// back, BRTDfunc) are no reflections: at -lr 1 and -lr -1 the mirror behind the panels
/// still reflects them (as reflections, before, the six means were 1.7 to 3.7 times
/// too dark), and under -ld they keep the distance the primary ray has left (before: 2.7
/// to 45 times too bright, and light where the reference has none).
#[test]
fn transmitted_ambient_rays_do_not_count_towards_the_reflection_limit() {
    assert_means_agree("tambient_lr1", 200, 6);
    assert_means_agree("tambient_lrneg1", 200, 6);
}

#[test]
fn transmitted_ambient_rays_keep_the_distance_limit() {
    assert_means_agree("tambient_ld", 200, 6);
}

/// 6.0a's m_mirror: an alternate material defined only after the mirror, defined nowhere,
/// or a texture without a material leaves the mirror unshaded, so rays pass through it,
/// while the shadow rays aimed at the mirrors' virtual sources are still reflected
/// (33 rays; before: a fatal "unknown modifier" for the first two).
#[test]
fn mirror_with_unfound_alternate_lets_rays_through() {
    let (ours, reference) = run_golden("mirror_alt");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// The same for ambient rays at the mirror fronts, which 6.0a does not hand to an
/// alternate it cannot find (with the texture alternate alone, shading them as a
/// mirror made the floor 4.2 times too dark).
#[test]
fn mirror_with_unfound_alternate_lets_ambient_rays_through() {
    assert_means_agree("mirror_alt_amb", 200, 3);
}

fn pipe(prog: &Path, args: &[&str], input: &[u8]) -> Vec<u8> {
    common::pipe_in(&repo(), Some(&raypath()), prog, args, input)
}

/// Random rays through the antimatter scene, and at -ld at the panels of the -ld scene
/// with random lengths, against the reference rtrace (live: needs RADIANCE_REF_BIN).
#[test]
fn random_rays_through_transmitting_surfaces_match_reference_rtrace_live() {
    let Some(bin) = rad_testkit::reference_bin(
        "random_rays_through_transmitting_surfaces_match_reference_rtrace_live",
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut lcg = rad_testkit::Lcg(20261214u64);
    let mut rnd = || lcg.unit();
    for (scene, extra, n) in [
        ("fixtures/scenes/tshadow_anti.rad", "-ld-", 2000),
        ("fixtures/scenes/tshadow_ld.rad", "-ld-", 1000),
        ("fixtures/scenes/tshadow_ld_spot.rad", "-ld+", 1000),
    ] {
        let oct = dir.path().join("scene.oct");
        std::fs::write(&oct, pipe(&bin.join("oconv"), &[scene], b"")).unwrap();
        // origins above or below the slabs and panels, aimed at random points of them
        let mut rays = String::new();
        for _ in 0..n {
            let below = rnd() < 0.6;
            let o = [
                rnd() * 12.0 - 6.0,
                rnd() * 6.0 - 3.0,
                if below { -2.0 } else { 4.0 },
            ];
            let t = [rnd() * 11.0 - 5.5, rnd() * 5.6 - 2.8, rnd()];
            let d = [t[0] - o[0], t[1] - o[1], t[2] - o[2]];
            rays += &format!("{} {} {} {} {} {}\n", o[0], o[1], o[2], d[0], d[1], d[2]);
        }
        let opts = [
            "-h-", "-ab", "0", "-dj", "0", "-ds", "0", "-dt", "0", "-dc", "1", "-ss", "0", "-lr",
            "8", "-av", ".02", ".02", ".02", extra, "-ov",
        ];
        let octs = oct.to_string_lossy().into_owned();
        let mut ref_args: Vec<&str> = opts.to_vec();
        ref_args.push(&octs);
        let reference = pipe(&bin.join("rtrace"), &ref_args, rays.as_bytes());
        let mut our_args: Vec<&str> = opts.to_vec();
        our_args.push(scene);
        let ours = pipe(
            Path::new(env!("CARGO_BIN_EXE_rtrace")),
            &our_args,
            rays.as_bytes(),
        );
        let (ours, reference) = (
            String::from_utf8_lossy(&ours),
            String::from_utf8_lossy(&reference),
        );
        assert_eq!(reference.lines().count(), n, "{scene}: reference records");
        let bad = count_mismatches(&ours, &reference, DET_TOL);
        eprintln!("{scene}: {bad} of {n} random rays differ from the reference");
        // 0.5 % or 1e-6 absolute (the deterministic tolerance); a handful of rays
        // may graze an edge of the many coincident box faces, where a last-bit difference
        // of the hit test can flip the hit
        assert!(bad <= n / 500, "{scene}: {bad} of {n} random rays differ");
    }
}
