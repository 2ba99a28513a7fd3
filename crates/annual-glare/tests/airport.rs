//! The airport case study (fixtures/airport): the study's steps against the reference
//! Radiance's per-step renders (goldens of scripts/golden-airport.sh) and against our own
//! full rpict renders at 50 steps of the year; the study file's outputs (group sr-h adding
//! up to the total, monthly maps adding up to the annual map, the study file equal to the
//! same flags, the report's hover in a headless Chromium); bad input refused.

use annual_glare::schedule::Schedule;
use annual_glare::study::{Study, StudyConfig};
use gensky_rs::Site;
use rtrace_rs::rpict::{parse_args, render_picture, Command};
use std::path::{Path, PathBuf};

mod common;
use common::{golden_field, step_at, words};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fixture(name: &str) -> String {
    repo()
        .join("fixtures/airport")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn design() -> Vec<String> {
    [
        "materials.rad",
        "pv_material.rad",
        "site.rad",
        "pv_array.rad",
    ]
    .iter()
    .map(|f| fixture(f))
    .collect()
}

fn config(view_opts: &str, w: usize, h: usize, render: &str) -> StudyConfig {
    let wv = words(view_opts);
    let mut v = rad_picture::View::default();
    let mut i = 0;
    while i < wv.len() {
        i += v.parse_option(&wv[i..]).unwrap().unwrap();
    }
    v.setup().unwrap();
    let mut cfg = StudyConfig::new(v, w, h);
    cfg.site = Site::from_degrees(42.93, 71.44, 75.0);
    let r = words(render);
    let mut i = 0;
    while i < r.len() {
        i += cfg.render.parse_option(&r[i..]).unwrap().unwrap() + 1;
    }
    cfg
}

#[test]
fn airport_matches_reference_radiance_goldens() {
    // Reference gensky + oconv + rpict -ab 0 -dj 0 -ps 1 -pj 0 at eight moments (six
    // mornings of the glare season, four of them glaring in this narrower view, a December
    // morning and a June noon): the solid angle
    // of pixels over 30,000 cd/m2 against the study's step (its fast path).
    let dir = repo().join("fixtures/golden/airport");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let n = e.ok()?.file_name().to_string_lossy().into_owned();
            n.strip_suffix(".cmd").map(String::from)
        })
        .collect();
    names.sort();
    assert_eq!(names.len(), 8, "goldens missing: {names:?}");
    let cmd0 = std::fs::read_to_string(dir.join(format!("{}.cmd", names[0]))).unwrap();
    // rpict fits -x -y to the view's aspect: the study takes the pictures' size
    let pic0 = rad_picture::Picture::read(&dir.join(format!("{}.hdr", names[0]))).unwrap();
    let (w, h) = (pic0.width, pic0.height);
    let mut cfg = config(&golden_field(&cmd0, "view:"), w, h, "-ab 0 -dj 0");
    cfg.schedule = Schedule::new(1).unwrap();
    let study = Study::new(cfg.clone(), &[design()]).unwrap();
    let v = &study.variants[0];
    let mut report = Vec::new();
    let (mut glare, mut none) = (0, 0);
    for name in &names {
        let cmd = std::fs::read_to_string(dir.join(format!("{name}.cmd"))).unwrap();
        assert_eq!(golden_field(&cmd, "view:"), golden_field(&cmd0, "view:"));
        let when = words(&golden_field(&cmd, "when:"));
        let hour: f64 = when[2].parse().unwrap();
        let step = step_at(
            &cfg.schedule,
            when[0].parse().unwrap(),
            when[1].parse().unwrap(),
            (hour * 60.0).round() / 60.0,
        );
        let sky = cfg.sky_at(&step).unwrap();
        let ours = study.step_over(v, &cfg.sun_sky(&sky), &sky).solid_angle();
        let pic = rad_picture::Picture::read(&dir.join(format!("{name}.hdr"))).unwrap();
        assert_eq!((pic.width, pic.height), (w, h));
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
            "{name}: ours {ours:.4e} sr, reference {reference:.4e} sr, {rel:.4}"
        ));
        if reference > 0.0 {
            glare += 1;
            // issue 8's criterion for the glare-relevant number: within 3 % of the
            // reference rpict at -ab 0
            assert!(rel <= 0.03, "{}", report.join("\n"));
        } else {
            none += 1;
            assert_eq!(ours, 0.0, "{}", report.join("\n"));
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(glare >= 4 && none >= 2, "{}", report.join("\n"));
}

#[test]
fn airport_fast_path_matches_full_rpict_renders_at_50_steps() {
    // 50 moments spread over the year (half of them mornings of the glare season): the
    // study's fast path against our own full rpict render (gensky-rs sky text + skyenv.rad
    // + the scene, -ab 0 -ps 1 -pj 0). Tolerance: 3 % where the solid angle is over 1e-4
    // sr (the issue's), and glare at the same steps.
    std::env::set_var("RADIANCE_RS_LIB", repo().join("lib"));
    let vopts = "-vtv -vp -150 5 41.6 -vd 1 0 -0.16 -vu 0 0 1 -vh 70 -vv 35";
    let render = "-ab 0 -dj 0";
    let dir = tempfile::tempdir().unwrap();
    let mut argv = words(&format!("{render} -ps 1 -pj 0 {vopts} -x 96 -y 48"));
    argv.push("scene.oct".into());
    let Command::Render(o) = parse_args(&argv).unwrap() else {
        panic!("not a render")
    };
    let base = rtrace_rs::scene_input::load_files(
        &std::iter::once(fixture("skyenv.rad"))
            .chain(design())
            .collect::<Vec<_>>(),
    )
    .unwrap();
    let site = Site::from_degrees(42.93, 71.44, 75.0);
    let render_at = |month: u32, day: u32, hour: f64| {
        let mut params = gensky_rs::SkyParams::at(month as i32, day as i32, hour);
        params.site = site;
        let skyfile = dir.path().join("sky.rad");
        std::fs::write(&skyfile, params.gensky_text().unwrap()).unwrap();
        let mut prims =
            rtrace_rs::scene_input::load_files(&[skyfile.to_string_lossy().into_owned()]).unwrap();
        prims.extend(base.iter().cloned());
        let ren = rtrace_rs::renderer::Renderer::new(
            rtrace_rs::scene::Scene::build(&prims).unwrap(),
            o.render.clone(),
        );
        render_picture(&ren, None, &o).unwrap()
    };
    // rpict fits -x 96 -y 48 to the view's aspect: the study takes the picture's size
    let pic0 = render_at(3, 1, 7.0);
    let (w, h) = (pic0.width, pic0.height);
    let mut cfg = config(vopts, w, h, render);
    cfg.schedule = Schedule::new(10).unwrap();
    let study = Study::new(cfg.clone(), &[design()]).unwrap();
    let v = &study.variants[0];
    let (mut n, mut glare) = (0, 0);
    let mut report = Vec::new();
    for i in 0..50u32 {
        // days 45..290 for the mornings (mid-February to mid-October), the rest anywhere
        let (day, hour) = if i % 2 == 0 {
            (45 + i * 5, 5.5 + f64::from(i % 7) * 1.0 / 3.0)
        } else {
            (i * 7 + 2, 7.0 + f64::from(i % 11))
        };
        let st = cfg
            .schedule
            .step(day as usize * 144 + (hour * 6.0).round() as usize)
            .unwrap();
        let Some(sky) = cfg.sky_at(&st) else {
            continue;
        };
        n += 1;
        let ours = study.step_over(v, &cfg.sun_sky(&sky), &sky).solid_angle();
        let pic = render_at(st.month, st.day, st.hour);
        let mut full = 0.0;
        for y in 0..h {
            for x in 0..w {
                let k = y * w + x;
                if v.counted[k] && rad_picture::luminance(pic.get(x, y)) > cfg.threshold {
                    full += v.records.solid_angle[k];
                }
            }
        }
        report.push(format!(
            "{:02}-{:02} {:.2}: fast {ours:.4e}, full {full:.4e}",
            st.month, st.day, st.hour
        ));
        assert_eq!(ours > 0.0, full > 0.0, "{}", report.join("\n"));
        if full > 1e-4 {
            glare += 1;
            assert!((ours - full).abs() <= 0.03 * full, "{}", report.join("\n"));
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(
        n >= 40 && glare >= 5,
        "{n} daylight, {glare} glare\n{}",
        report.join("\n")
    );
}

// ---- the command line and the study file ------------------------------------------------

fn run(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_annual-glare"))
        .args(args)
        .output()
        .unwrap()
}

/// A coarse airport study: a perspective at the array, 48 x 24, hourly, two variants.
fn study_toml(dir: &Path, extra: &str) -> PathBuf {
    let f = |n: &str| fixture(n).replace('\\', "/");
    let text = format!(
        r#"name = "airport test"
resolution = [48, 24]
step_minutes = 60
threshold = 30000
render = "-ab 0"
scene = ["{}", "{}"]
[site]
latitude = 42.93
longitude = 71.44
meridian = 75
[views.tower]
options = "-vtv -vp -150 5 41.6 -vd 1 0 -0.16 -vu 0 0 1 -vh 70 -vv 35"
[[variants]]
name = "design"
files = ["{}", "{}"]
[[variants]]
name = "rotated_east"
files = ["{}", "{}"]
[[groups]]
name = "A"
pattern = "A?.*"
[[groups]]
name = "B"
pattern = "B?.*"
[[groups]]
name = "C"
pattern = "C?.*"
{extra}"#,
        f("materials.rad"),
        f("site.rad"),
        f("pv_material.rad"),
        f("pv_array.rad"),
        f("pv_material.rad"),
        f("pv_array_east.rad"),
    );
    let p = dir.join("study.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn csv_rows(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

#[test]
fn study_file_outputs_add_up_and_equal_the_flags() {
    let d = tempfile::tempdir().unwrap();
    let toml = study_toml(d.path(), "");
    let out = d.path().join("out");
    let o = run(&[toml.to_str().unwrap(), "-out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let vs = json["variants"].as_array().unwrap();
    assert_eq!(vs.len(), 2);
    let total = vs[0]["sr_hours"].as_f64().unwrap();
    assert!(total > 0.0, "the design glares");
    // the paper's rotated array: no glare at the tower
    assert_eq!(vs[1]["sr_hours"].as_f64().unwrap(), 0.0);
    // the groups' sr-h (with "ungrouped") add up to the total: the same products summed in
    // another order (1e-9 relative), the CSV printing shortest round-trip digits
    let groups = csv_rows(&out.join("design_groups.csv"));
    assert_eq!(groups.len(), 12 * 4);
    let sum: f64 = groups.iter().map(|r| r[3].parse::<f64>().unwrap()).sum();
    assert!((sum - total).abs() <= 1e-9 * total, "{sum} {total}");
    // the monthly maps add up to the annual map: each RGBE value keeps 8 bits of mantissa,
    // so sums of 12 rounded values and the rounded annual value agree within 1 %
    let annual = rad_picture::Picture::read(&out.join("design_hours.hdr")).unwrap();
    let months: Vec<rad_picture::Picture> = (1..=12)
        .map(|m| rad_picture::Picture::read(&out.join(format!("design_hours_{m:02}.hdr"))).unwrap())
        .collect();
    let mut lit = 0;
    for y in 0..24 {
        for x in 0..48 {
            let a = f64::from(annual.get(x, y)[0]);
            let s: f64 = months.iter().map(|p| f64::from(p.get(x, y)[0])).sum();
            assert!(
                (a - s).abs() <= 0.01 * a.max(1e-9),
                "pixel {x},{y}: {a} vs {s}"
            );
            lit += usize::from(a > 0.0);
        }
    }
    assert!(lit > 0);
    // one steps row per daylight step, with the exact header; glare rows carry Ho's numbers
    let steps = std::fs::read_to_string(out.join("design_steps.csv")).unwrap();
    assert_eq!(
        steps.lines().next().unwrap(),
        annual_glare::products::STEPS_HEADER
    );
    let rows = csv_rows(&out.join("design_steps.csv"));
    let daylight = vs[0]["glare_hours"].as_f64().unwrap();
    assert!(daylight > 0.0);
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    let ds: usize = summary
        .lines()
        .find_map(|l| l.strip_prefix("daylight_steps_run\t"))
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(rows.len(), ds);
    let srh: f64 = rows.iter().map(|r| r[6].parse::<f64>().unwrap()).sum();
    // hourly steps: the sr of the rows summed is the sr-h (1e-9 relative, as above)
    assert!((srh - total).abs() <= 1e-9 * total, "{srh} {total}");
    for r in rows.iter().filter(|r| r[6].parse::<f64>().unwrap() > 0.0) {
        let (om, ec, er, sub): (f64, f64, f64, f64) = (
            r[6].parse().unwrap(),
            r[9].parse().unwrap(),
            r[10].parse().unwrap(),
            r[11].parse().unwrap(),
        );
        let (s2, _, e2) = evalglare_rs::reflected::ho_retinal(om, ec);
        // the CSV rounds to 4 and 5 decimals
        assert!(
            (s2 - sub).abs() < 1e-5 && (e2 - er).abs() < 1e-3 * e2.max(1.0),
            "{r:?}"
        );
        assert!(r[12] != "none");
    }
    // the report is there, self-contained
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("data:image/png;base64,") && !html.contains("src=\"http"));
    // the checkpoint of a complete run is removed (a rerun into the directory is allowed)
    assert!(!out.join("checkpoint.txt").exists());

    // the same study by flags alone: identical temporal maps
    let out2 = d.path().join("flags");
    let mut args: Vec<String> = words(
        "-vtv -vp -150 5 41.6 -vd 1 0 -0.16 -vu 0 0 1 -vh 70 -vv 35 -x 48 -y 24 -step 60 -t 30000 -ab 0 -a 42.93 -o 71.44 -m 75 +s",
    );
    args.extend(["-out".into(), out2.to_string_lossy().into_owned()]);
    args.extend(design());
    let a: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    let o = run(&a);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(out.join("design_temporal.csv")).unwrap(),
        std::fs::read(out2.join("design_temporal.csv")).unwrap()
    );
    assert_eq!(
        std::fs::read(out.join("design_steps.csv")).unwrap(),
        std::fs::read(out2.join("design_steps.csv")).unwrap()
    );
    // command-line options override the file: -step 120 halves the daylight steps (+-1 %)
    let out3 = d.path().join("override");
    let o = run(&[
        toml.to_str().unwrap(),
        "-step",
        "120",
        "-out",
        out3.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s3 = std::fs::read_to_string(out3.join("summary.txt")).unwrap();
    let ds3: usize = s3
        .lines()
        .find_map(|l| l.strip_prefix("daylight_steps_run\t"))
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (ds3 as f64 - ds as f64 / 2.0).abs() <= 0.01 * ds as f64,
        "{ds3} {ds}"
    );
}

#[test]
fn bad_study_input_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let refuse = |args: &[&str], what: &str| {
        let o = run(args);
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(!o.status.success(), "{args:?} accepted: {err}");
        assert!(err.starts_with("annual-glare: fatal - "), "{args:?}: {err}");
        assert!(err.contains(what), "{args:?}: {err}");
        // nothing that looks complete
        err
    };
    let scene = design();
    // a latitude outside -90..90
    let mut a = vec!["-a", "95", "-x", "8", "-y", "8"];
    a.extend(scene.iter().map(|s| s.as_str()));
    refuse(&a, "latitude 95");
    // an unknown key, a wrong type: the file and line
    let t = p.join("bad.toml");
    std::fs::write(&t, "name = \"x\"\nresolution = [8, 8]\nthreshhold = 3\n").unwrap();
    refuse(&[t.to_str().unwrap()], "bad.toml:3:");
    std::fs::write(&t, "name = \"x\"\nstep_minutes = \"ten\"\n").unwrap();
    refuse(&[t.to_str().unwrap()], "bad.toml:2:");
    // a missing scene file
    std::fs::write(&t, "name = \"x\"\n\nscene = [\"nope.rad\"]\n").unwrap();
    refuse(
        &[t.to_str().unwrap()],
        "bad.toml:3: scene file nope.rad not found",
    );
    // two variants with one name
    let dup = study_toml(p, "[[variants]]\nname = \"design\"\n");
    refuse(&[dup.to_str().unwrap()], "two variants named 'design'");
    // a view that sees no reflector (looking up at the sky), before the year runs
    let out = p.join("o1");
    let t0 = std::time::Instant::now();
    let mut a = vec![
        "-vtv", "-vp", "-150", "5", "41.6", "-vd", "-1", "0", "-0.2", "-vh", "40", "-vv", "20",
        "-x", "16", "-y", "16", "-out",
    ];
    let outs = out.to_string_lossy().into_owned();
    a.push(&outs);
    a.extend(scene.iter().map(|s| s.as_str()));
    refuse(&a, "sees no reflector");
    assert!(t0.elapsed().as_secs_f64() < 30.0);
    assert!(!out.join("summary.txt").exists());
    // an -out directory that holds another study's checkpoint
    let other = p.join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(
        other.join("checkpoint.txt"),
        "annual-glare checkpoint 1\nview=elsewhere\nnext 5\nvariants 1\n",
    )
    .unwrap();
    let good = study_toml(p, "");
    refuse(
        &[good.to_str().unwrap(), "-out", other.to_str().unwrap()],
        "another study",
    );
    refuse(
        &[
            good.to_str().unwrap(),
            "-out",
            other.to_str().unwrap(),
            "-resume",
        ],
        "another study",
    );
    // a group pattern that matches nothing: a warning naming it (the run goes on)
    let warn = study_toml(p, "[[groups]]\nname = \"D9\"\npattern = \"D9.*\"\n");
    let o = run(&[
        warn.to_str().unwrap(),
        "-step",
        "720",
        "-out",
        p.join("w").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("warning") && err.contains("'D9'"), "{err}");
}

/// A Chromium to test the report in: $CHROMIUM, or chromium / chromium-browser on PATH.
fn chromium() -> Option<PathBuf> {
    if let Ok(c) = std::env::var("CHROMIUM") {
        return Some(PathBuf::from(c));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| [d.join("chromium"), d.join("chromium-browser")])
        .find(|p| p.is_file())
}

#[test]
fn report_loads_and_hovers_in_headless_chromium() {
    let Some(browser) = chromium() else {
        eprintln!("skipped: no chromium on PATH (apt-get install chromium, or set CHROMIUM)");
        return;
    };
    let d = tempfile::tempdir().unwrap();
    let toml = study_toml(d.path(), "");
    let out = d.path().join("out");
    let o = run(&[toml.to_str().unwrap(), "-out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // a known glare step: the first cell over zero in the design's temporal CSV
    let csv = std::fs::read_to_string(out.join("design_temporal.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (day, col, value) = lines
        .enumerate()
        .find_map(|(day, l)| {
            let f: Vec<&str> = l.split(',').collect();
            (3..f.len()).find_map(|c| {
                let v: f64 = f[c].parse().ok()?;
                (v > 0.0).then_some((day, c, v))
            })
        })
        .expect("the design glares");
    let (month, mday) = annual_glare::schedule::month_day(day as u32);
    let lay = annual_glare::plot::temporal_layout(24);
    let step = col - 3;
    let px = lay.left as f64 + (day as f64 + 0.5) * lay.day_px as f64;
    let py = (lay.top + lay.height) as f64 - (step as f64 + 0.5) * lay.step_px as f64;
    let profile = tempfile::tempdir().unwrap();
    let url = format!(
        "file://{}#hover=0,{px},{py}",
        out.join("report.html").display()
    );
    let o = std::process::Command::new(&browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            &format!("--user-data-dir={}", profile.path().display()),
            "--dump-dom",
            &url,
        ])
        .output();
    let Ok(o) = o else {
        eprintln!("skipped: {} does not start", browser.display());
        return;
    };
    let dom = String::from_utf8_lossy(&o.stdout);
    assert!(
        dom.contains("data-ready=\"1\""),
        "the script did not finish: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!dom.contains("data-errors"), "script errors");
    let tip = dom
        .split("id=\"tip\"")
        .nth(1)
        .and_then(|t| t.split_once('>'))
        .and_then(|(_, t)| t.split_once("</div>"))
        .map(|(t, _)| t.to_string())
        .expect("no tooltip");
    let months = [
        "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
    ];
    let want = format!(
        "design: {mday} {} {} standard time, ",
        months[month as usize - 1],
        head[col]
    );
    assert!(
        tip.starts_with(&want),
        "tooltip '{tip}', expected '{want}...'"
    );
    let shown: f64 = tip[want.len()..].trim_end_matches(" sr").parse().unwrap();
    // the page holds 4 significant digits and shows 4: 5e-4 relative
    assert!((shown - value).abs() <= 5e-4 * value, "{shown} {value}");
}
