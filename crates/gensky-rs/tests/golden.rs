//! gensky-rs against the committed output of the reference gensky (scripts/golden-gensky-rs.sh):
//! every recorded argument set must give the same standard output, standard error and
//! exit status, character for character.

use gensky_rs::cli;
use rad_testkit::{golden_dir, read_jsonl};

struct Case {
    args: Vec<String>,
    status: i64,
    stdout: String,
    stderr: String,
}

/// The committed goldens, or GENSKY_GOLDEN_DIR (a wider set from the same script).
fn load_cases() -> Vec<Case> {
    let path = golden_dir("GENSKY_GOLDEN_DIR", "gensky-rs").join("cases.jsonl");
    read_jsonl(&path)
        .iter()
        .map(|v| Case {
            args: v["args"]
                .as_array()
                .expect("args array")
                .iter()
                .map(|a| a.as_str().expect("string arg").to_string())
                .collect(),
            status: v["status"].as_i64().expect("status"),
            stdout: v["stdout"].as_str().expect("stdout").to_string(),
            stderr: v["stderr"].as_str().expect("stderr").to_string(),
        })
        .collect()
}

fn run(args: &[String]) -> cli::Outcome {
    let words: Vec<&[u8]> = args.iter().map(|a| a.as_bytes()).collect();
    cli::run(b"gensky", &words)
}

/// SIGSEGV: the reference gensky crashes reading a value that is not there.
const REFERENCE_CRASH: i64 = -11;

#[test]
fn gensky_matches_reference_on_every_golden_case() {
    let cases = load_cases();
    // The generator writes 2,400 random argument sets and ~200 edge, order-sensitive and
    // bad-input cases.
    assert!(cases.len() >= 2400, "only {} golden cases", cases.len());
    let mut failures = Vec::new();
    let mut compared = 0;
    for c in &cases {
        if c.status == REFERENCE_CRASH {
            continue; // checked by missing_values_are_refused_where_gensky_crashes
        }
        compared += 1;
        let out = run(&c.args);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        if stdout != c.stdout || stderr != c.stderr || i64::from(out.status) != c.status {
            failures.push(format!(
                "gensky {:?}\n--- reference (status {})\n{}{}--- ours (status {})\n{}{}",
                c.args, c.status, c.stdout, c.stderr, out.status, stdout, stderr
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {compared} cases differ; first:\n{}",
        failures.len(),
        failures
            .iter()
            .take(3)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn bad_input_is_refused_as_gensky_refuses_it() {
    let cases = load_cases();
    let refusals: Vec<&Case> = cases.iter().filter(|c| c.status == 1).collect();
    // month 13, day 0, bad hour, unknown option and time zone, arg count ... (see script)
    assert!(
        refusals.len() >= 30,
        "only {} refusals recorded",
        refusals.len()
    );
    for c in refusals {
        let out = run(&c.args);
        assert_eq!(out.status, 1, "gensky {:?}", c.args);
        assert!(out.stdout.is_empty(), "gensky {:?} printed a sky", c.args);
        assert_eq!(
            String::from_utf8_lossy(&out.stderr),
            c.stderr,
            "gensky {:?}",
            c.args
        );
    }
}

#[test]
fn missing_values_are_refused_where_gensky_crashes() {
    let crashes: Vec<Case> = load_cases()
        .into_iter()
        .filter(|c| c.status == REFERENCE_CRASH)
        .collect();
    // One per value-taking option (-a -o -m -y -t -g -b -B -r -R) and a few more.
    assert!(crashes.len() >= 10, "only {} crash cases", crashes.len());
    for c in &crashes {
        let out = run(&c.args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        let option = c.args.last().expect("the option without value");
        assert_eq!(out.status, 1, "gensky {:?}", c.args);
        assert!(out.stdout.is_empty());
        assert!(
            stderr.starts_with(&format!(
                "gensky: Use error - missing value after {option}\nUsage: gensky"
            )),
            "gensky {:?}: {stderr}",
            c.args
        );
    }
}

/// Equal, or both NaN (`-ang 30 nan` is a valid gensky call).
fn same(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

#[test]
fn library_sky_carries_the_printed_numbers_of_the_golden_cases() {
    // The library route the annual study takes (SkyParams -> Sky, no text) must hand the
    // renderer the same numbers as gensky's text: equal after printing (exact).
    let mut checked = 0;
    for c in load_cases()
        .iter()
        .filter(|c| c.status == 0 && c.args.len() >= 3)
    {
        let words: Vec<&[u8]> = c.args.iter().map(|a| a.as_bytes()).collect();
        let params = cli::params_from_args(&words)
            .expect("accepted")
            .expect("not -defaults");
        let sky = params.compute().expect("computes");
        let lines: Vec<&str> = c.stdout.lines().collect();
        let i = lines
            .iter()
            .position(|l| *l == "2 skybr skybright.cal")
            .expect("skyfunc");
        let printed: Vec<f64> = lines[i + 2]
            .split_whitespace()
            .skip(1)
            .map(rad_cli::cnum::atof)
            .collect();
        assert_eq!(
            sky.skyfunc_args().len(),
            printed.len(),
            "gensky {:?}",
            c.args
        );
        for (a, b) in sky.skyfunc_args().iter().zip(&printed) {
            assert!(same(*a, *b), "gensky {:?}: {a} vs printed {b}", c.args);
        }
        match (
            sky.sun_source(),
            lines.iter().position(|l| *l == "solar source sun"),
        ) {
            (None, None) => {}
            (Some(sun), Some(j)) => {
                let radiance =
                    rad_cli::cnum::atof(lines[j - 2].split_whitespace().nth(1).expect("radiance"));
                let d: Vec<f64> = lines[j + 3]
                    .split_whitespace()
                    .skip(1)
                    .take(3)
                    .map(rad_cli::cnum::atof)
                    .collect();
                assert!(same(sun.radiance, radiance), "gensky {:?}", c.args);
                for (a, b) in sun.direction.to_array().iter().zip(&d) {
                    assert!(same(*a, *b), "gensky {:?}: {a} vs printed {b}", c.args);
                }
            }
            (a, b) => panic!("gensky {:?}: sun {a:?} vs text {b:?}", c.args),
        }
        // Round trip through to_gensky_args: the same sky text after the command line.
        let again: Vec<String> = params.to_gensky_args();
        let again_words: Vec<&[u8]> = again.iter().map(|a| a.as_bytes()).collect();
        let p2 = cli::params_from_args(&again_words)
            .expect("own args accepted")
            .expect("sky");
        let t1 = sky.to_rad_text(&["gensky"]);
        let t2 = p2.compute().expect("computes").to_rad_text(&["gensky"]);
        assert_eq!(t1, t2, "gensky {:?} vs {:?}", c.args, again);
        // gensky_text is what gensky prints for those arguments.
        let printed = cli::run(b"gensky", &again_words).stdout;
        assert_eq!(
            params.gensky_text().expect("sky").as_bytes(),
            &printed[..],
            "{again:?}"
        );
        checked += 1;
    }
    assert!(checked >= 2000, "only {checked} skies");
}
