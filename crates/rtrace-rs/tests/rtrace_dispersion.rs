//! Dielectric dispersion (the Hartmann constant of `dielectric`) against Radiance, on
//! fixtures/scenes/dispersion.rad (two prisms and a ball of glass, Hartmann constants 10, 3
//! and 30, the sun and a small lamp seen through them) and the goldens of
//! scripts/golden-rtrace-disp.sh:
//! - disp_*: the reference 6.0a rtrace/rpict, built without Radiance's DISPERSE, so no
//!   dispersion: our default.
//! - disp_hc_*: the Radiance source tree built with -DDISPERSE: our `-dH+`.
//!
//! Live: random rays against the reference rtrace (RADIANCE_REF_BIN) and, with
//! RADIANCE_DISPERSE_BIN (scripts/build-radiance-disperse.sh), against the DISPERSE build.

mod common;
#[path = "rpict_support.rs"]
mod support;

use common::{count_mismatches, golden_out, repo, run_golden_in, run_rtrace, DET_TOL};
use rad_picture::Picture;
use rtrace_rs::rpict::{parse_args, Command};
use std::path::{Path, PathBuf};

const RAYPATH: &str = ".:fixtures/scenes";
const DIR: &str = "rtrace-disp";

fn records(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .map(|l| {
            l.split_whitespace()
                .filter_map(|w| w.parse().ok())
                .collect()
        })
        .collect()
}

fn luminance(c: &[f64]) -> f64 {
    let w = rad_picture::color::RGB_TO_Y;
    w[0] * c[0] + w[1] * c[1] + w[2] * c[2]
}

/// Records that differ by more than DET_TOL (or 1e-6 absolute) in any channel.
fn differs(a: &[f64], b: &[f64]) -> bool {
    a.iter()
        .zip(b)
        .any(|(p, q)| (p - q).abs() > 1e-6 && (p - q).abs() > DET_TOL * q.abs())
}

/// Changed by a dispersed source: by more than 1e-4 relative (float rounding of the same
/// computation in another build stays below 1e-6 relative, printed to 7 digits) or 1e-6
/// absolute.
fn changed(a: &[f64], b: &[f64]) -> bool {
    a.iter()
        .zip(b)
        .any(|(p, q)| (p - q).abs() > 1e-6 && (p - q).abs() > 1e-4 * q.abs())
}

#[test]
fn dispersing_glass_matches_reference_6_0a_which_does_not_disperse() {
    let (ours, reference) = run_golden_in(DIR, "disp_det", &[], RAYPATH);
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

#[test]
fn dispersing_glass_ray_lengths_match_reference_6_0a() {
    let (ours, reference) = run_golden_in(DIR, "disp_refl", &[], RAYPATH);
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

#[test]
fn irradiance_behind_dispersing_glass_matches_reference_with_and_without_dispersion() {
    // -I: the shadow rays through the glass are never dispersed (Radiance disperses only
    // non-shadow rays leaving the glass), so both builds agree with us
    let (ours, reference) = run_golden_in(DIR, "disp_irr", &[], RAYPATH);
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
    let (ours, _) = run_golden_in(DIR, "disp_irr", &["-dH+"], RAYPATH);
    let disperse_build = golden_out(DIR, "disp_hc_irr");
    assert_eq!(count_mismatches(&ours, &disperse_build, DET_TOL), 0);
}

/// Ours with -dH+ (and without: `ours_plain`) against the DISPERSE build and 6.0a
/// (`plain`): records, records Radiance disperses (changes at all), of those the ones we
/// change, the ones off by more than DET_TOL, undispersed records off, the median and
/// worst luminance error of the dispersed records and their total luminance ratio.
fn dispersed_comparison(
    ours: &str,
    ours_plain: &str,
    disperse_build: &str,
    plain: &str,
) -> DispStats {
    let (a, b, c) = (records(ours), records(disperse_build), records(plain));
    let d = records(ours_plain);
    assert_eq!(a.len(), b.len());
    assert_eq!(b.len(), c.len());
    assert_eq!(c.len(), d.len());
    let mut s = DispStats::default();
    let mut lum_err = Vec::new();
    let (mut sum_ours, mut sum_ref) = (0.0, 0.0);
    for (((x, y), z), w) in a.iter().zip(&b).zip(&c).zip(&d) {
        s.records += 1;
        // the DISPERSE build is otherwise the same code as 6.0a's: where nothing is
        // dispersed its records repeat 6.0a's but for float rounding in the last digit
        if changed(y, z) {
            s.dispersed += 1;
            s.ours_dispersed += changed(x, w) as usize;
            s.dispersed_mismatch += differs(x, y) as usize;
            let (lx, ly) = (luminance(x), luminance(y));
            lum_err.push((lx - ly).abs() / ly.abs().max(1e-30));
            sum_ours += lx;
            sum_ref += ly;
        } else {
            s.plain_mismatch += differs(x, y) as usize;
        }
    }
    lum_err.sort_by(f64::total_cmp);
    s.median_lum_err = lum_err.get(lum_err.len() / 2).copied().unwrap_or(0.0);
    s.worst_lum_err = lum_err.last().copied().unwrap_or(0.0);
    s.total_lum_ratio = if sum_ref > 0.0 {
        sum_ours / sum_ref
    } else {
        1.0
    };
    eprintln!("{s:?}");
    s
}

#[derive(Debug, Default)]
struct DispStats {
    records: usize,
    dispersed: usize,
    ours_dispersed: usize,
    dispersed_mismatch: usize,
    plain_mismatch: usize,
    median_lum_err: f64,
    worst_lum_err: f64,
    total_lum_ratio: f64,
}

#[test]
fn dispersed_sources_match_radiance_disperse_build_up_to_the_cie_table() {
    let (ours, disperse_build) = run_golden_in(DIR, "disp_hc_det", &["-dH+"], RAYPATH);
    let (ours_plain, plain) = run_golden_in(DIR, "disp_det", &[], RAYPATH);
    let s = dispersed_comparison(&ours, &ours_plain, &disperse_build, &plain);
    // the scene's rays are aimed so that the lamp and the sun are dispersed by the prisms
    assert!(s.dispersed >= 40, "{s:?}");
    // every record Radiance does not disperse is the plain refraction, as exact as ever
    assert_eq!(s.plain_mismatch, 0, "{s:?}");
    // we disperse exactly the records Radiance disperses
    assert_eq!(s.ours_dispersed, s.dispersed, "{s:?}");
    // The colours of the bands come from our CIE 1931 table (src/dispersion.rs), which
    // differs from Radiance's in 53 of 120 entries by 1..11 of 255, so many dispersed
    // records differ by more than 0.5 % (measured: 43 of 73; median luminance error
    // 0.04 %, worst 49 % for a band a few nm wide at the end of the spectrum, summed
    // luminance of the dispersed records 0.994 of Radiance's). With Radiance's table
    // substituted the same rays agree to 4e-7 (measured), so these bounds are the
    // table's, with a margin of 2 or more.
    assert!(s.median_lum_err < 0.02, "{s:?}");
    assert!(s.worst_lum_err < 1.0, "{s:?}");
    assert!((s.total_lum_ratio - 1.0).abs() < 0.04, "{s:?}");
}

#[test]
fn dispersion_option_is_parsed_like_a_radiance_switch() {
    for (arg, ok) in [
        ("-dH", true),
        ("-dH+", true),
        ("-dH-", true),
        ("-dHx", false),
    ] {
        let out = run_rtrace(
            &["-h-", arg, "fixtures/scenes/dispersion.rad"],
            b"0 0 0 0 1 0\n",
            RAYPATH,
        );
        assert_eq!(out.status.success(), ok, "{arg}");
    }
}

// ---------------------------------------------------------------------------------------
// rpict

fn render(golden: &str, extra: &[&str]) -> (Picture, Picture) {
    let dir = repo().join("fixtures/golden").join(DIR);
    let cmd = std::fs::read_to_string(dir.join(format!("{golden}.cmd"))).unwrap();
    let field = |k: &str| {
        cmd.lines()
            .find_map(|l| l.strip_prefix(k))
            .unwrap()
            .trim()
            .to_string()
    };
    let mut argv: Vec<String> = field("options:")
        .split_whitespace()
        .map(String::from)
        .collect();
    argv.extend(extra.iter().map(|s| s.to_string()));
    argv.push("scene.oct".into());
    let Ok(Command::Render(o)) = parse_args(&argv) else {
        panic!("{golden}: options do not parse")
    };
    let scene = repo().join(field("scene:")).to_string_lossy().into_owned();
    let ours = support::render_with(&o, &[scene]);
    let reference = Picture::read(&dir.join(format!("{golden}.hdr"))).unwrap();
    (ours, reference)
}

/// Pixels whose largest channel difference exceeds 1 % of the pixel's largest channel
/// (two RGBE roundings of one value differ by < 1 %, see tests/rpict_goldens.rs).
fn pixels_off(ours: &Picture, reference: &Picture) -> usize {
    assert_eq!(
        (ours.width, ours.height),
        (reference.width, reference.height)
    );
    let mut bad = 0;
    for y in 0..ours.height {
        for x in 0..ours.width {
            let (a, b) = (reference.get(x, y), ours.get(x, y));
            let m = a[0].max(a[1]).max(a[2]).max(b[0].max(b[1]).max(b[2])) as f64;
            let d = (0..3)
                .map(|k| (a[k] - b[k]).abs() as f64)
                .fold(0.0, f64::max);
            bad += (d > 0.01 * m + 1e-6) as usize;
        }
    }
    bad
}

#[test]
fn rpict_through_dispersing_prism_matches_reference_6_0a() {
    for golden in ["disp_prism", "disp_wide"] {
        let (ours, reference) = render(golden, &[]);
        let off = pixels_off(&ours, &reference);
        eprintln!(
            "{golden}: {off} of {} pixels off by more than 1 %",
            ours.width * ours.height
        );
        // as tests/rpict_goldens.rs: a pixel's single ray on a sphere's or prism's edge
        // may fall on the other side through float rounding: 0.5 % of the pixels
        assert!(off * 200 <= ours.width * ours.height, "{golden}: {off}");
    }
}

#[test]
fn rpict_dispersed_spectra_match_radiance_disperse_build_up_to_the_cie_table() {
    let (ours, reference) = render("disp_hc_prism", &["-dH+"]);
    let (plain, _) = render("disp_prism", &[]);
    let n = ours.width * ours.height;
    let (mut dispersed, mut off, mut plain_off) = (0, 0, 0);
    let (mut sum_ours, mut sum_ref) = (0.0, 0.0);
    for y in 0..ours.height {
        for x in 0..ours.width {
            let (a, b, p) = (reference.get(x, y), ours.get(x, y), plain.get(x, y));
            let m = a.iter().chain(&p).fold(0f32, |m, &v| m.max(v)) as f64;
            let is_dispersed = (0..3).any(|k| (a[k] - p[k]).abs() as f64 > 0.01 * m + 1e-6);
            let m2 = a.iter().chain(&b).fold(0f32, |m, &v| m.max(v)) as f64;
            let is_off = (0..3).any(|k| (a[k] - b[k]).abs() as f64 > 0.01 * m2 + 1e-6);
            if is_dispersed {
                dispersed += 1;
                off += is_off as usize;
                let l = |c: [f32; 3]| luminance(&[c[0] as f64, c[1] as f64, c[2] as f64]);
                sum_ours += l(b);
                sum_ref += l(a);
            } else {
                plain_off += is_off as usize;
            }
        }
    }
    eprintln!(
        "disp_hc_prism: {dispersed} of {n} pixels dispersed, {off} of them off by more than \
         1 %, {plain_off} undispersed pixels off; dispersed luminance ours/Radiance {:.4}",
        sum_ours / sum_ref
    );
    assert!(dispersed >= 20, "{dispersed}");
    // undispersed pixels: as the 6.0a comparison, 0.5 % of the pixels
    assert!(plain_off * 200 <= n, "{plain_off}");
    // the bands' colours follow our CIE table (see the rtrace test): measured 126 of 268
    // dispersed pixels off by more than 1 %, their summed luminance 0.987 of Radiance's;
    // bound 4 %
    assert!(
        (sum_ours / sum_ref - 1.0).abs() < 0.04,
        "{}",
        sum_ours / sum_ref
    );
}

// ---------------------------------------------------------------------------------------
// live

fn pipe(prog: &Path, args: &[&str], input: &[u8]) -> String {
    String::from_utf8(common::pipe_in(&repo(), Some(RAYPATH), prog, args, input)).unwrap()
}

/// Seeded random rays (seed from RTRACE_DISP_SEED, else the clock): fans through the
/// prisms around the directions of the sources and random rays over the scene.
fn random_rays() -> String {
    let seed: u64 = std::env::var("RTRACE_DISP_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_nanos() as u64)
                .unwrap_or(1)
        });
    eprintln!("dispersion live check: RTRACE_DISP_SEED={seed}");
    let mut lcg = rad_testkit::Lcg(seed);
    let mut rnd = || lcg.unit();
    let mut rays = String::new();
    for i in 0..1500 {
        let (o, d) = if i < 1000 {
            let a = (-8.0 + 4.0 * rnd()).to_radians();
            let z0 = if i % 2 == 0 { 0.0 } else { -2.2 };
            let tilt = (rnd() - 0.5) * 0.02;
            ([0.0, 0.0, z0], [a.sin(), a.cos(), tilt])
        } else {
            (
                [rnd() * 4.0 - 2.0, rnd() * 2.0 - 2.0, rnd() * 2.0 - 1.0],
                [rnd() * 2.0 - 1.0, rnd() * 0.8 + 0.2, rnd() * 1.5 - 1.0],
            )
        };
        rays += &format!("{} {} {} {} {} {}\n", o[0], o[1], o[2], d[0], d[1], d[2]);
    }
    rays
}

const LIVE_OPTS: [&str; 18] = [
    "-h-", "-ab", "0", "-dj", "0", "-ds", "0", "-dt", "0", "-dc", "1", "-ss", "0", "-lr", "8",
    "-lw", "1e-4", "-ov",
];

fn live_run(bin: &Path, rays: &str, ours_extra: &[&str]) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    let oct = dir.path().join("disp.oct");
    let o = pipe(&bin.join("oconv"), &["fixtures/scenes/dispersion.rad"], b"");
    std::fs::write(&oct, o).unwrap();
    let octs = oct.to_string_lossy().into_owned();
    let mut args: Vec<&str> = LIVE_OPTS.to_vec();
    args.push(&octs);
    let reference = pipe(&bin.join("rtrace"), &args, rays.as_bytes());
    let mut ours_args: Vec<&str> = LIVE_OPTS.to_vec();
    ours_args.extend_from_slice(ours_extra);
    ours_args.push("fixtures/scenes/dispersion.rad");
    let ours = pipe(
        Path::new(env!("CARGO_BIN_EXE_rtrace")),
        &ours_args,
        rays.as_bytes(),
    );
    (ours, reference)
}

#[test]
fn random_rays_through_dispersing_glass_match_reference_rtrace_live() {
    let Some(bin) = rad_testkit::reference_bin(
        "random_rays_through_dispersing_glass_match_reference_rtrace_live",
    ) else {
        return;
    };
    let rays = random_rays();
    let (ours, reference) = live_run(&bin, &rays, &[]);
    assert_eq!(reference.lines().count(), 1500);
    assert_eq!(count_mismatches(&ours, &reference, DET_TOL), 0);
}

#[test]
fn random_rays_dispersed_match_radiance_disperse_build_live() {
    let Some(bin) =
        rad_testkit::reference_bin("random_rays_dispersed_match_radiance_disperse_build_live")
    else {
        return;
    };
    let Ok(dbin) = std::env::var("RADIANCE_DISPERSE_BIN") else {
        eprintln!(
            "skipping random_rays_dispersed_match_radiance_disperse_build_live: \
             RADIANCE_DISPERSE_BIN (scripts/build-radiance-disperse.sh) is not set"
        );
        return;
    };
    let rays = random_rays();
    // the DISPERSE build has no oconv: the reference's octree serves both
    let (_, plain) = live_run(&PathBuf::from(&bin), &rays, &[]);
    let dir = tempfile::tempdir().unwrap();
    let oct = dir.path().join("disp.oct");
    let o = pipe(
        &PathBuf::from(&bin).join("oconv"),
        &["fixtures/scenes/dispersion.rad"],
        b"",
    );
    std::fs::write(&oct, o).unwrap();
    let octs = oct.to_string_lossy().into_owned();
    let mut args: Vec<&str> = LIVE_OPTS.to_vec();
    args.push(&octs);
    let disperse_build = pipe(&PathBuf::from(dbin).join("rtrace"), &args, rays.as_bytes());
    let (ours, _) = live_run(&PathBuf::from(&bin), &rays, &["-dH+"]);
    let (ours_plain, _) = live_run(&PathBuf::from(&bin), &rays, &[]);
    let s = dispersed_comparison(&ours, &ours_plain, &disperse_build, &plain);
    assert_eq!(s.plain_mismatch, 0, "{s:?}");
    assert_eq!(s.ours_dispersed, s.dispersed, "{s:?}");
    // the table's bounds of the golden test (a random set has fewer dispersed records)
    assert!(s.median_lum_err < 0.02, "{s:?}");
    assert!((s.total_lum_ratio - 1.0).abs() < 0.04, "{s:?}");
}
