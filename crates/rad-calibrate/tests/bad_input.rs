//! The binary on the bad input the issue lists: a clear message naming the file and line
//! or the option, a non-zero exit, never a panic; and one good run of each front end
//! (report keys, table, plot).

use std::path::{Path, PathBuf};
use std::process::Command;

use rad_picture::Picture;

fn run(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_rad-calibrate"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn fixture(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/measured")
        .join(name)
        .display()
        .to_string()
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn table_args<'a>(data: &'a str, report: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "table",
        "--data",
        data,
        "--observed",
        "o",
        "--predicted",
        "p",
        "--report",
        report,
    ];
    a.extend_from_slice(extra);
    a
}

fn refused(args: &[&str], message: &str) {
    let (code, _, err) = run(args);
    assert_ne!(code, 0, "{args:?}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains(message), "{args:?}: {err}");
}

#[test]
fn bad_tables_are_refused_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("r.json").display().to_string();
    let ragged = write(dir.path(), "ragged.csv", "o,p,x\n1,2,3\n1,2\n");
    refused(
        &table_args(&ragged, &report, &[]),
        "rad-calibrate: fatal - ",
    );
    refused(
        &table_args(&ragged, &report, &[]),
        "ragged.csv:3: expected 3 fields as in the header, got 2",
    );
    let words = write(dir.path(), "words.csv", "o,p,x\n1,2,3\n1,abc,3\n");
    refused(
        &table_args(&words, &report, &[]),
        "words.csv:3: expected a number in column \"p\"",
    );
    refused(
        &table_args(&words, &report, &["--explain", "y"]),
        "words.csv:1: no column \"y\"",
    );
    let mut rows = String::from("o,p,x\n");
    for i in 0..50 {
        rows += &format!("{},{},{}\n", i + 1, -1 - i, i);
    }
    let negative = write(dir.path(), "negative.csv", &rows);
    refused(
        &table_args(&negative, &report, &[]),
        "negative.csv: all predicted values are zero or negative",
    );
    refused(
        &table_args(&negative, &report, &["--holdout", "1.5"]),
        "the holdout fraction must be in (0, 1), got 1.5",
    );
    refused(
        &table_args(&negative, &report, &["--holdout", "0"]),
        "--holdout",
    );
}

#[test]
fn bad_pictures_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let save = |name: &str, w: usize, h: usize, value: f32| {
        let mut p = Picture::new(w, h);
        p.pixels.iter_mut().for_each(|c| *c = [value; 3]);
        let path = dir.path().join(name);
        p.write(&path).unwrap();
        path.display().to_string()
    };
    let a = save("a.hdr", 40, 30, 1.0);
    let b = save("b.hdr", 30, 40, 1.0);
    let mask = save("mask.hdr", 40, 30, 0.0);
    let report = dir.path().join("r.json").display().to_string();
    refused(
        &[
            "image",
            "--measured",
            &a,
            "--simulated",
            &b,
            "--report",
            &report,
        ],
        "b.hdr is 30x40 but",
    );
    refused(
        &[
            "image",
            "--measured",
            &a,
            "--simulated",
            &a,
            "--mask",
            &mask,
            "--report",
            &report,
        ],
        "mask.hdr: the mask selects no pixel",
    );
}

#[test]
fn bad_series_and_sites_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("r.json").display().to_string();
    let golden = fixture("midc-srrl-golden-2018-10-18.csv");
    let sun = |site: [&str; 4], file: &str, format: &str| -> Vec<String> {
        let mut v: Vec<String> = ["sun", "--measured", file, "--format", format, "--site"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(site.iter().map(|s| s.to_string()));
        v.extend(["--report".to_string(), report.clone()]);
        v
    };
    let args = sun(["95", "105.18", "105", "1829"], &golden, "midc");
    refused(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        "--site: latitude 95 is outside [-90, 90]",
    );
    // The Golden series read at the North Pole: on October 18th (declination -10 deg)
    // the sun stays below the horizon all day.
    let args = sun(["90", "105.18", "105", "1829"], &golden, "midc");
    refused(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        "midc-srrl-golden-2018-10-18.csv: no daylight minute",
    );
    let night = write(
        dir.path(),
        "night.dat",
        "Station\n 37.70 105.92 2317 m\n 2016 1 1 1 3 0 3.0 120.0 0 0 0 0 0 0 0 0\n",
    );
    let args = sun(["37.7", "105.92", "105", "2317"], &night, "solrad");
    refused(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        "night.dat: no daylight minute",
    );
    let garbled = write(dir.path(), "garbled.csv", "DOY,MST\n291,1200\n");
    let args = sun(["39.7", "105.18", "105", "1829"], &garbled, "midc");
    refused(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        "garbled.csv:1: expected a column \"Direct Normal...\"",
    );
}

#[test]
fn a_table_run_writes_the_report_the_table_and_the_plot() {
    let dir = tempfile::tempdir().unwrap();
    let mut rows = String::from("o,p,incidence_angle,other\n");
    for i in 0..400 {
        let theta = f64::from(i) * 0.2;
        let u = (1.0 - theta.to_radians().cos()).powi(5);
        let p = 100.0 + f64::from(i % 7);
        rows += &format!("{},{p},{theta},{}\n", p * (1.0 + 9.0 * u), i % 13);
    }
    let data = write(dir.path(), "fresnel.csv", &rows);
    let report = dir.path().join("r.json").display().to_string();
    let plot = dir.path().join("r.png").display().to_string();
    let (code, out, err) = run(&table_args(&data, &report, &["--plot", &plot]));
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("variable incidence_angle, form fresnel_schlick"),
        "{out}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    for key in ["n", "error_before", "effects", "error_after", "holdout"] {
        assert!(json.get(key).is_some(), "{key} missing: {json}");
    }
    for key in ["rmse_log", "rmse_rel", "mbe_rel"] {
        assert!(json["error_before"].get(key).is_some(), "{key}");
    }
    for key in ["fraction", "error_before", "error_after"] {
        assert!(json["holdout"].get(key).is_some(), "{key}");
    }
    let e = &json["effects"][0];
    for key in [
        "name",
        "variable",
        "form",
        "parameters",
        "explained_fraction",
    ] {
        assert!(e.get(key).is_some(), "{key}");
    }
    let png = image::open(&plot).unwrap();
    assert!(png.width() >= 700 && png.height() >= 400);
}
