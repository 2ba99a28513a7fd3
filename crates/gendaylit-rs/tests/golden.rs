//! gendaylit-rs against the committed output of the reference gendaylit
//! (scripts/golden-gendaylit.sh): every recorded argument set must give the same standard
//! output, standard error and exit status, character for character.

use gendaylit_rs::cli;
use rad_testkit::{golden_dir, read_jsonl};

struct Case {
    args: Vec<String>,
    status: i64,
    stdout: String,
    stderr: String,
}

fn load_cases() -> Vec<Case> {
    // The committed goldens, or GENDAYLIT_GOLDEN_DIR (a wider set from the same script).
    let dir = golden_dir("GENDAYLIT_GOLDEN_DIR", "gendaylit");
    let read = |name: &str| read_jsonl(&dir.join(name));
    let (cases, outputs) = (read("cases.jsonl"), read("outputs.jsonl"));
    assert_eq!(
        cases.len(),
        outputs.len(),
        "cases.jsonl and outputs.jsonl differ in length"
    );
    cases
        .iter()
        .zip(&outputs)
        .map(|(c, o)| {
            let args: Vec<String> = c
                .as_array()
                .expect("args array")
                .iter()
                .map(|a| a.as_str().expect("string arg").to_string())
                .collect();
            let mut stdout = String::new();
            if o["header"].as_i64() == Some(1) {
                stdout = format!("# gendaylit {}\n", args.join(" "));
                if args.is_empty() {
                    stdout = "# gendaylit\n".into();
                }
            }
            stdout.push_str(o["stdout"].as_str().expect("stdout"));
            Case {
                args,
                status: o["status"].as_i64().expect("status"),
                stdout,
                stderr: o["stderr"].as_str().expect("stderr").to_string(),
            }
        })
        .collect()
}

/// SIGSEGV: the reference gendaylit crashes reading a value that is not there (it reads
/// argv past its end); gendaylit-rs refuses with a Use error and status 1 instead.
const REFERENCE_CRASH: i64 = -11;

#[test]
fn gendaylit_matches_reference_on_every_golden_case() {
    let cases = load_cases();
    // The generator writes 2,400 random argument sets and ~900 edge and bad-input cases.
    assert!(cases.len() >= 3000, "only {} golden cases", cases.len());
    let mut failures = Vec::new();
    let mut crashes = 0;
    for c in &cases {
        let got = cli::run("gendaylit", &c.args);
        if c.status == REFERENCE_CRASH {
            crashes += 1;
            if got.status != 1 || !got.stderr.contains("Use error - missing value after") {
                failures.push(format!("{:?}: expected a Use error, got {:?}", c.args, got));
            }
            continue;
        }
        if i64::from(got.status) != c.status || got.stdout != c.stdout || got.stderr != c.stderr {
            failures.push(format!(
                "gendaylit {}\n--- reference (status {})\n{}{}--- ours (status {})\n{}{}",
                c.args.join(" "),
                c.status,
                c.stdout,
                c.stderr,
                got.status,
                got.stdout,
                got.stderr
            ));
        }
    }
    if let Ok(f) = std::env::var("GENDAYLIT_FAILURES") {
        std::fs::write(f, failures.join("\n=====\n")).expect("write failures");
    }
    assert!(
        crashes <= 5,
        "{crashes} reference crashes: more than the hand-written ones"
    );
    assert!(
        failures.is_empty(),
        "{} of {} cases differ; first ones:\n{}",
        failures.len(),
        cases.len(),
        failures
            .iter()
            .take(6)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}
