//! Live cross-checks of pcomb and pfilt against the reference Radiance (skipped, with a
//! notice, when RADIANCE_REF_BIN is unset). pcomb: random expressions over the picture
//! functions (ri gi bi li with random offsets, x y, S T Dx ..., le pa), random -s/-c/-o
//! and output sizes, on the test pictures. pfilt: random combinations of its options
//! (sizes, filters, passes, exposures, aspect, stars) on pfilt's golden pictures. Stdout
//! (without the time lines), stderr and the exit status must be identical.

#[path = "common/golden.rs"]
mod golden;

use rad_testkit::Rng;
use std::os::unix::process::CommandExt;
use std::process::{Command, Stdio};

/// A random offset for the picture functions, -20 to 19.9 in steps of 0.1.
fn offset(rng: &mut Rng) -> String {
    let v = rng.below(400) as f64 / 10.0 - 20.0;
    format!("{v}")
}

/// A random expression of depth at most `depth` over `nfiles` inputs.
fn expression(rng: &mut Rng, depth: usize, nfiles: usize) -> String {
    let file = 1 + rng.below(nfiles.max(1));
    if depth == 0 || rng.below(4) == 0 {
        return match rng.below(12) {
            0 => format!("ri({file})"),
            1 => format!("gi({file},{})", offset(rng)),
            2 => format!("bi({file},{},{})", offset(rng), offset(rng)),
            3 => format!("li({file},{},{})", offset(rng), offset(rng)),
            4 => "x".into(),
            5 => "y/ymax".into(),
            6 => format!("S({file})*1e3"),
            7 => format!("Dx({file})"),
            8 => format!("T({file})"),
            9 => format!("le({file})*pa({file})"),
            10 => format!("{}", rng.below(100) as f64 / 7.0),
            _ => "WE".into(),
        };
    }
    let a = expression(rng, depth - 1, nfiles);
    let b = expression(rng, depth - 1, nfiles);
    match rng.below(7) {
        0 => format!("({a})+({b})"),
        1 => format!("({a})-({b})"),
        2 => format!("({a})*({b})"),
        3 => format!("({a})/({b}+1)"),
        4 => format!("if({a}-{b},{a},{b})"),
        5 => format!("max({a},{b})"),
        _ => format!("sqrt(if({a},{a},-({a})))"),
    }
}

fn run(exe: &str, args: &[String]) -> (Vec<u8>, Vec<u8>, bool) {
    run_as(exe, "pcomb", args)
}

fn run_as(exe: &str, tool: &str, args: &[String]) -> (Vec<u8>, Vec<u8>, bool) {
    let out = tempfile::NamedTempFile::new().unwrap();
    let res = Command::new(exe)
        .arg0(tool)
        .args(args)
        .current_dir(golden::repo_root())
        .stdin(Stdio::null())
        .stdout(out.reopen().unwrap())
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    (
        golden::untimed(&std::fs::read(out.path()).unwrap()),
        res.stderr,
        res.status.success(),
    )
}

#[test]
fn pcomb_matches_reference_on_random_expressions() {
    let Some(bin) = rad_testkit::reference_bin("the live pcomb checks") else {
        return;
    };
    let reference = format!("{}/pcomb", bin.display());
    let ours = env!("CARGO_BIN_EXE_pcomb");
    let pictures = [
        "fixtures/pictures/grad.hdr",
        "fixtures/pictures/render-vta.hdr",
        "fixtures/pictures/render-vtv.hdr",
        "fixtures/pictures/orient6.hdr",
        "fixtures/pictures/expo.hdr",
    ];
    let mut rng = Rng(0x5eed_0017);
    let mut failures = Vec::new();
    let cases = 60;
    for case in 0..cases {
        let pic = pictures[rng.below(pictures.len())];
        let nfiles = 1 + rng.below(2);
        let mut args: Vec<String> = Vec::new();
        if rng.below(3) == 0 {
            args.extend([
                "-x".into(),
                format!("xmax*{}", 1 + rng.below(3)),
                "-y".into(),
                "ymax/2".into(),
            ]);
        }
        if rng.below(4) == 0 {
            args.push("-w".into());
        }
        let chan = ["ro", "go", "bo", "lo"];
        for c in chan
            .iter()
            .take(if rng.below(3) == 0 { 4 } else { 3 })
            .skip(if rng.below(2) == 0 { 0 } else { 3 })
        {
            args.push("-e".into());
            args.push(format!("{c}={}", expression(&mut rng, 3, nfiles)));
        }
        for _ in 0..nfiles {
            match rng.below(4) {
                0 => args.push("-o".into()),
                1 => args.extend([
                    "-s".into(),
                    format!("{}", rng.below(30) as f64 / 10.0 - 1.0),
                ]),
                2 => args.extend(["-c".into(), "1".into(), ".5".into(), "2".into()]),
                _ => {}
            }
            args.push(pic.into());
        }
        let r = run(&reference, &args);
        let o = run(ours, &args);
        if r.0 != o.0 || r.1 != o.1 || r.2 != o.2 {
            failures.push(format!(
                "case {case}: pcomb {:?}: stdout same {}, stderr {:?} vs ours {:?}",
                args,
                r.0 == o.0,
                String::from_utf8_lossy(&r.1)
                    .chars()
                    .take(200)
                    .collect::<String>(),
                String::from_utf8_lossy(&o.1)
                    .chars()
                    .take(200)
                    .collect::<String>()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {cases} differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// A random pfilt command line (options and one picture).
fn pfilt_options(rng: &mut Rng) -> Vec<String> {
    let q = "fixtures/golden/pfilt/pictures";
    let pictures = [
        format!("{q}/sun.hdr"),
        format!("{q}/odd.hdr"),
        format!("{q}/aspect.hdr"),
        format!("{q}/exposed.hdr"),
        format!("{q}/cyl360.hdr"),
        format!("{q}/fisheye.hdr"),
        "fixtures/pictures/grad.hdr".to_string(),
        "fixtures/pictures/orient5.hdr".to_string(),
        "fixtures/pictures/xyze.hdr".to_string(),
        "fixtures/pictures/render-vta.hdr".to_string(),
    ];
    let mut a: Vec<String> = Vec::new();
    let mut push = |v: &[String]| a.extend_from_slice(v);
    let s = |x: &str| x.to_string();
    // sizes: reductions keep at least 11 output rows, so that -m's window (orad up to 9
    // at -r .8) fits (6.0a indexes before its buffer below that)
    let reduce = rng.below(5) < 3;
    match rng.below(5) {
        0 => {}
        1 | 2 => {
            let k = ["1.5", "2", "3"][rng.below(3)];
            push(&[s("-x"), format!("/{k}"), s("-y"), format!("/{k}")]);
        }
        3 => push(&[
            s("-x"),
            format!("{}", 12 + rng.below(40)),
            s("-y"),
            format!("{}", 12 + rng.below(30)),
        ]),
        _ => push(&[
            s("-x"),
            format!("{}", 70 + rng.below(60)),
            s("-y"),
            format!("/{}", ["0.7", "0.5", "1"][rng.below(3)]),
        ]),
    }
    let filter = rng.below(6);
    let threshold = filter == 2 && reduce;
    match filter {
        0 | 1 => push(&[s("-r"), format!("{}", 0.4 + rng.below(12) as f64 / 10.0)]),
        2 if reduce => push(&[
            s("-m"),
            format!("{}", 0.2 + rng.below(5) as f64 / 10.0),
            s("-r"),
            format!("{}", 0.5 + rng.below(4) as f64 / 10.0),
        ]),
        3 => push(&[s("-r"), s(".7"), s("-b")]),
        _ => {}
    }
    if rng.below(3) == 0 {
        push(&[s("-1")]);
    }
    match rng.below(5) {
        0 => push(&[s("-e"), format!("{}", 0.1 + rng.below(40) as f64 / 7.0)]),
        1 => push(&[s("-e"), format!("{:+}", rng.below(9) as f64 / 2.0 - 2.0)]),
        2 => push(&[
            s(["-er", "-eg", "-eb"][rng.below(3)]),
            format!("{}", 0.3 + rng.below(20) as f64 / 10.0),
        ]),
        _ => {}
    }
    // -p could leave -m fewer rows than its window (6.0a crashes there; see README)
    match rng.below(5) {
        0 if !threshold => push(&[s("-p"), format!("{}", 0.5 + rng.below(16) as f64 / 10.0)]),
        1 => push(&[s("-c")]),
        _ => {}
    }
    if rng.below(3) == 0 {
        push(&[s("-n"), format!("{}", 2 + rng.below(10))]);
        if rng.below(2) == 0 {
            push(&[s("-h"), format!("{}", 1 + rng.below(200))]);
        }
        if rng.below(3) == 0 {
            push(&[s("-s"), format!("{}", 1e-5 * (1 + rng.below(100)) as f64)]);
        }
        if rng.below(3) == 0 {
            push(&[s("-a")]);
        }
    }
    a.push(pictures[rng.below(pictures.len())].clone());
    a
}

#[test]
fn pfilt_matches_reference_on_random_options() {
    let Some(bin) = rad_testkit::reference_bin("the live pfilt checks") else {
        return;
    };
    let reference = format!("{}/pfilt", bin.display());
    let ours = env!("CARGO_BIN_EXE_pfilt");
    let mut rng = Rng(0x5eed_0f17);
    let mut failures = Vec::new();
    let cases = 80;
    for case in 0..cases {
        let args = pfilt_options(&mut rng);
        let r = run_as(&reference, "pfilt", &args);
        let o = run_as(ours, "pfilt", &args);
        if r != o {
            failures.push(format!(
                "case {case}: pfilt {}: stdout same {}, stderr {:?} vs ours {:?}",
                args.join(" "),
                r.0 == o.0,
                String::from_utf8_lossy(&r.1),
                String::from_utf8_lossy(&o.1)
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {cases} differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// A random lamp-table pattern of matcher atoms (letters of both cases, classes, `.` `*`
/// `\<` `\>` `^` `$`, an escaped delimiter), sometimes one that does not compile.
fn lamp_pattern(rng: &mut Rng) -> String {
    let atoms = [
        "a", "B", "w", "W", "ab", " ", "-", "1", ".", "*", "[ab]", "[^a]", "[a-c]", "[- ]", "\\<",
        "\\>", "\\/", "$", "x", "[0-9]", "[A-Z]", "[",
    ];
    let mut p = String::new();
    if rng.below(6) == 0 {
        p.push('^');
    }
    for _ in 0..1 + rng.below(5) {
        let a = atoms[rng.below(atoms.len())];
        // an unclosed class only now and then
        if a == "[" && rng.below(4) != 0 {
            continue;
        }
        p.push_str(a);
    }
    p
}

/// A random lamp table: patterns with xy and a factor (in and out of the gamut, with
/// some malformed numbers) or an alias of random words; rarely a bad line.
fn lamp_table(rng: &mut Rng) -> String {
    let mut t = String::from("# random table\n\n");
    for _ in 0..1 + rng.below(8) {
        let pattern = lamp_pattern(rng);
        let spec = match rng.below(8) {
            0 | 1 => format!("({})", lamp_name(rng)),
            2 => format!(
                "{} {} {}",
                rng.below(90) as f64 / 100.0,
                0.02 + rng.below(88) as f64 / 100.0,
                ["1", "0.5", "2", ".00001", "-1", "1e0"][rng.below(6)]
            ),
            3 if rng.below(4) == 0 => ["-.3 .3 1", ".3 .3", ".3 x 1", ""][rng.below(4)].into(),
            _ => format!(
                ".{} .{} .{}",
                20 + rng.below(40),
                20 + rng.below(40),
                50 + rng.below(50)
            ),
        };
        t.push_str(&format!("/{pattern}/\t{spec}\n"));
    }
    t
}

/// A random lamp name of the letters the patterns use.
fn lamp_name(rng: &mut Rng) -> String {
    let pieces = [
        "a", "A", "b", "B", "w", "W", "ab", " ", "-", "1", "x", "z", "_", "c",
    ];
    (0..1 + rng.below(6))
        .map(|_| pieces[rng.below(pieces.len())])
        .collect()
}

#[test]
fn pfilt_lamp_balance_matches_reference_on_random_tables() {
    let Some(bin) = rad_testkit::reference_bin("the live pfilt -t checks") else {
        return;
    };
    let reference = format!("{}/pfilt", bin.display());
    let ours = env!("CARGO_BIN_EXE_pfilt");
    let dir = tempfile::tempdir().unwrap();
    let mut rng = Rng(0x1a3b_7a8b);
    let mut failures = Vec::new();
    let cases = 300;
    let mut matched = 0;
    for case in 0..cases {
        let table = dir.path().join(format!("t{case}.tab"));
        std::fs::write(&table, lamp_table(&mut rng)).unwrap();
        let mut args: Vec<String> = vec!["-1".into()];
        if rng.below(3) == 0 {
            args.extend(["-e".into(), format!("{}", 0.5 + rng.below(8) as f64 / 4.0)]);
        }
        args.extend([
            "-f".into(),
            table.display().to_string(),
            "-t".into(),
            lamp_name(&mut rng),
            "fixtures/golden/pfilt/pictures/odd.hdr".into(),
        ]);
        let r = run_as(&reference, "pfilt", &args);
        let o = run_as(ours, "pfilt", &args);
        matched += usize::from(r.2);
        if r != o {
            failures.push(format!(
                "case {case}: pfilt {} with table\n{}: stdout same {}, stderr {:?} vs ours {:?}",
                args.join(" "),
                std::fs::read_to_string(&table).unwrap(),
                r.0 == o.0,
                String::from_utf8_lossy(&r.1),
                String::from_utf8_lossy(&o.1)
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {cases} differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
    eprintln!("pfilt -t: {matched} of {cases} random tables gave a picture, all identical");
    // the stream is fixed: a check that only ever saw errors would show nothing
    assert!(
        matched >= 40,
        "only {matched} of {cases} tables matched their lamp"
    );
}

/// A random hyperspectral picture (FORMAT=Radiance_spectra): NCOMP 4 to 26 samples, a
/// random wavelength range (sometimes without WAVELENGTH_SPLITS=, sometimes reversed or
/// away from the RGB peaks), smooth random spectra with a few hot pixels; at least 60 x
/// 45 pixels, so that pfilt_options' reductions leave -m its window.
fn spectral_picture(rng: &mut Rng) -> Vec<u8> {
    let nc = 4 + rng.below(23);
    let (w, h) = (60 + rng.below(30), 45 + rng.below(20));
    let mut p = format!("#?RADIANCE\nNCOMP={nc}\n");
    match rng.below(5) {
        0 => {}
        1 => p.push_str("WAVELENGTH_SPLITS= 380 480 588 780\n"),
        2 => p.push_str("WAVELENGTH_SPLITS= 1000 800 700 600\n"),
        _ => {
            let hi = 700 + rng.below(150);
            let lo = 350 + rng.below(100);
            p.push_str(&format!("WAVELENGTH_SPLITS= {hi} 588 480 {lo}\n"));
        }
    }
    p.push_str(&format!("FORMAT=Radiance_spectra\n\n-Y {h} +X {w}\n"));
    let mut out = p.into_bytes();
    let phase: Vec<usize> = (0..nc).map(|_| rng.below(200)).collect();
    for y in 0..h {
        for x in 0..w {
            let hot = rng.below(300) == 0;
            let mut top = 0u8;
            for &ph in &phase {
                let m = ((x * 3 + y * 2 + ph) % 256) as u8;
                top = top.max(m);
                out.push(m);
            }
            if top < 128 {
                let k = out.len() - nc;
                out[k] |= 0x80;
            }
            out.push(if hot { 140 } else { 126 + (x % 3) as u8 });
        }
    }
    out
}

#[test]
fn pfilt_matches_reference_on_random_hyperspectral_pictures() {
    let Some(bin) = rad_testkit::reference_bin("the live pfilt hyperspectral checks") else {
        return;
    };
    let reference = format!("{}/pfilt", bin.display());
    let ours = env!("CARGO_BIN_EXE_pfilt");
    let dir = tempfile::tempdir().unwrap();
    let mut rng = Rng(0x5bec_7a11);
    let mut failures = Vec::new();
    let cases = 60;
    let mut filtered = 0;
    for case in 0..cases {
        let picture = dir.path().join(format!("s{case}.hdr"));
        std::fs::write(&picture, spectral_picture(&mut rng)).unwrap();
        let mut args = pfilt_options(&mut rng);
        *args.last_mut().unwrap() = picture.display().to_string();
        let r = run_as(&reference, "pfilt", &args);
        let o = run_as(ours, "pfilt", &args);
        filtered += usize::from(r.2);
        if r != o {
            failures.push(format!(
                "case {case}: pfilt {}: stdout same {}, stderr {:?} vs ours {:?}",
                args.join(" "),
                r.0 == o.0,
                String::from_utf8_lossy(&r.1),
                String::from_utf8_lossy(&o.1)
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {cases} differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
    eprintln!("pfilt hyperspectral: {filtered} of {cases} random pictures filtered, all identical");
    assert!(
        filtered >= cases / 2,
        "only {filtered} of {cases} were filtered"
    );
}
