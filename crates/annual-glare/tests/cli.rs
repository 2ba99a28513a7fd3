//! The annual-glare binary: its result files, the remediation comparison, and refusals of
//! bad input with Radiance's `progname: fatal - message` and a non-zero exit.

use std::path::PathBuf;
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scene(name: &str) -> String {
    repo()
        .join("fixtures/annual")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

const VIEW: &str = "-vta -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 180 -vv 180";

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_annual-glare"))
        .args(args)
        .output()
        .unwrap()
}

fn field(summary: &str, section: &str, key: &str) -> String {
    let start = summary.find(&format!("[{section}]")).unwrap();
    summary[start..]
        .lines()
        .find_map(|l| l.strip_prefix(&format!("{key}\t")))
        .unwrap_or_else(|| panic!("no {key} in [{section}]"))
        .to_string()
}

#[test]
fn year_with_comparison_writes_maps_and_summary() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().to_string_lossy().into_owned();
    let mut args: Vec<&str> = VIEW.split_whitespace().collect();
    let (design, option) = (scene("pv_array.rad"), scene("pv_array_ar.rad"));
    args.extend([
        "-x", "32", "-y", "32", "-a", "40", "-o", "105", "-m", "105", "-step", "60", "-out", &dir,
        "-compare", &option, &design,
    ]);
    let o = run(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = std::fs::read_to_string(out.path().join("summary.txt")).unwrap();
    let base: f64 = field(&summary, "design", "sr_hours").parse().unwrap();
    let ar: f64 = field(&summary, "option", "sr_hours").parse().unwrap();
    assert!(base > 0.0 && ar > 0.0 && ar < base, "{summary}");
    // relative_reduction is printed as 1 - option/design to 4 decimals
    let r: f64 = field(&summary, "comparison", "relative_reduction")
        .split('\t')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((r - (1.0 - ar / base)).abs() < 1e-4, "{r}");
    // the 8760 hours of the year split into daylight and night: gensky's sun is up about
    // half of them (4,380 +- 2 % at latitude 40, from day lengths of 9.2 to 15.0 h)
    let day: f64 = field(&summary, "design", "daylight_steps").parse().unwrap();
    assert!((day - 4380.0).abs() < 0.02 * 4380.0, "{day}");
    // the CSV: a header and 365 rows of 3 + 24 fields; the spatial picture: 32 x 32 pixels
    // of hours, none more than the year's glare hours (a pixel glares only in glare steps)
    let csv = std::fs::read_to_string(out.path().join("design_temporal.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 366);
    assert!(lines.iter().all(|l| l.split(',').count() == 27));
    let pic = rad_picture::Picture::read(&out.path().join("design_hours.hdr")).unwrap();
    assert_eq!((pic.width, pic.height), (32, 32));
    let hours: f64 = field(&summary, "design", "glare_hours").parse().unwrap();
    let max = (0..32 * 32)
        .map(|i| pic.get(i % 32, i / 32)[0] as f64)
        .fold(0.0, f64::max);
    // RGBE keeps 8 bits of mantissa: 1 % tolerance
    assert!(max > 0.0 && max <= hours * 1.01, "{max} {hours}");
    for f in [
        "design_temporal.png",
        "design_hours.png",
        "option_temporal.png",
    ] {
        let img = image::open(out.path().join(f)).unwrap();
        assert!(img.width() > 300 && img.height() > 300, "{f}");
    }
}

#[test]
fn bad_input_is_refused() {
    let design = scene("pv_array.rad");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["-step", "7", &design], "7 minutes"),
        (vec!["-x", "0", &design], "resolution"),
        (vec!["-t", "-5", &design], "threshold"),
        (vec!["-bogus", &design], "unknown option"),
        (vec!["-x", "32"], "no scene"),
        (vec!["/nonexistent/scene.rad"], "nonexistent"),
        (
            vec![
                "-x",
                "8",
                "-y",
                "8",
                "-mask",
                "/nonexistent/mask.hdr",
                &design,
            ],
            "mask",
        ),
        (vec!["-vh"], "-vh"),
    ];
    for (args, what) in cases {
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} accepted");
        assert!(err.starts_with("annual-glare: fatal - "), "{args:?}: {err}");
        assert!(err.contains(what), "{args:?}: {err}");
    }
}

/// A whole-year .wea: 8,760 hourly records at the hours' middles, `direct` and `diffuse`
/// W/m2 wherever gensky-like daylight could be (06:30 to 17:30), zero at night.
fn wea_year(direct: u32, diffuse: u32) -> String {
    let mut s = String::from(
        "place test\nlatitude 40\nlongitude 105\ntime_zone 105\nsite_elevation 0\nweather_data_file_units 1\n",
    );
    let days = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    for (m, &n) in days.iter().enumerate() {
        for d in 1..=n {
            for h in 0..24 {
                let lit = (6..18).contains(&h);
                let (a, b) = if lit { (direct, diffuse) } else { (0, 0) };
                s.push_str(&format!("{} {d} {h}.500 {a} {b}\n", m + 1));
            }
        }
    }
    s
}

#[test]
fn weather_year_beside_the_clear_year() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().to_string_lossy().into_owned();
    let tmy = repo().join("fixtures/weather/greensboro-nc-723170-tmy3.csv");
    let tmy = tmy.to_string_lossy().into_owned();
    let mut args: Vec<&str> = VIEW.split_whitespace().collect();
    let design = scene("pv_array.rad");
    // no -a -o -m: the site comes from the weather file
    args.extend([
        "-x", "24", "-y", "24", "-step", "60", "-out", &dir, "-weather", &tmy, &design,
    ]);
    let o = run(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        !err.contains("is not the weather file's"),
        "site taken from the file: {err}"
    );
    let summary = std::fs::read_to_string(out.path().join("summary.txt")).unwrap();
    let wsr: f64 = field(&summary, "design_weather", "sr_hours")
        .parse()
        .unwrap();
    let csr: f64 = field(&summary, "design", "sr_hours").parse().unwrap();
    assert!(wsr > 0.0 && csr > 0.0, "{summary}");
    // every daylight step of the clear year is one of beam / no beam / no data
    let day: usize = field(&summary, "design", "daylight_steps").parse().unwrap();
    let ws = field(&summary, "weather", "weather_steps");
    // "N sunshine (...); N cloud (...); N without data (...)"
    let n: Vec<usize> = ws
        .split("; ")
        .map(|part| part.split_whitespace().next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(n[0] + n[1] + n[2], day, "{ws}");
    let csv = std::fs::read_to_string(out.path().join("weather_monthly.csv")).unwrap();
    assert_eq!(csv.lines().count(), 13, "{csv}");
    for f in [
        "design_weather_temporal.png",
        "design_weather_monthly.png",
        "design_weather_temporal.csv",
    ] {
        assert!(out.path().join(f).exists(), "{f}");
    }
    // an overcast year (no beam light, 100 W/m2 diffuse): no reflection reaches 30,000
    // cd/m2 (the brightest overcast Perez sky at 100 W/m2 is under 10,000 cd/m2, and the
    // panels reflect a few per cent of it), so the weather year has no glare at all
    let wea = out.path().join("overcast.wea");
    std::fs::write(&wea, wea_year(0, 100)).unwrap();
    let wea = wea.to_string_lossy().into_owned();
    let out2 = tempfile::tempdir().unwrap();
    let dir2 = out2.path().to_string_lossy().into_owned();
    let mut args: Vec<&str> = VIEW.split_whitespace().collect();
    args.extend([
        "-x", "24", "-y", "24", "-step", "60", "-out", &dir2, "-weather", &wea, &design,
    ]);
    let o = run(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = std::fs::read_to_string(out2.path().join("summary.txt")).unwrap();
    assert_eq!(
        field(&summary, "design_weather", "sr_hours"),
        "0.000000",
        "{summary}"
    );
    assert!(
        field(&summary, "design", "sr_hours")
            .parse::<f64>()
            .unwrap()
            > 0.0
    );
}
