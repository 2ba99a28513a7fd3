//! The study against rendering: a step of the study equals our full rpict render of the same
//! moment, and the reference Radiance (gensky + oconv + rpict) goldens give the same solid
//! angle over 30,000 cd/m2; checkpoints resume to the same maps.

use annual_glare::schedule::Schedule;
use annual_glare::study::{RunOptions, Study, StudyConfig};
use gensky_rs::Site;
use rtrace_rs::rpict::{parse_args, render_picture, Command};
use std::path::PathBuf;

mod common;
use common::{golden_field, step_at, words};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fixture(name: &str) -> String {
    repo()
        .join("fixtures/annual")
        .join(name)
        .to_string_lossy()
        .into_owned()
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

/// The study of the goldens: site -a 40 -o 105 -m 105, rpict's -ab 0 without jitter.
fn config(view_opts: &str, w: usize, h: usize, render: &str) -> StudyConfig {
    let mut cfg = StudyConfig::new(view(view_opts), w, h);
    cfg.site = Site::from_degrees(40.0, 105.0, 105.0);
    let r = words(render);
    let mut i = 0;
    while i < r.len() {
        i += cfg.render.parse_option(&r[i..]).unwrap().unwrap() + 1;
    }
    cfg
}

#[test]
fn study_step_equals_full_render() {
    // A glaring morning (21 March 08:00) rendered two ways by this workspace: the study's
    // re-shading of the stored hits with gensky-rs's sky, and a full rpict-style render of
    // the scene with gensky-rs's sky text, skyenv.rad and the array.
    std::env::set_var("RADIANCE_RS_LIB", repo().join("lib"));
    let vopts = "-vtv -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 50 -vv 50";
    let render = "-ab 0 -dj 0 -ss 0";
    let (w, h) = (48, 48);
    let cfg = config(vopts, w, h, render);
    let step = step_at(&cfg.schedule, 3, 21, 8.0);
    let sky = cfg.sky_at(&step).unwrap();
    let study = Study::new(cfg.clone(), &[vec![fixture("pv_array.rad")]]).unwrap();
    let (rgb, sr) = study.shade_step(0, &step).unwrap();

    let mut params = gensky_rs::SkyParams::at(3, 21, 8.0);
    params.site = cfg.site;
    let dir = tempfile::tempdir().unwrap();
    let skyfile = dir.path().join("sky.rad");
    std::fs::write(&skyfile, params.gensky_text().unwrap()).unwrap();
    let mut argv = words(&format!("{render} -ps 1 -pj 0 {vopts} -x {w} -y {h}"));
    argv.push("scene.oct".into());
    let Command::Render(o) = parse_args(&argv).unwrap() else {
        panic!("not a render")
    };
    let files = vec![
        skyfile.to_string_lossy().into_owned(),
        fixture("skyenv.rad"),
        fixture("pv_array.rad"),
    ];
    let prims = rtrace_rs::scene_input::load_files(&files).unwrap();
    let ren = rtrace_rs::renderer::Renderer::new(
        rtrace_rs::scene::Scene::build(&prims).unwrap(),
        o.render.clone(),
    );
    let pic = render_picture(&ren, None, &o).unwrap();
    assert_eq!((pic.width, pic.height), (w, h));
    assert!(sky.sun_source().is_some());

    let v = &study.variants[0];
    let mut worst = 0.0f64;
    let mut sr_full = 0.0;
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let full = pic.get(x, y);
            let ours = [rgb[i].x as f32, rgb[i].y as f32, rgb[i].z as f32];
            let (lf, lo) = (rad_picture::luminance(full), rad_picture::luminance(ours));
            worst = worst.max((lf - lo).abs() / lf.abs().max(1e-3));
            if v.counted[i] && lf > cfg.threshold {
                sr_full += v.records.solid_angle[i];
            }
        }
    }
    // The same rays and arithmetic; the full render's picture is stored as float RGB, so
    // equal to rounding (1e-6 relative, f32's 24-bit mantissa with margin).
    assert!(worst < 1e-6, "worst relative luminance difference {worst}");
    assert!(sr > 1e-3, "the moment has glare: {sr} sr");
    assert!(
        (sr - sr_full).abs() <= 1e-12,
        "study {sr} sr, full render {sr_full} sr"
    );
}

#[test]
fn study_matches_reference_radiance_goldens() {
    // Goldens of scripts/golden-annual-glare.sh: reference gensky + oconv + rpict -ab 0
    // -dj 0 -ps 1 -pj 0 for moments of the study year. Their solid angle over 30,000 cd/m2
    // (pixels that see a surface, our pixel solid angles) against the study's step.
    let dir = repo().join("fixtures/golden/annual-glare");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let n = e.ok()?.file_name().to_string_lossy().into_owned();
            n.strip_suffix(".cmd").map(String::from)
        })
        .collect();
    names.sort();
    assert!(names.len() >= 5, "goldens missing: {names:?}");
    let mut report = Vec::new();
    for name in &names {
        let cmd = std::fs::read_to_string(dir.join(format!("{name}.cmd"))).unwrap();
        let when = words(&golden_field(&cmd, "when:"));
        let res = words(&golden_field(&cmd, "resolution:"));
        let (w, h): (usize, usize) = (res[1].parse().unwrap(), res[3].parse().unwrap());
        let cfg = config(&golden_field(&cmd, "view:"), w, h, "-ab 0 -dj 0");
        let step = step_at(
            &cfg.schedule,
            when[0].parse().unwrap(),
            when[1].parse().unwrap(),
            when[2].parse().unwrap(),
        );
        let study = Study::new(cfg.clone(), &[vec![fixture("pv_array.rad")]]).unwrap();
        let (_, ours) = study.shade_step(0, &step).unwrap();
        // the study's fast path (only pixels that can reach the threshold are shaded)
        // finds the same pixels as shading all of them: equal sums in the same order
        let ss = cfg.sun_sky(&cfg.sky_at(&step).unwrap());
        let fast: f64 = study
            .step_over(&study.variants[0], &ss, &cfg.sky_at(&step).unwrap())
            .pixels
            .iter()
            .map(|p| p.1)
            .sum();
        assert!(
            (fast - ours).abs() <= 1e-12 * ours,
            "{name}: fast {fast}, full {ours}"
        );
        let pic = rad_picture::Picture::read(&dir.join(format!("{name}.hdr"))).unwrap();
        assert_eq!((pic.width, pic.height), (w, h));
        let v = &study.variants[0];
        let mut reference = 0.0;
        for y in 0..h {
            for x in 0..w {
                let i = y * w + x;
                if v.counted[i] && rad_picture::luminance(pic.get(x, y)) > cfg.threshold {
                    reference += v.records.solid_angle[i];
                }
            }
        }
        let rel = (ours - reference).abs() / reference.max(1e-30);
        report.push(format!(
            "{name}: ours {ours:.6e} sr, reference {reference:.6e} sr, {rel:.4}"
        ));
        // Tolerance: issue 8's criterion for the glare-relevant number, the solid angle of
        // pixels over 30,000 cd/m2 within 3 % of the reference rpict at -ab 0.
        assert!(reference > 0.0, "{name}: no glare in the reference");
        assert!(rel <= 0.03, "{}", report.join("\n"));
    }
    eprintln!("{}", report.join("\n"));
}

#[test]
fn resumed_study_equals_uninterrupted_study() {
    // 21 March at 30-minute steps, 24 x 24: an interrupted run (first half, checkpoint)
    // resumed for the rest gives the same maps as one run, bit for bit (same steps, same
    // order of accumulation).
    let mut cfg = config(
        "-vta -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 180 -vv 180",
        24,
        24,
        "-ab 0 -dj 0 -ss 0",
    );
    cfg.schedule = Schedule::new(30).unwrap();
    let study = Study::new(cfg, &[vec![fixture("pv_array.rad")]]).unwrap();
    let day = 79 * 48;
    let dir = tempfile::tempdir().unwrap();
    let cp = dir.path().join("cp.txt");
    let whole = study
        .run(&RunOptions {
            steps: Some(day..day + 48),
            ..RunOptions::default()
        })
        .unwrap();
    let first = study
        .run(&RunOptions {
            steps: Some(day..day + 24),
            checkpoint: Some(cp.clone()),
            ..RunOptions::default()
        })
        .unwrap();
    let rest = study
        .run(&RunOptions {
            steps: Some(day..day + 48),
            checkpoint: Some(cp.clone()),
            resume: true,
            ..RunOptions::default()
        })
        .unwrap();
    assert_eq!(rest.resumed_from, day + 24);
    assert!(whole.maps[0].total_sr_hours() > 0.0, "the day has glare");
    assert!(first.maps[0].total_sr_hours() <= whole.maps[0].total_sr_hours());
    assert_eq!(
        rest.maps[0].total_sr_hours(),
        whole.maps[0].total_sr_hours()
    );
    assert_eq!(rest.maps[0].temporal_map(), whole.maps[0].temporal_map());
    assert_eq!(
        rest.maps[0].pixel_hours_map(),
        whole.maps[0].pixel_hours_map()
    );
    assert_eq!(
        rest.daylight_steps + first.daylight_steps,
        whole.daylight_steps
    );
    // the run's fast path against shading every pixel at every step of the day
    let mut full = annual_glare::accumulate::GlareMaps::new(&study.config.schedule, 24, 24);
    for i in day..day + 48 {
        let st = study.config.schedule.step(i).unwrap();
        if let Some((rgb, _)) = study.shade_step(0, &st) {
            let over: Vec<(usize, f64)> = study.over_threshold(&study.variants[0], &rgb).collect();
            full.record(&st, over);
        }
    }
    // same pixels, summed in the same order: equal bit for bit
    assert_eq!(full.temporal_map(), whole.maps[0].temporal_map());
    assert_eq!(full.total_sr_hours(), whole.maps[0].total_sr_hours());
    let all = study
        .run(&RunOptions {
            steps: Some(day..day + 48),
            shade_all: true,
            ..RunOptions::default()
        })
        .unwrap();
    assert_eq!(all.maps[0].temporal_map(), whole.maps[0].temporal_map());
    assert_eq!(
        all.maps[0].pixel_hours_map(),
        whole.maps[0].pixel_hours_map()
    );
    // the corneal irradiance of the two paths: the same pixels and luminances, summed in
    // the same order (1e-12 relative for the f32 rounding of the luminance being equal)
    let (a, b) = (
        all.maps[0].peak_irradiance(),
        whole.maps[0].peak_irradiance(),
    );
    assert!((a.0 - b.0).abs() <= 1e-12 * b.0 && b.0 > 0.0, "{a:?} {b:?}");
    // a checkpoint of another study is refused, not mixed in
    let mut other = study.config.clone();
    other.threshold = 10_000.0;
    let study2 = Study {
        config: other,
        variants: study.variants,
    };
    assert!(study2
        .run(&RunOptions {
            steps: Some(day..day + 48),
            checkpoint: Some(cp),
            resume: true,
            ..RunOptions::default()
        })
        .is_err());
}

#[test]
fn live_random_moments_match_reference_rpict() {
    // Live cross-check (skipped without the reference): random moments of the glare
    // season (any day, 06:40-08:50 in 10-minute steps), rendered by the reference gensky +
    // oconv + rpict -ab 0 -dj 0 -ps 1 -pj 0, solid angle over 30,000 cd/m2 against ours.
    let Ok(bin) = std::env::var("RADIANCE_REF_BIN") else {
        eprintln!("live_random_moments_match_reference_rpict: RADIANCE_REF_BIN unset, skipped");
        return;
    };
    let lib = std::env::var("RADIANCE_REF_LIB").unwrap_or_default();
    let seed = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(1);
    eprintln!("live cross-check seed {seed}");
    let mut x = seed | 1;
    let mut next = move |n: u64| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x % n
    };
    let vopts = "-vta -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 180 -vv 180";
    let (w, h) = (96usize, 96usize);
    let cfg = config(vopts, w, h, "-ab 0 -dj 0");
    let study = Study::new(cfg.clone(), &[vec![fixture("pv_array.rad")]]).unwrap();
    let v = &study.variants[0];
    let dir = tempfile::tempdir().unwrap();
    let raypath = format!(".:{lib}");
    // moments with glare in our study of the year, and one daylight moment of any kind
    let year = study.run(&RunOptions::default()).unwrap();
    let m = &year.maps[0];
    let glaring: Vec<usize> = (0..cfg.schedule.len())
        .filter(|&i| m.temporal(i / 144, i % 144) > 0.0)
        .collect();
    let daylit: Vec<usize> = (0..cfg.schedule.len())
        .filter(|&i| m.is_daylight(i / 144, i % 144))
        .collect();
    assert!(!glaring.is_empty());
    let picks = [
        glaring[next(glaring.len() as u64) as usize],
        glaring[next(glaring.len() as u64) as usize],
        glaring[next(glaring.len() as u64) as usize],
        daylit[next(daylit.len() as u64) as usize],
    ];
    for index in picks {
        let step = cfg.schedule.step(index).unwrap();
        let hour = format!("{:.10}", step.hour);
        let (mo, dy) = (step.month.to_string(), step.day.to_string());
        let sky = std::process::Command::new(format!("{bin}/gensky"))
            .args([&mo, &dy, &hour, "-a", "40", "-o", "105", "-m", "105", "+s"])
            .output()
            .unwrap();
        let skyfile = dir.path().join("sky.rad");
        std::fs::write(&skyfile, &sky.stdout).unwrap();
        let oct = std::process::Command::new(format!("{bin}/oconv"))
            .arg(&skyfile)
            .arg(fixture("skyenv.rad"))
            .arg(fixture("pv_array.rad"))
            .env("RAYPATH", &raypath)
            .output()
            .unwrap();
        let octfile = dir.path().join("s.oct");
        std::fs::write(&octfile, &oct.stdout).unwrap();
        let pic = std::process::Command::new(format!("{bin}/rpict"))
            .args(words(&format!(
                "-ab 0 -dj 0 -ps 1 -pj 0 {vopts} -x {w} -y {h}"
            )))
            .arg(&octfile)
            .env("RAYPATH", &raypath)
            .output()
            .unwrap();
        let pic = rad_picture::Picture::from_bytes(&pic.stdout, "rpict output").unwrap();
        let mut reference = 0.0;
        let mut largest_pixel = 0.0f64;
        for y in 0..h {
            for xx in 0..w {
                let i = y * w + xx;
                if v.counted[i] && rad_picture::luminance(pic.get(xx, y)) > cfg.threshold {
                    reference += v.records.solid_angle[i];
                    largest_pixel = largest_pixel.max(v.records.solid_angle[i]);
                }
            }
        }
        let ours = study.shade_step(0, &step).map_or(0.0, |r| r.1) + 0.0;
        eprintln!("{mo}/{dy} {hour}: ours {ours:.6e} sr, reference {reference:.6e} sr");
        // Tolerance: issue 8's 3 % for the solid angle over 30,000 cd/m2; where a moment
        // has only a few such pixels, one pixel crossing the threshold (the reference reads
        // gensky's printed digits, a pixel's luminance may sit on the threshold) is allowed.
        let tol = (0.03 * reference).max(largest_pixel * 1.0001);
        assert!(
            (ours - reference).abs() <= tol,
            "{mo}/{dy} {hour}: ours {ours}, ref {reference}"
        );
    }
}
