//! radcompare's command line: its options, the comparison of the two inputs by type,
//! and what it prints and returns.

use super::files::{file_order_pixels, identify, is_blank, text_lines, FileType};
use super::header::HeaderInfo;
use super::*;

/// Outcome of a whole radcompare run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunResult {
    /// 0 no significant difference, 1 different, 2 trouble.
    pub status: u8,
    pub stdout: String,
    pub stderr: String,
}

/// Run radcompare with `args` (without the program name). Files are read whole ("-"
/// for stdin as the second input, or a lone "-" option for the first).
pub fn run(args: &[String]) -> RunResult {
    let mut lim = Limits::default();
    let usage = || {
        RunResult {
        status: 2,
        stdout: String::new(),
        stderr: "Usage: radcompare [-h][-c#][-s|-w|-v][-rel min_test][-rms epsilon][-max epsilon] reference test\n".into(),
    }
    };
    let mut a = 0;
    let mut first_stdin = false;
    while a < args.len() && args[a].starts_with('-') {
        let b = args[a].as_bytes();
        match b.get(1).copied().unwrap_or(0) {
            b'h' => lim.ignore_header = !lim.ignore_header,
            b'n' => lim.escape_newlines = !lim.escape_newlines,
            b'c' => lim.comment = b.get(2).copied(),
            b's' => lim.report = Report::Quiet,
            b'w' => lim.report = lim.report.min(Report::Errors),
            b'v' => lim.report = Report::Verbose,
            b'm' => {
                a += 1;
                let Some(v) = args.get(a) else { return usage() };
                lim.max_lim = cnum::atof(v);
            }
            b'r' => {
                let which = b.get(2).copied();
                a += 1;
                let Some(v) = args.get(a) else { return usage() };
                match which {
                    Some(b'e') => lim.rel_min = cnum::atof(v),
                    Some(b'm') => lim.rms_lim = cnum::atof(v),
                    _ => return usage(),
                }
            }
            0 => {
                first_stdin = true;
                break;
            }
            _ => return usage(),
        }
        a += 1;
    }
    if a + 2 != args.len() {
        return usage();
    }
    let report = lim.report;
    let mut c = Comparer::new(lim);
    let (n1, n2) = (&args[a], &args[a + 1]);
    if n1 == n2 {
        let mut out = String::new();
        if report >= Report::Warnings {
            out.push_str("radcompare: warning - identical inputs given\n");
        }
        return RunResult {
            status: 0,
            stdout: out,
            stderr: String::new(),
        };
    }
    let read = |n: &str, stdin: bool| -> Result<Vec<u8>, String> {
        if stdin {
            let mut v = Vec::new();
            std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut v)
                .map_err(|_| "<stdin>: cannot open for reading\n".to_string())?;
            Ok(v)
        } else {
            std::fs::read(n).map_err(|_| format!("{n}: cannot open for reading\n"))
        }
    };
    let f1name = if first_stdin {
        "<stdin>".to_string()
    } else {
        n1.clone()
    };
    let second_stdin = n2 == "-";
    let f2name = if second_stdin {
        "<stdin>".to_string()
    } else {
        n2.clone()
    };
    let d1 = match read(n1, first_stdin) {
        Ok(d) => d,
        Err(e) => {
            return RunResult {
                status: 2,
                stdout: String::new(),
                stderr: e,
            }
        }
    };
    let d2 = match read(n2, second_stdin) {
        Ok(d) => d,
        Err(e) => {
            return RunResult {
                status: 2,
                stdout: String::new(),
                stderr: e,
            }
        }
    };
    let (mut h1, mut h2) = (HeaderInfo::default(), HeaderInfo::default());
    let mut out = String::new();
    let t1 = identify(&f1name, &d1, &mut h1, &mut out, report);
    let t1 = match t1 {
        Ok(t) => t,
        Err(e) => {
            return RunResult {
                status: 2,
                stdout: out,
                stderr: e,
            }
        }
    };
    if let Some(w) = h1.id_warning.take() {
        out.push_str(&w);
    }
    let t2 = match identify(&f2name, &d2, &mut h2, &mut out, report) {
        Ok(t) => t,
        Err(e) => {
            return RunResult {
                status: 2,
                stdout: out,
                stderr: e,
            }
        }
    };
    if let Some(w) = h2.id_warning.take() {
        out.push_str(&w);
    }
    c.messages = out;
    let done = |c: Comparer, ok: bool| RunResult {
        status: if ok { 0 } else { 1 },
        stdout: c.messages,
        stderr: String::new(),
    };
    if t1 != t2 {
        let m = format!(
            "radcompare: '{f1name}' format is {} and '{f2name}' is {}\n",
            t1.name(),
            t2.name()
        );
        c.say(&m);
        return done(c, false);
    }
    let ignore_header = c.limits.ignore_header || matches!(t1, FileType::Text | FileType::Binary);
    if !ignore_header {
        for (k, v1) in &h1.vars.in_order() {
            match h2.get(k) {
                None => {
                    let m = format!("radcompare: variable '{k}' missing in '{f2name}'\n");
                    c.say(&m);
                    return done(c, false);
                }
                Some(v2) => {
                    if !c.equiv_string(v1.as_bytes(), v2.as_bytes()) {
                        let m = format!("radcompare: header variable '{k}' has different values\n");
                        c.say(&m);
                        if report >= Report::Verbose {
                            let m = format!("{f1name}: {k}={v1}\n{f2name}: {k}={v2}\n");
                            c.say(&m);
                        }
                        return done(c, false);
                    }
                }
            }
        }
        let extra = h2.vars.len().saturating_sub(h1.vars.len());
        if report >= Report::Warnings && extra > 0 {
            let m =
                format!("radcompare: warning - '{f2name}' has {extra} extra header setting(s)\n");
            c.say(&m);
        }
        if report >= Report::Warnings {
            if h1.lines != h2.lines {
                c.say("radcompare: warning - headers are different lengths\n");
            }
            if t1 == FileType::Unknown {
                c.say("radcompare: warning - unrecognized format\n");
            }
        }
    }
    if report >= Report::Verbose {
        let m = format!("radcompare: data format is {}\n", t1.name());
        c.say(&m);
    }
    let ok = match t1 {
        FileType::Rgbe | FileType::Xyze => {
            if report >= Report::Verbose {
                c.say("radcompare: comparing inputs as HDR images\n");
            }
            let p1 = file_order_pixels(&d1, h1.data_start, &f1name);
            let p2 = file_order_pixels(&d2, h2.data_start, &f2name);
            match (p1, p2) {
                (Ok((r1, px1)), Ok((r2, px2))) => {
                    if r1.orient != r2.orient {
                        let m = format!("radcompare: HDR images '{f1name}' and '{f2name}' have different pixel ordering\n");
                        c.say(&m);
                        false
                    } else if (r1.xres, r1.yres) != (r2.xres, r2.yres) {
                        let m = format!("radcompare: HDR images '{f1name}' and '{f2name}' are different sizes\n");
                        c.say(&m);
                        false
                    } else {
                        let len = r1.scanlen();
                        let total = r1.xres * r1.yres;
                        let mut ok = true;
                        for k in 0..total {
                            if k >= px1.len() || k >= px2.len() {
                                c.say("radcompare: unexpected end-of-file\n");
                                ok = false;
                                break;
                            }
                            if !c.color_check(px1[k], px2[k]) {
                                c.pixel_differs(k / len, k % len, px1[k], px2[k], &f1name, &f2name);
                                ok = false;
                                break;
                            }
                        }
                        ok && c.good_rms(&f1name, &f2name)
                    }
                }
                _ => {
                    c.say("radcompare: unexpected end-of-file\n");
                    false
                }
            }
        }
        FileType::Text | FileType::Ascii => {
            if report >= Report::Verbose {
                let mut m = "radcompare: comparing inputs as ASCII text".to_string();
                if c.limits.escape_newlines {
                    m.push_str(", allowing escaped newlines");
                }
                if let Some(cc) = c.limits.comment {
                    m.push_str(&format!(
                        ", ignoring comments starting with '{}'",
                        cc as char
                    ));
                }
                m.push('\n');
                c.say(&m);
            }
            let l1 = text_lines(
                &d1[h1.data_start..],
                c.limits.escape_newlines,
                c.limits.comment,
            );
            let l2 = text_lines(
                &d2[h2.data_start..],
                c.limits.escape_newlines,
                c.limits.comment,
            );
            let (mut n1c, mut n2c) = (h1.lines, h2.lines);
            let mut j = 0;
            let mut ok = true;
            for a1 in &l1 {
                n1c += 1;
                if is_blank(a1) {
                    continue;
                }
                let mut other: Option<&Vec<u8>> = None;
                while j < l2.len() {
                    n2c += 1;
                    j += 1;
                    if !is_blank(&l2[j - 1]) {
                        other = Some(&l2[j - 1]);
                        break;
                    }
                }
                let Some(a2) = other else {
                    let m = format!("{f2name}: unexpected end-of-file\n");
                    c.say(&m);
                    ok = false;
                    break;
                };
                if !c.equiv_string(a1, a2) {
                    let mut m = format!(
                        "radcompare: inputs '{f1name}' and '{f2name}' differ at line {n1c}"
                    );
                    if n1c != n2c {
                        m.push_str(&format!("|{n2c}\n"));
                    } else {
                        m.push('\n');
                    }
                    if report >= Report::Verbose && a1.len() < 256 && a2.len() < 256 {
                        m.push_str("------------- Mismatch -------------\n");
                        m.push_str(&format!("{f1name}@{n1c}:\t{}", String::from_utf8_lossy(a1)));
                        m.push_str(&format!("{f2name}@{n2c}:\t{}", String::from_utf8_lossy(a2)));
                    }
                    c.say(&m);
                    ok = false;
                    break;
                }
            }
            if ok && l2[j..].iter().any(|l| !is_blank(l)) {
                let m = format!("{f1name}: unexpected end-of-file\n");
                c.say(&m);
                ok = false;
            }
            ok && c.good_rms(&f1name, &f2name)
        }
        FileType::Float | FileType::Double => {
            let size = if t1 == FileType::Float { 4 } else { 8 };
            let word = if size == 4 { "float" } else { "double" };
            if report >= Report::Verbose {
                let m = if size == 4 {
                    "radcompare: comparing inputs as 32-bit IEEE floats\n"
                } else {
                    "radcompare: comparing inputs as 64-bit IEEE doubles\n"
                };
                c.say(m);
            }
            let value = |d: &[u8], swap: bool| -> f64 {
                let mut b = d.to_vec();
                if swap {
                    b.reverse();
                }
                if size == 4 {
                    f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64
                } else {
                    let mut a8 = [0u8; 8];
                    a8.copy_from_slice(&b);
                    f64::from_le_bytes(a8)
                }
            };
            let v1: Vec<&[u8]> = d1[h1.data_start..].chunks_exact(size).collect();
            let v2: Vec<&[u8]> = d2[h2.data_start..].chunks_exact(size).collect();
            let mut ok = true;
            for (k, a1) in v1.iter().enumerate() {
                let Some(a2) = v2.get(k) else {
                    c.say("radcompare: unexpected end-of-file\n");
                    ok = false;
                    break;
                };
                if !c.real_check(value(a1, h1.swap), value(a2, h2.swap)) {
                    let n = k + 1;
                    let sfx = ["th", "st", "nd", "rd", "th", "th", "th", "th", "th", "th"][n % 10];
                    let m = format!("radcompare: {n}{sfx} {word} values differ\n");
                    c.say(&m);
                    ok = false;
                    break;
                }
            }
            if ok && v2.len() > v1.len() {
                c.say("radcompare: unexpected end-of-file\n");
                ok = false;
            }
            ok && c.good_rms(&f1name, &f2name)
        }
        FileType::Other(n)
            if n != "Radiance_octree"
                && n != "Radiance_tmesh"
                && n != "BSDF_RBFmesh"
                && !n.contains("indexed") =>
        {
            return RunResult {
                status: 2,
                stdout: c.messages,
                stderr: format!("radcompare: comparison of {n} data is not implemented here\n"),
            };
        }
        _ => {
            if report >= Report::Verbose {
                c.say("radcompare: comparing inputs as binary\n");
            }
            // Byte by byte after the headers; offsets are file positions (ftell).
            let (b1, b2) = (&d1[h1.data_start..], &d2[h2.data_start..]);
            let pos = b1.iter().zip(b2).position(|(x, y)| x != y);
            match pos {
                Some(p) => {
                    let m = format!(
                        "radcompare: binary files '{f1name}' and '{f2name}' differ at byte offset {}|{}\n",
                        h1.data_start + p + 1,
                        h2.data_start + p + 1
                    );
                    c.say(&m);
                    if report >= Report::Verbose {
                        let m = format!(
                            "radcompare: byte in '{f1name}' is 0x{:X}, byte in '{f2name}' is 0x{:X}\n",
                            b1[p], b2[p]
                        );
                        c.say(&m);
                    }
                    false
                }
                None if b1.len() < b2.len() => {
                    let m = format!("{f1name}: unexpected end-of-file\n");
                    c.say(&m);
                    false
                }
                None if b2.len() < b1.len() => {
                    let m = format!("{f2name}: unexpected end-of-file\n");
                    c.say(&m);
                    false
                }
                None => true,
            }
        }
    };
    done(c, ok)
}
