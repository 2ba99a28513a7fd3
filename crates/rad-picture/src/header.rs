//! The information header of a Radiance picture: the `#?RADIANCE` magic, free text
//! lines, and the variables tools act on (FORMAT, EXPOSURE, VIEW, PIXASPECT,
//! PRIMARIES, COLORCORR, SOFTWARE), read the way Radiance's header.c reads them.

use crate::error::PictureError;
use crate::view::{is_view_line, View};
use rad_cli::cnum::atof;

/// Pixel encoding named by the FORMAT= line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `32-bit_rle_rgbe` (also assumed when there is no FORMAT line, as Radiance does).
    Rgbe,
    /// `32-bit_rle_xyze`.
    Xyze,
}

impl Format {
    /// The FORMAT= value.
    pub fn id(self) -> &'static str {
        match self {
            Format::Rgbe => "32-bit_rle_rgbe",
            Format::Xyze => "32-bit_rle_xyze",
        }
    }
}

/// Longest header Radiance pictures plausibly carry; a longer one is refused rather than
/// buffered without end (a binary file with no blank line, say).
pub const MAX_HEADER_BYTES: usize = 1 << 24;

/// A picture's header, raw lines plus the variables parsed from them.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// Header text lines in order, without their newlines (the magic line included,
    /// the terminating blank line not).
    pub lines: Vec<String>,
    /// FORMAT= (Rgbe if absent).
    pub format: Format,
    /// Product of all EXPOSURE= values (1 if none).
    pub exposure: f64,
    /// View from the VIEW= lines (and rpict/rview command lines), options accumulated
    /// in order onto Radiance's default view; None if the header names no view.
    pub view: Option<View>,
    /// Product of all PIXASPECT= values (1 if none).
    pub pixaspect: f64,
    /// Last PRIMARIES= line: (x, y) of red, green, blue, white.
    pub primaries: Option<[[f64; 2]; 4]>,
    /// Product of all COLORCORR= triples (1 1 1 if none).
    pub colorcorr: [f64; 3],
    /// Last SOFTWARE= value.
    pub software: Option<String>,
}

impl Default for Header {
    /// The header of a new picture: just the `#?RADIANCE` magic.
    fn default() -> Header {
        Header {
            lines: vec!["#?RADIANCE".to_string()],
            format: Format::Rgbe,
            exposure: 1.0,
            view: None,
            pixaspect: 1.0,
            primaries: None,
            colorcorr: [1.0; 3],
            software: None,
        }
    }
}

/// The value of `FORMAT=` as Radiance 6's `formatval` takes it: the rest of the line
/// after leading white space, at most 63 bytes, trailing white space removed.
pub fn format_value(line: &str) -> Option<&str> {
    let rest = line
        .strip_prefix("FORMAT=")?
        .trim_start_matches(|c: char| c.is_ascii_whitespace());
    if rest.is_empty() {
        return None;
    }
    let mut end = rest.len().min(63);
    while !rest.is_char_boundary(end) {
        end -= 1;
    }
    let v = rest[..end].trim_end_matches(|c: char| c.is_ascii_whitespace());
    Some(if v.is_empty() { &rest[..1] } else { v })
}

impl Header {
    /// Read the header lines from the start of `data` up to and including the blank
    /// line; returns the header and the offset of the byte after the blank line.
    pub fn parse(data: &[u8], file: &str) -> Result<(Header, usize), PictureError> {
        let herr = |line: usize, what: String| PictureError::Header {
            file: file.to_string(),
            line,
            what,
        };
        // Radiance's getheader: a header must start with a printable character.
        match data.first() {
            None => return Err(herr(1, "empty file (expected a Radiance picture)".into())),
            Some(&c) if !(0x20..0x7f).contains(&c) => {
                return Err(herr(
                    1,
                    "bad magic: not a Radiance picture (expected #?RADIANCE)".into(),
                ))
            }
            _ => {}
        }
        let mut h = Header {
            lines: Vec::new(),
            ..Header::default()
        };
        let mut pos = 0;
        let mut lineno = 0;
        loop {
            lineno += 1;
            let rest = &data[pos..];
            let Some(nl) = rest.iter().position(|&c| c == b'\n') else {
                return Err(herr(lineno, "header not terminated by a blank line".into()));
            };
            if pos + nl > MAX_HEADER_BYTES {
                return Err(herr(
                    lineno,
                    format!("header longer than {MAX_HEADER_BYTES} bytes"),
                ));
            }
            let raw = &rest[..nl];
            pos += nl + 1;
            // End of header: an empty line (or a lone CR, as getheader allows).
            if raw.is_empty() || raw == b"\r" {
                break;
            }
            let line = String::from_utf8_lossy(raw).into_owned();
            h.take_line(&line, lineno, file)?;
            h.lines.push(line);
        }
        if h.lines.first().is_some_and(|l| l.starts_with("#?")) {
            let id = &h.lines[0][2..];
            let id = id.split_ascii_whitespace().next().unwrap_or("");
            if id != "RADIANCE" && id != "RGBE" {
                return Err(herr(
                    1,
                    format!("bad magic \"#?{id}\": not a Radiance picture (expected #?RADIANCE)"),
                ));
            }
        }
        if let Some(v) = h.view.as_mut() {
            let mut probe = v.clone();
            probe.setup().map_err(|e| PictureError::View {
                file: file.to_string(),
                line: 0,
                source: e,
            })?;
            *v = probe;
        }
        Ok((h, pos))
    }

    /// Apply one header line's variables.
    fn take_line(&mut self, line: &str, lineno: usize, file: &str) -> Result<(), PictureError> {
        if let Some(fmt) = format_value(line) {
            self.format = match fmt {
                "32-bit_rle_rgbe" => Format::Rgbe,
                "32-bit_rle_xyze" => Format::Xyze,
                _ => {
                    return Err(PictureError::Header {
                        file: file.to_string(),
                        line: lineno,
                        what: format!(
                            "wrong format \"{fmt}\" (expected 32-bit_rle_rgbe or 32-bit_rle_xyze)"
                        ),
                    })
                }
            };
        } else if let Some(rest) = line.strip_prefix("EXPOSURE=") {
            self.exposure *= atof(rest);
        } else if let Some(rest) = line.strip_prefix("PIXASPECT=") {
            self.pixaspect *= atof(rest);
        } else if let Some(rest) = line.strip_prefix("COLORCORR=") {
            let v: Vec<f64> = rest.split_ascii_whitespace().take(3).map(atof).collect();
            if v.len() == 3 {
                for (c, x) in self.colorcorr.iter_mut().zip(v) {
                    *c *= x;
                }
            }
        } else if let Some(rest) = line.strip_prefix("PRIMARIES=") {
            let v: Vec<f64> = rest.split_ascii_whitespace().take(8).map(atof).collect();
            if v.len() == 8 {
                self.primaries = Some([[v[0], v[1]], [v[2], v[3]], [v[4], v[5]], [v[6], v[7]]]);
            }
        } else if let Some(rest) = line.strip_prefix("SOFTWARE=") {
            self.software = Some(rest.trim().to_string());
        }
        if line.starts_with("VIEW=") {
            let mut v = self.view.clone().unwrap_or_default();
            v.parse_view_line(line).map_err(|e| PictureError::View {
                file: file.to_string(),
                line: lineno,
                source: e,
            })?;
            self.view = Some(v);
        } else if is_view_line(line) && !line.starts_with('#') {
            // rpict/rview command lines recorded in the header: Radiance's lenient scan.
            let mut v = self.view.clone().unwrap_or_default();
            if v.scan_view_lenient(line) > 0 {
                self.view = Some(v);
            }
        }
        Ok(())
    }

    /// The header text as Radiance tools write it: the magic first, all lines except
    /// FORMAT= (checkheader drops them), then FORMAT= and the blank line.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::new();
        if !self.lines.first().is_some_and(|l| l.starts_with("#?")) {
            out.extend_from_slice(b"#?RADIANCE\n");
        }
        for l in &self.lines {
            if format_value(l).is_some() {
                continue;
            }
            out.extend_from_slice(l.as_bytes());
            out.push(b'\n');
        }
        out.extend_from_slice(b"FORMAT=");
        out.extend_from_slice(self.format.id().as_bytes());
        out.extend_from_slice(b"\n\n");
        out
    }

    /// Append a header line (e.g. a tool's command line or `EXPOSURE=`).
    pub fn push_line(&mut self, line: impl Into<String>) {
        self.lines.push(line.into());
    }
}

/// The `CAPDATE=` and `GMT=` lines Radiance's fputnow() writes into a header, for now.
/// CAPDATE is local time in Radiance; no time-zone database is consulted here, so both
/// lines give UTC (the same as Radiance's on a machine whose local time is UTC).
pub fn capdate_lines() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    capdate_lines_at(secs)
}

/// [`capdate_lines`] for a time in seconds since 1970-01-01 00:00:00 UTC.
pub fn capdate_lines_at(unix_secs: i64) -> String {
    let s = date_time(unix_secs);
    format!("CAPDATE= {s}\nGMT= {s}\n")
}

/// `YYYY:MM:DD HH:MM:SS` (Radiance's header date form) of a Unix time, by the proleptic
/// Gregorian calendar (H. Hinnant's civil-from-days).
fn date_time(unix_secs: i64) -> String {
    let days = unix_secs.div_euclid(86400);
    let rem = unix_secs.rem_euclid(86400);
    let z = days + 719468;
    let era = z.div_euclid(146097);
    let doe = z - era * 146097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}:{m:02}:{d:02} {:02}:{:02}:{:02}",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

#[cfg(test)]
mod date_tests {
    /// Expected dates from Python's datetime.utcfromtimestamp (an independent calendar).
    #[test]
    fn header_dates_follow_the_gregorian_calendar() {
        for (t, want) in [
            (0, "1970:01:01 00:00:00"),
            (951782400, "2000:02:29 00:00:00"),
            (951868799, "2000:02:29 23:59:59"),
            (4102531199, "2100:01:01 23:59:59"),
            (-1, "1969:12:31 23:59:59"),
        ] {
            assert_eq!(super::date_time(t), want, "unix time {t}");
        }
        assert_eq!(
            super::capdate_lines_at(0),
            "CAPDATE= 1970:01:01 00:00:00\nGMT= 1970:01:01 00:00:00\n"
        );
    }
}
