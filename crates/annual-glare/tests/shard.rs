//! -shard K/N and `annual-glare merge`: three shards merged write the files of one run of
//! the study, byte for byte (only the run's own timings differ: trace and wall seconds in
//! summary.txt, summary.json and report.html, masked below); merge refuses missing,
//! repeated and foreign parts; bad -shard values are refused.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_annual-glare"))
}

fn study_args(threshold: &str) -> Vec<String> {
    let pv = repo().join("fixtures/annual/pv_array.rad");
    let mut a: Vec<String> = "-vta -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 180 -vv 180 -x 24 -y 24 -a 40 -o 105 -m 105 -step 60 -t"
        .split_whitespace()
        .map(String::from)
        .collect();
    a.push(threshold.into());
    a.push(pv.to_string_lossy().into_owned());
    a
}

fn run(out: &Path, extra: &[&str], threshold: &str) -> std::process::Output {
    let mut c = bin();
    c.arg("-out")
        .arg(out)
        .args(extra)
        .args(study_args(threshold));
    c.output().unwrap()
}

/// `annual-glare merge -out OUT SHARD_DIR...`
fn merge(out: &Path, shards: &[impl AsRef<Path>]) -> std::process::Output {
    bin()
        .arg("merge")
        .arg("-out")
        .arg(out)
        .args(shards.iter().map(|s| s.as_ref()))
        .output()
        .unwrap()
}

#[test]
fn three_shards_merge_into_the_files_of_one_run() {
    let d = tempfile::tempdir().unwrap();
    let one = d.path().join("one");
    assert!(run(&one, &[], "30000").status.success());
    let shards: Vec<PathBuf> = (1..=3).map(|k| d.path().join(format!("s{k}"))).collect();
    for (k, s) in shards.iter().enumerate() {
        let part = format!("{}/3", k + 1);
        let o = run(s, &["-shard", &part], "30000");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let merged = d.path().join("merged");
    let o = merge(&merged, &shards);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names = common::file_names(&one);
    assert_eq!(names, common::file_names(&merged), "the same files");
    assert!(names.len() >= 5, "{names:?}");
    let mut exact = 0;
    for n in &names {
        let (a, b) = (one.join(n), merged.join(n));
        if std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap() {
            exact += 1;
        }
        assert!(
            common::masked(&a, false) == common::masked(&b, false),
            "{n} differs"
        );
    }
    // every file but the three that carry the run's timings is identical as it stands
    assert!(exact + 3 >= names.len(), "{exact} of {}", names.len());
    let summary = std::fs::read_to_string(merged.join("summary.txt")).unwrap();
    assert!(summary.contains("sr_hours"), "{summary}");

    // a part missing, a part twice, a part of another study (another threshold)
    let refuse = |dirs: &[&PathBuf], what: &str| {
        let o = merge(&d.path().join("bad"), dirs);
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && e.contains(what), "{what}: {e}");
    };
    refuse(&[&shards[0], &shards[2]], "missing part(s) 2/3");
    refuse(
        &[&shards[0], &shards[1], &shards[1], &shards[2]],
        "given twice",
    );
    let other = d.path().join("other");
    assert!(run(&other, &["-shard", "2/3"], "20000").status.success());
    refuse(&[&shards[0], &other, &shards[2]], "another study");
    refuse(&[&one], "not a finished shard");
}

#[test]
fn bad_shard_values_are_refused() {
    let d = tempfile::tempdir().unwrap();
    for v in ["0/3", "4/3", "1/0", "a/3", "1/b", "2", "1/3x", "-1/3"] {
        let o = run(&d.path().join("x"), &["-shard", v], "30000");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && e.contains("bad -shard"), "{v}: {e}");
    }
}

/// Every file under `dir` (relative paths, sorted).
fn tree(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn shards_of_a_study_of_two_views_split_the_year_for_both_and_merge_exactly() {
    let d = tempfile::tempdir().unwrap();
    let mut views = Vec::new();
    for (i, v) in [
        "-vta -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 180 -vv 180",
        "-vtv -vp -12 2 6 -vd 12 4 -5 -vu 0 0 1 -vh 60 -vv 60",
    ]
    .iter()
    .enumerate()
    {
        let p = d.path().join(format!("view{i}.vf"));
        std::fs::write(&p, format!("rview {v}\n")).unwrap();
        views.push("-vf".to_string());
        views.push(p.to_string_lossy().into_owned());
    }
    let args = |out: &Path, extra: &[&str]| {
        let mut a = vec!["-out".to_string(), out.to_string_lossy().into_owned()];
        a.extend(extra.iter().map(|s| s.to_string()));
        a.extend(views.iter().cloned());
        a.extend(
            "-x 16 -y 16 -a 40 -o 105 -m 105 -step 60"
                .split_whitespace()
                .map(String::from),
        );
        a.push(
            repo()
                .join("fixtures/annual/pv_array.rad")
                .to_string_lossy()
                .into_owned(),
        );
        a
    };
    let one = d.path().join("one");
    let o = bin().args(args(&one, &[])).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let shards: Vec<PathBuf> = (1..=3).map(|k| d.path().join(format!("s{k}"))).collect();
    for (k, s) in shards.iter().enumerate() {
        let part = format!("{}/3", k + 1);
        let o = bin().args(args(s, &["-shard", &part])).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let merged = d.path().join("merged");
    let o = merge(&merged, &shards);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names = tree(&one);
    assert_eq!(names, tree(&merged), "the same files");
    assert!(names.iter().any(|n| n.starts_with("view1")), "{names:?}");
    assert!(names.contains(&PathBuf::from("ranking.csv")), "{names:?}");
    for n in &names {
        assert!(
            common::masked(&one.join(n), false) == common::masked(&merged.join(n), false),
            "{n:?} differs"
        );
    }
}
