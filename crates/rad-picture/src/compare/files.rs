//! How radcompare tells its inputs apart (picture, text, float/double data, binary) and
//! reads them: pixels in file order, text lines with escapes and comments.

use super::header::HeaderInfo;
use super::*;

/// File types radcompare tells apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum FileType {
    Unknown,
    Text,
    Ascii,
    Rgbe,
    Xyze,
    Float,
    Double,
    Binary,
    Other(&'static str),
}

impl FileType {
    pub(super) fn name(self) -> &'static str {
        match self {
            FileType::Unknown => "Unrecognized",
            FileType::Text => "TEXT_generic",
            FileType::Ascii => "ascii",
            FileType::Rgbe => "32-bit_rle_rgbe",
            FileType::Xyze => "32-bit_rle_xyze",
            FileType::Float => "float",
            FileType::Double => "double",
            FileType::Binary => "BINARY_unknown",
            FileType::Other(n) => n,
        }
    }

    pub(super) fn from_format(f: Option<&str>) -> FileType {
        match f {
            Some("ascii") => FileType::Ascii,
            Some("32-bit_rle_rgbe") => FileType::Rgbe,
            Some("32-bit_rle_xyze") => FileType::Xyze,
            Some("float") => FileType::Float,
            Some("double") => FileType::Double,
            Some("Radiance_spectra") => FileType::Other("Radiance_spectra"),
            Some("16-bit_encoded_depth") => FileType::Other("16-bit_encoded_depth"),
            Some("32-bit_encoded_normal") => FileType::Other("32-bit_encoded_normal"),
            Some("BSDF_RBFmesh") => FileType::Other("BSDF_RBFmesh"),
            Some("Radiance_octree") => FileType::Other("Radiance_octree"),
            Some("Radiance_tmesh") => FileType::Other("Radiance_tmesh"),
            Some("8-bit_indexed_name") => FileType::Other("8-bit_indexed_name"),
            Some("16-bit_indexed_name") => FileType::Other("16-bit_indexed_name"),
            Some("24-bit_indexed_name") => FileType::Other("24-bit_indexed_name"),
            _ => FileType::Unknown,
        }
    }
}

pub(super) fn identify(
    name: &str,
    data: &[u8],
    h: &mut HeaderInfo,
    out: &mut String,
    report: Report,
) -> Result<FileType, String> {
    if data.is_empty() {
        if report != Report::Quiet {
            out.push_str(&format!("{name}: unexpected end-of-file\n"));
        }
        return Err(String::new());
    }
    if data.starts_with(b"#?") {
        h.has_header = true;
        let nl = data
            .iter()
            .position(|&c| c == b'\n')
            .map(|p| p + 1)
            .unwrap_or(data.len());
        let id = &data[2..nl.min(2 + 31)];
        h.lines += 1;
        if report >= Report::Warnings && !id.starts_with(b"RADIANCE") {
            h.id_warning = Some(format!(
                "{name}: warning - unexpected header ID: {}",
                String::from_utf8_lossy(id)
            ));
        }
        let mut pos = nl;
        loop {
            let rest = &data[pos..];
            let Some(e) = rest.iter().position(|&c| c == b'\n') else {
                return Err(format!("{name}: unknown error reading header\n"));
            };
            let line = &rest[..=e];
            pos += e + 1;
            if line == b"\n" || line == b"\r\n" {
                break;
            }
            h.take(line);
        }
        h.lines += 1;
        h.data_start = pos;
        return Ok(FileType::from_format(h.get("FORMAT")));
    }
    let probe = &data[..data.len().min(10240)];
    let binary = probe.iter().any(|&c| c == 0 || c > 127);
    Ok(if binary {
        FileType::Binary
    } else {
        FileType::Text
    })
}

/// Decode a picture's scanlines in file order (radcompare compares in file order).
pub(super) fn file_order_pixels(
    data: &[u8],
    start: usize,
    name: &str,
) -> Result<(Resolution, Vec<[f32; 3]>), String> {
    let (res, mut pos) =
        crate::picture::parse_resolution(data, start, name).map_err(|e| e.to_string())?;
    let mut colrs = Vec::with_capacity((res.xres * res.yres).min(data.len()));
    let mut planes = Planes::default();
    for _ in 0..res.numscans() {
        if decode_scanline_with(data, &mut pos, res.scanlen(), &mut colrs, &mut planes).is_err() {
            break;
        }
    }
    Ok((res, colrs.into_iter().map(rgbe_to_float).collect()))
}

/// Text lines as radcompare's `read_line` returns them.
pub(super) fn text_lines(data: &[u8], escape_newlines: bool, comment: Option<u8>) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    let mut pos = 0;
    while pos < data.len() {
        let mut line = Vec::new();
        loop {
            let rest = &data[pos..];
            let e = rest
                .iter()
                .position(|&c| c == b'\n')
                .map(|p| p + 1)
                .unwrap_or(rest.len());
            line.extend_from_slice(&rest[..e]);
            pos += e;
            if line.ends_with(b"\r\n") {
                line.truncate(line.len() - 2);
                line.push(b'\n');
            }
            if escape_newlines && line.len() > 1 && line.ends_with(b"\\\n") {
                line.truncate(line.len() - 2);
                line.push(b' ');
                if pos < data.len() {
                    continue;
                }
            }
            break;
        }
        if let Some(cc) = comment {
            let k = line
                .iter()
                .position(|c| !c.is_ascii_whitespace())
                .unwrap_or(line.len());
            if line.get(k) == Some(&cc) {
                line.truncate(k);
                line.push(b'\n');
            }
        }
        out.push(line);
    }
    out
}

pub(super) fn is_blank(l: &[u8]) -> bool {
    l.iter().all(|c| c.is_ascii_whitespace())
}
