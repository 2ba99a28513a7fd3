//! The .rad grammar as Radiance's `readobj`, `fgetword` and `readfargs` read it: a
//! zero-copy reader over one file's text that yields primitives (borrowing the text)
//! and `!command` lines, with the line of each and the column of each error.
//!
//! The rules reproduced (Radiance 6 `src/common/readobj.c`, `fgetword.c`, `readfargs.c`,
//! `words.c`): between primitives, white space is skipped, `#` starts a comment running
//! to the end of the line and `!` a command line (with `\`-escaped newlines); a primitive
//! is `modifier type identifier` then, for `alias`, one word (the referenced modifier),
//! otherwise `N s1..sN  M i1..iM  K r1..rK`. Words are separated by any white space;
//! quotes (`"` or `'`, no escapes) may open and close anywhere inside a word and are
//! removed, shell-like (`"p4"0` is `p40`): that is how the reference Radiance 6.0a reads
//! (its 2023 `fgetword`; the 2021 source in radiance-src ended a word at the closing
//! quote). Counts must be integers (`isint`), reals numbers as `isflt` defines them (no
//! `inf`/`nan`; `1e400` is read as infinity, like `atof`). A `#` inside a primitive is
//! an ordinary word, as in Radiance. Integer arguments must be 0 in number, as Radiance
//! is compiled without `IARGS`.
//!
//! Deliberate differences, all turning Radiance's silent acceptance into errors: an
//! unterminated quote is an error (Radiance takes the rest of the file), and words are
//! not cut at Radiance's 511-character `MAXSTR` limit.

use std::borrow::Cow;
use std::sync::Arc;

use rad_cli::cnum;

use crate::error::{Location, ParseError};
use crate::otype::ObjType;

/// Byte classes of the word scanner: C `isspace` separators, and the bytes that end the
/// fast path of a word (quotes, NUL).
const SPACE: u8 = 1;
const SPECIAL: u8 = 2;
static CLASS: [u8; 256] = {
    let mut t = [0u8; 256];
    t[b' ' as usize] = SPACE;
    t[b'\t' as usize] = SPACE;
    t[b'\n' as usize] = SPACE;
    t[0x0b] = SPACE;
    t[0x0c] = SPACE;
    t[b'\r' as usize] = SPACE;
    t[b'"' as usize] = SPECIAL;
    t[b'\'' as usize] = SPECIAL;
    t[0] = SPECIAL;
    t
};

/// C's `isspace` in the "C" locale: the separators of Radiance words.
#[inline]
pub(crate) fn is_c_space(b: u8) -> bool {
    CLASS[b as usize] == SPACE
}

/// A primitive as read, borrowing the scene text (and the reader's argument buffers).
#[derive(Debug, Clone, Copy)]
pub struct PrimitiveRef<'a> {
    pub modifier: &'a str,
    pub kind: ObjType,
    pub name: &'a str,
    /// String arguments; for `alias`, the one referenced modifier.
    pub sargs: &'a [Cow<'a, str>],
    /// Integer arguments (always empty: Radiance is compiled without `IARGS`).
    pub iargs: &'a [i64],
    pub rargs: &'a [f64],
    pub file: &'a Arc<str>,
    pub line: usize,
}

/// What the reader found next.
#[derive(Debug)]
pub(crate) enum Item<'a> {
    /// A primitive, available from [`Reader::current`].
    Primitive,
    /// A `!command` line (without the `!`), with the line it started on.
    Command(String, usize),
    /// A comment from its `#` through its newline (only when comments are kept).
    Comment(&'a str),
}

/// A word and the byte offset it started at.
struct Word<'a> {
    text: Cow<'a, str>,
    start: usize,
}

/// Reads one text (a file, stdin, or a command's output) primitive by primitive.
pub(crate) struct Reader<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    line_start: usize,
    file: Arc<str>,
    keep_comments: bool,
    raw_alias: bool,
    // The current primitive, overwritten by each `next`.
    modifier: Cow<'a, str>,
    kind: ObjType,
    name: Cow<'a, str>,
    prim_line: usize,
    sargs: Vec<Cow<'a, str>>,
    rargs: Vec<f64>,
}

impl<'a> Reader<'a> {
    pub(crate) fn new(text: &'a str, file: Arc<str>) -> Self {
        Reader {
            text,
            bytes: text.as_bytes(),
            pos: 0,
            line: 1,
            line_start: 0,
            file,
            keep_comments: false,
            raw_alias: false,
            modifier: Cow::Borrowed(""),
            kind: ObjType::Polygon,
            name: Cow::Borrowed(""),
            prim_line: 0,
            sargs: Vec::new(),
            rargs: Vec::new(),
        }
    }

    /// Return comments as items instead of skipping them (xform echoes them).
    pub(crate) fn keep_comments(mut self) -> Self {
        self.keep_comments = true;
        self
    }

    /// Read an alias's target as Radiance's getbbox does (`readobj2`: `fscanf("%*s")`, a
    /// white-space delimited word with no quote handling, and nothing at end of file).
    pub(crate) fn raw_alias_target(mut self, on: bool) -> Self {
        self.raw_alias = on;
        self
    }

    pub(crate) fn file(&self) -> &Arc<str> {
        &self.file
    }

    /// The primitive the last `next` returned `Item::Primitive` for.
    pub(crate) fn current(&self) -> PrimitiveRef<'_> {
        PrimitiveRef {
            modifier: &self.modifier,
            kind: self.kind,
            name: &self.name,
            sargs: &self.sargs,
            iargs: &[],
            rargs: &self.rargs,
            file: &self.file,
            line: self.prim_line,
        }
    }

    fn loc(&self, line: usize) -> Location {
        Location {
            file: self.file.clone(),
            line,
        }
    }

    /// An error at byte offset `at`, which lies on the current line.
    fn error_at(&self, at: usize, message: String) -> ParseError {
        let column = at.saturating_sub(self.line_start) + 1;
        ParseError::new(self.loc(self.line), Some(column), message)
    }

    /// An error at the end of the input.
    fn error_eof(&self, message: String) -> ParseError {
        self.error_at(self.bytes.len(), message)
    }

    #[inline]
    fn skip_space(&mut self) {
        let b = self.bytes;
        let mut p = self.pos;
        while p < b.len() && is_c_space(b[p]) {
            if b[p] == b'\n' {
                self.line += 1;
                self.line_start = p + 1;
            }
            p += 1;
        }
        self.pos = p;
    }

    /// Radiance's `fgetword` (Radiance 6.0a, 2023 version): the next word, `None` at end
    /// of input. Quotes (`"` or `'`) may open and close anywhere in a word, shell-like,
    /// and are removed: `"p4"0` is `p40`, `a"b c"d` is `ab cd`.
    #[inline]
    fn word(&mut self) -> Result<Option<Word<'a>>, ParseError> {
        self.skip_space();
        let start = self.pos;
        let b = self.bytes;
        let mut end = start;
        while end < b.len() && CLASS[b[end] as usize] == 0 {
            end += 1;
        }
        // Stopped at ASCII (or the end), so this is a char boundary.
        let plain = &self.text[start..end];
        match b.get(end) {
            None if plain.is_empty() => return Ok(None),
            Some(&c) if !is_c_space(c) => {}
            _ => {
                self.pos = end;
                return Ok(Some(Word {
                    text: Cow::Borrowed(plain),
                    start,
                }));
            }
        }
        // Quotes inside the word: build it.
        let b = self.bytes;
        let mut w: Vec<u8> = plain.as_bytes().to_vec();
        let mut p = start + plain.len();
        let mut quote = 0u8;
        let (mut qline, mut qcol) = (self.line, 0);
        while p < b.len() {
            let c = b[p];
            if quote != 0 && c == quote {
                quote = 0;
            } else if quote == 0 && (c == b'"' || c == b'\'') {
                quote = c;
                qline = self.line;
                qcol = p - self.line_start + 1;
            } else if quote == 0 && c == 0 {
                // fgetword drops a NUL outside quotes (it compares equal to "no quote").
            } else {
                if quote == 0 && is_c_space(c) {
                    break;
                }
                if c == b'\n' {
                    self.line += 1;
                    self.line_start = p + 1;
                }
                w.push(c);
            }
            p += 1;
        }
        if quote != 0 {
            let q = quote as char;
            return Err(ParseError::new(
                self.loc(qline),
                Some(qcol),
                format!("unterminated {q} quoted string"),
            ));
        }
        self.pos = p;
        if w.is_empty() && p >= b.len() {
            return Ok(None);
        }
        let text = match String::from_utf8(w) {
            Ok(s) => s,
            Err(e) => String::from_utf8_lossy(e.as_bytes()).into_owned(),
        };
        Ok(Some(Word {
            text: Cow::Owned(text),
            start,
        }))
    }

    fn skip_comment(&mut self) {
        match memchr_newline(&self.bytes[self.pos..]) {
            Some(i) => self.pos += i, // the newline itself is counted by skip_space
            None => self.pos = self.bytes.len(),
        }
    }

    /// Radiance's `fgetline` after a `!`: the rest of the line, joined with the next
    /// while the newline is escaped by a backslash (kept, so the shell sees it).
    fn command_line(&mut self) -> String {
        let b = self.bytes;
        let mut cmd: Vec<u8> = Vec::new();
        let mut p = self.pos + 1; // skip the '!'
        while p < b.len() {
            let mut c = b[p];
            p += 1;
            if c == b'\r' {
                // fgetline: CR LF is a newline, and so is a lone CR (old Mac files).
                if p < b.len() && b[p] == b'\n' {
                    p += 1;
                }
                c = b'\n';
            }
            if c == b'\n' {
                self.line += 1;
                self.line_start = p;
                if cmd.last() != Some(&b'\\') {
                    break;
                }
            }
            cmd.push(c);
        }
        self.pos = p;
        String::from_utf8_lossy(&cmd).into_owned()
    }

    /// Advance to the next primitive or command; `None` at the end of the text.
    pub(crate) fn next(&mut self) -> Result<Option<Item<'a>>, ParseError> {
        loop {
            self.skip_space();
            match self.bytes.get(self.pos) {
                None => return Ok(None),
                Some(b'#') => {
                    let start = self.pos;
                    self.skip_comment();
                    if self.keep_comments {
                        // Include the newline, which skip_space will count.
                        let end = (self.pos + 1).min(self.bytes.len());
                        return Ok(Some(Item::Comment(&self.text[start..end])));
                    }
                }
                Some(b'!') => {
                    let line = self.line;
                    let cmd = self.command_line();
                    return Ok(Some(Item::Command(cmd, line)));
                }
                Some(_) => {
                    self.primitive()?;
                    return Ok(Some(Item::Primitive));
                }
            }
        }
    }

    /// `type "name"` of the current primitive, for messages.
    fn what(&self) -> String {
        format!("{} \"{}\"", self.kind, self.name)
    }

    /// `getobject` + `readfargs`.
    fn primitive(&mut self) -> Result<(), ParseError> {
        self.prim_line = self.line;
        let modifier = self
            .word()?
            .ok_or_else(|| self.error_eof("missing modifier".into()))?;
        if modifier.text.contains('\t') {
            return Err(self.error_at(
                modifier.start,
                format!("illegal tab in modifier \"{}\"", modifier.text),
            ));
        }
        let kind_word = self.word()?.ok_or_else(|| {
            self.error_eof(format!(
                "unexpected end of file: missing type after modifier \"{}\"",
                modifier.text
            ))
        })?;
        let kind = ObjType::from_name(&kind_word.text).ok_or_else(|| {
            self.error_at(
                kind_word.start,
                format!("unknown type \"{}\"", kind_word.text),
            )
        })?;
        let name = self.word()?.ok_or_else(|| {
            self.error_eof(format!(
                "unexpected end of file: missing identifier after type {kind}"
            ))
        })?;
        if name.text.contains('\t') {
            return Err(self.error_at(
                name.start,
                format!("illegal tab in identifier \"{}\"", name.text),
            ));
        }
        self.modifier = modifier.text;
        self.kind = kind;
        self.name = name.text;
        self.sargs.clear();
        self.rargs.clear();
        if kind == ObjType::Alias && self.raw_alias {
            self.skip_space();
            let b = self.bytes;
            let start = self.pos;
            let mut end = start;
            while end < b.len() && !is_c_space(b[end]) {
                end += 1;
            }
            self.pos = end;
            if end > start {
                // Slicing at ASCII white space or the end keeps char boundaries.
                self.sargs.push(Cow::Borrowed(&self.text[start..end]));
            }
            return Ok(());
        }
        if kind == ObjType::Alias {
            let target = self.word()?.ok_or_else(|| {
                self.error_eof(format!(
                    "unexpected end of file: {} needs the modifier it refers to",
                    self.what()
                ))
            })?;
            self.sargs.push(target.text);
            return Ok(());
        }
        let ns = self.count("string")?;
        for i in 0..ns {
            let w = self.word()?.ok_or_else(|| {
                self.error_eof(format!(
                    "unexpected end of file: {} declares {ns} string arguments, found {i}",
                    self.what()
                ))
            })?;
            self.sargs.push(w.text);
        }
        let ni = self.count("integer")?;
        if ni != 0 {
            return Err(ParseError::new(
                self.loc(self.prim_line),
                None,
                format!(
                    "{}: bad arguments: {ni} integer arguments (Radiance takes none)",
                    self.what()
                ),
            ));
        }
        let nr = self.count("real")?;
        for i in 0..nr {
            let w = self.word()?.ok_or_else(|| {
                self.error_eof(format!(
                    "unexpected end of file: {} declares {nr} real arguments, found {i}",
                    self.what()
                ))
            })?;
            match real_value(&w.text) {
                Some(v) => self.rargs.push(v),
                None => {
                    return Err(self.error_at(
                        w.start,
                        format!(
                            "{}: bad real argument {} \"{}\" (expected a number)",
                            self.what(),
                            i + 1,
                            w.text
                        ),
                    ))
                }
            }
        }
        Ok(())
    }

    /// An argument count: a non-negative integer word.
    fn count(&mut self, class: &str) -> Result<usize, ParseError> {
        let w = self.word()?.ok_or_else(|| {
            self.error_eof(format!(
                "unexpected end of file: {} needs a {class} argument count",
                self.what()
            ))
        })?;
        match int_value(&w.text) {
            Some(n) if n >= 0 => usize::try_from(n).map_err(|_| {
                self.error_at(
                    w.start,
                    format!("{}: {class} argument count too large", self.what()),
                )
            }),
            _ => Err(self.error_at(
                w.start,
                format!(
                    "{}: bad {class} argument count \"{}\" (expected a non-negative integer)",
                    self.what(),
                    w.text
                ),
            )),
        }
    }
}

fn memchr_newline(b: &[u8]) -> Option<usize> {
    b.iter().position(|&c| c == b'\n')
}

/// A word as an integer, if Radiance's `isint` accepts it (leading white space of a
/// quoted word is allowed, as `isint` skips it).
pub(crate) fn int_value(word: &str) -> Option<i64> {
    let b = word.as_bytes();
    if !b.is_empty() && b.len() <= 18 && b.iter().all(u8::is_ascii_digit) {
        return Some(b.iter().fold(0i64, |v, &c| v * 10 + i64::from(c - b'0')));
    }
    if !cnum::isint(word) {
        return None;
    }
    // Beyond i64 (where atoi would wrap) the count is refused, not read.
    word.trim_start_matches(|c: char| c.is_ascii() && cnum::is_c_space(c as u8))
        .parse::<i64>()
        .ok()
}

/// A word as a real, if Radiance's `isflt` accepts it; the value as `atof` gives it
/// (one pass, exact by Clinger's fast path for the plain numbers of a scene).
#[inline]
pub(crate) fn real_value(word: &str) -> Option<f64> {
    cnum::flt_value(word)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real_values_round_exactly_like_the_standard_parser() {
        // Both must be correctly rounded, so they agree bit for bit on every input.
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..200_000 {
            let r = next();
            let digits = (r % 20) as usize + 1;
            let mant: String = (0..digits)
                .map(|k| char::from(b'0' + ((r >> (k % 60)) % 10) as u8))
                .collect();
            let point = (next() % (digits as u64 + 1)) as usize;
            let e = (next() % 60) as i64 - 30;
            let sign = ["", "-", "+"][(next() % 3) as usize];
            let w = match next() % 3 {
                0 => format!("{sign}{}.{}", &mant[..point], &mant[point..]),
                1 => format!("{sign}{}.{}e{e}", &mant[..point], &mant[point..]),
                _ => format!("{sign}{mant}"),
            };
            let want = w.parse::<f64>().unwrap();
            assert_eq!(
                real_value(&w).map(f64::to_bits),
                Some(want.to_bits()),
                "{w}"
            );
        }
    }

    #[test]
    fn number_syntax_is_radiance_isflt() {
        for (w, v) in [
            ("5", 5.0),
            ("-5.", -5.0),
            (".5", 0.5),
            ("+1e3", 1000.0),
            ("1E-2", 0.01),
            ("  2", 2.0),
            ("5.e1", 50.0),
        ] {
            assert_eq!(real_value(w), Some(v), "{w}");
        }
        for w in [
            ".", "", "1e", "1e+", "inf", "nan", "1.5x", "0x10", "1,5", "- 1", "1 ",
        ] {
            assert_eq!(real_value(w), None, "{w}");
        }
        assert_eq!(int_value("+12"), Some(12));
        assert_eq!(int_value("1.0"), None);
        assert_eq!(int_value("99999999999999999999"), None);
    }
}
