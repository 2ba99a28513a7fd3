//! Reading pictures into pictool's layout (through rad-picture) and writing evalglare's
//! output pictures byte for byte as pictool's `pict_write` does (Radiance's `setcolr` and
//! new-style run-length scanlines).

use crate::evaluate::{Input, OutPicture};
use crate::geometry::{EvalView, ViewKind};
use rad_picture::{Picture, ViewType};
use std::fmt;
use std::io::Write;
use std::path::Path;

/// Errors reading or writing pictures.
#[derive(Debug)]
pub enum IoError {
    Picture(String),
    /// pictool refuses EXPOSURE= lines containing a tab.
    BadExposure(String),
    NonFinite(String),
    TooLarge(String),
    Write(String, std::io::Error),
}

impl fmt::Display for IoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IoError::Picture(m) => write!(f, "{m}"),
            IoError::BadExposure(file) => write!(
                f,
                "{file}: error: header contains invalid exposure entry!!!! check exposure and correct header setting ! stopping !!!!"
            ),
            IoError::NonFinite(file) => write!(
                f,
                "{file}: picture has NaN or infinite pixel values (after the header's exposure)"
            ),
            IoError::TooLarge(file) => write!(f, "{file}: picture too large"),
            IoError::Write(file, e) => write!(f, "Can't open {file} for writing: {e}"),
        }
    }
}

impl std::error::Error for IoError {}

/// The evaluation view of a rad-picture view, set up; Err with Radiance's message if
/// `setview` refuses it.
pub fn eval_view(v: &rad_picture::View) -> Result<EvalView, &'static str> {
    let kind = match v.vtype {
        ViewType::Perspective => ViewKind::Perspective,
        ViewType::Parallel => ViewKind::Parallel,
        ViewType::Cylindrical => ViewKind::Cylindrical,
        ViewType::Hemispherical => ViewKind::Hemispherical,
        ViewType::Angular => ViewKind::Angular,
        ViewType::Planisphere => ViewKind::Planisphere,
    };
    let mut e = EvalView::new(
        kind,
        v.vp.to_array(),
        (v.vd * v.vdist).to_array(),
        v.vu.to_array(),
        v.horiz,
        v.vert,
        v.hoff,
        v.voff,
        v.fore,
        v.aft,
    );
    e.setup()?;
    Ok(e)
}

/// The header's view as its lines give it, before `setview`: evalglare's pictool sets up
/// the -vd vector as written (normalised once), and a view already normalised by
/// rad-picture and scaled back by its length differs from it in the last bits.
fn raw_header_view(lines: &[String]) -> Option<rad_picture::View> {
    let mut view: Option<rad_picture::View> = None;
    for line in lines.iter().skip(1) {
        if line.starts_with("VIEW=") {
            let mut v = view.clone().unwrap_or_default();
            v.parse_view_line(line).ok()?;
            view = Some(v);
        } else if rad_picture::view::is_view_line(line) && !line.starts_with('#') {
            let mut v = view.clone().unwrap_or_default();
            if v.scan_view_lenient(line) > 0 {
                view = Some(v);
            }
        }
    }
    view
}

/// Read a picture (`-` = stdin) into pictool's layout: bottom row first, column-major,
/// colours divided by the exposure as pictool does (float times 1/exposure).
///
/// A VIEW= line that Radiance's `setview` refuses does not stop the reading (pictool only
/// marks the view invalid, and a command-line view may replace it); the picture is then
/// read with its VIEW= lines disabled and comes without a view.
pub fn read_input(path: &str) -> Result<Input, IoError> {
    let data = if path == "-" {
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut v)
            .map_err(|e| IoError::Picture(format!("<stdin>: {e}")))?;
        v
    } else {
        // evalglare 3.06's words, without the system's reason
        std::fs::read(Path::new(path))
            .map_err(|_| IoError::Picture(format!("Can't open {path}")))?
    };
    let name = if path == "-" { "<stdin>" } else { path };
    read_input_bytes(data, name)
}

/// [`read_input`] on a picture already in memory (`name` for messages).
pub fn read_input_bytes(data: Vec<u8>, name: &str) -> Result<Input, IoError> {
    match Picture::from_bytes(&data, name) {
        Ok(pic) => input_from_picture(&pic, name),
        Err(rad_picture::PictureError::View { .. }) => {
            let data = without_view_lines(data);
            let pic =
                Picture::from_bytes(&data, name).map_err(|e| IoError::Picture(e.to_string()))?;
            let mut inp = input_from_picture(&pic, name)?;
            inp.view = None;
            Ok(inp)
        }
        // evalglare 3.06 reports a picture it cannot read by pictool's row of the scanline
        // that failed (rows count from the bottom for -Y pictures); without a resolution it
        // names the last row of its default 512 x 512 picture
        Err(rad_picture::PictureError::Pixels { scanline, .. }) => {
            let row = match resolution_rows(&data) {
                Some((true, rows)) => rows.saturating_sub(1 + scanline),
                Some((false, _)) => scanline,
                None => 511,
            };
            Err(IoError::Picture(format!("error reading line {row}")))
        }
        Err(_) => Err(IoError::Picture("error reading line 511".to_string())),
    }
}

/// From a picture's resolution line (`-Y 20 +X 30`): whether rows run downwards and how
/// many scanlines there are, as pictool orders them.
fn resolution_rows(data: &[u8]) -> Option<(bool, usize)> {
    let end = data.windows(2).position(|w| w == b"\n\n")? + 2;
    let line = data[end..].split(|&c| c == b'\n').next()?;
    let words: Vec<&str> = std::str::from_utf8(line).ok()?.split_whitespace().collect();
    if words.len() < 4 {
        return None;
    }
    let (first, n1, second, n2) = (words[0], words[1], words[2], words[3]);
    let (n1, n2): (usize, usize) = (n1.parse().ok()?, n2.parse().ok()?);
    match first {
        "-Y" => Some((true, n1)),
        "+Y" => Some((false, n1)),
        // X-major pictures: pictool swaps the sizes to read them Y-major.
        _ => Some((second == "-Y", n2)),
    }
}

/// The file with every header line starting "VIEW=" turned into a comment (same length).
fn without_view_lines(mut data: Vec<u8>) -> Vec<u8> {
    let end = data
        .windows(2)
        .position(|w| w == b"\n\n")
        .unwrap_or(data.len());
    let mut start = 0;
    while start < end {
        let stop = data[start..end]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(end, |k| start + k);
        if data[start..stop].starts_with(b"VIEW=") {
            data[start] = b'#';
        }
        start = stop + 1;
    }
    data
}

/// Convert a decoded picture (see [`read_input`]).
pub fn input_from_picture(pic: &Picture, name: &str) -> Result<Input, IoError> {
    if pic
        .header
        .lines
        .iter()
        .any(|l| l.contains("EXPOSURE=") && l.contains('\t'))
    {
        return Err(IoError::BadExposure(name.to_string()));
    }
    let (nx, ny) = (pic.width, pic.height);
    if nx.checked_mul(ny).is_none_or(|n| n != pic.pixels.len()) {
        return Err(IoError::TooLarge(name.to_string()));
    }
    let sf = 1.0 / pic.header.exposure;
    let mut color = vec![[0f32; 3]; nx * ny];
    let mut finite = true;
    for r in 0..ny {
        let y = ny - 1 - r;
        let row = &pic.pixels[r * nx..(r + 1) * nx];
        for (x, p) in row.iter().enumerate() {
            let c = [
                (p[0] as f64 * sf) as f32,
                (p[1] as f64 * sf) as f32,
                (p[2] as f64 * sf) as f32,
            ];
            finite &= c.iter().all(|v| v.is_finite());
            color[x * ny + y] = c;
        }
    }
    if !finite {
        return Err(IoError::NonFinite(name.to_string()));
    }
    let view = pic
        .header
        .view
        .as_ref()
        .and_then(|_| raw_header_view(&pic.header.lines))
        .and_then(|v| eval_view(&v).ok());
    Ok(Input {
        nx,
        ny,
        color,
        view,
    })
}

/// Radiance `setcolr`: float RGB to RGBE.
pub fn setcolr(r: f64, g: f64, b: f64) -> [u8; 4] {
    let mut d = if r > g { r } else { g };
    if b > d {
        d = b;
    }
    if d <= 1e-32 {
        return [0; 4];
    }
    let (m, e) = libm::frexp(d);
    let d = m * 256.0 / d;
    let c = |v: f64| -> u8 {
        if v > 0.0 {
            (v * d) as i32 as u8
        } else {
            0
        }
    };
    [c(r), c(g), c(b), (e + 128) as u8]
}

/// The bytes pictool's `pict_write` produces, with `date_lines` in place of its CAPDATE
/// and GMT lines (the current time there).
pub fn picture_bytes(p: &OutPicture, date_lines: &str) -> Vec<u8> {
    let mut out = Vec::with_capacity(p.nx * p.ny * 4 + 512);
    out.extend_from_slice(b"#?RADIANCE\n");
    out.extend_from_slice(date_lines.as_bytes());
    out.extend_from_slice(p.comment.as_bytes());
    out.extend_from_slice(b"VIEW=");
    out.extend_from_slice(p.view.to_options().as_bytes());
    out.extend_from_slice(b"\nFORMAT=32-bit_rle_rgbe\n\n");
    out.extend_from_slice(format!("-Y {:>8} +X {:>8}\n", p.ny, p.nx).as_bytes());
    let mut scan = vec![[0u8; 4]; p.nx];
    for y in (0..p.ny).rev() {
        for (x, s) in scan.iter_mut().enumerate() {
            let c = p.color[x * p.ny + y];
            *s = setcolr(c[0] as f64, c[1] as f64, c[2] as f64);
        }
        rad_picture::scanline::encode_scanline(&scan, &mut out);
    }
    out
}

/// Write an output picture.
pub fn write_picture(path: &str, p: &OutPicture) -> Result<(), IoError> {
    let bytes = picture_bytes(p, &rad_picture::header::capdate_lines());
    let mut f = std::fs::File::create(path).map_err(|e| IoError::Write(path.to_string(), e))?;
    f.write_all(&bytes)
        .map_err(|e| IoError::Write(path.to_string(), e))
}
