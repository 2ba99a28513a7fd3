//! Live cross-checks against the reference Radiance (skipped, with a notice, when
//! RADIANCE_REF_BIN is unset): random pictures encoded by the reference's pvalue -r
//! equal our encoding of the same values; our pvalue prints exactly what the
//! reference's prints for them, in random scanline orientations and options.

use rad_picture::Picture;
use rad_testkit::{reference_bin, Rng};
use std::os::unix::process::CommandExt;
use std::process::{Command, Stdio};

/// Random values with runs (so run-length coding has work), zeros, negatives, and a
/// wide dynamic range.
fn random_values(rng: &mut Rng, n: usize) -> Vec<[f64; 3]> {
    let mut v = Vec::with_capacity(n);
    while v.len() < n {
        let kind = rng.below(10);
        let c = match kind {
            0 => [0.0; 3],
            1 => [-rng.uniform(), rng.uniform(), 0.0],
            _ => {
                let scale = 10f64.powf(rng.uniform() * 12.0 - 6.0);
                [
                    rng.uniform() * scale,
                    rng.uniform() * scale,
                    rng.uniform() * scale,
                ]
            }
        };
        let run = if rng.below(3) == 0 {
            1 + rng.below(200)
        } else {
            1
        };
        for _ in 0..run.min(n - v.len()) {
            v.push(c);
        }
    }
    v
}

fn run(
    bin: &str,
    arg0: &str,
    args: &[&str],
    stdin: &[u8],
    dir: &std::path::Path,
) -> (Vec<u8>, bool) {
    use std::io::Write;
    let out = dir.join("stdout");
    let mut child = Command::new(bin)
        .arg0(arg0)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(std::fs::File::create(&out).unwrap())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let _ = child.stdin.take().unwrap().write_all(stdin);
    let ok = child.wait().unwrap().success();
    (std::fs::read(&out).unwrap(), ok)
}

fn pixel_offset(bytes: &[u8]) -> usize {
    let blank = bytes.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    blank + bytes[blank..].iter().position(|&c| c == b'\n').unwrap() + 1
}

#[test]
fn random_pictures_encode_and_print_as_the_reference() {
    let Some(rbin) = reference_bin("the live pvalue checks") else {
        return;
    };
    let rbin = rbin.display();
    let ref_pvalue = format!("{rbin}/pvalue");
    let our_pvalue = env!("CARGO_BIN_EXE_pvalue");
    let dir = tempfile::tempdir().unwrap();
    let seed = std::env::var("RAD_PICTURE_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed_1234_u64);
    let mut rng = Rng(seed);
    let orients = [
        "-y {h} +x {w}",
        "-y {h} -x {w}",
        "+y {h} +x {w}",
        "+y {h} -x {w}",
        "+x {w} -y {h}",
        "-x {w} +y {h}",
    ];
    let forward_opts: [&[&str]; 6] = [
        &[],
        &["-h", "-H", "-df"],
        &["-o", "-b"],
        &["-u", "-pr"],
        &["-dd", "-e", "+1"],
        &["-di", "-R"],
    ];
    for case in 0..24 {
        let w = [1, 5, 16, 17, 18, 64, 127, 128, 129, 300][rng.below(10)];
        let h = 1 + rng.below(20);
        let vals = random_values(&mut rng, w * h);
        let mut text = String::new();
        for v in &vals {
            text.push_str(&format!("{:e} {:e} {:e}\n", v[0], v[1], v[2]));
        }
        // Encoding: the reference's pvalue -r vs our writer on the same float values.
        let hs = h.to_string();
        let ws = w.to_string();
        let (refpic, ok) = run(
            &ref_pvalue,
            "pvalue",
            &["-r", "-h", "-d", "-y", &hs, "+x", &ws],
            text.as_bytes(),
            dir.path(),
        );
        assert!(ok, "case {case}: reference pvalue -r failed");
        let mut ours = Picture::new(w, h);
        for (p, v) in ours.pixels.iter_mut().zip(&vals) {
            *p = [v[0] as f32, v[1] as f32, v[2] as f32];
        }
        let mine = ours.to_bytes();
        assert!(
            refpic[pixel_offset(&refpic)..] == mine[pixel_offset(&mine)..],
            "case {case} (seed {seed}, {w} x {h}): pixel bytes differ from the reference's pvalue -r"
        );
        // Printing: a random orientation written by the reference, then both pvalues.
        let o = orients[rng.below(orients.len())]
            .replace("{h}", &hs)
            .replace("{w}", &ws);
        let mut args = vec!["-r", "-h", "-d"];
        args.extend(o.split_whitespace());
        let (pic, ok) = run(&ref_pvalue, "pvalue", &args, text.as_bytes(), dir.path());
        assert!(ok);
        std::fs::write(dir.path().join("pic.hdr"), &pic).unwrap();
        for opts in forward_opts {
            let mut a: Vec<&str> = opts.to_vec();
            a.push("pic.hdr");
            let (r, rok) = run(&ref_pvalue, "pvalue", &a, b"", dir.path());
            let (m, mok) = run(our_pvalue, "pvalue", &a, b"", dir.path());
            assert_eq!(rok, mok, "case {case} {a:?}: exit status");
            assert!(
                r == m,
                "case {case} (seed {seed}) pvalue {a:?} on {o}: output differs"
            );
        }
    }
}

#[test]
fn every_picture_of_the_radiance_test_suite_reads_and_re_encodes() {
    // The pictures shipped in Radiance's source tree (test/), when it is present
    // (RADIANCE_SRC, default /work/radiance-src): each must decode, and re-encode to
    // its own pixel bytes where its writer used Radiance's run-length coder.
    let src = std::env::var("RADIANCE_SRC").unwrap_or_else(|_| "/work/radiance-src".into());
    let dir = std::path::Path::new(&src).join("test");
    if !dir.is_dir() {
        eprintln!("skipping: no Radiance source tree at {src}");
        return;
    }
    let mut files = Vec::new();
    let mut stack = vec![dir];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "hdr" || x == "pic") {
                files.push(p);
            }
        }
    }
    files.sort();
    let (mut identical, mut total) = (0, 0);
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        if bytes.is_empty() {
            eprintln!("{}: empty file, skipped", f.display());
            continue;
        }
        let pic =
            Picture::from_bytes(&bytes, &f.display().to_string()).unwrap_or_else(|e| panic!("{e}"));
        let ours = pic.to_bytes();
        let same = ours[pixel_offset(&ours)..] == bytes[pixel_offset(&bytes)..];
        eprintln!(
            "{} {}x{} {}",
            f.display(),
            pic.width,
            pic.height,
            if same {
                "pixel bytes identical"
            } else {
                "re-encoded differently"
            }
        );
        // Scanlines of 8..16 pixels were run-length coded before Radiance 6 (MINELEN 8)
        // and are flat now; from 17 pixels on the coding is the same in every version.
        assert!(
            same || pic.width < 17,
            "{}: pixel bytes differ after re-encoding",
            f.display()
        );
        identical += same as usize;
        total += 1;
    }
    eprintln!("{identical} of {total} Radiance test pictures re-encode to identical pixel bytes");
    assert!(total > 0);
}
