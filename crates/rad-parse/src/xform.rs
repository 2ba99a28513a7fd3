//! Radiance's `xform` (src/gen/xform.c): transform scene text, rewriting each primitive's
//! arguments for the new position, orientation and scale, with `-n` name prefixes, `-m`
//! modifier replacement, `-I` inversion, `-a` arrays, `-f` argument files and `!command`
//! expansion (`-e`, the default) or pass-through (`-c`).
//!
//! Output is written as Radiance writes it: a `#` header echoing the command, comments
//! copied, one primitive per block with reals in `%18.12g` (`%12.6g` for mist and
//! dielectric colours), strings re-quoted as `fputword` quotes them.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Location, ParseError};
use crate::load::{run_command_in, MAX_COMMAND_DEPTH};
use crate::otype::ObjType;
use crate::scan::{is_c_space, Item, PrimitiveRef, Reader};
use crate::transform::Transform;
use rad_cli::cfmt::Spec;

/// An xform failure: the message after `xform: fatal - `.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct XformError(pub String);

impl std::fmt::Display for XformError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for XformError {}

impl From<ParseError> for XformError {
    fn from(e: ParseError) -> Self {
        XformError(e.to_string())
    }
}

impl From<std::io::Error> for XformError {
    fn from(e: std::io::Error) -> Self {
        XformError(format!("write error: {e}"))
    }
}

fn err<T>(msg: impl Into<String>) -> Result<T, XformError> {
    Err(XformError(msg.into()))
}

/// Radiance `fputword`: quote a word that has white space or an inner quote.
pub fn put_word(s: &str, out: &mut String) {
    let b = s.as_bytes();
    let mut hasspace = false;
    let mut quote = 0u8;
    for (i, &c) in b.iter().enumerate() {
        if is_c_space(c) {
            hasspace = true;
        } else if i > 0 && c == b'"' && i + 1 < b.len() {
            quote = b'\'';
        } else if i > 0 && c == b'\'' && i + 1 < b.len() {
            quote = b'"';
        }
    }
    // Radiance 6.0a (fputword.c 3.11, 2024) also quotes the empty word.
    if b.is_empty() || hasspace || quote != 0 {
        let q = if quote == 0 { '"' } else { quote as char };
        out.push(q);
        out.push_str(s);
        out.push(q);
    } else {
        out.push_str(s);
    }
}

/// `%18.12g`, the format of xform's transformed reals.
fn g18(v: f64, out: &mut String) {
    Spec::g(12).width(18).write(out, v);
}

/// `%12.6g`, used for mist and dielectric/interface values.
fn g12(v: f64, out: &mut String) {
    Spec::g(6).width(12).write(out, v);
}

/// C `atoi`: leading white space, optional sign, digits; 0 if none.
fn atoi(s: &str) -> i64 {
    let t = s.trim_start_matches(|c: char| c.is_ascii() && is_c_space(c as u8));
    let (neg, digits) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let mut v: i64 = 0;
    for c in digits.bytes().take_while(u8::is_ascii_digit) {
        v = v.saturating_mul(10).saturating_add(i64::from(c - b'0'));
    }
    if neg {
        -v
    } else {
        v
    }
}

/// Radiance's `fgetline` over a whole text: lines with `\`-escaped newlines kept joined.
fn arg_file_lines(text: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    let mut chars = text.chars().peekable();
    let mut any = false;
    while let Some(mut c) = chars.next() {
        any = true;
        if c == '\r' {
            if chars.peek() == Some(&'\n') {
                chars.next();
            }
            c = '\n';
        }
        if c == '\n' && !cur.ends_with('\\') {
            lines.push(std::mem::take(&mut cur));
            any = false;
            continue;
        }
        cur.push(c);
    }
    if any {
        lines.push(cur);
    }
    lines
}

/// Settings of one xform pass (one `main` call in Radiance's recursion).
struct Pass {
    xav: Vec<String>,
    xfa: usize,
    tot: Transform,
    reverse: bool,
    invert: bool,
    expand: bool,
    newmod: Option<String>,
    idprefix: Option<String>,
}

/// Radiance xform's option loop and transform: the pass settings and where the file
/// names start.
fn build_pass(argv: &[String]) -> Result<(Pass, usize), XformError> {
    if argv.is_empty() {
        return err("no program name in argument list");
    }
    let mut invert = false;
    let mut expand = true;
    let mut newmod: Option<String> = None;
    let mut idprefix: Option<String> = None;
    let argc = argv.len();
    let mut a = 1;
    while a < argc {
        let arg = argv[a].as_bytes();
        if arg.first() != Some(&b'-') {
            break;
        }
        let bare = arg.len() == 2;
        match arg.get(1) {
            Some(b'm') if bare && a + 1 < argc => {
                a += 1;
                newmod.get_or_insert_with(|| argv[a].clone());
            }
            Some(b'n') if bare && a + 1 < argc => {
                a += 1;
                idprefix = Some(match idprefix {
                    None => argv[a].clone(),
                    Some(p) => format!("{p}.{}", argv[a]),
                });
            }
            Some(b'c') if bare => expand = false,
            Some(b'e') if bare => expand = true,
            Some(b'I') if bare => invert = !invert,
            _ => break,
        }
        a += 1;
    }
    let xfa = a;
    let (mut tot, used) = Transform::from_args(&argv[a..]);
    a += used;
    let mut reverse = tot.scale < 0.0;
    if reverse {
        tot.scale = -tot.scale;
    }
    if invert {
        reverse = !reverse;
    }
    if a < argc && argv[a].starts_with('-') {
        return err(format!("command line error at '{}'", argv[a]));
    }
    let pass = Pass {
        xav: argv[..a].to_vec(),
        xfa,
        tot,
        reverse,
        invert,
        expand,
        newmod,
        idprefix,
    };
    Ok((pass, a))
}

/// The xform program state shared across array and argument-file repetitions.
pub struct Xform<'w> {
    out: &'w mut dyn Write,
    nrept: i64,
    stdin_used: bool,
    stdin_text: Option<String>,
    /// Directories searched for input files (Radiance `RAYPATH`).
    pub raypath: Vec<String>,
}

impl<'w> Xform<'w> {
    pub fn new(out: &'w mut dyn Write) -> Self {
        let rp = std::env::var("RAYPATH").unwrap_or_else(|_| ".:/usr/local/lib/ray".into());
        Xform {
            out,
            nrept: 1,
            stdin_used: false,
            stdin_text: None,
            raypath: rp.split(':').map(String::from).collect(),
        }
    }

    /// Radiance xform's `main`: `argv[0]` is the program name as invoked.
    pub fn main(&mut self, argv: &[String]) -> Result<(), XformError> {
        if let Some(fi) = argv.iter().skip(1).position(|a| a == "-f") {
            return self.doargf(argv, fi + 1);
        }
        if let Some(ai) = argv.iter().skip(1).position(|a| a == "-a") {
            return self.doarray(argv, ai + 1);
        }
        let (pass, xac) = build_pass(argv)?;
        let prog = &argv[0];
        let argc = argv.len();
        self.header(&pass)?;
        if xac == argc {
            if self.stdin_used {
                return err(format!("{prog}: cannot use stdin more than once"));
            }
            let text = self.stdin()?;
            self.xform_text(&pass, &text, "standard input", None, 0)?;
        } else {
            for name in &argv[xac..] {
                let (path, dir) = self.open_main(name, pass.expand)?;
                let text = std::fs::read(&path)
                    .map_err(|e| XformError(format!("cannot open file \"{name}\": {e}")))?;
                let text = String::from_utf8_lossy(&text).into_owned();
                let shown = path.strip_prefix("./").unwrap_or(&path).to_string();
                self.xform_text(&pass, &text, &shown, dir.as_deref(), 0)?;
            }
        }
        Ok(())
    }

    /// One xform pass over scene text in memory (the options of `argv`, which must name
    /// no files; no `-a`/`-f`). `!command` lines are run only if `run_commands`, else
    /// passed through as `-c` does.
    pub fn transform_text(
        &mut self,
        argv: &[String],
        text: &str,
        run_commands: bool,
    ) -> Result<(), XformError> {
        let (mut pass, xac) = build_pass(argv)?;
        if xac != argv.len() {
            return err(format!("unexpected file argument \"{}\"", argv[xac]));
        }
        pass.expand &= run_commands;
        self.header(&pass)?;
        self.xform_text(&pass, text, "standard input", None, 0)
    }

    fn header(&mut self, pass: &Pass) -> Result<(), XformError> {
        let mut header = String::from("#");
        for w in &pass.xav {
            header.push(' ');
            header.push_str(w);
        }
        header.push('\n');
        self.out.write_all(header.as_bytes())?;
        Ok(())
    }
    fn stdin(&mut self) -> Result<String, XformError> {
        if let Some(t) = &self.stdin_text {
            return Ok(t.clone());
        }
        let mut buf = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin(), &mut buf)
            .map_err(|e| XformError(format!("cannot read standard input: {e}")))?;
        let t = String::from_utf8_lossy(&buf).into_owned();
        self.stdin_text = Some(t.clone());
        Ok(t)
    }

    /// Radiance `openmain`: find the file on RAYPATH; with command expansion, commands
    /// in it run in the file's directory (xform changes directory there).
    fn open_main(&self, name: &str, expand: bool) -> Result<(String, Option<PathBuf>), XformError> {
        let path = crate::bbox::find_on_path(name, &self.raypath)
            .ok_or_else(|| XformError(format!("cannot find file \"{name}\"")))?;
        let dir = if expand {
            Path::new(&path)
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .map(Path::to_path_buf)
        } else {
            None
        };
        Ok((path, dir))
    }

    /// Radiance `doargf`: one transform per line of an argument file.
    fn doargf(&mut self, av: &[String], fi: usize) -> Result<(), XformError> {
        let ac = av.len();
        let prog = &av[0];
        if fi >= ac - 1 || (av[fi + 1].starts_with('-') && av[fi + 1].len() > 1) {
            return err(format!("{prog}: missing file for -f option"));
        }
        let text;
        let n;
        if av[fi + 1] == "-" {
            if self.stdin_used {
                return err(format!("{prog}: cannot use stdin more than once"));
            }
            self.stdin_used = true;
            let mut buf = Vec::new();
            std::io::Read::read_to_end(&mut std::io::stdin(), &mut buf)
                .map_err(|e| XformError(format!("cannot read standard input: {e}")))?;
            text = String::from_utf8_lossy(&buf).into_owned();
            n = 100; // Radiance: "we just don't know!"
        } else {
            let bytes = std::fs::read(&av[fi + 1]).map_err(|_| {
                XformError(format!(
                    "{prog}: cannot open argument file \"{}\"",
                    av[fi + 1]
                ))
            })?;
            text = String::from_utf8_lossy(&bytes).into_owned();
            n = arg_file_lines(&text)
                .iter()
                .filter(|l| !l.is_empty() && !l.starts_with('#'))
                .count() as i64;
            if n == 0 {
                return err(format!("{prog}: empty argument file \"{}\"", av[fi + 1]));
            }
        }
        self.nrept = self.nrept.saturating_mul(n);
        let mut k = 0;
        for line in arg_file_lines(&text) {
            if line.is_empty() || line.starts_with('#') {
                writeln!(self.out, "{line}")?;
                continue;
            }
            let mut avp: Vec<String> = av[..fi].to_vec();
            avp.extend(split_arg_line(&line));
            avp.extend(av[fi + 2..].iter().cloned());
            let mut oldid = None;
            for i in 2..avp.len() {
                if avp[i - 1] == "-n" {
                    oldid = Some((i, avp[i].clone()));
                    break;
                }
            }
            match oldid {
                Some((i, old)) => avp[i] = format!("{old}.{k}"),
                None => {
                    avp.splice(1..1, ["-n".to_string(), format!("i{k}")]);
                }
            }
            self.main(&avp)?;
            k += 1;
        }
        Ok(())
    }

    /// Radiance `doarray`: `-a N` repeats the pass N times with `-i 0` ... `-i N-1`.
    fn doarray(&mut self, av: &[String], ai: usize) -> Result<(), XformError> {
        let ac = av.len();
        let n = if ai + 1 < ac { atoi(&av[ai + 1]) } else { 0 };
        if n <= 0 {
            return err(format!("{}: missing count for -a option", av[0]));
        }
        self.nrept = self.nrept.saturating_mul(n);
        let mut oldid: Option<String> = None;
        let mut id_slots = Vec::new();
        for i in 1..ac {
            if av[i - 1] == "-n" {
                oldid = Some(av[i].clone());
                id_slots.push(i);
            }
        }
        for k in 0..n {
            let newid = match &oldid {
                None => format!("a{k}"),
                Some(o) => format!("{o}.{k}"),
            };
            let mut avp = av.to_vec();
            for &i in &id_slots {
                avp[i] = newid.clone();
            }
            avp[ai] = "-i".into();
            avp[ai + 1] = k.to_string();
            if oldid.is_none() {
                avp.splice(1..1, ["-n".to_string(), newid.clone()]);
            }
            self.main(&avp)?;
        }
        Ok(())
    }

    /// Radiance `xform()`: one input stream.
    fn xform_text(
        &mut self,
        pass: &Pass,
        text: &str,
        name: &str,
        dir: Option<&Path>,
        depth: usize,
    ) -> Result<(), XformError> {
        let mut reader = Reader::new(text, name.into()).keep_comments();
        let mut nobjs = 0;
        let mut buf = String::new();
        loop {
            let item = match reader.next() {
                Ok(Some(item)) => item,
                Ok(None) => break,
                Err(e) => {
                    self.out.flush()?;
                    return Err(e.into());
                }
            };
            match item {
                Item::Comment(c) => self.out.write_all(c.as_bytes())?,
                Item::Command(cmd, line) => {
                    nobjs += 1;
                    if pass.expand {
                        let loc = Location {
                            file: reader.file().clone(),
                            line,
                        };
                        if depth >= MAX_COMMAND_DEPTH {
                            self.out.flush()?;
                            return Err(ParseError::new(
                                loc,
                                None,
                                format!(
                                    "command \"!{cmd}\" nested more than {MAX_COMMAND_DEPTH} deep (does a scene include itself?)"
                                ),
                            )
                            .into());
                        }
                        let output = match run_command_in(&cmd, dir, Some(&loc)) {
                            Ok(o) => o,
                            Err(e) => {
                                self.out.flush()?;
                                return Err(e.into());
                            }
                        };
                        self.xform_text(pass, &output, &format!("!{cmd}"), dir, depth + 1)?;
                    } else {
                        let mut s = format!("\n!{cmd}");
                        if pass.xav.len() > 1 {
                            s.push_str(&format!(" | {} -e", pass.xav[0]));
                            for (i, w) in pass.xav.iter().enumerate().skip(1) {
                                if i >= pass.xfa || w != "-c" {
                                    s.push(' ');
                                    s.push_str(w);
                                }
                            }
                        }
                        s.push('\n');
                        self.out.write_all(s.as_bytes())?;
                    }
                }
                Item::Primitive => {
                    nobjs += 1;
                    buf.clear();
                    let p = reader.current();
                    if let Err(e) = transform_primitive(pass, &p, &mut buf) {
                        self.out.write_all(buf.as_bytes())?;
                        self.out.flush()?;
                        return Err(e);
                    }
                    self.out.write_all(buf.as_bytes())?;
                }
            }
        }
        if nobjs == 0 {
            // Radiance xform's own wording, not error()'s.
            eprintln!("{}: ({name}): warning - empty file", pass.xav[0]);
        }
        Ok(())
    }
}

/// Split one line of an `-f` argument file into words the way Radiance's `doargf` does,
/// including its quirk that after a quoted word every later word also runs to the next
/// quote of the same kind (or the end of the line).
fn split_arg_line(line: &str) -> Vec<String> {
    let b = line.as_bytes();
    let mut i = 0;
    if b.first() == Some(&b'!') {
        i = 1;
    }
    if line[i..].starts_with("xform ") {
        i += 6;
    }
    let mut words = Vec::new();
    let mut inquote = 0u8;
    loop {
        while i < b.len() && is_c_space(b[i]) {
            i += 1;
        }
        if i < b.len() && (b[i] == b'"' || b[i] == b'\'') {
            inquote = b[i];
            i += 1;
        }
        if i >= b.len() {
            break;
        }
        if b[i] == b'\\' && i + 1 < b.len() {
            i += 1;
            if b[i] == b'\n' {
                continue;
            }
        }
        let start = i;
        let end;
        if inquote != 0 {
            i += 1;
            while i < b.len() && b[i] != inquote {
                i += 1;
            }
            end = i;
            if i < b.len() {
                i += 1;
            }
        } else {
            i += 1;
            while i < b.len() && !is_c_space(b[i]) {
                i += 1;
            }
            end = i;
        }
        words.push(String::from_utf8_lossy(&b[start..end]).into_owned());
    }
    words
}

fn bad(p: &PrimitiveRef<'_>) -> XformError {
    XformError(format!(
        "{}:{}: bad {} \"{}\"",
        p.file, p.line, p.kind, p.name
    ))
}

/// The type a surface becomes under `-I` (Radiance xform `tinvers`).
fn inverse_type(t: ObjType) -> ObjType {
    match t {
        ObjType::Cone => ObjType::Cup,
        ObjType::Cup => ObjType::Cone,
        ObjType::Sphere => ObjType::Bubble,
        ObjType::Bubble => ObjType::Sphere,
        ObjType::Cylinder => ObjType::Tube,
        ObjType::Tube => ObjType::Cylinder,
        other => other,
    }
}

/// Radiance `xfobject` and the per-type argument functions.
fn transform_primitive(
    pass: &Pass,
    p: &PrimitiveRef<'_>,
    out: &mut String,
) -> Result<(), XformError> {
    let t = p.kind;
    out.push('\n');
    if t.is_modifier() {
        put_word(p.modifier, out);
        out.push(' ');
        out.push_str(t.name());
        out.push(' ');
    } else {
        put_word(pass.newmod.as_deref().unwrap_or(p.modifier), out);
        out.push(' ');
        out.push_str(if pass.invert {
            inverse_type(t).name()
        } else {
            t.name()
        });
        out.push(' ');
    }
    match &pass.idprefix {
        Some(pfx) if !t.is_modifier() => put_word(&format!("{pfx}.{}", p.name), out),
        _ => put_word(p.name, out),
    }
    out.push('\n');
    let x = &pass.tot;
    let a = p.rargs;
    let pt = |i: usize| glam::DVec3::new(a[i], a[i + 1], a[i + 2]);
    let push3 = |v: glam::DVec3, out: &mut String| {
        out.push(' ');
        g18(v.x, out);
        out.push(' ');
        g18(v.y, out);
        out.push(' ');
        g18(v.z, out);
    };
    let no_strings = p.sargs.is_empty();
    match t {
        ObjType::Alias => {
            out.push('\t');
            out.push_str(p.sargs.first().map(|s| &**s).unwrap_or(""));
            out.push('\n');
        }
        ObjType::Source => {
            if !no_strings || a.len() != 4 {
                return Err(bad(p));
            }
            out.push_str("0\n0\n4");
            let d = x.vector(pt(0));
            push3(d, out);
            out.push(' ');
            g18(a[3], out);
            out.push('\n');
        }
        ObjType::Sphere | ObjType::Bubble => {
            if !no_strings || a.len() != 4 {
                return Err(bad(p));
            }
            out.push_str("0\n0\n4");
            push3(x.point(pt(0)), out);
            out.push(' ');
            g18(a[3] * x.scale, out);
            out.push('\n');
        }
        ObjType::Polygon => {
            if !no_strings || !a.len().is_multiple_of(3) {
                return Err(bad(p));
            }
            out.push_str(&format!("0\n0\n{}\n", a.len()));
            let n = a.len();
            for i in (0..n).step_by(3) {
                let v = if pass.reverse { pt(n - i - 3) } else { pt(i) };
                push3(x.point(v), out);
                out.push('\n');
            }
        }
        ObjType::Cone | ObjType::Cup | ObjType::Cylinder | ObjType::Tube | ObjType::Ring => {
            let cyl = matches!(t, ObjType::Cylinder | ObjType::Tube);
            let n = if cyl { 7 } else { 8 };
            if !no_strings || a.len() != n {
                return Err(bad(p));
            }
            out.push_str(if cyl { "0\n0\n7\n" } else { "0\n0\n8\n" });
            push3(x.point(pt(0)), out);
            out.push('\n');
            if t == ObjType::Ring {
                let mut d = x.vector(pt(3));
                if pass.invert {
                    d = -d;
                }
                push3(d, out);
            } else {
                push3(x.point(pt(3)), out);
            }
            out.push('\n');
            out.push(' ');
            g18(a[6] * x.scale, out);
            if !cyl {
                out.push(' ');
                g18(a[7] * x.scale, out);
            }
            out.push('\n');
        }
        ObjType::Glow => {
            if !no_strings || a.len() != 4 {
                return Err(bad(p));
            }
            out.push_str("0\n0\n4");
            for &v in &a[..3] {
                out.push(' ');
                g18(v, out);
            }
            out.push(' ');
            g18(a[3] * x.scale, out);
            out.push('\n');
        }
        ObjType::Spotlight => {
            if !no_strings || a.len() != 7 {
                return Err(bad(p));
            }
            out.push_str("0\n0\n7");
            for &v in &a[..4] {
                out.push(' ');
                g18(v, out);
            }
            out.push_str("\n\t");
            let d = x.vector(pt(4));
            g18(d.x, out);
            out.push(' ');
            g18(d.y, out);
            out.push(' ');
            g18(d.z, out);
            out.push('\n');
        }
        ObjType::Mist => {
            if a.len() > 7 {
                return Err(bad(p));
            }
            out.push_str(&p.sargs.len().to_string());
            for s in p.sargs {
                out.push(' ');
                match &pass.idprefix {
                    None => out.push_str(s),
                    Some(pfx) => {
                        // Each '>'-separated source name gets the prefix.
                        let mut rest: &str = s;
                        while !rest.is_empty() {
                            out.push_str(pfx);
                            out.push('.');
                            let cut = rest.find('>').map(|k| k + 1).unwrap_or(rest.len());
                            out.push_str(&rest[..cut]);
                            rest = &rest[cut..];
                        }
                    }
                }
            }
            out.push_str(&format!("\n0\n{}", a.len()));
            if a.len() > 2 {
                for &v in &a[..3] {
                    out.push(' ');
                    g12(v / x.scale, out);
                }
            }
            for &v in a.iter().skip(3) {
                out.push(' ');
                g12(v, out);
            }
            out.push('\n');
        }
        ObjType::Dielectric => {
            if !no_strings || a.len() != 5 {
                return Err(bad(p));
            }
            out.push_str("0\n0\n5");
            for &v in &a[..3] {
                out.push(' ');
                g12(v.powf(1.0 / x.scale), out);
            }
            for &v in &a[3..5] {
                out.push(' ');
                g12(v, out);
            }
            out.push('\n');
        }
        ObjType::Interface => {
            if !no_strings || a.len() != 8 {
                return Err(bad(p));
            }
            out.push_str("0\n0\n8\n");
            for half in [0, 4] {
                for (j, &v) in a[half..half + 3].iter().enumerate() {
                    if j > 0 {
                        out.push(' ');
                    }
                    g12(v.powf(1.0 / x.scale), out);
                }
                out.push(' ');
                g12(a[half + 3], out);
                out.push('\n');
            }
        }
        ObjType::Brighttext | ObjType::Colortext | ObjType::Mixtext => {
            if a.len() < 9 {
                return Err(bad(p));
            }
            strings(p.sargs, &[], out);
            out.push_str(&format!("\n0\n{}\n", a.len()));
            push3(x.point(pt(0)), out);
            out.push('\n');
            push3(x.vector(pt(3)), out);
            out.push('\n');
            push3(x.vector(pt(6)), out);
            for (i, &v) in a.iter().enumerate().skip(9) {
                if i % 3 == 0 {
                    out.push('\n');
                }
                out.push(' ');
                g18(v, out);
            }
            out.push('\n');
        }
        _ if t.has_function() || t.is_volume() => {
            // Radiance addxform: the new transform is appended after "-i 1" (which ends
            // any iteration the object's own transform left open).
            let xfargs = &pass.xav[pass.xfa..];
            let mut extra: Vec<&str> = Vec::new();
            if !xfargs.is_empty() && xfargs[0] != "-i" {
                extra.extend(["-i", "1"]);
            }
            extra.extend(xfargs.iter().map(String::as_str));
            strings(p.sargs, &extra, out);
            out.push_str("\n0\n");
            reals(a, out);
        }
        _ => {
            strings(p.sargs, &[], out);
            out.push_str("\n0\n");
            reals(a, out);
        }
    }
    Ok(())
}

/// `N s1 ... sN` with `fputword` quoting, then raw extra words (xform's own arguments).
fn strings(sargs: &[std::borrow::Cow<str>], extra: &[&str], out: &mut String) {
    out.push_str(&(sargs.len() + extra.len()).to_string());
    for s in sargs {
        out.push(' ');
        put_word(s, out);
    }
    for s in extra {
        out.push(' ');
        out.push_str(s);
    }
}

/// `N r1 ... rN` in `%18.12g`, then a newline.
fn reals(a: &[f64], out: &mut String) {
    out.push_str(&a.len().to_string());
    for &v in a {
        out.push(' ');
        g18(v, out);
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fputword_quotes_like_radiance() {
        let q = |s: &str| {
            let mut o = String::new();
            put_word(s, &mut o);
            o
        };
        assert_eq!(q("plain"), "plain");
        assert_eq!(q("two words"), "\"two words\"");
        assert_eq!(q("it's"), "\"it's\"");
        assert_eq!(q("say\"x"), "'say\"x'");
        assert_eq!(q("end'"), "end'");
        assert_eq!(q(""), "\"\"");
    }

    #[test]
    fn argument_lines_split_as_doargf() {
        assert_eq!(split_arg_line("!xform -t 1 2 3"), ["-t", "1", "2", "3"]);
        // The quote state sticks after a quoted word (Radiance doargf behaviour).
        assert_eq!(
            split_arg_line("-n \"a b\" -t 1 0 0"),
            ["-n", "a b", "-t 1 0 0"]
        );
        assert_eq!(atoi(" 12x"), 12);
        assert_eq!(atoi("-3"), -3);
    }
}
