//! Several views in one run (repeated -vf; the study file's named views, view_points and
//! view_rings): each view's files are those of a run of that view alone, the ranking
//! orders the views by sr-h, and bad viewpoint lists are refused with the study file's
//! file:line and a non-zero exit.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn pv() -> String {
    repo()
        .join("fixtures/annual/pv_array.rad")
        .to_string_lossy()
        .into_owned()
}

fn run(args: &[String]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_annual-glare"))
        .args(args)
        .output()
        .unwrap()
}

fn strings(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

/// Three views of the PV array: from the west above it (the fixture's), and two others.
const VIEWS: [&str; 3] = [
    "rview -vta -vp -15 6.7 8 -vd 15 0 -7 -vu 0 0 1 -vh 180 -vv 180",
    "rview -vtv -vp -12 2 6 -vd 12 4 -5 -vu 0 0 1 -vh 60 -vv 60",
    "rview -vtv -vp 5 -14 7 -vd 1 14 -6 -vu 0 0 1 -vh 50 -vv 50",
];

const STUDY: &str = "-x 20 -y 20 -a 40 -o 105 -m 105 -step 60";

fn write_views(dir: &Path) -> Vec<String> {
    VIEWS
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let p = dir.join(format!("v{i}.vf"));
            std::fs::write(&p, format!("{v}\n")).unwrap();
            p.to_string_lossy().into_owned()
        })
        .collect()
}

fn field(text: &str, key: &str) -> String {
    text.lines()
        .find_map(|l| l.strip_prefix(&format!("{key}\t")))
        .unwrap_or_else(|| panic!("no {key}"))
        .to_string()
}

#[test]
fn each_view_of_a_run_of_three_writes_what_a_run_of_it_alone_writes() {
    let d = tempfile::tempdir().unwrap();
    let vfs = write_views(d.path());
    let all = d.path().join("all");
    let mut a = vec!["-out".to_string(), all.to_string_lossy().into_owned()];
    for v in &vfs {
        a.push("-vf".into());
        a.push(v.clone());
    }
    a.extend(strings(STUDY));
    a.push(pv());
    let o = run(&a);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut srh = Vec::new();
    for (i, v) in vfs.iter().enumerate() {
        let one = d.path().join(format!("one{i}"));
        let mut b = vec![
            "-out".to_string(),
            one.to_string_lossy().into_owned(),
            "-vf".into(),
            v.clone(),
        ];
        b.extend(strings(STUDY));
        b.push(pv());
        let o = run(&b);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let sub = all.join(format!("v{i}"));
        // the maps and per-step files, byte for byte (summary.txt, summary.json and
        // report.html carry the command line and the run's timings)
        let mut compared = 0;
        for e in std::fs::read_dir(&one).unwrap() {
            let n = e.unwrap().file_name().to_string_lossy().into_owned();
            if n.starts_with("summary") || n == "report.html" {
                continue;
            }
            let (x, y) = (
                std::fs::read(one.join(&n)).unwrap(),
                std::fs::read(sub.join(&n)),
            );
            assert!(y.as_ref().ok() == Some(&x), "view v{i}: {n} differs");
            compared += 1;
        }
        assert!(compared >= 4, "{compared} files compared");
        let s1 = std::fs::read_to_string(one.join("summary.txt")).unwrap();
        let s2 = std::fs::read_to_string(sub.join("summary.txt")).unwrap();
        assert_eq!(field(&s1, "sr_hours"), field(&s2, "sr_hours"));
        srh.push((
            format!("v{i}"),
            field(&s1, "sr_hours").parse::<f64>().unwrap(),
        ));
    }
    // the ranking: every view once, by sr-h from the largest, the values of the views' own
    // summaries (both printed with 6 decimals)
    let csv = std::fs::read_to_string(all.join("ranking.csv")).unwrap();
    let rows: Vec<Vec<String>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 3, "{csv}");
    srh.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    assert!(srh[0].1 > 0.0, "{srh:?}");
    for (k, (r, (name, v))) in rows.iter().zip(&srh).enumerate() {
        assert_eq!(r[0], (k + 1).to_string());
        assert_eq!(&r[1], name, "{csv}");
        assert_eq!(r[2], format!("{v:.6}"), "{csv}");
    }
    for f in ["summary.txt", "summary.json", "ranking.png"] {
        assert!(all.join(f).is_file(), "{f}");
    }
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(all.join("summary.json")).unwrap()).unwrap();
    assert_eq!(j["views"].as_array().unwrap().len(), 3);
    assert_eq!(j["views"][0]["view"], srh[0].0.as_str());
}

/// A study file with the views of a named view, a point list and a ring.
fn study_file(dir: &Path, views: &str) -> PathBuf {
    let p = dir.join("study.toml");
    std::fs::write(
        &p,
        format!(
            "scene = [\"{}\"]\nresolution = [12, 12]\nstep_minutes = 120\n{views}[site]\nlatitude = 40\nlongitude = 105\nmeridian = 105\n",
            pv()
        ),
    )
    .unwrap();
    p
}

#[test]
fn the_study_files_view_lists_run_every_view() {
    let d = tempfile::tempdir().unwrap();
    let views = "[views.west]\noptions = \"-vta -vp -15 6.7 8 -vd 15 0 -7 -vh 180 -vv 180\"\n\
        [[view_points]]\nname = \"south\"\npoint = [5, -14, 7]\ndirection = [1, 14, -6]\noptions = \"-vtv -vh 50 -vv 50\"\n\
        [[view_rings]]\nname = \"mast\"\npoint = [0, 3, 9]\ncount = 4\nelevation = -30\noptions = \"-vtv -vh 80 -vv 60\"\n";
    let f = study_file(d.path(), views);
    let out = d.path().join("out");
    let o = run(&[
        f.to_string_lossy().into_owned(),
        "-out".into(),
        out.to_string_lossy().into_owned(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("ranking.csv")).unwrap();
    let mut names: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["mast_000", "mast_090", "mast_180", "mast_270", "south", "west"]
    );
    for n in names {
        assert!(out.join(n).join("design_temporal.csv").is_file(), "{n}");
    }
    // the ring's view east (azimuth 90 from north, clockwise) looks along +x, 30 degrees
    // down: cos 30 = 0.866..., sin 30 = 0.5
    let s = std::fs::read_to_string(out.join("mast_090/summary.txt")).unwrap();
    let view = field(&s, "view");
    assert!(view.contains("-vp 0 3 9"), "{view}");
    assert!(view.contains("-vd 0.866025"), "{view}");
}

#[test]
fn bad_viewpoint_lists_name_the_study_files_line() {
    let d = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, usize); 7] = [
        (
            "[[view_points]]\nname = \"a\"\npoint = [0, 0, 5]\ndirection = [0, 0, 0]\n",
            "has no length",
            7,
        ),
        (
            "[[view_points]]\nname = \"a\"\npoint = [0, nan, 5]\ndirection = [0, 1, 0]\n",
            "three finite numbers",
            6,
        ),
        ("view_points = []\n", "empty list", 4),
        ("view_rings = []\n", "empty list", 4),
        (
            "[[view_rings]]\nname = \"r\"\npoint = [0, 0, 5]\ncount = 0\n",
            "count 0",
            7,
        ),
        (
            "[[view_points]]\nname = \"a\"\npoint = [0, 0, 5]\ndirection = [0, 1, 0]\n[[view_points]]\nname = \"a\"\npoint = [1, 0, 5]\ndirection = [0, 1, 0]\n",
            "two views named 'a' (the other at",
            9,
        ),
        (
            "[views.r_000]\noptions = \"-vp 0 0 5\"\n[[view_rings]]\nname = \"r\"\npoint = [0, 0, 5]\ncount = 2\n",
            "two views named 'r_000'",
            7,
        ),
    ];
    for (views, what, line) in cases {
        let f = study_file(d.path(), views);
        let o = run(&[
            f.to_string_lossy().into_owned(),
            "-out".into(),
            d.path().join("out").to_string_lossy().into_owned(),
        ]);
        let e = String::from_utf8_lossy(&o.stderr);
        let at = format!("study.toml:{line}:");
        assert!(!o.status.success(), "{views}: accepted");
        assert!(e.contains(what) && e.contains(&at), "{views}: {e}");
        assert!(e.starts_with("annual-glare: fatal - "), "{e}");
    }
    // two -vf of the same name
    let vf = write_views(d.path());
    let other = d.path().join("sub");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::copy(&vf[1], other.join("v0.vf")).unwrap();
    let mut a = vec!["-vf".to_string(), vf[0].clone(), "-vf".into()];
    a.push(other.join("v0.vf").to_string_lossy().into_owned());
    a.extend(strings(STUDY));
    a.push(pv());
    let o = run(&a);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && e.contains("two views named 'v0'"),
        "{e}"
    );
}

/// Three views of the PV field of fixtures/annual-scale from points 11 to 22 m apart,
/// looking the same way (two ashik2 panel types: every pixel a specular reflector the
/// fast path indexes, the views' mirror directions in the same cells), so that one index of
/// the three views' pixels answers each step for all of them and one pass shades all
/// their candidates: each view's files are still those of a run of it alone, byte for
/// byte, with its hits kept and with -compact (the pixels traced again when shaded).
#[test]
fn views_that_see_the_same_panels_share_the_steps_and_write_what_each_alone_writes() {
    let d = tempfile::tempdir().unwrap();
    let scene = repo()
        .join("fixtures/annual-scale/pv_field.rad")
        .to_string_lossy()
        .into_owned();
    let vfs: Vec<String> = (0..3)
        .map(|i| {
            let p = d.path().join(format!("w{i}.vf"));
            let v = format!(
                "rview -vtv -vp {} {} {} -vd 0 40 -25 -vu 0 0 1 -vh 40 -vv 30\n",
                48 + 9 * i,
                -30 - 6 * i,
                25 + 3 * i
            );
            std::fs::write(&p, v).unwrap();
            p.to_string_lossy().into_owned()
        })
        .collect();
    let study = "-x 32 -y 24 -a 40 -o 105 -m 105 -step 120";
    for extra in [&[][..], &["-compact"][..]] {
        let all = d.path().join(format!("all{}", extra.len()));
        let mut a = vec!["-out".to_string(), all.to_string_lossy().into_owned()];
        for v in &vfs {
            a.extend(["-vf".to_string(), v.clone()]);
        }
        a.extend(strings(study));
        a.extend(extra.iter().map(|s| s.to_string()));
        a.push(scene.clone());
        let o = run(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        for (i, v) in vfs.iter().enumerate() {
            let one = d.path().join(format!("one{i}_{}", extra.len()));
            let mut b = vec![
                "-out".to_string(),
                one.to_string_lossy().into_owned(),
                "-vf".into(),
                v.clone(),
            ];
            b.extend(strings(study));
            b.extend(extra.iter().map(|s| s.to_string()));
            b.push(scene.clone());
            let o = run(&b);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            let sub = all.join(format!("w{i}"));
            let names = common::file_names(&one);
            let theirs = common::file_names(&sub);
            assert_eq!(names, theirs, "view w{i} {extra:?}: the same files");
            for n in &names {
                let (x, y) = (
                    common::masked(&one.join(n), true),
                    common::masked(&sub.join(n), true),
                );
                assert!(x == y, "view w{i} {extra:?}: {n} differs");
            }
            // the views see glare (the comparison is not of empty maps)
            let s = std::fs::read_to_string(one.join("summary.txt")).unwrap();
            let srh: f64 = field(&s, "sr_hours").parse().unwrap();
            assert!(srh > 0.0, "view w{i}: {srh} sr-h");
        }
    }
}
