//! Live cross-check: random expressions and random records through our rcalc and the
//! reference rcalc, compared byte for byte (tolerance zero: identical printed digits, and
//! identical success or failure). Skips when RADIANCE_REF_BIN is unset.

use std::io::Write;
use std::process::{Command, Stdio};

/// xorshift64*: a fixed-seed generator, so failures are reproducible.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

const FUNCS1: &[&str] = &[
    "sin", "cos", "tan", "asin", "acos", "atan", "exp", "log", "log10", "sqrt", "floor", "ceil",
    "rand", "f1", "sq",
];

fn number(r: &mut Rng) -> String {
    match r.below(6) {
        0 => format!("{}", r.below(10)),
        1 => format!("{:.3}", r.unit() * 10.0),
        2 => format!("{}e{}", r.below(100), r.below(7) as i64 - 3),
        3 => ".5".to_string(),
        4 => "0".to_string(),
        _ => format!("{:.6}", r.unit()),
    }
}

fn expr(r: &mut Rng, depth: u32) -> String {
    if depth == 0 {
        return match r.below(5) {
            0 | 1 => number(r),
            2 => format!("${}", 1 + r.below(4)),
            3 => ["a", "b", "c", "PI", "recno"][r.below(5) as usize].to_string(),
            _ => format!("in({})", r.below(5)),
        };
    }
    let d = depth - 1;
    match r.below(12) {
        0 => format!("{}+{}", expr(r, d), expr(r, d)),
        1 => format!("{}-{}", expr(r, d), expr(r, d)),
        2 => format!("{}*{}", expr(r, d), expr(r, d)),
        3 => format!("{}/{}", expr(r, d), expr(r, d)),
        4 => format!(
            "({})^{}",
            expr(r, d),
            ["2", ".5", "-1", "3", "a"][r.below(5) as usize]
        ),
        5 => format!("-({})", expr(r, d)),
        6 => format!("if({},{},{})", expr(r, d), expr(r, d), expr(r, d)),
        7 => format!(
            "select({},{},{},{})",
            r.below(4),
            expr(r, d),
            expr(r, d),
            expr(r, d)
        ),
        8 => format!("max({},{},{})", expr(r, d), expr(r, d), expr(r, d)),
        9 => format!("min({},{})", expr(r, d), expr(r, d)),
        10 => match r.below(4) {
            0 => format!("atan2({},{})", expr(r, d), expr(r, d)),
            1 => format!("g2({},{})", expr(r, d), expr(r, d)),
            2 => format!(
                "ap({},{})",
                ["f1", "sq", "sin", "floor"][r.below(4) as usize],
                expr(r, d)
            ),
            _ => format!("+{} {{c}}", expr(r, d)),
        },
        _ => format!(
            "{}({})",
            FUNCS1[r.below(FUNCS1.len() as u64) as usize],
            expr(r, d)
        ),
    }
}

fn program(r: &mut Rng) -> String {
    let mut p = String::new();
    p.push_str(&format!("a = {};", expr(r, 2)));
    p.push_str(&format!(
        "b : {};",
        expr(r, 1).replace('$', "").replace("recno", "2")
    ));
    p.push_str(&format!("c = {};", expr(r, 2)));
    p.push_str(&format!("f1(x) = x*{} + {};", expr(r, 1), number(r)));
    p.push_str("sq(x) : x*x;");
    p.push_str(&format!(
        "g2(u,v) = u*{} - v/{};",
        expr(r, 1).replace('$', "in"),
        number(r)
    ));
    p.push_str("ap(fn,x) = fn(x)+1;");
    if r.below(3) == 0 {
        p.push_str(&format!("k : {};", number(r)));
    }
    if r.below(4) == 0 {
        p.push_str(&format!("cond = {};", expr(r, 1)));
    }
    for i in 1..=1 + r.below(5) {
        let depth = 1 + r.below(3) as u32;
        p.push_str(&format!("${i} = {};", expr(r, depth)));
    }
    p
}

fn records(r: &mut Rng) -> String {
    let mut s = String::new();
    for _ in 0..20 {
        let n = 1 + r.below(5);
        let cols: Vec<String> = (0..n)
            .map(|_| match r.below(4) {
                0 => format!("{}", r.below(1000) as i64 - 500),
                1 => format!("{:.9}", r.unit() * 2.0 - 1.0),
                2 => format!("{:e}", (r.unit() - 0.5) * 1e6),
                _ => format!("{:.3}", r.unit() * 100.0),
            })
            .collect();
        s.push_str(&cols.join("\t"));
        s.push('\n');
    }
    s
}

/// Standard output and the outcome: Some(success), or None when killed by a signal or
/// stopped after 20 s (an endless loop; the output is then cut at 1 MB).
fn run(bin: &str, args: &[String], input: &str) -> (Vec<u8>, Option<bool>) {
    let mut child = Command::new(bin)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn rcalc");
    let mut stdin = child.stdin.take().expect("stdin");
    let data = input.as_bytes().to_vec();
    // rcalc may exit before reading everything (a syntax error, -n): ignore a broken pipe
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&data);
    });
    let mut stdout = child.stdout.take().expect("stdout");
    let reader = std::thread::spawn(move || {
        use std::io::Read;
        let mut out = Vec::new();
        let mut buf = [0u8; 8192];
        while let Ok(n) = stdout.read(&mut buf) {
            if n == 0 {
                break;
            }
            if out.len() < 1 << 20 {
                out.extend_from_slice(&buf[..n]);
            }
        }
        out
    });
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
    let status = loop {
        match child.try_wait().expect("wait rcalc") {
            Some(st) => break Some(st),
            None if std::time::Instant::now() > deadline => {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            None => std::thread::sleep(std::time::Duration::from_millis(2)),
        }
    };
    let _ = writer.join();
    let out = reader.join().unwrap_or_default();
    (out, status.and_then(|s| s.code()).map(|c| c == 0))
}

/// One live cross-check against the reference rcalc: the two binaries, the trial count
/// (RCALC_LIVE_TRIALS raises it for a longer hunt) and the disagreements found so far.
struct Live {
    reference: String,
    ours: &'static str,
    trials: usize,
    failures: Vec<String>,
}

impl Live {
    /// None (after a notice) when RADIANCE_REF_BIN is unset: the check is skipped.
    fn new(what: &str) -> Option<Live> {
        let Ok(refbin) = std::env::var("RADIANCE_REF_BIN") else {
            eprintln!("skipping live rcalc {what}cross-check: RADIANCE_REF_BIN is not set");
            return None;
        };
        let trials = std::env::var("RCALC_LIVE_TRIALS")
            .ok()
            .and_then(|t| t.parse().ok())
            .unwrap_or(300);
        Some(Live {
            reference: format!("{refbin}/rcalc"),
            ours: env!("CARGO_BIN_EXE_rcalc"),
            trials,
            failures: Vec::new(),
        })
    }

    /// Run both on `args` and `input`; a disagreement is recorded (and its inputs dumped
    /// to $RCALC_LIVE_DUMP/<tag><trial>.args/.in). Where the reference crashes (endless
    /// recursion overflows its stack; its buffered output is lost), ours must fail with an
    /// error; the output is not compared. `show` puts both outputs in the report.
    fn compare(&mut self, tag: &str, trial: usize, args: &[String], input: &str, show: bool) {
        let (o, ok_o) = run(self.ours, args, input);
        let (w, ok_w) = run(&self.reference, args, input);
        let agree = match ok_w {
            None => ok_o == Some(false),
            Some(_) => o == w && ok_o == ok_w,
        };
        if agree {
            return;
        }
        if let Ok(dir) = std::env::var("RCALC_LIVE_DUMP") {
            let base = format!("{dir}/{tag}{trial}");
            let _ = std::fs::write(format!("{base}.args"), args.join("\n"));
            let _ = std::fs::write(format!("{base}.in"), input);
        }
        let mut m = format!("trial {trial}: rcalc {args:?}");
        if show {
            m.push_str(&format!(
                "\nours ({ok_o:?}):\n{}\nreference ({ok_w:?}):\n{}",
                String::from_utf8_lossy(&o),
                String::from_utf8_lossy(&w)
            ));
        }
        self.failures.push(m);
    }

    /// Fail with the first `most` disagreements, if there were any.
    fn finish(self, most: usize) {
        assert!(
            self.failures.is_empty(),
            "{} of {} differ:\n{}",
            self.failures.len(),
            self.trials,
            self.failures[..self.failures.len().min(most)].join("\n")
        );
    }
}

#[test]
fn random_expressions_match_reference_rcalc() {
    let Some(mut live) = Live::new("") else {
        return;
    };
    let mut r = Rng(0x9e37_79b9_7f4a_7c15);
    for trial in 0..live.trials {
        let prog = program(&mut r);
        let input = records(&mut r);
        let mut args = Vec::new();
        match r.below(8) {
            0 => args.push("-n".to_string()),
            1 => args.push("-w".to_string()),
            2 => args.push("-b".to_string()),
            3 => args.push("-t,".to_string()),
            _ => {}
        }
        args.push("-e".to_string());
        args.push(prog.clone());
        if r.below(6) == 0 {
            // definitions after -n are not folded, those before are
            args.push("-n".to_string());
            args.push("-e".to_string());
            args.push(format!("$9 = {};", expr(&mut r, 2)));
        }
        live.compare("trial", trial, &args, &input, true);
    }
    live.finish(5);
}

/// Chains of + - * / with constants and parentheses, compared bit for bit through `-od`:
/// the reference folds and reassociates constants in its own way (see parse.rs
/// folded_sum / folded_product), which only binary output shows.
fn chain(r: &mut Rng, depth: u32) -> String {
    let leaf = |r: &mut Rng| match r.below(5) {
        0 => format!("${}", 1 + r.below(3)),
        1 => ["x", "y", "0.1", "3.3", "49"][r.below(5) as usize].to_string(),
        2 => number(r),
        3 => format!("{:.17}", r.unit() * 3.0),
        _ => format!("{}", 1 + r.below(60)),
    };
    let n = 2 + r.below(4);
    let mut s = if depth > 0 && r.below(3) == 0 {
        format!("({})", chain(r, depth - 1))
    } else {
        leaf(r)
    };
    for _ in 0..n {
        let op = ["+", "-", "*", "/"][r.below(4) as usize];
        let t = if depth > 0 && r.below(3) == 0 {
            format!("({})", chain(r, depth - 1))
        } else {
            leaf(r)
        };
        s.push_str(op);
        s.push_str(&t);
    }
    s
}

#[test]
fn arithmetic_chains_match_reference_rcalc_bit_for_bit() {
    let Some(mut live) = Live::new("-od ") else {
        return;
    };
    let mut r = Rng(0x2545_f491_4f6c_dd1d);
    for trial in 0..live.trials {
        let mut prog = format!(
            "x = {:.17}; y = $2*{};",
            r.unit() * 10.0 - 5.0,
            number(&mut r)
        );
        for i in 1..=3 {
            prog.push_str(&format!("${i} = {};", chain(&mut r, 2)));
        }
        let input = records(&mut r);
        let mut args = Vec::new();
        if r.below(4) == 0 {
            args.push("-n".to_string());
        }
        args.extend(["-od".to_string(), "-e".to_string(), prog]);
        live.compare("chain", trial, &args, &input, false);
    }
    live.finish(5);
}

/// Random record templates (`-i`, `-o`, with -b -l -p -P toggles) over random text.
#[test]
fn random_templates_match_reference_rcalc() {
    let Some(mut live) = Live::new("template ") else {
        return;
    };
    let mut r = Rng(0x5151_7272_9393_b4b4);
    let lits = ["a=", " b=", ",", " ", "  ", ":", "x", "\t", "name ", "$$"];
    for trial in 0..live.trials {
        let mut fmt = String::new();
        let nf = 1 + r.below(4);
        for k in 0..nf {
            if k > 0 || r.below(2) == 0 {
                fmt.push_str(lits[r.below(lits.len() as u64) as usize]);
            }
            match r.below(3) {
                0 => fmt.push_str(&format!("$({})", ["s", "t"][r.below(2) as usize])),
                _ => fmt.push_str(&format!("${{{}}}", ["u", "v", "w"][r.below(3) as usize])),
            }
        }
        if r.below(2) == 0 {
            fmt.push_str(lits[r.below(lits.len() as u64) as usize]);
        }
        let mut input = String::new();
        for _ in 0..12 {
            let nw = 1 + r.below(5);
            for k in 0..nw {
                if k > 0 || r.below(3) == 0 {
                    input.push_str(lits[r.below(lits.len() as u64 - 1) as usize]);
                }
                match r.below(4) {
                    0 => input.push_str(["bob", "al", "x1", "-"][r.below(4) as usize]),
                    1 => input.push_str(&format!("{}", r.below(100))),
                    2 => input.push_str(&format!("{:.3}", r.unit() * 10.0 - 5.0)),
                    _ => input.push_str(&format!("{:e}", r.unit() * 1e5)),
                }
            }
            input.push('\n');
        }
        let mut args = Vec::new();
        for (opt, p) in [("-b", 5), ("-l", 5), ("-p", 4), ("-P", 6)] {
            if r.below(p) == 0 {
                args.push(opt.to_string());
            }
        }
        if r.below(3) == 0 {
            args.push("-s".to_string());
            args.push("s=bob".to_string());
        }
        // a template that can match nothing makes the reference repeat it forever (ours
        // refuses it); -in keeps both finite so the rest can still be compared
        args.push("-in".to_string());
        args.push("40".to_string());
        args.push("-i".to_string());
        args.push(fmt.clone());
        let outfmt = fmt.replace("${w}", "${ w*2 }").replace("${u}", "${u+1000}");
        if r.below(3) == 0 {
            args.push("-e".to_string());
            args.push("$1=u;$2=v+w;cond=u-1".to_string());
        } else {
            args.push("-o".to_string());
            args.push(format!("<{outfmt}>"));
        }
        live.compare("tmpl", trial, &args, &input, true);
    }
    live.finish(3);
}
