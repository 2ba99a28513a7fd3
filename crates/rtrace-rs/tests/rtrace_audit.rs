//! rtrace against the reference Radiance 6.0a rtrace on the scenes of fixtures/scenes-audit
//! (the goldens of scripts/golden-rtrace-audit.sh, each with its exact command in a .cmd
//! file): coincident surfaces (rayreject()), BRTDfunc with specular transmission as a
//! transparent material (istransp()), mesh vertex normals under transmitting materials
//! (usesPhongSmoothing()), ray contributions in a medium (raycontrib()) and mist that
//! names light sources (srcscatter()).

mod common;

use common::{count_mismatches, mean_se, record_colors, repo, run_golden_in, DET_TOL};

/// RAYPATH for our rtrace: the audit scenes (stripes.cal), the mat2 scenes (the mist
/// scene's files), fixtures/scenes for Radiance's rayinit.cal, then the repository's lib.
fn raypath() -> String {
    format!(
        ".:fixtures/scenes-audit:fixtures/scenes-mat2:fixtures/scenes:{}",
        repo().join("lib").display()
    )
}

fn run_golden(name: &str) -> (String, String) {
    run_golden_in("rtrace-audit", name, &[], &raypath())
}

/// Mean and standard error of each colour component over consecutive groups of `n`
/// records.
fn group_stats(out: &str, n: usize) -> Vec<[(f64, f64); 3]> {
    let rows = record_colors(out);
    assert_eq!(rows.len() % n, 0, "records in whole groups of {n}");
    rows.chunks(n)
        .map(|g| std::array::from_fn(|c| mean_se(g.iter().map(|r| r[c]))))
        .collect()
}

/// Groups of `n` repeated rays whose mean values differ by more than `rel` of the
/// reference's (or 1e-6) and by more than `nse` combined standard errors (the two
/// estimates are independent random samples; `nse` 0 leaves only the relative test).
fn count_group_mismatches(ours: &str, reference: &str, n: usize, rel: f64, nse: f64) -> usize {
    let (a, b) = (group_stats(reference, n), group_stats(ours, n));
    assert_eq!(a.len(), b.len(), "group count");
    let mut bad = 0;
    for (g, (x, y)) in a.iter().zip(&b).enumerate() {
        let off = (0..3).any(|c| {
            let ((p, sp), (q, sq)) = (x[c], y[c]);
            let d = (p - q).abs();
            d > 1e-6 && d > rel * p.abs() && d > nse * (sp * sp + sq * sq).sqrt()
        });
        if off {
            bad += 1;
            eprintln!("group {g}: reference {x:?}\n         ours      {y:?}");
        }
    }
    bad
}

/// Coincident polygons, a ring, sphere and bubble, cylinder and tube, cone and cup with
/// different materials, from both sides: 6.0a's rayreject() lets an opaque surface beat
/// a transparent one, then a front-side hit beat a back-side one, then the later
/// modifier win (27 of the 60 records differed while only the last rule was applied).
/// Deterministic settings: issue 7's 0.5 % tolerance, the modifier names equal.
#[test]
fn coincident_surfaces_tie_break_matches_reference_radiance() {
    let (ours, reference) = run_golden("coincide_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// rtrace -i through BRTDfunc panes: one with specular transmission is transparent to
/// 6.0a's irradiance hack (raytirrad()) and passes the ray on to the floor, as does one
/// with only its green transmission expression non-zero; only the one whose three are
/// all "0" is opaque (6 of 15 records differed before). Deterministic: 0.5 %.
#[test]
fn transmitting_brtdfunc_is_transparent_to_irradiance_as_in_reference_radiance() {
    let (ours, reference) = run_golden("brtd_irrad");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
    let (ours, reference) = run_golden("brtd_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// Ambient rays (-ab 1, random directions) at mirrors whose alternate material is a
/// BRTDfunc: 6.0a's m_mirror hands them to the alternate only when it is transparent.
/// The means of 200 repeats of each of 8 floor points: the four groups in front of the
/// transmitting alternate were 1.4 to 2.1 % low before; the four in front of the opaque
/// one agree within 0.02 %, so 0.5 % (25 times that) separates the two.
#[test]
fn mirror_with_transmitting_brtdfunc_alternate_matches_reference_radiance() {
    let (ours, reference) = run_golden("brtd_mirralt");
    assert_eq!(
        count_group_mismatches(&ours, &reference, 200, 0.005, 0.0),
        0
    );
}

/// A mesh with vertex normals (smooth.rtm) under trans, trans2, glass and BRTDfunc over a
/// striped floor: the interpolated-normal perturbation bends the transmitted rays, as
/// 6.0a's usesPhongSmoothing() is false for a modifier not named "Phong"; the copy under
/// a texfunc named "Phong" sees straight through. Deterministic: 0.5 %.
#[test]
fn mesh_normals_under_transmitting_materials_match_reference_radiance() {
    let (ours, reference) = run_golden("meshphong_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// The same copies of smooth.rtm with its vertex normals reversed (against the
/// triangles' own normals, which 6.0a's raynormal() then mirrors about the surface):
/// values and perturbed normals (-ovn). Deterministic: 0.5 %.
#[test]
fn reversed_mesh_normals_match_reference_radiance() {
    let (ours, reference) = run_golden("meshflip_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// A void mesh whose triangles take the mesh's own materials (obj2mesh -a): 6.0a's
/// usesPhongSmoothing() looks at the name of that material, so the half under a trans
/// named "Phong" sees straight through and the other half (the same trans under another
/// name) bends its transmitted rays (renaming the first changes its records by up to
/// 15 %). Deterministic: 0.5 %, the material names equal.
#[test]
fn mesh_materials_named_phong_match_reference_radiance() {
    let (ours, reference) = run_golden("meshpseudo_det");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// -oV and -oW with a medium (-me): 6.0a's raycontrib() includes the extinction along the
/// primary ray (all 80 records differed when -oW printed the bare coefficient 1).
/// Deterministic: 0.5 %.
#[test]
fn ray_contributions_in_a_medium_match_reference_radiance() {
    let (ours, reference) = run_golden("mist_contrib");
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

/// Mist naming a light, a glow (whose samples beyond its radius srcskip() drops) and the
/// sun, seen through, from inside and into the lamp, with up to 16 in-scattering samples
/// per ray (-ms .1) and a global medium: the means of 300 repeats of each of 10 rays
/// within issue 7's 2 % for random sampling (the reference's own standard errors are at
/// most 0.6 %). Before, rtrace refused a mist with light sources.
#[test]
fn mist_source_in_scattering_matches_reference_radiance() {
    let (ours, reference) = run_golden("mistsrc_ms01");
    assert_eq!(count_group_mismatches(&ours, &reference, 300, 0.02, 0.0), 0);
}

/// The same with one random sample per ray (-ms 0): the group means scatter by up to 9 %
/// (standard error of the reference's mean), so a group counts as off only beyond 2 %
/// and 4 combined standard errors.
#[test]
fn mist_source_in_scattering_one_sample_matches_reference_radiance() {
    let (ours, reference) = run_golden("mistsrc_ms0");
    assert_eq!(count_group_mismatches(&ours, &reference, 300, 0.02, 4.0), 0);
}

/// Our distinct warnings on golden `name`'s scene and options (for `rays`) against the
/// reference's, kept in the golden's .err file, word for word.
fn assert_warnings_match(name: &str, rays: &[u8]) {
    let g = common::golden_cmd("rtrace-audit", name);
    let mut args = g.opts.clone();
    args.extend(g.scenes.iter().cloned());
    let out = common::run_rtrace(&args, rays, &raypath());
    assert!(out.status.success());
    let mut ours: Vec<String> = String::from_utf8_lossy(&out.stderr)
        .lines()
        .map(String::from)
        .collect();
    ours.sort();
    ours.dedup();
    let path = repo().join(format!("fixtures/golden/rtrace-audit/{name}.err"));
    let reference = std::fs::read_to_string(path).unwrap();
    let reference: Vec<String> = reference.lines().map(String::from).collect();
    assert_eq!(ours, reference, "{name}");
}

/// The reference's warning for a mist source name that matches no light source.
#[test]
fn mist_with_unknown_source_warns_as_reference_radiance() {
    // one ray is enough for the warnings
    assert_warnings_match("mistsrc_ms01", b"0 0 -5 0 0 1\n");
}

/// A mist naming a light seen in a mirror ("mir>lamp"): with the virtual source
/// pretest (-dp 512) a pretest ray meets the mist before the virtual source exists, so
/// 6.0a finds no such source (and says so) and the mist scatters no light; without it
/// (-dp 0) the relayed light scatters. The means of 300 repeats of each of 4 rays within
/// 2 % (the reference's standard errors are below 0.1 %); with -dp 512 the relayed
/// light would have added 245 % and 390 % to the first two.
#[test]
fn mist_naming_a_relayed_source_matches_reference_radiance() {
    for name in ["mistrelay_dp512", "mistrelay_dp0"] {
        let (ours, reference) = run_golden(name);
        assert_eq!(
            count_group_mismatches(&ours, &reference, 300, 0.02, 0.0),
            0,
            "{name}"
        );
        let g = common::golden_cmd("rtrace-audit", name);
        let rays = std::fs::read(repo().join(&g.rays)).unwrap();
        assert_warnings_match(name, &rays);
    }
}

/// A mist naming a spotlight (whose cone srcray() tests) and an illum window, through,
/// beside and outside the beam: the means of 300 repeats of each of 5 rays within 2 %
/// (the reference's standard errors are at most 0.35 %).
#[test]
fn mist_naming_a_spotlight_and_an_illum_matches_reference_radiance() {
    let (ours, reference) = run_golden("mistspot");
    assert_eq!(count_group_mismatches(&ours, &reference, 300, 0.02, 0.0), 0);
}
