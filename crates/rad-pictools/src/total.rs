//! total: sum up (multiply, take the extremes of, average) columns of numbers, as
//! Radiance's src/cal/total.c: ASCII records split on white space or the -t character
//! (read as its fgets does, so a line over 131071 bytes is two records), binary float
//! or double records (-if, -id), results printed with `%.9g` (or binary, -of, -od),
//! a result at every blank line, every -N lines, and at the end of each file.

use std::io::{BufRead, Write};

use rad_cli::cfmt::write_g;

/// total.c's MAXCOL.
const MAX_COLUMNS: usize = 8192;
/// The buffer fgets reads a line into (16 * MAXCOL bytes, with its terminating NUL).
const LINE_BUFFER: usize = 16 * MAX_COLUMNS;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Func {
    Add,
    Mult,
    Max,
    Min,
}

impl Func {
    /// total.c's init_val: what a column starts at, and what an empty field reads as.
    fn initial(self) -> f64 {
        match self {
            Func::Add => 0.0,
            Func::Mult => 1.0,
            Func::Max => -1e12,
            Func::Min => 1e12,
        }
    }
}

/// Binary input or output: doubles, floats, or ASCII.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Binary {
    Ascii,
    Double,
    Float,
}

struct Options {
    func: Func,
    power: f64,
    mean: bool,
    count: i64,
    input_columns: usize,
    input: Binary,
    output: Binary,
    tab: u8,
    subtotal: bool,
    in_limit: i64,
    out_limit: i64,
}

/// Run total with its command line (`argv[0]` first), reading `stdin` when no file is
/// named; messages go to stderr. Returns the exit status (0, or 1/2 when an input could
/// not be opened, as total's), writing results to `out` as they are made.
pub fn run_on(argv: &[String], stdin: &mut dyn BufRead, out: &mut dyn Write) -> u8 {
    let argv0 = argv.first().map(String::as_str).unwrap_or("total");
    let mut o = Options {
        func: Func::Add,
        power: 0.0,
        mean: false,
        count: 0,
        input_columns: 0,
        input: Binary::Ascii,
        output: Binary::Ascii,
        tab: b'\t',
        subtotal: false,
        in_limit: 0,
        out_limit: 0,
    };
    let usage = || {
        eprintln!(
            "Usage: {argv0} [-m][-sE|p|u|l][-tC][-i{{f|d}}[N]][-o{{f|d}}][-count [-r]] [file..]"
        );
        1
    };
    let mut a = 1;
    while a < argv.len() {
        let w = argv[a].as_bytes();
        if w.first() != Some(&b'-') {
            break;
        }
        let c1 = w.get(1).copied().unwrap_or(0);
        let c2 = w.get(2).copied().unwrap_or(0);
        if c1.is_ascii_digit() {
            o.count = i64::from(rad_cli::cnum::atoi(&w[1..]));
            a += 1;
            continue;
        }
        match c1 {
            b'm' => o.mean = !o.mean,
            b'p' => o.func = Func::Mult,
            b's' => {
                o.func = Func::Add;
                o.power = rad_cli::cnum::atof(&w[2..]);
            }
            b'u' => o.func = Func::Max,
            b'l' => o.func = Func::Min,
            b't' => o.tab = c2,
            b'r' => o.subtotal = !o.subtotal,
            b'i' => match c2 {
                b'n' => {
                    a += 1;
                    // total dereferences a missing count (a crash); ours is the usage
                    let Some(v) = argv.get(a) else { return usage() };
                    o.in_limit = rad_cli::cnum::atol(v);
                }
                b'a' => o.input = Binary::Ascii,
                b'd' | b'f' => {
                    let n = if w.get(3).is_some_and(u8::is_ascii_digit) {
                        rad_cli::cnum::atoi(&w[3..]) as i64
                    } else {
                        1
                    };
                    if n > MAX_COLUMNS as i64 {
                        eprintln!("{argv0}: too many input columns");
                        return 1;
                    }
                    o.input_columns = n.max(0) as usize;
                    o.input = if n == 0 {
                        Binary::Ascii
                    } else if c2 == b'd' {
                        Binary::Double
                    } else {
                        Binary::Float
                    };
                }
                _ => return usage(),
            },
            b'o' => match c2 {
                b'n' => {
                    a += 1;
                    let Some(v) = argv.get(a) else { return usage() };
                    o.out_limit = rad_cli::cnum::atol(v);
                }
                b'a' => o.output = Binary::Ascii,
                b'd' => o.output = Binary::Double,
                b'f' => o.output = Binary::Float,
                _ => return usage(),
            },
            _ => return usage(),
        }
        a += 1;
    }
    if o.mean && o.func == Func::Max {
        eprintln!("{argv0}: average maximum?!");
        return 1;
    }
    if o.mean && o.func == Func::Min {
        eprintln!("{argv0}: average minimum?!");
        return 1;
    }
    let mut state = State {
        records_out: 0,
        tally: vec![0.0; MAX_COLUMNS],
        sign: vec![1; MAX_COLUMNS],
        fields: vec![0.0; MAX_COLUMNS],
        line: Vec::with_capacity(256),
    };
    if a >= argv.len() {
        return match state.execute(&o, stdin, out) {
            Ok(()) => 0,
            Err(_) => 1,
        };
    }
    let mut status = 0;
    while a < argv.len() && (o.out_limit <= 0 || state.records_out < o.out_limit) {
        let name = &argv[a];
        match std::fs::File::open(name) {
            Ok(f) => {
                let mut r = std::io::BufReader::with_capacity(1 << 16, f);
                if state.execute(&o, &mut r, out).is_err() {
                    status = 2;
                }
            }
            Err(_) => {
                eprintln!("{name}: cannot open");
                status = 2;
            }
        }
        a += 1;
    }
    status
}

struct State {
    records_out: i64,
    tally: Vec<f64>,
    sign: Vec<i8>,
    fields: Vec<f64>,
    line: Vec<u8>,
}

impl State {
    /// total.c's execute() over one input.
    fn execute(
        &mut self,
        o: &Options,
        input: &mut dyn BufRead,
        out: &mut dyn Write,
    ) -> std::io::Result<()> {
        let mut lines_total: i64 = 0;
        let mut eof = false;
        while !eof {
            if lines_total == 0 {
                if o.func == Func::Mult {
                    self.tally.fill(0.0);
                    self.sign.fill(1);
                } else {
                    self.tally.fill(o.func.initial());
                }
            }
            let mut ncol = 0;
            let mut nlin: i64 = 0;
            while (o.count <= 0 || nlin < o.count) && (o.in_limit <= 0 || nlin < o.in_limit) {
                let nread = self.record(o, input, &mut eof)?;
                if nread == 0 {
                    break;
                }
                for n in 0..nread {
                    let v = self.fields[n];
                    match o.func {
                        Func::Add => {
                            if v == 0.0 {
                                continue;
                            }
                            if o.power != 0.0 {
                                self.tally[n] += v.abs().powf(o.power);
                            } else {
                                self.tally[n] += v;
                            }
                        }
                        Func::Mult => {
                            let mut v = v;
                            if v == 0.0 {
                                self.sign[n] = 0;
                            } else if v < 0.0 {
                                self.sign[n] = -self.sign[n];
                                v = -v;
                            }
                            if self.sign[n] != 0 {
                                self.tally[n] += v.ln();
                            }
                        }
                        Func::Max => {
                            if v > self.tally[n] {
                                self.tally[n] = v;
                            }
                        }
                        Func::Min => {
                            if v < self.tally[n] {
                                self.tally[n] = v;
                            }
                        }
                    }
                }
                ncol = ncol.max(nread);
                nlin += 1;
            }
            if nlin == 0 {
                break;
            }
            lines_total += nlin;
            let mut result = Vec::with_capacity(ncol);
            for n in 0..ncol {
                let mut r = self.tally[n];
                if o.mean {
                    r /= lines_total as f64;
                    if o.func == Func::Add && o.power != 0.0 && r != 0.0 {
                        r = r.powf(1.0 / o.power);
                    }
                }
                if o.func == Func::Mult {
                    r = f64::from(self.sign[n]) * r.exp();
                }
                result.push(r);
            }
            put_record(o, &result, out)?;
            self.records_out += 1;
            if o.out_limit > 0 && self.records_out >= o.out_limit {
                break;
            }
            if !o.subtotal {
                lines_total = 0;
            }
            if o.in_limit > 0 && nlin >= o.in_limit {
                break;
            }
        }
        Ok(())
    }

    /// total.c's getrecord: the number of fields read into `self.fields` (0 at a blank
    /// line or the end of the input; `eof` set at the end).
    fn record(
        &mut self,
        o: &Options,
        input: &mut dyn BufRead,
        eof: &mut bool,
    ) -> std::io::Result<usize> {
        let size = match o.input {
            Binary::Ascii => 0,
            Binary::Double => 8,
            Binary::Float => 4,
        };
        if size > 0 {
            let want = size * o.input_columns;
            self.line.clear();
            let got = read_up_to(input, &mut self.line, want)?;
            if got < want {
                *eof = true;
            }
            let n = got / size;
            for (i, chunk) in self.line.chunks_exact(size).take(n).enumerate() {
                self.fields[i] = if size == 8 {
                    f64::from_ne_bytes(chunk.try_into().unwrap_or([0; 8]))
                } else {
                    f64::from(f32::from_ne_bytes(chunk.try_into().unwrap_or([0; 4])))
                };
            }
            return Ok(n);
        }
        if !fgets(input, &mut self.line, LINE_BUFFER - 1)? {
            *eof = true;
            return Ok(0);
        }
        let tab = o.tab;
        let white_tab = tab.is_ascii_whitespace() || tab == 0x0b;
        let line = &self.line;
        let mut cp = 0;
        let mut nf = 0;
        while nf < MAX_COLUMNS {
            while cp < line.len() && is_space(line[cp]) {
                cp += 1;
            }
            if cp >= line.len() {
                break;
            }
            let start = cp;
            while cp < line.len()
                && !(if white_tab {
                    is_space(line[cp])
                } else {
                    line[cp] == tab
                })
            {
                cp += 1;
            }
            let field = &line[start..cp];
            if cp < line.len() {
                cp += 1;
            }
            self.fields[nf] = if field.is_empty() || is_space(field[0]) {
                o.func.initial()
            } else {
                rad_cli::cnum::atof(field)
            };
            nf += 1;
        }
        Ok(nf)
    }
}

/// C's isspace in the C locale.
fn is_space(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

/// C's fgets into a buffer of `max + 1` bytes: up to and including a newline, at most
/// `max` bytes. A NUL byte ends the string as C sees it. False at the end of the input.
fn fgets(input: &mut dyn BufRead, line: &mut Vec<u8>, max: usize) -> std::io::Result<bool> {
    line.clear();
    while line.len() < max {
        let buf = input.fill_buf()?;
        if buf.is_empty() {
            break;
        }
        let room = max - line.len();
        let take = buf.len().min(room);
        match buf[..take].iter().position(|&c| c == b'\n') {
            Some(i) => {
                line.extend_from_slice(&buf[..=i]);
                input.consume(i + 1);
                break;
            }
            None => {
                line.extend_from_slice(&buf[..take]);
                input.consume(take);
            }
        }
    }
    if line.is_empty() {
        return Ok(false);
    }
    if let Some(z) = line.iter().position(|&c| c == 0) {
        line.truncate(z);
    }
    Ok(true)
}

/// Read up to `want` bytes (fewer only at the end of the input).
fn read_up_to(input: &mut dyn BufRead, buf: &mut Vec<u8>, want: usize) -> std::io::Result<usize> {
    while buf.len() < want {
        let b = input.fill_buf()?;
        if b.is_empty() {
            break;
        }
        let take = b.len().min(want - buf.len());
        buf.extend_from_slice(&b[..take]);
        input.consume(take);
    }
    Ok(buf.len())
}

/// total.c's putrecord.
fn put_record(o: &Options, values: &[f64], out: &mut dyn Write) -> std::io::Result<()> {
    match o.output {
        Binary::Double => {
            for v in values {
                out.write_all(&v.to_ne_bytes())?;
            }
        }
        Binary::Float => {
            for v in values {
                out.write_all(&(*v as f32).to_ne_bytes())?;
            }
        }
        Binary::Ascii => {
            let mut s = String::with_capacity(values.len() * 12);
            for (i, v) in values.iter().enumerate() {
                write_g(&mut s, *v, 9);
                if i + 1 < values.len() {
                    s.push(o.tab as char);
                }
            }
            s.push('\n');
            out.write_all(s.as_bytes())?;
            if !o.subtotal {
                out.flush()?;
            }
        }
    }
    Ok(())
}
