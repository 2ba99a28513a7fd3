//! What Radiance's own test suite (test/renders) needs of our command lines: `@file` and
//! `$VARIABLE` expansion in rtrace and rpict, `!command` scene arguments in oconv, rtrace
//! and rpict, and identifiers that need quotes surviving oconv -> octree -> rtrace.
//! Every expected message was printed by the reference 6.0a on the same input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("suite-args-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(bin: &str, args: &[&str], dir: &Path, stdin: &str, env: &[(&str, &str)]) -> Output {
    use std::io::Write;
    let mut c = Command::new(bin);
    c.args(args)
        .current_dir(dir)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    for (k, v) in env {
        c.env(k, v);
    }
    let mut child = c.spawn().expect("tool runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

const RTRACE: &str = env!("CARGO_BIN_EXE_rtrace");
const RPICT: &str = env!("CARGO_BIN_EXE_rpict");
const OCONV: &str = env!("CARGO_BIN_EXE_oconv");

#[test]
fn option_files_and_variables_expand_at_option_positions() {
    let d = scratch("expand");
    std::fs::write(d.join("inner.opt"), "-ab 3\n").unwrap();
    std::fs::write(d.join("outer.opt"), "@inner.opt\t-aa .3\n").unwrap();
    // reference: `rtrace @outer.opt -defaults` prints -ab 3 and -aa 0.300000
    for bin in [RTRACE, RPICT] {
        let o = run(bin, &["@outer.opt", "-defaults"], &d, "", &[]);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = stdout(&o);
        assert!(out.contains("-ab 3 "), "{out}");
        assert!(out.contains("-aa 0.300000"), "{out}");
        // reference: OPTS="-ab 5 -aa .3" rtrace '$OPTS' -defaults
        let o = run(
            bin,
            &["$OPTS", "-defaults"],
            &d,
            "",
            &[("OPTS", "-ab 5 -aa .3")],
        );
        let out = stdout(&o);
        assert!(out.contains("-ab 5 "), "{out}");
    }
}

#[test]
fn missing_option_file_or_variable_is_a_system_error() {
    let d = scratch("missing");
    for (bin, name) in [(RTRACE, "rtrace"), (RPICT, "rpict")] {
        let o = run(bin, &["@nofile", "x.oct"], &d, "", &[]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert_eq!(
            stderr(&o),
            format!("{name}: system - cannot expand '@nofile': No such file or directory\n")
        );
        let o = run(bin, &["$SUITE_NO_SUCH_VARIABLE", "x.oct"], &d, "", &[]);
        assert_eq!(o.status.code(), Some(2));
        assert_eq!(
            stderr(&o),
            format!(
                "{name}: system - cannot expand '$SUITE_NO_SUCH_VARIABLE': No such file or directory\n"
            )
        );
    }
}

#[test]
fn option_file_naming_itself_stops_instead_of_looping() {
    let d = scratch("loop");
    std::fs::write(d.join("a.opt"), "-ab 1 @b.opt").unwrap();
    std::fs::write(d.join("b.opt"), "-aa .2 @a.opt").unwrap();
    let o = run(RTRACE, &["@a.opt", "x.oct"], &d, "", &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("names itself"), "{}", stderr(&o));
}

const SCENE: &str = "void light bright 0 0 3 100 100 100\n\
bright sphere lamp 0 0 4 0 0 10 1\n\
void plastic grey 0 0 5 .5 .5 .5 0 0\n\
grey polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n";

#[test]
fn command_scene_arguments_are_run_through_the_shell() {
    let d = scratch("cmd");
    std::fs::write(d.join("s.rad"), SCENE).unwrap();
    let o = run(OCONV, &["s.rad"], &d, "", &[]);
    std::fs::write(d.join("file.oct"), &o.stdout).unwrap();
    let o = run(OCONV, &["!cat s.rad"], &d, "", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(d.join("cmd.oct"), &o.stdout).unwrap();
    let ray = "0 0 1 0 0 -1\n";
    let want = run(RTRACE, &["-h", "file.oct"], &d, ray, &[]);
    let got = run(RTRACE, &["-h", "cmd.oct"], &d, ray, &[]);
    assert_eq!(stdout(&got), stdout(&want));
    // the reference prints 5.000001e-01 for this ray (6-digit output: within 2e-6)
    let v: f64 = stdout(&want)
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((v - 0.5000001).abs() < 2e-6, "{v}");
    // rtrace and rpict read an octree from a command (Radiance readoct)
    let oc = format!("!{OCONV} s.rad");
    let got = run(RTRACE, &["-h", &oc], &d, ray, &[]);
    assert_eq!(stdout(&got), stdout(&want), "{}", stderr(&got));
    // reference: rtrace '!false' -> "rtrace: fatal - (!false): not an octree"
    let o = run(RTRACE, &["-h", "!false"], &d, ray, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(stderr(&o), "rtrace: fatal - (!false): not an octree\n");
    // reference 6.0a oconv '!false': two warnings, exit 0, an empty octree
    let o = run(OCONV, &["!false"], &d, "", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o),
        "oconv: warning - bad status from \"!false\"\noconv: warning - (!false): empty file\n"
    );
    // and the octree header records the argument quoted, as printargs does
    let o = run(OCONV, &["!cat s.rad"], &d, "", &[]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("\noconv \"!cat s.rad\"\n"));
}

#[test]
fn quoted_identifiers_survive_oconv_and_rtrace() {
    let d = scratch("quote");
    std::fs::write(d.join("plain.rad"), SCENE).unwrap();
    let quoted = SCENE
        .replace("grey", "\"grey #1\"")
        .replace("bright", "'bright \"a\"'")
        .replace("floor", "\"it's a floor\"");
    std::fs::write(d.join("quoted.rad"), &quoted).unwrap();
    let ray = "0 0 1 0 0 -1\n";
    let mut outs = Vec::new();
    for f in ["plain.rad", "quoted.rad"] {
        let o = run(OCONV, &[f], &d, "", &[]);
        assert!(o.status.success(), "{f}: {}", stderr(&o));
        let oct = d.join(f.replace(".rad", ".oct"));
        std::fs::write(&oct, &o.stdout).unwrap();
        let o = run(RTRACE, &["-h", oct.to_str().unwrap()], &d, ray, &[]);
        assert!(o.status.success(), "{f}: {}", stderr(&o));
        outs.push(stdout(&o));
    }
    // the names change nothing: lamp 9 units above a .5 grey floor, same value
    assert_eq!(outs[0], outs[1]);
}
