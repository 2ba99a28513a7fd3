//! The weather readers on the real files in fixtures/weather (NREL TMY3 Greensboro, PVGIS
//! EPW) and on damaged copies: the numbers read are the files' own (checked against the
//! lines quoted below), and every damage gives a file:line error or a warning, never a
//! silent zero.

use std::path::PathBuf;

use gendaylit_rs::weather::{self, Format};
use rad_testkit::Rng;

fn fixture(name: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/weather")
        .join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

const TMY3: &str = "greensboro-nc-723170-tmy3.csv";
const EPW: &str = "pvgis-tmy-45n-8e-2005-2023.epw";

#[test]
fn greensboro_tmy3_reads_a_whole_year_at_the_hours_middles() {
    let w = weather::parse("g.csv", &fixture(TMY3)).expect("reads");
    assert_eq!(w.format, Format::Tmy3);
    assert_eq!(w.records.len(), 8760);
    assert!(w.warnings.is_empty(), "{:?}", w.warnings);
    // line 1: 723170,"GREENSBORO PIEDMONT TRIAD INT",NC,-5.0,36.100,-79.950,273
    assert_eq!(
        (
            w.site.latitude,
            w.site.longitude,
            w.site.meridian,
            w.site.elevation
        ),
        (36.1, 79.95, 75.0, 273.0)
    );
    // hour ending 01:00 on 01/01 stands for 00:00-01:00: its middle is 0.5 h
    let r = &w.records[0];
    assert_eq!((r.month, r.day, r.hour, r.line), (1, 1, 0.5, 3));
    let noon = w
        .records
        .iter()
        .find(|r| r.month == 6 && r.day == 21 && r.hour == 12.5)
        .expect("21 June 12:30");
    assert!(noon.direct_normal.is_some() && noon.diffuse_horizontal.is_some());
}

#[test]
fn pvgis_epw_reads_the_site_east_as_negative_west() {
    let w = weather::parse("p.epw", &fixture(EPW)).expect("reads");
    assert_eq!(w.format, Format::Epw);
    assert_eq!(w.records.len(), 8760);
    // LOCATION,unknown,-,unknown,ECMWF/ERA,unknown,45.000000,8.000000,1,250
    assert_eq!(
        (w.site.latitude, w.site.longitude, w.site.meridian),
        (45.0, -8.0, -15.0)
    );
    // the 13th record (hour 13 of 1 January) is 12:30 with DNI 5.48 W/m2, DHI 131
    let r = &w.records[12];
    assert_eq!(
        (r.hour, r.direct_normal, r.diffuse_horizontal),
        (12.5, Some(5.48), Some(131.0))
    );
}

#[test]
fn epw2wea_output_reads_back_with_the_same_hours() {
    let epw = fixture(EPW);
    let c = gendaylit_rs::epw2wea::convert("p.epw", epw.as_bytes(), false).expect("converts");
    let wea = weather::parse("p.wea", &String::from_utf8_lossy(&c.wea)).expect("reads");
    let w = weather::parse("p.epw", &epw).expect("reads");
    assert_eq!(wea.records.len(), w.records.len());
    for (a, b) in wea.records.iter().zip(&w.records) {
        assert_eq!((a.month, a.day, a.hour), (b.month, b.day, b.hour));
        // the .wea rounds to whole W/m2 (%.0f)
        assert!(
            (a.direct_normal.unwrap_or(0.0) - b.direct_normal.unwrap_or(0.0)).abs() <= 0.5 + 1e-9
        );
    }
    assert_eq!(wea.site.longitude, -8.0);
}

fn edit_line(text: &str, line: usize, f: impl Fn(&str) -> String) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { f(l) } else { l.to_string() })
        .collect::<Vec<_>>()
        .join("\n")
}

fn set_field(l: &str, k: usize, v: &str) -> String {
    let mut f: Vec<String> = l.split(',').map(String::from).collect();
    f[k] = v.to_string();
    f.join(",")
}

#[test]
fn a_truncated_tmy3_names_the_cut_line() {
    let t = fixture(TMY3);
    let cut: String = t.lines().take(1002).collect::<Vec<_>>().join("\n");
    let cut = &cut[..cut.len() - 40];
    let e = weather::parse("g.csv", cut).expect_err("a cut line");
    assert_eq!(e.line, 1002, "{e}");
    assert!(
        e.to_string()
            .starts_with("g.csv:1002: expected 71 TMY3 fields, found"),
        "{e}"
    );
    // cut at a line's end: it reads, and says the year is not whole
    let short: String = t.lines().take(1002).collect::<Vec<_>>().join("\n");
    let w = weather::parse("g.csv", &short).expect("reads");
    assert!(
        w.warnings
            .iter()
            .any(|m| m.contains("1000 records, not a whole year")),
        "{:?}",
        w.warnings
    );
}

#[test]
fn missing_values_are_missing_not_zero_and_said_once_with_the_first_line() {
    let e = fixture(EPW);
    // EPW data starts at line 9; lines 20-22 get DNI 9999, line 30 DHI 9999
    let mut t = e.clone();
    for l in [20, 21, 22] {
        t = edit_line(&t, l, |x| set_field(x, 14, "9999"));
    }
    t = edit_line(&t, 30, |x| set_field(x, 15, "9999"));
    let w = weather::parse("p.epw", &t).expect("reads");
    assert_eq!(w.records[11].direct_normal, None);
    assert_eq!(w.records[21].diffuse_horizontal, None);
    assert_eq!(w.warnings.len(), 1, "{:?}", w.warnings);
    assert!(
        w.warnings[0].starts_with("p.epw:20: missing irradiance")
            && w.warnings[0].contains("4 records in all"),
        "{:?}",
        w.warnings
    );
    // SURFRAD's -9999.9 and TMY3's -9900 too
    let t = edit_line(&fixture(TMY3), 200, |x| {
        set_field(&set_field(x, 7, "-9900"), 10, "-9999.9")
    });
    let w = weather::parse("g.csv", &t).expect("reads");
    assert_eq!(
        (
            w.records[197].direct_normal,
            w.records[197].diffuse_horizontal
        ),
        (None, None)
    );
    assert!(
        w.warnings[0].starts_with("g.csv:200: missing irradiance"),
        "{:?}",
        w.warnings
    );
}

#[test]
fn negative_irradiance_reads_as_zero_with_a_warning() {
    let t = edit_line(&fixture(EPW), 25, |x| set_field(x, 15, "-2.5"));
    let w = weather::parse("p.epw", &t).expect("reads");
    assert_eq!(w.records[16].diffuse_horizontal, Some(0.0));
    assert!(
        w.warnings[0].starts_with("p.epw:25: negative irradiance read as 0"),
        "{:?}",
        w.warnings
    );
}

#[test]
fn a_leap_year_of_8784_hours_reads_whole_with_29_february() {
    let e = fixture(EPW);
    let lines: Vec<&str> = e.lines().collect();
    let mut out: Vec<String> = lines[..8].iter().map(|s| s.to_string()).collect();
    let mut leap_day = Vec::new();
    for l in &lines[8..] {
        let f: Vec<&str> = l.split(',').collect();
        if f[1] == "3" && f[2] == "1" && f[3] == "1" {
            out.append(&mut leap_day);
        }
        out.push(l.to_string());
        if f[1] == "2" && f[2] == "28" {
            leap_day.push(set_field(l, 2, "29"));
        }
    }
    let w = weather::parse("leap.epw", &out.join("\n")).expect("reads");
    assert_eq!(w.records.len(), 8784);
    assert!(w.warnings.is_empty(), "{:?}", w.warnings);
    assert!(w.records.iter().any(|r| (r.month, r.day) == (2, 29)));
}

#[test]
fn wrong_field_counts_text_and_disorder_are_file_line_errors() {
    let e = fixture(EPW);
    let short = edit_line(&e, 40, |x| {
        x.split(',').take(12).collect::<Vec<_>>().join(",")
    });
    assert_eq!(
        weather::parse("p.epw", &short)
            .expect_err("short")
            .to_string(),
        "p.epw:40: expected 35 EPW fields, found 12"
    );
    let text = edit_line(&e, 41, |x| set_field(x, 14, "abc"));
    assert_eq!(
        weather::parse("p.epw", &text)
            .expect_err("text")
            .to_string(),
        "p.epw:41: field 15 (direct normal irradiance): expected a number, found \"abc\""
    );
    let swapped = {
        let mut l: Vec<&str> = e.lines().collect();
        l.swap(50, 51);
        l.join("\n")
    };
    let err = weather::parse("p.epw", &swapped).expect_err("order");
    assert_eq!(err.line, 52, "{err}");
    let t = fixture(TMY3);
    let long = edit_line(&t, 5, |x| format!("{x},1"));
    assert_eq!(
        weather::parse("g.csv", &long)
            .expect_err("long")
            .to_string(),
        "g.csv:5: expected 71 TMY3 fields, found 72"
    );
    let bad_date = edit_line(&t, 6, |x| set_field(x, 0, "02/30/1988"));
    assert!(weather::parse("g.csv", &bad_date)
        .expect_err("date")
        .to_string()
        .starts_with("g.csv:6: date \"02/30/1988\""));
    let wea = "place x\nlatitude 40\nlongitude 105\ntime_zone 105\nsite_elevation 0\nweather_data_file_units 1\n1 1 0.5 0 0\n1 1 1.5 0\n";
    assert_eq!(
        weather::parse("x.wea", wea).expect_err("wea").to_string(),
        "x.wea:8: expected month day hour direct diffuse, found 4 fields"
    );
    assert!(weather::parse("x", "").is_err() && weather::parse("x", "hello").is_err());
}

/// A poor man's fuzzing (cargo-fuzz's target fuzz/fuzz_targets/weather.rs does this at
/// length): 3,000 random byte edits, cuts and splices of each format's head must read or be
/// refused, never panic.
#[test]
fn mutated_weather_files_are_read_or_refused_never_a_panic() {
    let epw: String = fixture(EPW).lines().take(40).collect::<Vec<_>>().join("\n");
    let tmy: String = fixture(TMY3)
        .lines()
        .take(40)
        .collect::<Vec<_>>()
        .join("\n");
    let c = gendaylit_rs::epw2wea::convert("p.epw", epw.as_bytes(), false).expect("converts");
    let wea = String::from_utf8_lossy(&c.wea).into_owned();
    let alphabet = b",.-+0123456789 \n\r9eE/:abcLOCATIONplace\"";
    let mut r = Rng(0x5eed_1234_abcd_ef01);
    for base in [epw.as_bytes(), tmy.as_bytes(), wea.as_bytes()] {
        for _ in 0..3000 {
            let mut b = base.to_vec();
            for _ in 0..1 + r.below(6) {
                let at = r.below(b.len());
                match r.below(4) {
                    0 => b[at] = alphabet[r.below(alphabet.len())],
                    1 => {
                        b.remove(at);
                    }
                    2 => b.insert(at, alphabet[r.below(alphabet.len())]),
                    _ => b.truncate(at),
                }
                if b.is_empty() {
                    break;
                }
            }
            let text = String::from_utf8_lossy(&b);
            let _ = weather::parse("m", &text);
            let _ = gendaylit_rs::epw2wea::convert("m", &b, r.below(2) == 0);
        }
    }
}
