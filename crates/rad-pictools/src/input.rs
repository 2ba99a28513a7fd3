//! Input pictures as Radiance's picture filters open them: a file, standard input (`-`)
//! or the output of a command (`!cmd`), the header read line by line (raw bytes, for
//! echoing), then the resolution line and the RGBE scanlines in file order.

use std::io::Read;

use rad_picture::picture::parse_resolution;
use rad_picture::scanline::{decode_scanline_with, Planes};
use rad_picture::{rgbe_to_float, Resolution};

use crate::ToolError;

/// Where an input comes from, and the name Radiance's tools give it in messages.
pub fn source_name(arg: &str) -> &str {
    if arg == "-" {
        "<stdin>"
    } else if arg.starts_with('!') {
        "<Command>"
    } else {
        arg
    }
}

/// All bytes of an input: a file, `-` for standard input, `!cmd` for a command's output
/// (run by `sh -c`, as popen does). A file that cannot be opened gives perror's message.
pub fn read_source(arg: &str) -> Result<Vec<u8>, ToolError> {
    if arg == "-" {
        let mut v = Vec::new();
        std::io::stdin()
            .lock()
            .read_to_end(&mut v)
            .map_err(|e| ToolError::new(format!("<stdin>: {}", io_message(&e))))?;
        return Ok(v);
    }
    if let Some(cmd) = arg.strip_prefix('!') {
        let out = std::process::Command::new("sh")
            .arg("-c")
            .arg(cmd)
            .stderr(std::process::Stdio::inherit())
            .output()
            .map_err(|e| ToolError::new(format!("{arg}: {}", io_message(&e))))?;
        return Ok(out.stdout);
    }
    std::fs::read(arg).map_err(|e| ToolError::new(format!("{arg}: {}", io_message(&e))))
}

/// The C library's strerror text of an I/O error (perror's wording, without Rust's
/// "(os error n)").
pub fn io_message(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

/// The header lines of `data` (each with its newline), and the offset after the blank
/// line, as Radiance's getheader reads them. A stream that does not start with a
/// printable byte has no header lines (getheader fails; the callers then find no
/// resolution line, as Radiance's do).
pub fn header_lines(data: &[u8]) -> (Vec<&[u8]>, usize) {
    let mut lines = Vec::new();
    match data.first() {
        Some(&c) if (0x20..0x7f).contains(&c) || c == b'\t' => {}
        _ => return (lines, 0),
    }
    let mut pos = 0;
    while pos < data.len() {
        let end = data[pos..]
            .iter()
            .position(|&c| c == b'\n')
            .map(|i| pos + i + 1)
            .unwrap_or(data.len());
        let line = &data[pos..end];
        pos = end;
        if line == b"\n" || line == b"\r\n" {
            return (lines, pos);
        }
        lines.push(line);
    }
    (lines, pos)
}

/// Radiance's `formatval`: the value of a `FORMAT=` line.
pub fn format_of(line: &[u8]) -> Option<String> {
    let text = String::from_utf8_lossy(line);
    rad_picture::header::format_value(text.trim_end_matches('\n')).map(str::to_string)
}

/// Radiance's `globmatch` with `?` and `*` (enough for picture formats).
pub fn glob_match(pattern: &str, s: &str) -> bool {
    fn m(p: &[u8], s: &[u8]) -> bool {
        match p.first() {
            None => s.is_empty(),
            Some(b'*') => (0..=s.len()).any(|i| m(&p[1..], &s[i..])),
            Some(b'?') => !s.is_empty() && m(&p[1..], &s[1..]),
            Some(&c) => s.first() == Some(&c) && m(&p[1..], &s[1..]),
        }
    }
    m(pattern.as_bytes(), s.as_bytes())
}

/// The resolution line at `pos`, or None when it is missing or bad (Radiance's
/// fgetsresolu fails: "bad picture size").
pub fn resolution_at(data: &[u8], pos: usize) -> Option<(Resolution, usize)> {
    parse_resolution(data, pos, "").ok()
}

/// Decode `nscans` scanlines of `scanlen` pixels from `data[pos..]` to floats (Radiance's
/// freadscan), in file order. `Err(k)` when scanline `k` is short or corrupt.
pub fn decode_pixels(
    data: &[u8],
    mut pos: usize,
    scanlen: usize,
    nscans: usize,
) -> Result<Vec<[f32; 3]>, usize> {
    let mut out = Vec::with_capacity(scanlen * nscans);
    let mut colrs = Vec::with_capacity(scanlen);
    let mut planes = Planes::default();
    for s in 0..nscans {
        colrs.clear();
        decode_scanline_with(data, &mut pos, scanlen, &mut colrs, &mut planes).map_err(|_| s)?;
        out.extend(colrs.iter().map(|&c| rgbe_to_float(c)));
    }
    Ok(out)
}

/// `n` pixels of a float matrix (6.0a pcomb's float input: native-order floats, 3 a
/// pixel, or 1 copied to all three) from `data[pos..]`; None when it is short.
pub fn float_pixels(data: &[u8], pos: usize, n: usize, ncomp: usize) -> Option<Vec<[f32; 3]>> {
    let bytes = data.get(pos..)?;
    let len = n.checked_mul(4 * ncomp)?;
    let bytes = bytes.get(..len)?;
    let value = |c: &[u8]| f32::from_ne_bytes([c[0], c[1], c[2], c[3]]);
    Some(
        bytes
            .chunks_exact(4 * ncomp)
            .map(|p| {
                if ncomp == 1 {
                    [value(p); 3]
                } else {
                    [value(&p[0..4]), value(&p[4..8]), value(&p[8..12])]
                }
            })
            .collect(),
    )
}
