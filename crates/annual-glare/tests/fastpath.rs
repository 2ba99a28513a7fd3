//! The fast path against shading every pixel (-allpix): on varied scenes (rough metal,
//! ashik2 in several orientations, a glass facade, a mirror, a patterned surface, the
//! fixture's PV array) and rendering options (-st 0: ashik2 and metal sample their lobes;
//! -dr 0: the mirror makes no virtual suns and its reflection sees the sun itself; -dj:
//! jittered sun samples), the maps of a study are equal bit for bit; and so are those of
//! the compact store (no hits kept, each shaded pixel traced again, -compact).

use annual_glare::study::{RunOptions, Study, StudyConfig};
use gensky_rs::Site;
use std::path::PathBuf;

fn words(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

fn view(opts: &str) -> rad_picture::View {
    let w = words(opts);
    let mut v = rad_picture::View::default();
    let mut i = 0;
    while i < w.len() {
        i += v.parse_option(&w[i..]).unwrap().unwrap();
    }
    v.setup().unwrap();
    v
}

/// A site of metal, ashik2, glass, mirror and a patterned box (coordinates in metres, x
/// east, y north).
const SITE: &str = "
void metal roof_metal 0 0 5 .8 .8 .85 .9 .05
void plastic ground 0 0 5 .2 .2 .2 0 0
void ashik2 pv_east 4 0 1 0 . 0 8 .05 .05 .05 .06 .06 .06 2000 300
void ashik2 pv_iso 4 0 0 1 . 0 8 .04 .04 .04 .3 .3 .3 800 800
void glass facade_glass 0 0 3 .6 .6 .6
void mirror mir 0 0 3 .85 .85 .85
void plastic glossy 0 0 5 .3 .3 .3 .04 .02
void colorfunc tint 4 .5 .9 .7 . 0 0
tint plastic tinted 0 0 5 .6 .6 .6 0 0
ground polygon g 0 0 12 -100 -100 0 100 -100 0 100 100 0 -100 100 0
roof_metal polygon roof 0 0 12 0 0 2 10 0 2 10 6 4.2 0 6 4.2
pv_east polygon pv1 0 0 12 12 0 0.5 12 8 0.5 14 8 1.7 14 0 1.7
pv_iso polygon pv2 0 0 12 -8 -2 0.5 -4 -2 0.5 -4 -5 2 -8 -5 2
facade_glass polygon fac 0 0 12 -2 8 0 -2 14 0 -2 14 6 -2 8 6
mir polygon mp 0 0 12 4 -6 0.2 7 -6 0.2 7 -8 1.8 4 -8 1.8
glossy polygon gl 0 0 12 -6 4 0.1 -3 4 0.1 -3 7 0.1 -6 7 0.1
tinted polygon box 0 0 12 16 10 0 18 10 0 18 10 2 16 10 2
";

/// A study at 20-minute steps; `threshold` lower than the paper's puts more pixels near
/// it, where a bound that was not conservative would show.
fn study(scene: &str, vopts: &str, render: &str, res: usize, threshold: f64) -> Study {
    study_stored(scene, vopts, render, res, threshold, false)
}

/// [`study`] keeping no hits when `compact` (every shaded pixel traced again).
fn study_stored(
    scene: &str,
    vopts: &str,
    render: &str,
    res: usize,
    threshold: f64,
    compact: bool,
) -> Study {
    let mut cfg = StudyConfig::new(view(vopts), res, res);
    cfg.compact = compact;
    cfg.threshold = threshold;
    cfg.site = Site::from_degrees(40.0, 105.0, 105.0);
    cfg.schedule = annual_glare::schedule::Schedule::new(20).unwrap();
    let r = words(render);
    let mut i = 0;
    while i < r.len() {
        i += cfg.render.parse_option(&r[i..]).unwrap().unwrap() + 1;
    }
    Study::new(cfg, &[vec![scene.to_string()]]).unwrap()
}

/// Run days of the year both ways; the maps must be equal bit for bit. Returns the
/// sr-h of those days and how many records the fast path indexed.
fn compare(s: &Study, days: &[usize]) -> (f64, usize) {
    let spd = s.config.schedule.steps_per_day() as usize;
    let mut total = 0.0;
    for &d in days {
        let steps = Some(d * spd..(d + 1) * spd);
        let fast = s
            .run(&RunOptions {
                steps: steps.clone(),
                ..RunOptions::default()
            })
            .unwrap();
        let all = s
            .run(&RunOptions {
                steps,
                shade_all: true,
                ..RunOptions::default()
            })
            .unwrap();
        let (f, a) = (&fast.maps[0], &all.maps[0]);
        assert_eq!(f.temporal_map(), a.temporal_map(), "day {d}: temporal maps");
        assert_eq!(
            f.pixel_hours_map(),
            a.pixel_hours_map(),
            "day {d}: pixel hours"
        );
        assert_eq!(f.total_sr_hours(), a.total_sr_hours(), "day {d}: sr-h");
        assert_eq!(
            f.peak_irradiance(),
            a.peak_irradiance(),
            "day {d}: irradiance"
        );
        assert_eq!(f.hazard_hours(), a.hazard_hours(), "day {d}: hazard");
        total += f.total_sr_hours();
    }
    (total, s.variants[0].fast.indexed())
}

fn site_file() -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("site.rad");
    std::fs::write(&p, SITE).unwrap();
    let s = p.to_string_lossy().into_owned();
    (dir, s)
}

const SITE_VIEW: &str = "-vtv -vp 3 -25 18 -vd 0 1 -0.7 -vu 0 0 1 -vh 80 -vv 70";
/// The 21st of every month.
const DAYS: [usize; 12] = [20, 51, 79, 110, 140, 171, 201, 232, 263, 293, 324, 354];

#[test]
fn site_default_options_fast_equals_allpix() {
    // rpict's defaults: -dr 1, so the mirror makes virtual suns: the variant is shaded in
    // full every step (the fallback must equal -allpix too)
    let (_d, f) = site_file();
    let s = study(&f, SITE_VIEW, "-ab 0", 32, 5000.0);
    let (srh, _) = compare(&s, &DAYS);
    assert!(srh > 0.0, "the site has glare on these days");
}

#[test]
fn site_no_relays_sampled_lobes_fast_equals_allpix() {
    // -dr 0 (no virtual suns: the fast path applies), -st 0 (ashik2 and the rough metal
    // send sampled specular rays: the escaping-ray bound and test), -dj .5 (jittered sun)
    let (_d, f) = site_file();
    for render in [
        "-ab 0 -dr 0",
        "-ab 0 -dr 0 -st 0",
        "-ab 0 -dr 0 -st 0 -dj .5",
    ] {
        let s = study(&f, SITE_VIEW, render, 32, 5000.0);
        assert!(s.variants[0].fast.eligible, "{render}");
        let (srh, indexed) = compare(&s, &DAYS);
        assert!(srh > 0.0, "{render}: the site has glare on these days");
        assert!(indexed > 100, "{render}: {indexed} records indexed");
        assert!(
            !s.variants[0].fast.always.is_empty(),
            "{render}: the patterned box and the glass with ground behind are always shaded"
        );
    }
}

#[test]
fn pv_array_fisheye_and_tilted_views_fast_equals_allpix() {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let pv = repo
        .join("fixtures/annual/pv_array.rad")
        .to_string_lossy()
        .into_owned();
    for vopts in [
        "-vta -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 180 -vv 180",
        "-vtv -vp -20 6.7 10 -vd 1 0 -0.45 -vu 0.2 0 1 -vh 60 -vv 45",
    ] {
        let s = study(&pv, vopts, "-ab 0 -dj 0", 40, 30_000.0);
        assert!(s.variants[0].fast.eligible);
        let (srh, _) = compare(&s, &DAYS);
        assert!(srh > 0.0, "{vopts}: glare on these days");
    }
}

/// The maps of one day as the run gives them (temporal, pixel hours, sr-h, irradiance,
/// hazard), to compare two runs bit for bit.
type DayMaps = (Vec<f64>, Vec<f64>, f64, (f64, f64), [f64; 3]);
fn day_maps(s: &Study, day: usize, shade_all: bool) -> DayMaps {
    let spd = s.config.schedule.steps_per_day() as usize;
    let r = s
        .run(&RunOptions {
            steps: Some(day * spd..(day + 1) * spd),
            shade_all,
            ..RunOptions::default()
        })
        .unwrap();
    let m = &r.maps[0];
    (
        m.temporal_map().to_vec(),
        m.pixel_hours_map().to_vec(),
        m.total_sr_hours(),
        m.peak_irradiance(),
        m.hazard_hours(),
    )
}

#[test]
fn compact_store_equals_stored_hits_and_allpix() {
    let (_d, f) = site_file();
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let pv = repo
        .join("fixtures/annual/pv_array.rad")
        .to_string_lossy()
        .into_owned();
    let cases = [
        // the fallback (virtual suns: every pixel shaded, each traced again)
        (f.as_str(), SITE_VIEW, "-ab 0", 24, 5000.0),
        // the fast path with sampled lobes (escaping rays) and a patterned surface
        (f.as_str(), SITE_VIEW, "-ab 0 -dr 0 -st 0", 32, 5000.0),
        (
            pv.as_str(),
            "-vta -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 180 -vv 180",
            "-ab 0 -dj 0",
            40,
            30_000.0,
        ),
    ];
    for (scene, vopts, render, res, t) in cases {
        let full = study_stored(scene, vopts, render, res, t, false);
        let compact = study_stored(scene, vopts, render, res, t, true);
        assert!(compact.variants[0].compact.is_some() && full.variants[0].compact.is_none());
        assert_eq!(
            compact.variants[0].fast.indexed(),
            full.variants[0].fast.indexed(),
            "{render}: the same index"
        );
        let mut srh = 0.0;
        for d in [79, 171, 354] {
            let a = day_maps(&full, d, true);
            assert!(
                day_maps(&compact, d, false) == a,
                "{render}: day {d}, compact fast path"
            );
            assert!(
                day_maps(&compact, d, true) == a,
                "{render}: day {d}, compact -allpix"
            );
            srh += a.2;
        }
        assert!(srh > 0.0, "{render}: glare on these days");
    }
}

#[test]
fn compact_store_is_chosen_when_the_hits_do_not_fit() {
    // 96 x 96 pixels: 1.69 MB stored, 0.35 MB compact (memory_per_pixel and
    // memory_per_pixel_compact: 192 and 40 bytes a pixel: the hit 144, the index 24 a
    // record, 8 for an escaping ray, 3 for its share of a block, 8 the solid angle, 1 the
    // mask, 4 the year's counts)
    let (_d, f) = site_file();
    let px = 96 * 96;
    assert_eq!(annual_glare::study::memory_per_pixel(1) * px, 1_769_472);
    assert_eq!(
        annual_glare::study::memory_per_pixel_compact(1) * px,
        368_640
    );
    let mut cfg = StudyConfig::new(view(SITE_VIEW), 96, 96);
    cfg.max_memory_mb = 1;
    let s = Study::new(cfg.clone(), &[vec![f.clone()]]).unwrap();
    assert!(s.variants[0].compact.is_some());
    cfg.max_memory_mb = 2;
    let s = Study::new(cfg, &[vec![f]]).unwrap();
    assert!(s.variants[0].compact.is_none());
}
