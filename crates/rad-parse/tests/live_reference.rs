//! Live cross-check against the reference Radiance (skipped, with a notice, unless
//! RADIANCE_REF_BIN is set, e.g. by `eval "$(../shared/tools/radiance-ref)"`):
//! random scenes through the reference getbbox and xform and ours, outputs compared.

use std::path::Path;
use std::process::Command;

use rad_testkit::Xorshift64 as Rng;

/// A number of one of several magnitudes, printed in one of three ways.
fn num(rng: &mut Rng) -> String {
    let mags = [1e-6, 1e-2, 1.0, 1.0, 30.0, 1e4, 1e8];
    let m = mags[(rng.next_u64() % mags.len() as u64) as usize];
    let v = (rng.uniform() * 2.0 - 1.0) * m;
    match rng.next_u64() % 3 {
        0 => format!("{v:.6e}"),
        1 => format!("{v}"),
        _ => format!("{v:.3}"),
    }
}

fn scene(rng: &mut Rng) -> String {
    let mut s = String::from("void plastic m 0 0 5 .5 .5 .5 0 0\n");
    for i in 0..40 {
        let n = |rng: &mut Rng, k: usize| (0..k).map(|_| num(rng)).collect::<Vec<_>>().join(" ");
        let line = match rng.next_u64() % 9 {
            0 | 1 => {
                let nv = 3 + (rng.next_u64() % 4) as usize;
                format!("m polygon p{i} 0 0 {} {}", 3 * nv, n(rng, 3 * nv))
            }
            2 => format!(
                "m sphere s{i} 0 0 4 {} {}",
                n(rng, 3),
                rng.uniform() * 10.0 + 0.01
            ),
            3 => format!("m cone c{i} 0 0 8 {}", n(rng, 8)),
            4 => format!("m cylinder y{i} 0 0 7 {}", n(rng, 7)),
            5 => format!(
                "m ring r{i} 0 0 8 {} {} {}",
                n(rng, 6),
                rng.uniform(),
                rng.uniform() + 1.0
            ),
            6 => format!("void spotlight l{i} 0 0 7 1 1 1 30 {}", n(rng, 3)),
            7 => format!("void brightfunc b{i} 4 v f.cal -s 2 0 1 {}", num(rng)),
            _ => format!("m source d{i} 0 0 4 {} 1", n(rng, 3)),
        };
        s.push_str(&line);
        s.push('\n');
    }
    s
}

#[test]
fn random_scenes_match_reference_getbbox_and_xform() {
    let Ok(refbin) = std::env::var("RADIANCE_REF_BIN") else {
        eprintln!("live_reference: RADIANCE_REF_BIN not set, skipping the live cross-check");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut rng = Rng(0x5EED_2026_1214);
    let ours_bbox = env!("CARGO_BIN_EXE_getbbox");
    let ours_xform = env!("CARGO_BIN_EXE_xform");
    for k in 0..30 {
        let f = dir.path().join(format!("s{k}.rad"));
        std::fs::write(&f, scene(&mut rng)).unwrap();
        let run = |bin: &str, args: &[String]| {
            let o = Command::new(bin)
                .args(args)
                .current_dir(dir.path())
                .output()
                .unwrap();
            (
                o.status.success(),
                String::from_utf8_lossy(&o.stdout).into_owned(),
            )
        };
        let file = f.to_string_lossy().into_owned();
        let a = run(
            &Path::new(&refbin).join("getbbox").to_string_lossy(),
            &["-w".into(), file.clone()],
        );
        let b = run(ours_bbox, &["-w".into(), file.clone()]);
        assert_eq!(
            a,
            b,
            "getbbox on scene {k}:\n{}",
            std::fs::read_to_string(&f).unwrap()
        );
        let angle = format!("{:.3}", rng.uniform() * 360.0);
        let xf: Vec<String> = [
            "-n", "q", "-rx", &angle, "-s", "1.7", "-t", "1", "-2", "3", &file,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let a = run(&Path::new(&refbin).join("xform").to_string_lossy(), &xf);
        let b = run(ours_xform, &xf);
        // The first line is "# <argv[0]> args": the programs' paths differ.
        let body = |s: &str| {
            s.split_once('\n')
                .map(|(_, r)| r.to_string())
                .unwrap_or_default()
        };
        assert_eq!((a.0, body(&a.1)), (b.0, body(&b.1)), "xform {xf:?}");
    }
}

/// Scene text with the lexical corners of the grammar: odd number forms, quotes inside
/// words, every white-space character, comments, `#` inside arguments, short argument
/// lists, inline commands.
fn odd_scene(rng: &mut Rng) -> String {
    const NUMS: [&str; 24] = [
        "1",
        "-0",
        "+.5",
        "5.",
        "1e5",
        "1E-3",
        "1.e2",
        ".5e+1",
        "1e",
        "0x10",
        "nan",
        "inf",
        "1e400",
        "-1e-400",
        "'2'",
        "\"3\"",
        "1,5",
        "--1",
        "007",
        "1.5.2",
        "9999999999999999999",
        "0.1234567890123456789",
        "1e-310",
        "12e",
    ];
    const WORDS: [&str; 10] = [
        "a",
        "\"b c\"",
        "'d'e",
        "f\"g h\"i",
        "''",
        "#",
        "!x",
        "-rx",
        "\"it's\"",
        "a'\"'b",
    ];
    const SPACE: [&str; 7] = [" ", "  ", "\t", "\n", "\r\n", "\x0b", "\x0c"];
    let mut s = String::new();
    let sp = |rng: &mut Rng| SPACE[(rng.next_u64() % SPACE.len() as u64) as usize];
    for i in 0..4 {
        match rng.next_u64() % 10 {
            0 => s.push_str("# a comment\n"),
            1 => s.push_str(&format!("!echo void light e{i} 0 0 3 1 1 1\n")),
            _ => {}
        }
        let kind = [
            "polygon",
            "sphere",
            "plastic",
            "brightfunc",
            "alias",
            "ring",
        ][(rng.next_u64() % 6) as usize];
        s.push_str(&format!("void{}{kind}{}o{i}", sp(rng), sp(rng)));
        if kind == "alias" {
            s.push_str(&format!(
                "{}{}\n",
                sp(rng),
                WORDS[(rng.next_u64() % WORDS.len() as u64) as usize]
            ));
            continue;
        }
        // xform refuses string arguments on surfaces: give them only to materials.
        let ns = if matches!(kind, "plastic" | "brightfunc") {
            (rng.next_u64() % 3) as usize
        } else {
            0
        };
        s.push_str(&format!("{}{ns}", sp(rng)));
        for _ in 0..ns {
            s.push_str(sp(rng));
            s.push_str(WORDS[(rng.next_u64() % WORDS.len() as u64) as usize]);
        }
        let right = match kind {
            "polygon" => 9,
            "sphere" => 4,
            "plastic" => 5,
            "ring" => 8,
            _ => 3,
        };
        let nr = if rng.next_u64().is_multiple_of(10) {
            [0, 3, 4, 5, 8, 9][(rng.next_u64() % 6) as usize]
        } else {
            right
        };
        let short = rng.next_u64().is_multiple_of(8);
        s.push_str(&format!("{}0{}{nr}", sp(rng), sp(rng)));
        for k in 0..nr {
            if short && k + 1 == nr {
                break;
            }
            s.push_str(sp(rng));
            if rng.next_u64().is_multiple_of(12) {
                s.push_str(NUMS[(rng.next_u64() % NUMS.len() as u64) as usize]);
            } else {
                s.push_str(&num(rng));
            }
        }
        s.push('\n');
    }
    s
}

#[test]
fn odd_lexical_scenes_read_as_reference_xform_reads_them() {
    let Ok(refbin) = std::env::var("RADIANCE_REF_BIN") else {
        eprintln!("live_reference: RADIANCE_REF_BIN not set, skipping the live cross-check");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut rng = Rng(0x0DD5_CE4E_2026_1214);
    let (mut ok, mut failed) = (0, 0);
    // More cases on demand: RAD_PARSE_LIVE_CASES=5000 cargo test ... (150 in CI).
    let n: usize = std::env::var("RAD_PARSE_LIVE_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(150);
    const OPTION_SETS: [&[&str]; 5] = [
        &["-n", "z", "-rz", "30"],
        &["-I", "-m", "mm", "-s", "2", "-mx"],
        &["-n", "a", "-a", "2", "-t", "1", "0", "0"],
        &["-c", "-ry", "-45", "-s", "0.1"],
        &["-e", "-my", "-mz", "-t", "1e-3", "0", "5"],
    ];
    for k in 0..n {
        let opts = OPTION_SETS[k % OPTION_SETS.len()];
        let f = dir.path().join(format!("odd{k}.rad"));
        std::fs::write(&f, odd_scene(&mut rng)).unwrap();
        let run = |bin: &str| {
            let o = Command::new(bin)
                .args(opts)
                .arg(&f)
                .current_dir(dir.path())
                .output()
                .unwrap();
            // Headers (one per array pass) name the program by its path: normalise it.
            let out = String::from_utf8_lossy(&o.stdout).replace(bin, "xform");
            (o.status.success(), out)
        };
        let a = run(&Path::new(&refbin).join("xform").to_string_lossy());
        let b = run(env!("CARGO_BIN_EXE_xform"));
        let text = std::fs::read_to_string(&f).unwrap();
        let bbox = |bin: &str| {
            let o = Command::new(bin)
                .arg("-w")
                .arg(&f)
                .current_dir(dir.path())
                .output()
                .unwrap();
            (
                o.status.success(),
                String::from_utf8_lossy(&o.stdout).into_owned(),
            )
        };
        let (ra, rb) = (
            bbox(&Path::new(&refbin).join("getbbox").to_string_lossy()),
            bbox(env!("CARGO_BIN_EXE_getbbox")),
        );
        assert_eq!(ra.0, rb.0, "getbbox status on {text:?}");
        if ra.0 {
            assert_eq!(ra.1, rb.1, "getbbox output on {text:?}");
        }
        assert_eq!(a.0, b.0, "xform status on {text:?}");
        if a.0 {
            assert_eq!(a.1, b.1, "xform output on {text:?}");
            ok += 1;
        } else {
            failed += 1;
        }
    }
    eprintln!("odd scenes: {ok} accepted by both, {failed} refused by both");
    // Both kinds must be exercised for the comparison to mean something.
    assert!(ok > 20 && failed > 20, "{ok} accepted, {failed} refused");
}

#[test]
fn test_suite_scenes_with_commands_match_reference_getbbox() {
    let Ok(refbin) = std::env::var("RADIANCE_REF_BIN") else {
        eprintln!("live_reference: RADIANCE_REF_BIN not set, skipping the live cross-check");
        return;
    };
    // The reference runs its own xform (a PATH directory of symlinks first); ours runs
    // ours. Generators we do not have (genbox, genprism, genrev, pkgBSDF) come from the
    // reference bin directory, last on both PATHs.
    let refdir = tempfile::tempdir().unwrap();
    for tool in ["xform", "getbbox"] {
        std::os::unix::fs::symlink(Path::new(&refbin).join(tool), refdir.path().join(tool))
            .unwrap();
    }
    let ourdir = Path::new(env!("CARGO_BIN_EXE_getbbox"))
        .parent()
        .unwrap()
        .to_path_buf();
    let path = std::env::var("PATH").unwrap_or_default();
    let renders =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/radiance-test/renders");
    let mut compared = 0;
    for e in std::fs::read_dir(&renders).unwrap() {
        let f = e.unwrap().path();
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        if f.extension().and_then(|x| x.to_str()) != Some("rad") || !text.contains("\n!") {
            continue;
        }
        let run = |dir: &Path| {
            let o = Command::new("getbbox")
                .args(["-w", &f.file_name().unwrap().to_string_lossy()])
                .current_dir(&renders)
                .env("PATH", format!("{}:{path}:{refbin}", dir.display()))
                .output()
                .unwrap();
            (
                o.status.success(),
                String::from_utf8_lossy(&o.stdout).into_owned(),
            )
        };
        let (a, b) = (run(refdir.path()), run(&ourdir));
        assert_eq!(a, b, "getbbox {}", f.display());
        compared += usize::from(a.0);
    }
    eprintln!("test-suite scenes with commands: {compared} bounding boxes identical");
    assert!(compared >= 5, "{compared}");
}

/// genbox's rounded boxes made of polygons (-r with -i or -n, a quarter smoothed with
/// -s), random sizes, radii, segment counts and directions: our genbox and the reference's, byte for byte (the
/// comment line aside, which names each program as it was called).
#[test]
fn random_rounded_polygon_boxes_match_reference_genbox() {
    let Some(refbin) = std::env::var_os("RADIANCE_REF_BIN") else {
        eprintln!("SKIP: RADIANCE_REF_BIN is not set (no reference genbox)");
        return;
    };
    let mut rng = Rng(0x6e6f_7862_6567);
    let ours = env!("CARGO_BIN_EXE_genbox");
    let theirs = Path::new(&refbin).join("genbox");
    for case in 0..24 {
        let size: Vec<f64> = (0..3).map(|_| 0.01 + rng.uniform() * 10.0).collect();
        let least = size.iter().cloned().fold(f64::INFINITY, f64::min);
        let round = least * (0.02 + 0.45 * rng.uniform());
        let mut args: Vec<String> = vec!["m".into(), format!("box{case}")];
        args.extend(size.iter().map(|s| format!("{s:.6}")));
        args.extend(["-r".to_string(), format!("{round:.6}")]);
        if case % 3 != 0 {
            args.extend(["-n".to_string(), (2 + rng.next_u64() % 9).to_string()]);
        }
        if case % 2 == 0 {
            args.push("-i".into());
        }
        if case % 4 == 1 {
            args.push("-s".into());
        }
        let run = |exe: &Path| {
            let o = Command::new(exe).args(&args).output().unwrap();
            let text = String::from_utf8_lossy(&o.stdout).into_owned();
            let body = text.split_once('\n').map(|(_, b)| b.to_string());
            (
                o.status.code(),
                body,
                String::from_utf8_lossy(&o.stderr).into_owned(),
            )
        };
        assert_eq!(
            run(Path::new(ours)),
            run(&theirs),
            "genbox {}",
            args.join(" ")
        );
    }
}

/// genbox -o (.OBJ output) on random boxes: plain, bevelled and rounded (random segment
/// counts, sometimes inward, sometimes with -s normals, radii up to half the least side,
/// where genbox joins the corners' vertices to the edges'): ours and the reference's,
/// byte for byte after the comment line.
#[test]
fn random_obj_boxes_match_reference_genbox() {
    let Some(refbin) = std::env::var_os("RADIANCE_REF_BIN") else {
        eprintln!("SKIP: RADIANCE_REF_BIN is not set (no reference genbox)");
        return;
    };
    let mut rng = Rng(0x6f62_6a62_6f78);
    let ours = env!("CARGO_BIN_EXE_genbox");
    let theirs = Path::new(&refbin).join("genbox");
    for case in 0..30 {
        let size: Vec<f64> = (0..3).map(|_| 0.01 + rng.uniform() * 10.0).collect();
        let least = size.iter().cloned().fold(f64::INFINITY, f64::min);
        let mut args: Vec<String> = vec!["m".into(), format!("box{case}")];
        args.extend(size.iter().map(|s| format!("{s:.6}")));
        match case % 3 {
            0 => {}
            1 => args.extend([
                "-b".to_string(),
                format!("{:.6}", least * 0.4 * rng.uniform()),
            ]),
            _ => {
                let round = least * (0.02 + 0.48 * rng.uniform());
                args.extend(["-r".to_string(), format!("{round:.6}")]);
                args.extend(["-n".to_string(), (1 + rng.next_u64() % 9).to_string()]);
            }
        }
        if rng.below(2) == 0 {
            args.push("-i".into());
        }
        if rng.below(2) == 0 {
            args.push("-s".into());
        }
        args.push("-o".into());
        let run = |exe: &Path| {
            let o = Command::new(exe).args(&args).output().unwrap();
            let text = String::from_utf8_lossy(&o.stdout).into_owned();
            let body = text.split_once('\n').map(|(_, b)| b.to_string());
            (
                o.status.code(),
                body,
                String::from_utf8_lossy(&o.stderr).into_owned(),
            )
        };
        assert_eq!(
            run(Path::new(ours)),
            run(&theirs),
            "genbox {}",
            args.join(" ")
        );
    }
}
