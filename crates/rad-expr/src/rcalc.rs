//! The record calculator `rcalc`: Radiance's command line (`-e -f -i -o -s -n -l -u -b -p -w
//! -tS -in -on -id[N] -iD -if -iF -od -oD -of -oF`), its text, binary and template record
//! formats, and its output exactly as rcalc prints it (`%.9g` columns separated by tabs).

use std::io::{self, BufRead, Read, Write};

use crate::cnum::atof;
use crate::error::ExprError;
use crate::eval::{Evaluator, Warnings};
use crate::program::{ExprId, Program, Slot};
use rad_cli::cfmt::Spec;

/// rcalc's INBSIZ: longer text lines are read as several records, as fgets does.
const INBSIZ: usize = 16384;
/// calcomp's RMAXWORD, the longest string or number field of a template.
const MAX_WORD: usize = 127;

/// An rcalc failure, printed as `rcalc: fatal - ...` by the binary.
#[derive(Debug)]
pub enum RcalcError {
    Expr(ExprError),
    Usage(String),
    Io(String),
    Message(String),
}

impl std::fmt::Display for RcalcError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RcalcError::Expr(e) => write!(f, "{e}"),
            RcalcError::Usage(u) => write!(f, "{u}"),
            RcalcError::Io(m) | RcalcError::Message(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for RcalcError {}

impl From<ExprError> for RcalcError {
    fn from(e: ExprError) -> Self {
        RcalcError::Expr(e)
    }
}

impl From<io::Error> for RcalcError {
    fn from(e: io::Error) -> Self {
        RcalcError::Io(e.to_string())
    }
}

fn is_c_space(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

/// rcalc's isnum(): characters that may appear in a number field of a template.
fn is_num_char(c: u8) -> bool {
    c.is_ascii_digit() || matches!(c, b'-' | b'.' | b'+' | b'e' | b'E')
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Passive {
    Off,
    Unmatched,
    Rejected,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Binary {
    Text,
    F64 { swap: bool },
    F32 { swap: bool },
}

/// One field of a record template (`-i` / `-o`).
#[derive(Debug, Clone)]
enum Field {
    Lit(Vec<u8>),
    /// `$(name)`: index into the string variables.
    Str {
        var: usize,
        width: usize,
    },
    /// `${name}` on input: index into the input numeric variables.
    NumIn {
        var: usize,
        width: usize,
    },
    /// `${expr}` on output.
    NumOut {
        expr: ExprId,
        width: usize,
    },
}

#[derive(Debug, Clone)]
struct StrVar {
    name: String,
    val: Option<Vec<u8>>,
    preset: Option<Vec<u8>>,
}

struct NumVar {
    name: String,
    slot: Option<Slot>,
    value: f64,
    set: bool,
}

/// Everything rcalc's command line sets.
struct Rcalc {
    prog: Program,
    blnkeq: bool,
    igneol: bool,
    /// -p: pass input that matches no record to the output; -P also passes, unchanged,
    /// the records that `cond` rejects (Radiance 6 rcalc).
    passive: Passive,
    sepchar: u8,
    noinput: bool,
    itype: Binary,
    nbicols: usize,
    otype: Binary,
    incnt: i64,
    outcnt: i64,
    nowarn: bool,
    unbuff: bool,
    inpfmt: Option<Vec<Field>>,
    outfmt: Option<Vec<Field>>,
    svars: Vec<StrVar>,
    nvars: Vec<NumVar>,
}

const USAGE: &str =
    " [-b][-l][-n][-p][-w][-u][-tS][-s svar=sval][-e expr][-f source][-i infmt][-o outfmt] [file]";

/// Run rcalc with `args` (without the program name) on stdin/stdout.
pub fn run(args: &[String]) -> Result<(), RcalcError> {
    let stdout = io::stdout();
    let mut out = io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let r = run_with(args, &mut io::stdin().lock(), &mut out);
    let f = out.flush();
    r?;
    f?;
    Ok(())
}

/// Run rcalc with explicit input and output streams (the testable core of [`run`]).
pub fn run_with(
    args: &[String],
    stdin: &mut dyn BufRead,
    out: &mut dyn Write,
) -> Result<(), RcalcError> {
    let mut rc = Rcalc {
        prog: Program::for_rcalc(),
        blnkeq: true,
        igneol: false,
        passive: Passive::Off,
        sepchar: b'\t',
        noinput: false,
        itype: Binary::Text,
        nbicols: 0,
        otype: Binary::Text,
        incnt: 0,
        outcnt: 0,
        nowarn: false,
        unbuff: false,
        inpfmt: None,
        outfmt: None,
        svars: Vec::new(),
        nvars: Vec::new(),
    };
    let usage = || RcalcError::Usage(format!("Usage: rcalc{USAGE}"));
    let mut i = 0;
    let value = |i: &mut usize| -> Result<String, RcalcError> {
        *i += 1;
        args.get(*i).cloned().ok_or_else(usage)
    };
    let count = |s: &str| -> usize {
        let d: String = s.chars().take_while(char::is_ascii_digit).collect();
        if d.is_empty() {
            1
        } else {
            d.parse().unwrap_or(usize::MAX)
        }
    };
    // Like rcalc, options are read while arguments start with '-'; only the letters after
    // the dash that rcalc looks at matter ("-bx" is -b).
    while i < args.len() && args[i].starts_with('-') {
        let a = args[i].as_bytes();
        match a.get(1) {
            Some(b'b') => rc.blnkeq = !rc.blnkeq,
            Some(b'l') => rc.igneol = !rc.igneol,
            // Radiance 6: -p and -P set (not toggle) the passive mode; the last one wins
            Some(b'p') => rc.passive = Passive::Unmatched,
            Some(b'P') => rc.passive = Passive::Rejected,
            Some(b't') => rc.sepchar = a.get(2).copied().unwrap_or(0),
            Some(b's') => {
                let v = value(&mut i)?;
                rc.preset_string(&v);
            }
            Some(b'f') => {
                let name = value(&mut i)?;
                let path = crate::program::find_file(&name)
                    .ok_or_else(|| RcalcError::Message(format!("cannot find file '{name}'")))?;
                let text = std::fs::read(&path)
                    .map_err(|e| RcalcError::Message(format!("{name}: {e}")))?;
                let shown = path.to_string_lossy();
                let shown = shown.strip_prefix("./").unwrap_or(&shown).to_string();
                rc.prog.load_str(&String::from_utf8_lossy(&text), &shown)?;
            }
            Some(b'e') => {
                let e = value(&mut i)?;
                rc.prog.load_str(&e, "-e")?;
            }
            Some(b'n') => {
                rc.noinput = true;
                // Radiance 6 rcalc: -n stops constant folding for the definitions that follow
                // (a later "$1=1/0" warns and prints 0 instead of failing to parse).
                rc.prog.set_fold_constants(false);
            }
            Some(b'i') => match a.get(2) {
                None => {
                    rc.itype = Binary::Text;
                    rc.nbicols = 0;
                    let spec = value(&mut i)?;
                    let f = rc.read_format(&spec, false)?;
                    rc.inpfmt = Some(f);
                }
                Some(b'n') => rc.incnt = c_atol(&value(&mut i)?),
                Some(b'a') => {
                    rc.itype = Binary::Text;
                    rc.nbicols = 0;
                }
                Some(&c @ (b'd' | b'D' | b'f' | b'F')) => {
                    let swap = c.is_ascii_uppercase();
                    rc.itype = if c.eq_ignore_ascii_case(&b'd') {
                        Binary::F64 { swap }
                    } else {
                        Binary::F32 { swap }
                    };
                    rc.nbicols = count(&args[i][3..]);
                    let size = if c.eq_ignore_ascii_case(&b'd') { 8 } else { 4 };
                    if rc.nbicols.saturating_mul(size) > INBSIZ {
                        return Err(RcalcError::Message("too many input columns".into()));
                    }
                }
                _ => return Err(usage()),
            },
            Some(b'o') => match a.get(2) {
                None => {
                    rc.otype = Binary::Text;
                    let spec = value(&mut i)?;
                    let f = rc.read_format(&spec, true)?;
                    rc.outfmt = Some(f);
                }
                Some(b'n') => rc.outcnt = c_atol(&value(&mut i)?),
                Some(b'a') => rc.otype = Binary::Text,
                Some(b'd') => rc.otype = Binary::F64 { swap: false },
                Some(b'D') => rc.otype = Binary::F64 { swap: true },
                Some(b'f') => rc.otype = Binary::F32 { swap: false },
                Some(b'F') => rc.otype = Binary::F32 { swap: true },
                _ => return Err(usage()),
            },
            Some(b'w') => {
                rc.nowarn = !rc.nowarn;
                rc.prog.set_parse_warnings(if rc.nowarn {
                    Warnings::Count
                } else {
                    Warnings::Print
                });
            }
            Some(b'u') => rc.unbuff = !rc.unbuff,
            _ => return Err(usage()),
        }
        i += 1;
    }
    let files = &args[i..];
    if rc.passive != Passive::Off && (rc.inpfmt.is_none() || rc.outfmt.is_none()) {
        return Err(RcalcError::Message(
            "options -p and -P require -i and -o formats".into(),
        ));
    }
    if rc.noinput && !files.is_empty() {
        return Err(RcalcError::Message(
            "file argument(s) incompatible with -n".into(),
        ));
    }
    rc.run(files, stdin, out)
}

/// C's atol: leading blanks, sign, digits.
fn c_atol(s: &str) -> i64 {
    let t = s.trim_start();
    let (neg, t) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let d: String = t.chars().take_while(char::is_ascii_digit).collect();
    let v = d
        .parse::<i64>()
        .unwrap_or(if d.is_empty() { 0 } else { i64::MAX });
    if neg {
        -v
    } else {
        v
    }
}

impl Rcalc {
    fn is_blank(&self, c: Option<u8>) -> bool {
        match c {
            None => false,
            Some(c) => {
                if self.igneol {
                    is_c_space(c)
                } else {
                    c == b' ' || c == b'\t'
                }
            }
        }
    }

    fn string_var(&mut self, name: &[u8]) -> usize {
        let name = String::from_utf8_lossy(name).into_owned();
        if let Some(i) = self.svars.iter().position(|s| s.name == name) {
            return i;
        }
        self.svars.push(StrVar {
            name,
            val: None,
            preset: None,
        });
        self.svars.len() - 1
    }

    fn preset_string(&mut self, eqn: &str) {
        let Some(eq) = eqn.find('=') else {
            return;
        };
        let i = self.string_var(&eqn.as_bytes()[..eq]);
        let v = eqn.as_bytes()[eq + 1..].to_vec();
        self.svars[i].val = Some(v.clone());
        self.svars[i].preset = Some(v);
    }

    /// rcalc readfmt/readfield: a template inline (if it has a '$') or from a file.
    fn read_format(&mut self, spec: &str, output: bool) -> Result<Vec<Field>, RcalcError> {
        let text: Vec<u8> = if spec.contains('$') {
            spec.as_bytes().to_vec()
        } else {
            let t = std::fs::read(spec)
                .map_err(|e| RcalcError::Message(format!("{spec}: cannot open ({e})")))?;
            if t.is_empty() {
                return Err(RcalcError::Message(format!("{spec}: empty file")));
            }
            if t.len() >= INBSIZ - 3 {
                return Err(RcalcError::Message(format!("{spec}: format too long")));
            }
            t
        };
        let mut fields = Vec::new();
        let mut src: &[u8] = &text;
        let mut pos = 0;
        let mut added_newline = false;
        loop {
            if pos >= src.len() {
                break;
            }
            let (kind, body, width, next) = read_field(src, pos)?;
            pos = next;
            let field = match kind {
                FieldKind::Lit => Field::Lit(body),
                FieldKind::Str => Field::Str {
                    var: self.string_var(&body),
                    width,
                },
                FieldKind::Num => {
                    let name = String::from_utf8_lossy(&body).into_owned();
                    if output {
                        Field::NumOut {
                            expr: self.prog.compile_expr(&name, "-o")?,
                            width,
                        }
                    } else {
                        let var = match self.nvars.iter().position(|v| v.name == name) {
                            Some(v) => v,
                            None => {
                                self.nvars.push(NumVar {
                                    name,
                                    slot: None,
                                    value: 0.0,
                                    set: false,
                                });
                                self.nvars.len() - 1
                            }
                        };
                        Field::NumIn { var, width }
                    }
                }
            };
            fields.push(field);
            // rcalc adds a final newline to a template that lacks one (unless -l).
            if !self.igneol && pos >= src.len() && !added_newline && src.last() != Some(&b'\n') {
                src = b"\n";
                pos = 0;
                added_newline = true;
            }
        }
        Ok(fields)
    }

    fn run(
        mut self,
        files: &[String],
        stdin: &mut dyn BufRead,
        out: &mut dyn Write,
    ) -> Result<(), RcalcError> {
        // rcalc execute(): these are decided once the definitions are complete.
        let conditional = self.prog.is_var_defined("cond");
        // -n never reaches rcalc's execute(), so recno and outno stay undefined
        let records = !self.noinput;
        let recno = (records && self.prog.is_referenced("recno"))
            .then(|| self.prog.define_external("recno"));
        let outno = (records && self.prog.is_referenced("outno"))
            .then(|| self.prog.define_external("outno"));
        for v in &mut self.nvars {
            v.slot = Some(self.prog.define_external(&v.name));
        }
        let cond = self.prog.var_slot("cond");
        let max_chan = if self.prog.uses_builtin(crate::Builtin::In) {
            usize::MAX
        } else {
            self.prog.max_input_channel() as usize
        };
        let prog = std::mem::take(&mut self.prog);
        let mut ev = Evaluator::new(&prog);
        ev.set_warnings(if self.nowarn {
            Warnings::Count
        } else {
            Warnings::Print
        });
        let mut line = String::new();
        let mut bytes = Vec::new();
        if self.noinput {
            ev.clear_inputs();
            self.put_out(&mut ev, &mut line, &mut bytes, out)?;
            return Ok(());
        }
        if self.blnkeq {
            self.nb_synch();
        }
        let mut run_file = |rc: &mut Rcalc, input: &mut dyn BufRead| -> Result<(), RcalcError> {
            let mut nrecs: i64 = 0;
            let mut nout: i64 = 0;
            let mut reader = RecordReader::new(rc, input)?;
            loop {
                if !reader.next_record(rc, &mut ev, max_chan, out)? {
                    break;
                }
                nrecs += 1;
                if let Some(s) = recno {
                    ev.set(s, nrecs as f64);
                }
                if let Some(s) = outno {
                    ev.set(s, (nout + 1) as f64);
                }
                ev.invalidate();
                let take = match cond {
                    Some(c) if conditional => ev.var(c)? > 0.0,
                    _ => true,
                };
                if take {
                    rc.put_out(&mut ev, &mut line, &mut bytes, out)?;
                    nout += 1;
                } else if rc.passive == Passive::Rejected {
                    out.write_all(reader.matched())?;
                }
                if rc.incnt > 0 && nrecs >= rc.incnt {
                    break;
                }
                if rc.outcnt > 0 && nout >= rc.outcnt {
                    break;
                }
            }
            Ok(())
        };
        if files.is_empty() {
            run_file(&mut self, stdin)?;
        } else {
            for f in files {
                let file = std::fs::File::open(f)
                    .map_err(|_| RcalcError::Message(format!("{f}: cannot open")))?;
                let mut r = io::BufReader::with_capacity(1 << 16, file);
                run_file(&mut self, &mut r)?;
            }
        }
        Ok(())
    }

    /// rcalc nbsynch(): a template's leading blanks are not matched.
    fn nb_synch(&mut self) {
        let igneol = self.igneol;
        let blank = |c: u8| {
            if igneol {
                is_c_space(c)
            } else {
                c == b' ' || c == b'\t'
            }
        };
        if let Some(fmt) = &mut self.inpfmt {
            if let Some(Field::Lit(l)) = fmt.first_mut() {
                let n = l.iter().take_while(|&&c| blank(c)).count();
                l.drain(..n);
                if l.is_empty() {
                    fmt.remove(0);
                }
            }
        }
    }

    /// rcalc putout(): one output record.
    fn put_out(
        &self,
        ev: &mut Evaluator<'_>,
        line: &mut String,
        bytes: &mut Vec<u8>,
        out: &mut dyn Write,
    ) -> Result<(), RcalcError> {
        line.clear();
        bytes.clear();
        let result = if let Some(fmt) = &self.outfmt {
            self.put_rec(fmt, ev, line)
        } else if self.otype == Binary::Text {
            let mut colpos = 0u32;
            let sep = self.sepchar as char;
            let r = ev.for_each_output(|n, v| {
                if colpos == 0 {
                    colpos = 1;
                }
                while colpos < n {
                    line.push(sep);
                    colpos += 1;
                }
                Spec::g(9).write(line, v);
            });
            // after an error rcalc exits with the fields printed so far, without the newline
            if colpos > 0 && r.is_ok() {
                line.push('\n');
            }
            r
        } else {
            let mut colpos = 0u32;
            let otype = self.otype;
            ev.for_each_output(|n, v| {
                let width = if matches!(otype, Binary::F64 { .. }) {
                    8
                } else {
                    4
                };
                colpos += 1;
                while colpos < n {
                    bytes.extend(std::iter::repeat_n(0u8, width));
                    colpos += 1;
                }
                match otype {
                    Binary::F64 { swap } => {
                        let b = if swap {
                            v.to_be_bytes()
                        } else {
                            v.to_ne_bytes()
                        };
                        bytes.extend_from_slice(&b);
                    }
                    Binary::F32 { swap } => {
                        let f = v as f32;
                        let b = if swap {
                            f.to_be_bytes()
                        } else {
                            f.to_ne_bytes()
                        };
                        bytes.extend_from_slice(&b);
                    }
                    Binary::Text => {}
                }
            })
        };
        out.write_all(line.as_bytes())?;
        out.write_all(bytes)?;
        if self.unbuff {
            out.flush()?;
        }
        result.map_err(RcalcError::from)
    }

    /// rcalc putrec(): an output record through the `-o` template.
    fn put_rec(
        &self,
        fmt: &[Field],
        ev: &mut Evaluator<'_>,
        line: &mut String,
    ) -> Result<(), ExprError> {
        let mut adlast = false;
        for (k, f) in fmt.iter().enumerate() {
            let next = fmt.get(k + 1);
            let adnext = self.blnkeq
                && next.is_some()
                && !matches!(next, Some(Field::Lit(l)) if l.first() == Some(&b' '));
            match f {
                Field::Lit(l) => {
                    line.push_str(&String::from_utf8_lossy(l));
                    adlast = l.last() != Some(&b' ');
                }
                Field::Str { var, width } => {
                    let sv = &self.svars[*var];
                    let Some(val) = &sv.val else {
                        return Err(ExprError::file(&sv.name, "undefined string"));
                    };
                    let val = String::from_utf8_lossy(val);
                    let pad = width.saturating_sub(val.len());
                    if adlast {
                        line.push_str(&val);
                    }
                    if !(adlast && adnext) {
                        line.extend(std::iter::repeat_n(' ', pad));
                    }
                    if !adlast {
                        line.push_str(&val);
                    }
                    adlast = true;
                }
                Field::NumOut { expr, width } => {
                    let n = *width;
                    let dv = ev.eval_expr(*expr)?;
                    let av = dv.abs();
                    // rcalc putrec(): %g in up to 9 columns, %.{n-5}e in more, %.0f for
                    // a value within 1e-14 of a nonzero integer.
                    let mut conv = if n <= 9 { Spec::g(6) } else { Spec::e(n - 5) };
                    if av < 2147483648.0 {
                        let iv = (av + 0.5) as i64;
                        if iv != 0 && (av - iv as f64).abs() <= av * 1e-14 {
                            conv = Spec::f(0);
                        }
                    }
                    if !(adlast && adnext) {
                        conv = conv.width(n).left(adlast);
                    }
                    conv.write(line, dv);
                    adlast = true;
                }
                Field::NumIn { .. } => {}
            }
        }
        Ok(())
    }
}

enum FieldKind {
    Lit,
    Str,
    Num,
}

/// rcalc readfield(): the next template field from `src[pos..]`: its kind, its text (blanks
/// removed from names), its width in the template (including `$`, braces) and the position
/// after it.
fn read_field(
    src: &[u8],
    mut pos: usize,
) -> Result<(FieldKind, Vec<u8>, usize, usize), RcalcError> {
    let mut body = Vec::new();
    let mut width = 0;
    let kind;
    if src[pos] == b'$' {
        match src.get(pos + 1) {
            Some(b'{') | Some(b'(') => {
                let close = if src[pos + 1] == b'{' { b'}' } else { b')' };
                kind = if close == b'}' {
                    FieldKind::Num
                } else {
                    FieldKind::Str
                };
                pos += 2;
                width = 2;
                while pos < src.len() && body.len() < INBSIZ - 1 {
                    width += 1;
                    let c = src[pos];
                    pos += 1;
                    if c == close {
                        break;
                    }
                    if !is_c_space(c) {
                        body.push(c);
                    }
                }
                return Ok((kind, body, width, pos));
            }
            Some(b'$') => {
                // "$$" is a literal dollar sign
                pos += 1;
            }
            _ => return Err(RcalcError::Message("format error".into())),
        }
    }
    // literal up to the next '$'
    body.push(src[pos]);
    pos += 1;
    width += 1;
    while pos < src.len() && src[pos] != b'$' && body.len() < INBSIZ - 1 {
        body.push(src[pos]);
        pos += 1;
        width += 1;
    }
    Ok((FieldKind::Lit, body, width, pos))
}

/// Reads records of the chosen input type and sets the evaluator's inputs.
struct RecordReader<'a> {
    input: &'a mut dyn BufRead,
    buf: Vec<u8>,
    /// For templates: the whole input and the scan state of rcalc's lookahead buffer.
    data: Vec<u8>,
    beg: usize,
    pos: usize,
    /// The span of `data` the last template record matched.
    matched: (usize, usize),
}

impl<'a> RecordReader<'a> {
    /// The input text of the last record matched by the `-i` template.
    fn matched(&self) -> &[u8] {
        &self.data[self.matched.0..self.matched.1]
    }

    fn new(rc: &Rcalc, input: &'a mut dyn BufRead) -> Result<Self, RcalcError> {
        let mut data = Vec::new();
        if rc.inpfmt.is_some() {
            input.read_to_end(&mut data)?;
        }
        Ok(RecordReader {
            input,
            buf: Vec::with_capacity(256),
            data,
            beg: 0,
            pos: 0,
            matched: (0, 0),
        })
    }

    fn next_record(
        &mut self,
        rc: &mut Rcalc,
        ev: &mut Evaluator<'_>,
        max_chan: usize,
        out: &mut dyn Write,
    ) -> Result<bool, RcalcError> {
        if rc.inpfmt.is_some() {
            let got = self.template_record(rc, out)?;
            if got {
                for v in &rc.nvars {
                    if let Some(s) = v.slot {
                        ev.set(s, if v.set { v.value } else { 0.0 });
                    }
                }
                ev.clear_inputs();
            }
            return Ok(got);
        }
        match rc.itype {
            Binary::F64 { swap } | Binary::F32 { swap } => {
                let size = if matches!(rc.itype, Binary::F64 { .. }) {
                    8
                } else {
                    4
                };
                self.buf.resize(size * rc.nbicols, 0);
                if !read_full(self.input, &mut self.buf)? {
                    return Ok(false);
                }
                let inputs = ev.inputs_mut();
                inputs.clear();
                for c in self.buf.chunks_exact(size) {
                    let v = if size == 8 {
                        let mut b = [0u8; 8];
                        b.copy_from_slice(c);
                        if swap {
                            f64::from_be_bytes(b)
                        } else {
                            f64::from_ne_bytes(b)
                        }
                    } else {
                        let mut b = [0u8; 4];
                        b.copy_from_slice(c);
                        f64::from(if swap {
                            f32::from_be_bytes(b)
                        } else {
                            f32::from_ne_bytes(b)
                        })
                    };
                    inputs.push(v);
                }
                ev.invalidate();
                Ok(true)
            }
            Binary::Text => {
                self.buf.clear();
                // fgets(inpbuf, INBSIZ): a line, or its first INBSIZ-1 bytes.
                let n = (&mut *self.input)
                    .take((INBSIZ - 1) as u64)
                    .read_until(b'\n', &mut self.buf)?;
                if n == 0 {
                    return Ok(false);
                }
                let whitespace = rc.blnkeq && is_c_space(rc.sepchar);
                split_columns(&self.buf, whitespace, rc.sepchar, max_chan, ev.inputs_mut());
                ev.invalidate();
                Ok(true)
            }
        }
    }

    fn chr(&self) -> Option<u8> {
        self.data.get(self.pos).copied()
    }

    fn scan(&mut self) {
        if self.pos < self.data.len() {
            self.pos += 1;
        }
    }

    /// rcalc resetinp(): back to the home position and one character on (passing it to the
    /// output in passive mode).
    fn reset(&mut self, rc: &Rcalc, out: &mut dyn Write) -> io::Result<()> {
        if let Some(&c) = self.data.get(self.beg) {
            if rc.passive != Passive::Off {
                out.write_all(&[c])?;
            }
        }
        if self.beg < self.data.len() {
            self.beg += 1;
        }
        self.pos = self.beg;
        Ok(())
    }

    /// rcalc getrec(): the next stretch of input that matches the `-i` template.
    fn template_record(&mut self, rc: &mut Rcalc, out: &mut dyn Write) -> Result<bool, RcalcError> {
        let Some(fmt) = rc.inpfmt.take() else {
            return Ok(false);
        };
        let r = self.template_record_with(rc, &fmt, out);
        rc.inpfmt = Some(fmt);
        r
    }

    fn template_record_with(
        &mut self,
        rc: &mut Rcalc,
        fmt: &[Field],
        out: &mut dyn Write,
    ) -> Result<bool, RcalcError> {
        while self.chr().is_some() {
            if rc.blnkeq {
                while rc.is_blank(self.chr()) {
                    self.reset(rc, out)?;
                }
                if self.chr().is_none() {
                    return Ok(false);
                }
            }
            let eatline = !rc.igneol && self.chr() != Some(b'\n');
            // clearrec(): fields start fresh for every attempt
            for v in &mut rc.nvars {
                v.set = false;
            }
            for s in &mut rc.svars {
                s.val = s.preset.clone();
            }
            let mut matched = true;
            for (k, f) in fmt.iter().enumerate() {
                if !self.field(rc, f, fmt.get(k + 1)) {
                    matched = false;
                    break;
                }
            }
            if matched {
                if self.pos == self.beg && rc.incnt <= 0 {
                    // The reference repeats an empty match forever (endless output); unless
                    // -in bounds the records, stop with an error instead of hanging.
                    return Err(RcalcError::Message(
                        "input format matches an empty record (it would repeat forever)".into(),
                    ));
                }
                self.matched = (self.beg, self.pos);
                self.beg = self.pos;
                return Ok(true);
            }
            self.reset(rc, out)?;
            if eatline {
                while self.chr() != Some(b'\n') {
                    if self.chr().is_none() {
                        return Ok(false);
                    }
                    self.reset(rc, out)?;
                }
                self.reset(rc, out)?;
            }
        }
        Ok(false)
    }

    /// rcalc getfield(): match one template field at the scan position.
    fn field(&mut self, rc: &mut Rcalc, f: &Field, next: Option<&Field>) -> bool {
        let delim = match next {
            Some(Field::Lit(l)) => l.first().copied(),
            _ => None,
        };
        match f {
            Field::Lit(l) => {
                let mut k = 0;
                while k < l.len() {
                    if rc.blnkeq && rc.is_blank(Some(l[k])) {
                        if !rc.is_blank(self.chr()) {
                            return false;
                        }
                        while k < l.len() && rc.is_blank(Some(l[k])) {
                            k += 1;
                        }
                        loop {
                            self.scan();
                            if !rc.is_blank(self.chr()) {
                                break;
                            }
                        }
                    } else if Some(l[k]) == self.chr() {
                        k += 1;
                        self.scan();
                    } else {
                        return false;
                    }
                }
                true
            }
            Field::Str { var, width } => {
                let mut buf = Vec::new();
                loop {
                    let c = self.chr();
                    let inword = match c {
                        None | Some(b'\n') => false,
                        Some(c) => match delim {
                            Some(d) if rc.blnkeq => {
                                if rc.is_blank(Some(d)) {
                                    !rc.is_blank(Some(c))
                                } else {
                                    c != d
                                }
                            }
                            _ => buf.len() < *width,
                        },
                    };
                    if !inword {
                        break;
                    }
                    buf.extend(c);
                    self.scan();
                    if buf.len() >= MAX_WORD {
                        break;
                    }
                }
                let sv = &mut rc.svars[*var];
                match &sv.val {
                    None => {
                        sv.val = Some(buf);
                        true
                    }
                    Some(v) => *v == buf,
                }
            }
            Field::NumIn { var, width } => {
                let mut buf = Vec::new();
                let mut num_start: Option<usize> = None;
                loop {
                    let c = self.chr();
                    let accept = c.is_some_and(|c| {
                        (num_start.is_none() && rc.is_blank(Some(c))) || is_num_char(c)
                    });
                    let inword = if !accept {
                        false
                    } else {
                        match (delim, c) {
                            (Some(d), Some(c)) if rc.blnkeq => {
                                if rc.is_blank(Some(d)) {
                                    !rc.is_blank(Some(c))
                                } else {
                                    c != d
                                }
                            }
                            _ => buf.len() < *width,
                        }
                    };
                    if !inword {
                        break;
                    }
                    if num_start.is_none() && !rc.is_blank(c) {
                        num_start = Some(buf.len());
                    }
                    buf.extend(c);
                    self.scan();
                    if buf.len() >= MAX_WORD {
                        break;
                    }
                }
                let d = num_start.map_or(0.0, |s| atof(&buf[s..]));
                let v = &mut rc.nvars[*var];
                if !v.set {
                    v.value = d;
                    v.set = true;
                    true
                } else {
                    let rel = (v.value - d) / if d == 0.0 { 1.0 } else { d };
                    (-0.001..=0.001).contains(&rel)
                }
            }
            Field::NumOut { .. } => true,
        }
    }
}

/// Read exactly `buf.len()` bytes; false at a clean or partial end of input.
fn read_full(input: &mut dyn BufRead, buf: &mut [u8]) -> io::Result<bool> {
    let mut got = 0;
    while got < buf.len() {
        match input.read(&mut buf[got..]) {
            Ok(0) => return Ok(false),
            Ok(n) => got += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(true)
}

/// The numeric columns of a text record as rcalc's chanvalue reads them: separated by runs
/// of white space (the default) or by each `sepchar` (`-tS`, or `-b`), each read by atof.
/// Only the first `max` columns are parsed.
fn split_columns(line: &[u8], whitespace: bool, sep: u8, max: usize, out: &mut Vec<f64>) {
    out.clear();
    let mut i = 0;
    let n = line.len();
    if whitespace {
        while out.len() < max {
            while i < n && is_c_space(line[i]) {
                i += 1;
            }
            if i >= n {
                break;
            }
            let s = i;
            while i < n && !is_c_space(line[i]) {
                i += 1;
            }
            out.push(atof(&line[s..i]));
        }
    } else {
        // rcalc's in(0) does not count a last field that is only the newline; its value
        // would read as 0 anyway.
        while out.len() < max && i < n && line[i] != b'\n' {
            let s = i;
            while i < n && line[i] != sep {
                i += 1;
            }
            out.push(atof(&line[s..i]));
            i += 1; // past the separator (or the end)
        }
    }
}
