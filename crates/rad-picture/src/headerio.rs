//! Streaming header reading as Radiance's `getheader` does it (raw bytes, line by line,
//! stopping at the blank line), and `printargs` for recording a command line; shared by
//! the getinfo and pvalue tools.

use std::io::{self, BufRead, Write};

/// Why a header could not be read.
#[derive(Debug)]
pub enum HeaderEnd {
    /// The first byte is not printable: not a Radiance file.
    BadMagic,
    /// The stream ended before the blank line.
    Unterminated,
    Io(io::Error),
}

impl std::fmt::Display for HeaderEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HeaderEnd::BadMagic => write!(
                f,
                "bad header (not a Radiance file: first byte not printable)"
            ),
            HeaderEnd::Unterminated => write!(f, "bad header (no blank line before end of file)"),
            HeaderEnd::Io(e) => write!(f, "{e}"),
        }
    }
}

/// Read header lines from `r`, calling `each` with every line (with its newline, if it
/// had one) before the terminating blank line, which is consumed but not passed on.
/// Lines already passed to `each` stay passed when an error follows, as in Radiance.
pub fn read_header(
    r: &mut dyn BufRead,
    each: &mut dyn FnMut(&[u8]) -> io::Result<()>,
) -> Result<(), HeaderEnd> {
    let first = r.fill_buf().map_err(HeaderEnd::Io)?;
    match first.first() {
        Some(&c) if (0x20..0x7f).contains(&c) => {}
        _ => return Err(HeaderEnd::BadMagic),
    }
    let mut line = Vec::new();
    let mut total = 0usize;
    loop {
        line.clear();
        let n = r.read_until(b'\n', &mut line).map_err(HeaderEnd::Io)?;
        if n == 0 {
            return Err(HeaderEnd::Unterminated);
        }
        total += n;
        if total > crate::header::MAX_HEADER_BYTES {
            return Err(HeaderEnd::Unterminated);
        }
        if line == b"\n" || line == b"\r\n" {
            return Ok(());
        }
        each(&line).map_err(HeaderEnd::Io)?;
    }
}

/// Radiance's `fputword`: a word, quoted when it is empty or holds white space or inner quotes.
pub fn quote_word(s: &str) -> String {
    let b = s.as_bytes();
    let mut hasspace = false;
    let mut quote = 0u8;
    for (i, &c) in b.iter().enumerate() {
        if c.is_ascii_whitespace() {
            hasspace = true;
        } else if i > 0 && c == b'"' && i + 1 < b.len() {
            quote = b'\'';
        } else if i > 0 && c == b'\'' && i + 1 < b.len() {
            quote = b'"';
        }
    }
    // an empty word is quoted too (fputword.c of 6.0a: `!*s | hasspace | quote`)
    if b.is_empty() || hasspace || quote != 0 {
        let q = if quote == 0 { '"' } else { quote as char };
        format!("{q}{s}{q}")
    } else {
        s.to_string()
    }
}

/// Radiance's `printargs`: the words separated by spaces, then a newline.
pub fn args_line(words: &[String]) -> String {
    let mut s = words
        .iter()
        .map(|w| quote_word(w))
        .collect::<Vec<_>>()
        .join(" ");
    s.push('\n');
    s
}

/// Write `printargs` output.
pub fn print_args(w: &mut dyn Write, words: &[String]) -> io::Result<()> {
    w.write_all(args_line(words).as_bytes())
}

/// Radiance's `isbigendian`: Some(true/false) for a `BigEndian=` line, None otherwise.
pub fn big_endian_value(line: &[u8]) -> Option<bool> {
    let key = b"BigEndian";
    if line.len() < key.len() || &line[..key.len()] != key {
        return None;
    }
    let mut i = key.len();
    while i < line.len() && line[i].is_ascii_whitespace() {
        i += 1;
    }
    if line.get(i) != Some(&b'=') {
        return None;
    }
    i += 1;
    while i < line.len() && line[i].is_ascii_whitespace() {
        i += 1;
    }
    Some(line.get(i) == Some(&b'1'))
}

/// Radiance 6's `fputformat`: `FORMAT=id`, padded with spaces so that binary data
/// (float, double, 16-bit, 32-bit, 64-bit) after the header's blank line starts
/// aligned -- when the output position is known. `pos` is the output offset at which
/// the line starts (None for a pipe, where Radiance's ftell fails and nothing is padded).
pub fn format_line(id: &str, pos: Option<u64>) -> String {
    let is_picture = id.len() == 15 && id.starts_with("32-bit_rle_") && id.ends_with('e');
    let align: u64 = if is_picture {
        0
    } else if id.starts_with("float") {
        4
    } else if id.starts_with("double") {
        8
    } else if id.starts_with("16-bit") {
        2
    } else if id.starts_with("32-bit") {
        4
    } else if id.starts_with("64-bit") {
        8
    } else {
        0
    };
    let mut s = format!("FORMAT={id}");
    if align > 0 {
        if let Some(p) = pos {
            let r = (p + s.len() as u64 + 2) % align;
            if r != 0 {
                s.push_str(&" ".repeat((align - r) as usize));
            }
        }
    }
    s.push('\n');
    s
}

/// The current offset of standard output if it is seekable (a file), as C's
/// `ftell(stdout)` would see it before anything was written; None for pipes/terminals.
pub fn stdout_offset() -> Option<u64> {
    use std::io::Seek;
    use std::os::fd::FromRawFd;
    // SAFETY: fd 1 stays open for the life of the process; ManuallyDrop keeps this
    // borrowed handle from closing it. Only the position is queried.
    let mut f = std::mem::ManuallyDrop::new(unsafe { std::fs::File::from_raw_fd(1) });
    let meta = f.metadata().ok()?;
    if !meta.is_file() {
        return None;
    }
    f.stream_position().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_lines_stop_at_the_blank_line() {
        let mut r: &[u8] = b"#?RADIANCE\nA=1\r\n\r\nrest";
        let mut got = Vec::new();
        read_header(&mut r, &mut |l| {
            got.push(l.to_vec());
            Ok(())
        })
        .unwrap();
        assert_eq!(got, vec![b"#?RADIANCE\n".to_vec(), b"A=1\r\n".to_vec()]);
        assert_eq!(r, b"rest");
    }

    #[test]
    fn binary_and_unterminated_headers_are_errors() {
        let mut r: &[u8] = b"\x89PNG\r\n";
        assert!(matches!(
            read_header(&mut r, &mut |_| Ok(())),
            Err(HeaderEnd::BadMagic)
        ));
        let mut r: &[u8] = b"#?RADIANCE\nno end";
        assert!(matches!(
            read_header(&mut r, &mut |_| Ok(())),
            Err(HeaderEnd::Unterminated)
        ));
    }

    #[test]
    fn words_are_quoted_like_fputword() {
        assert_eq!(quote_word("a b"), "\"a b\"");
        assert_eq!(quote_word("it's"), "\"it's\"");
        assert_eq!(quote_word("-vf"), "-vf");
        assert_eq!(big_endian_value(b"BigEndian=1\n"), Some(true));
        assert_eq!(big_endian_value(b"BigEndian = 0\n"), Some(false));
        assert_eq!(big_endian_value(b"Big=1\n"), None);
    }
}
