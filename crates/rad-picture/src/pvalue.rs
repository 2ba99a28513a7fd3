//! The `pvalue` tool: Radiance pictures to and from ASCII, integer, byte, 16-bit, float
//! and double pixel values, as Radiance's src/px/pvalue.c (options -h -H -o -u -b -p?
//! -d? -e -g -R -n -s -x -y -r, -p primaries, -pXYZ).

// Loops over colour channels and pixels index several arrays at once, as pvalue.c does.
#![allow(clippy::needless_range_loop)]

use crate::color::{bright, float_to_rgbe, rgbe_to_float, STD_PRIMARIES};
use crate::headerio::{
    args_line, big_endian_value, format_line, read_header, stdout_offset, HeaderEnd,
};
use crate::resolution::{Resolution, PIXSTANDARD, XDECR, YDECR, YMAJOR};
use crate::scanline::{decode_scanline_with, encode_scanline, Planes};
use rad_cli::cfmt::{fmt_e, Spec};
use std::io::{self, Read, Write};

/// A pvalue failure, worded `file: what` for `pvalue: fatal - ...`.
#[derive(Debug)]
pub struct PvalueError(pub String);

impl std::fmt::Display for PvalueError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

fn err<T>(m: impl Into<String>) -> Result<T, PvalueError> {
    Err(PvalueError(m.into()))
}

fn werr(e: io::Error) -> PvalueError {
    PvalueError(format!("write error: {e}"))
}

/// What goes out per pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Prim {
    Red,
    Green,
    Blue,
    All,
    Bright,
}

impl Prim {
    fn index(self) -> usize {
        match self {
            Prim::Red => 0,
            Prim::Green => 1,
            Prim::Blue => 2,
            _ => 0,
        }
    }
}

/// The parsed command line.
#[derive(Debug, Clone)]
struct Options {
    uniq: bool,
    doexposure: bool,
    dataonly: bool,
    putprim: Prim,
    reverse: bool,
    format: u8,
    fmtid: &'static str,
    header: bool,
    skipbytes: u64,
    swapbytes: bool,
    interleave: bool,
    resolution: bool,
    /// -o: 1, -O: -1 (also undo the 179 lm/W of XYZE), 0 otherwise.
    original: i32,
    gamcor: f64,
    /// None = XYZ input (-pXYZ); Some(prims) otherwise.
    outprims: Option<[[f64; 2]; 4]>,
    custom_prims: bool,
    ord: [usize; 3],
    exposure: [f32; 3],
    expval: f64,
    picres: Resolution,
    /// Index of the first file argument (or args.len()).
    first_file: usize,
    /// Where standard output starts, if it is a file (for FORMAT= padding).
    out_offset: Option<u64>,
}

/// C's atof on an option value (leading number, 0 if none).
fn atof(s: &str) -> f64 {
    crate::header::atof_prefix(s)
}

fn atoi(s: &str) -> i64 {
    crate::resolution::atoi(s.as_bytes())
}

fn parse_options(args: &[String]) -> Result<Options, PvalueError> {
    let mut o = Options {
        uniq: false,
        doexposure: false,
        dataonly: false,
        putprim: Prim::All,
        reverse: false,
        format: b'a',
        fmtid: "ascii",
        header: true,
        skipbytes: 0,
        swapbytes: false,
        interleave: true,
        resolution: true,
        original: 0,
        gamcor: 1.0,
        outprims: Some(STD_PRIMARIES),
        custom_prims: false,
        ord: [0, 1, 2],
        exposure: [1.0; 3],
        expval: 1.0,
        picres: Resolution {
            orient: PIXSTANDARD,
            xres: 0,
            yres: 0,
        },
        first_file: args.len(),
        out_offset: None,
    };
    let mut xr: i64 = 0;
    let mut yr: i64 = 0;
    let mut i = 0;
    let value = |i: usize| -> Result<&str, PvalueError> {
        match args.get(i) {
            Some(v) => Ok(v.as_str()),
            None => err(format!("missing value after option {}", args[i - 1])),
        }
    };
    while i < args.len() {
        let a = args[i].as_bytes();
        if a.is_empty() || (a[0] != b'-' && a[0] != b'+') {
            break;
        }
        let minus = a[0] == b'-';
        let unknown = || err(format!("unknown option: {}", args[i]));
        match a.get(1).copied().unwrap_or(0) {
            b'h' => o.header = !minus,
            b'H' => o.resolution = !minus,
            b's' => {
                i += 1;
                o.skipbytes = atoi(value(i)?).max(0) as u64;
            }
            b'u' => o.uniq = minus,
            b'o' => o.original = minus as i32,
            b'O' => o.original = -(minus as i32),
            b'g' => {
                let mut g = atof(value(i + 1)?);
                if !minus {
                    g = 1.0 / g;
                }
                o.gamcor = g;
                i += 1;
            }
            b'e' => {
                let v = value(i + 1)?;
                let mut d = atof(v);
                if v.starts_with('-') || v.starts_with('+') {
                    d = 2f64.powf(d);
                }
                if minus {
                    o.expval *= d;
                }
                for c in &mut o.exposure {
                    *c = (*c as f64 * d) as f32;
                }
                o.doexposure = true;
                i += 1;
            }
            b'R' => o.ord = if minus { [2, 1, 0] } else { [0, 1, 2] },
            b'r' => o.reverse = minus,
            b'n' => o.interleave = !minus,
            b'b' => o.putprim = if minus { Prim::Bright } else { Prim::All },
            b'p' => match a.get(2).copied().unwrap_or(0) {
                0 => {
                    let mut p = [[0.0; 2]; 4];
                    for c in p.iter_mut().flatten() {
                        i += 1;
                        // Radiance keeps primaries as float.
                        *c = atof(value(i)?) as f32 as f64;
                    }
                    o.outprims = Some(p);
                    o.custom_prims = true;
                }
                b'x' | b'X' => o.outprims = None,
                b'r' | b'R' => o.putprim = Prim::Red,
                b'g' | b'G' => o.putprim = Prim::Green,
                b'b' | b'B' => o.putprim = Prim::Blue,
                _ => return unknown(),
            },
            b'd' => {
                o.dataonly = minus;
                match a.get(2).copied().unwrap_or(0) {
                    0 | b'a' => {
                        o.format = b'a';
                        o.fmtid = "ascii";
                    }
                    b'i' => {
                        o.format = b'i';
                        o.fmtid = "ascii";
                    }
                    b'b' => {
                        o.dataonly = true;
                        o.format = b'b';
                        o.fmtid = "byte";
                    }
                    c @ (b'W' | b'w') => {
                        o.swapbytes |= c == b'W';
                        o.dataonly = true;
                        o.format = b'w';
                        o.fmtid = "16-bit";
                    }
                    c @ (b'F' | b'f') => {
                        o.swapbytes |= c == b'F';
                        o.dataonly = true;
                        o.format = b'f';
                        o.fmtid = "float";
                    }
                    c @ (b'D' | b'd') => {
                        o.swapbytes |= c == b'D';
                        o.dataonly = true;
                        o.format = b'd';
                        o.fmtid = "double";
                    }
                    _ => return unknown(),
                }
            }
            // Radiance 6: the first of -x/-y given decides the scanline direction.
            b'x' | b'X' => {
                o.resolution = false;
                if minus {
                    o.picres.orient |= XDECR;
                } else {
                    o.picres.orient &= !XDECR;
                }
                if yr == 0 {
                    o.picres.orient &= !YMAJOR;
                }
                i += 1;
                xr = atoi(value(i)?);
            }
            b'y' | b'Y' => {
                o.resolution = false;
                if minus {
                    o.picres.orient |= YDECR;
                } else {
                    o.picres.orient &= !YDECR;
                }
                if xr == 0 {
                    o.picres.orient |= YMAJOR;
                }
                i += 1;
                yr = atoi(value(i)?);
            }
            _ => return unknown(),
        }
        i += 1;
    }
    o.first_file = i;
    if o.dataonly && o.format == b'b' {
        o.fmtid = if o.putprim == Prim::All {
            "24-bit_rgb"
        } else {
            "8-bit_grey"
        };
    }
    if o.dataonly && o.format == b'w' {
        o.fmtid = if o.putprim == Prim::All {
            "48-bit_rgb"
        } else {
            "16-bit_grey"
        };
    }
    // Sizes from -x/-y; checked against MAX_PIXELS before any use.
    o.picres.xres = xr.max(0) as usize;
    o.picres.yres = yr.max(0) as usize;
    if xr < 0 || yr < 0 {
        o.picres.xres = 0;
    }
    Ok(o)
}

/// Run pvalue with `args` (without the program name); `argv0` is the name it was
/// invoked by, recorded in the output header as Radiance's printargs does.
pub fn run(argv0: &str, args: &[String]) -> Result<(), PvalueError> {
    let mut o = parse_options(args)?;
    o.out_offset = stdout_offset();
    // Radiance 6's printargs records the program's name without its directory.
    let name = argv0.rsplit('/').next().unwrap_or(argv0);
    let mut words = vec![name.to_string()];
    words.extend_from_slice(&args[..o.first_file]);
    let files = &args[o.first_file..];
    let stdout = io::stdout();
    let mut out = io::BufWriter::with_capacity(1 << 20, stdout.lock());
    let r = if o.reverse {
        reverse(&o, &words, files, &mut out)
    } else {
        forward(&o, &words, files, &mut out)
    };
    let f = out.flush().map_err(werr);
    r.and(f)
}

/// Bytes of an input file (or stdin), after skipping `skip` bytes.
fn load_input(name: Option<&str>, skip: u64) -> Result<(Vec<u8>, String), PvalueError> {
    let (mut data, label) = match name {
        None => {
            let mut v = Vec::new();
            io::stdin()
                .lock()
                .read_to_end(&mut v)
                .map_err(|e| PvalueError(format!("<stdin>: {e}")))?;
            (v, "<stdin>".to_string())
        }
        Some(n) => match std::fs::read(n) {
            Ok(v) => (v, n.to_string()),
            Err(e) => return err(format!("{n}: cannot open: {e}")),
        },
    };
    if skip > 0 {
        if skip as usize > data.len() {
            return err(format!("{label}: cannot skip {skip} bytes on input"));
        }
        data.drain(..skip as usize);
    }
    Ok((data, label))
}

/// Split the header at the front of `data` into raw lines (with newlines); returns the
/// offset after the blank line.
fn header_lines(data: &[u8], label: &str) -> Result<(Vec<Vec<u8>>, usize), PvalueError> {
    let mut r: &[u8] = data;
    let mut lines = Vec::new();
    read_header(&mut r, &mut |l| {
        lines.push(l.to_vec());
        Ok(())
    })
    .map_err(|e| match e {
        HeaderEnd::BadMagic => PvalueError(format!("{label}: bad magic: not a Radiance picture")),
        other => PvalueError(format!("{label}: {other}")),
    })?;
    Ok((lines, data.len() - r.len()))
}

/// One pixel's output in the chosen format.
fn put_value(o: &Options, prim: Prim, col: [f32; 3], is_xyz: bool, buf: &mut Vec<u8>) {
    let bri = |c: [f32; 3]| if is_xyz { c[1] as f64 } else { bright(c) };
    let vals: ([f64; 3], usize) = match prim {
        Prim::All => (
            [
                col[o.ord[0]] as f64,
                col[o.ord[1]] as f64,
                col[o.ord[2]] as f64,
            ],
            3,
        ),
        Prim::Bright => ([bri(col), 0.0, 0.0], 1),
        p => ([col[p.index()] as f64, 0.0, 0.0], 1),
    };
    let vs = &vals.0[..vals.1];
    match o.format {
        b'a' => {
            for (k, &v) in vs.iter().enumerate() {
                if k > 0 {
                    buf.push(b' ');
                }
                Spec::e(3).width(15).write(buf, v);
            }
            buf.push(b'\n');
        }
        b'i' => {
            let s: Vec<String> = vs
                .iter()
                .map(|&v| ((v * 256.0) as i32).to_string())
                .collect();
            buf.extend_from_slice(s.join(" ").as_bytes());
            buf.push(b'\n');
        }
        b'b' => {
            for &v in vs {
                // C: long i = v*256.; byte = min(i, 255) (negatives wrap as C's cast does).
                let i = (v * 256.0) as i64;
                buf.push(i.min(255) as u8);
            }
        }
        b'w' => {
            for &v in vs {
                let i = (v * 65536.0) as i64;
                let w = i.min(65535) as u16;
                let b = if o.swapbytes {
                    w.to_be_bytes()
                } else {
                    w.to_le_bytes()
                };
                buf.extend_from_slice(&b);
            }
        }
        b'f' => {
            for &v in vs {
                let f = v as f32;
                let b = if o.swapbytes {
                    f.to_be_bytes()
                } else {
                    f.to_le_bytes()
                };
                buf.extend_from_slice(&b);
            }
        }
        _ => {
            for &v in vs {
                let b = if o.swapbytes {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                };
                buf.extend_from_slice(&b);
            }
        }
    }
}

/// What pvalue's `checkhead` gathered from an input header.
struct HeaderScan {
    /// Lines to copy to the output header.
    kept: Vec<u8>,
    exposure: [f32; 3],
    doexposure: bool,
    is_xyz: bool,
    wrong_format: Option<String>,
    /// NCOLS= / NROWS= values (0 if absent).
    ncols: i64,
    nrows: i64,
    /// NCOMP= value (3 if absent).
    ncomp: i64,
    /// The FORMAT= value, as found.
    format_id: Option<String>,
    /// BigEndian= value, if present.
    big_endian: Option<bool>,
}

/// Radiance pvalue's `checkhead` over every header line.
fn scan_header(o: &Options, lines: &[Vec<u8>]) -> HeaderScan {
    let mut h = HeaderScan {
        kept: Vec::new(),
        exposure: o.exposure,
        doexposure: o.doexposure,
        is_xyz: false,
        wrong_format: None,
        ncols: 0,
        nrows: 0,
        ncomp: 3,
        format_id: None,
        big_endian: None,
    };
    for l in lines {
        let text = String::from_utf8_lossy(l);
        if let Some(fmt) = crate::header::format_value(&text) {
            h.format_id = Some(fmt.to_string());
            match fmt {
                "32-bit_rle_xyze" => h.is_xyz = true,
                "32-bit_rle_rgbe" | "Radiance_spectra" => h.is_xyz = false,
                _ => h.wrong_format = Some(fmt.to_string()),
            }
            continue;
        }
        if let Some(v) = text.strip_prefix("NROWS=") {
            h.nrows = atoi(v);
            continue;
        }
        if let Some(v) = text.strip_prefix("NCOLS=") {
            h.ncols = atoi(v);
            continue;
        }
        if let Some(v) = text.strip_prefix("NCOMP=") {
            h.ncomp = atoi(v);
            continue;
        }
        if text.starts_with("WAVELENGTH_SPLITS=") {
            continue;
        }
        if o.original != 0 && text.starts_with("EXPOSURE=") {
            let d = 1.0 / atof(&text[9..]);
            for c in &mut h.exposure {
                *c = (*c as f64 * d) as f32;
            }
            h.doexposure = true;
            continue;
        }
        if o.original != 0 && text.starts_with("COLORCORR=") {
            let v: Vec<f32> = text[10..]
                .split_ascii_whitespace()
                .take(3)
                .map(|w| atof(w) as f32)
                .collect();
            if v.len() == 3 {
                for k in 0..3 {
                    h.exposure[k] /= v[k];
                }
            }
            h.doexposure = true;
            continue;
        }
        if let Some(be) = big_endian_value(l) {
            h.big_endian = Some(be);
            continue;
        }
        h.kept.extend_from_slice(l);
    }
    h
}

fn forward(
    o: &Options,
    words: &[String],
    files: &[String],
    out: &mut dyn Write,
) -> Result<(), PvalueError> {
    if files.len() > 1 {
        return err("bad # file arguments");
    }
    let (data, label) = load_input(files.first().map(String::as_str), o.skipbytes)?;
    let (lines, pos) = header_lines(&data, &label)?;
    let h = scan_header(o, &lines);
    if let Some(f) = &h.wrong_format {
        return err(format!(
            "{label}: input not a Radiance RGBE picture (FORMAT={f})"
        ));
    }
    if h.ncomp != 3 {
        return err(format!(
            "{label}: spectral pictures (NCOMP={}) are not supported",
            h.ncomp
        ));
    }
    let mut exposure = h.exposure;
    let mut doexposure = h.doexposure;
    // View lines are validated as the library does: a junk VIEW= is refused.
    crate::header::Header::parse(&data, &label).map_err(|e| PvalueError(e.to_string()))?;
    let (res, mut pos) = if h.ncols > 0 && h.nrows > 0 {
        // NCOLS/NROWS in the header stand for the resolution line (standard order).
        let r = Resolution {
            orient: PIXSTANDARD,
            xres: h.ncols as usize,
            yres: h.nrows as usize,
        };
        if r.xres
            .checked_mul(r.yres)
            .is_none_or(|n| n > crate::picture::MAX_PIXELS)
        {
            return err(format!(
                "{label}: claimed size {} x {} is too large",
                r.xres, r.yres
            ));
        }
        (r, pos)
    } else {
        crate::picture::parse_resolution(&data, pos, &label)
            .map_err(|e| PvalueError(e.to_string()))?
    };
    if o.original < 0 && h.is_xyz {
        for c in &mut exposure {
            *c = (*c as f64 * (1.0 / crate::color::WHITE_EFFICACY)) as f32;
        }
        doexposure = true;
    }
    let mut hdr = Vec::new();
    if o.header {
        hdr.extend_from_slice(&h.kept);
        hdr.extend_from_slice(args_line(words).as_bytes());
        if o.dataonly {
            let ncomp = if o.putprim == Prim::All { 3 } else { 1 };
            hdr.extend_from_slice(format!("NCOMP={ncomp}\n").as_bytes());
        }
        if o.dataonly && !o.resolution && !o.uniq {
            hdr.extend_from_slice(
                format!("NCOLS={}\nNROWS={}\n", res.scanlen(), res.numscans()).as_bytes(),
            );
        }
        if o.expval < 0.99 || o.expval > 1.01 {
            hdr.extend_from_slice(format!("EXPOSURE={}\n", fmt_e(o.expval, 4)).as_bytes());
        }
        if o.swapbytes {
            hdr.extend_from_slice(b"BigEndian=1\n");
        } else if o.format != b'a' && o.format != b'i' && o.format != b'b' {
            hdr.extend_from_slice(b"BigEndian=0\n");
        }
        let line = format_line(o.fmtid, o.out_offset.map(|p| p + hdr.len() as u64));
        hdr.extend_from_slice(line.as_bytes());
        hdr.push(b'\n');
    }
    if o.resolution {
        hdr.extend_from_slice(res.to_line().as_bytes());
    }
    out.write_all(&hdr).map_err(werr)?;
    let is_xyz = h.is_xyz;
    let dogamma = o.gamcor < 0.95 || o.gamcor > 1.05;
    let (len, nscans) = (res.scanlen(), res.numscans());
    let passes: Vec<Prim> = if o.putprim == Prim::All && !o.interleave {
        vec![Prim::Red, Prim::Green, Prim::Blue]
    } else {
        vec![o.putprim]
    };
    let start = pos;
    let mut planes = Planes::default();
    let mut colrs: Vec<[u8; 4]> = Vec::with_capacity(len.min(1 << 16));
    let mut buf: Vec<u8> = Vec::with_capacity(1 << 16);
    for prim in passes {
        pos = start;
        let mut lastc = [0f32; 3];
        for y in 0..nscans {
            colrs.clear();
            decode_scanline_with(&data, &mut pos, len, &mut colrs, &mut planes).map_err(
                |what| PvalueError(format!("{label}: read error in scanline {y}: {what}")),
            )?;
            buf.clear();
            for (x, &c) in colrs.iter().enumerate() {
                let mut col = rgbe_to_float(c);
                if o.uniq {
                    if col == lastc {
                        continue;
                    }
                    lastc = col;
                }
                if doexposure {
                    for k in 0..3 {
                        col[k] *= exposure[k];
                    }
                }
                if dogamma {
                    for v in &mut col {
                        *v = (*v as f64).powf(1.0 / o.gamcor) as f32;
                    }
                }
                if !o.dataonly {
                    let (lx, ly) = res.pix2loc(x, y);
                    let px = (lx * res.xres as f64) as i32;
                    let py = (ly * res.yres as f64) as i32;
                    use std::io::Write as _;
                    let _ = write!(buf, "{px:7} {py:7} ");
                }
                put_value(o, prim, col, is_xyz, &mut buf);
            }
            out.write_all(&buf).map_err(werr)?;
        }
    }
    Ok(())
}

/// A cursor over one input stream of values for the reverse conversion.
struct ValueStream {
    data: Vec<u8>,
    pos: usize,
    label: String,
}

impl ValueStream {
    fn skip_ws(&mut self) {
        while self.pos < self.data.len() && self.data[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
    }

    fn word(&mut self) -> Option<&str> {
        self.skip_ws();
        let s = self.pos;
        while self.pos < self.data.len() && !self.data[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        if s == self.pos {
            None
        } else {
            std::str::from_utf8(&self.data[s..self.pos]).ok()
        }
    }

    fn real(&mut self) -> Option<f64> {
        let w = self.word()?;
        let w = w.strip_prefix('+').unwrap_or(w);
        w.parse::<f64>().ok()
    }

    fn int(&mut self) -> Option<i64> {
        let w = self.word()?;
        let w = w.strip_prefix('+').unwrap_or(w);
        w.parse::<i64>().ok()
    }

    fn bytes(&mut self, n: usize) -> Option<&[u8]> {
        let s = self.pos;
        if s + n > self.data.len() {
            return None;
        }
        self.pos += n;
        Some(&self.data[s..s + n])
    }
}

/// Read one binary or text value as a double, per the format.
fn get_one(o: &Options, s: &mut ValueStream, swap: bool) -> Option<f64> {
    match o.format {
        b'a' => s.real(),
        b'i' => s.int().map(|v| (v as i32 as f64 + 0.5) / 256.0),
        b'b' => s.bytes(1).map(|b| (b[0] as f64 + 0.5) / 256.0),
        b'w' => s.bytes(2).map(|b| {
            let mut a = [b[0], b[1]];
            if swap {
                a.reverse();
            }
            (u16::from_le_bytes(a) as f64 + 0.5) / 65536.0
        }),
        b'f' => s.bytes(4).map(|b| {
            let mut a = [b[0], b[1], b[2], b[3]];
            if swap {
                a.reverse();
            }
            f32::from_le_bytes(a) as f64
        }),
        _ => s.bytes(8).map(|b| {
            let mut a = [0u8; 8];
            a.copy_from_slice(b);
            if swap {
                a.reverse();
            }
            f64::from_le_bytes(a)
        }),
    }
}

fn value_size(format: u8) -> usize {
    match format {
        b'b' => 1,
        b'w' => 2,
        b'f' => 4,
        b'd' => 8,
        _ => 0,
    }
}

fn reverse(
    o: &Options,
    words: &[String],
    files: &[String],
    out: &mut dyn Write,
) -> Result<(), PvalueError> {
    let mut o = o.clone();
    let three = files.len() == 3 && o.putprim != Prim::Bright;
    if files.len() > 1 && !three {
        return err("bad # file arguments");
    }
    let (data, label) = load_input(files.first().map(String::as_str), o.skipbytes)?;
    let mut streams = vec![ValueStream {
        data,
        pos: 0,
        label,
    }];
    if three {
        for f in &files[1..] {
            let (d, l) = load_input(Some(f), o.skipbytes)?;
            streams.push(ValueStream {
                data: d,
                pos: 0,
                label: l,
            });
        }
        o.interleave = false;
    } else if o.putprim != Prim::Bright && !o.interleave {
        if files.is_empty() {
            return err("non-interleaved file(s) must be named");
        }
        for _ in 0..2 {
            let d = streams[0].data.clone();
            let l = streams[0].label.clone();
            streams.push(ValueStream {
                data: d,
                pos: 0,
                label: l,
            });
        }
    }
    let mut hdr: Vec<u8> = Vec::new();
    let mut exposure = o.exposure;
    let mut doexposure = o.doexposure;
    let mut ncomp = 3i64;
    let mut res = o.picres;
    let mut resolution = o.resolution;
    if o.header {
        let (lines, pos) = header_lines(&streams[0].data, &streams[0].label)?;
        streams[0].pos = pos;
        let h = scan_header(&o, &lines);
        if let Some(fmt) = &h.format_id {
            // Radiance 6: an ASCII (default) conversion takes the input's FORMAT.
            let known = match fmt.as_str() {
                "ascii" => Some((b'a', "ascii")),
                "float" => Some((b'f', "float")),
                "double" => Some((b'd', "double")),
                "byte" => Some((b'b', "byte")),
                "16-bit" => Some((b'w', "16-bit")),
                _ => None,
            };
            let wrong = if o.format == b'a' {
                match known {
                    Some((f, id)) => {
                        o.format = f;
                        o.fmtid = id;
                        false
                    }
                    None => true,
                }
            } else {
                fmt != o.fmtid
            };
            if wrong {
                return err(format!(
                    "{}: wrong input format (expected {})",
                    streams[0].label, o.fmtid
                ));
            }
        }
        if h.nrows > 0 {
            res.yres = h.nrows as usize;
        }
        if h.ncols > 0 {
            res.xres = h.ncols as usize;
        }
        if h.ncomp != 3 || lines.iter().any(|l| l.starts_with(b"NCOMP=")) {
            ncomp = h.ncomp;
            o.dataonly = true;
        }
        if let Some(be) = h.big_endian {
            // Data written in the other byte order than ours (little-endian) is swapped.
            o.swapbytes = be;
        }
        exposure = h.exposure;
        doexposure = h.doexposure;
        hdr.extend_from_slice(&h.kept);
        for s in streams.iter_mut().skip(1) {
            let (_, p) = header_lines(&s.data, &s.label)?;
            s.pos = p;
        }
        resolution &= res.xres == 0 || res.yres == 0;
    } else {
        hdr.extend_from_slice(b"#?RADIANCE\n");
    }
    if resolution {
        let r = read_res(&mut streams[0])?;
        for k in 1..streams.len() {
            if read_res(&mut streams[k])? != r {
                return err("resolution mismatch");
            }
        }
        res = r;
    }
    if res.xres == 0 || res.yres == 0 {
        return err(format!("{}: missing resolution", streams[0].label));
    }
    if res
        .xres
        .checked_mul(res.yres)
        .is_none_or(|n| n > crate::picture::MAX_PIXELS)
    {
        return err(format!(
            "{}: claimed size {} x {} exceeds the limit of {} pixels",
            streams[0].label,
            res.xres,
            res.yres,
            crate::picture::MAX_PIXELS
        ));
    }
    hdr.extend_from_slice(args_line(words).as_bytes());
    if o.expval < 0.99 || o.expval > 1.01 {
        hdr.extend_from_slice(format!("EXPOSURE={}\n", fmt_e(o.expval, 4)).as_bytes());
    }
    if !o.header && o.putprim != Prim::All {
        ncomp = 1; // no header, so trust the user (Radiance 6)
    } else if ncomp == 1 {
        if o.putprim == Prim::All {
            o.putprim = Prim::Bright;
        }
    } else {
        if ncomp != 3 {
            return err("input NCOMP must be 1 or 3");
        }
        if o.putprim != Prim::All {
            return err("NCOMP mismatch");
        }
    }
    let _ = ncomp;
    match o.outprims {
        Some(p) => {
            if o.custom_prims {
                let v: Vec<String> = p.iter().flatten().map(|x| format!("{x:.4}")).collect();
                hdr.extend_from_slice(format!("PRIMARIES= {}\n", v.join(" ")).as_bytes());
            }
            hdr.extend_from_slice(b"FORMAT=32-bit_rle_rgbe\n");
        }
        None => {
            if o.original < 0 {
                for c in &mut exposure {
                    *c = (*c as f64 * crate::color::WHITE_EFFICACY) as f32;
                }
                doexposure = true;
            }
            hdr.extend_from_slice(b"FORMAT=32-bit_rle_xyze\n");
        }
    }
    hdr.push(b'\n');
    hdr.extend_from_slice(res.to_line().as_bytes());
    out.write_all(&hdr).map_err(werr)?;

    let npix = res.xres * res.yres;
    let size = value_size(o.format);
    if !o.interleave && o.putprim == Prim::All {
        if o.format == b'a' {
            return err("ASCII input files must be interleaved");
        }
        if o.format == b'i' {
            return err("integer input files must be interleaved");
        }
        if !three {
            streams[1].pos += size * npix;
            streams[2].pos += 2 * size * npix;
        }
    }
    let dogamma = o.gamcor < 0.95 || o.gamcor > 1.05;
    let (len, nscans) = (res.scanlen(), res.numscans());
    // Every pixel takes at least one input byte: a scanline longer than the input
    // cannot be filled, so refuse it before allocating for it (the size came from
    // the command line or the input's header).
    let available = streams
        .iter()
        .map(|s| s.data.len().saturating_sub(s.pos))
        .max()
        .unwrap_or(0);
    if len > available {
        return err(format!("{}: read error", streams[0].label));
    }
    let mut scan = vec![[0f32; 3]; len];
    let mut colrs = vec![[0u8; 4]; len];
    let mut buf = Vec::with_capacity(len * 4 + 16);
    let rord = {
        let mut r = [0usize; 3];
        for (k, &c) in o.ord.iter().enumerate() {
            r[c] = k;
        }
        r
    };
    let swap = o.swapbytes;
    let read_error = |s: &ValueStream| PvalueError(format!("{}: read error", s.label));
    // With -u Radiance writes each pixel as it goes: on a read error what was converted
    // of the scanline is out already.
    let flush_partial = |buf: &[u8], out: &mut dyn Write| {
        if o.uniq {
            let _ = out.write_all(buf);
        }
    };
    // Interleaved binary floats need no parsing: convert whole scanlines at once.
    let bulk_float = streams.len() == 1
        && o.putprim == Prim::All
        && o.dataonly
        && !o.uniq
        && !dogamma
        && (o.format == b'f' || o.format == b'd');
    for _y in 0..nscans {
        buf.clear();
        if bulk_float {
            let size = value_size(o.format);
            let s = &mut streams[0];
            let need = len * 3 * size;
            let Some(chunk) = s.data.get(s.pos..s.pos + need) else {
                return Err(read_error(s));
            };
            for (px, c) in scan.iter_mut().zip(chunk.chunks_exact(3 * size)) {
                let mut v = [0f32; 3];
                for (k, vk) in v.iter_mut().enumerate() {
                    let b = &c[k * size..(k + 1) * size];
                    *vk = if size == 4 {
                        let a = [b[0], b[1], b[2], b[3]];
                        if swap {
                            f32::from_be_bytes(a)
                        } else {
                            f32::from_le_bytes(a)
                        }
                    } else {
                        let mut a = [0u8; 8];
                        a.copy_from_slice(b);
                        (if swap {
                            f64::from_be_bytes(a)
                        } else {
                            f64::from_le_bytes(a)
                        }) as f32
                    };
                }
                let mut col = [v[rord[0]], v[rord[1]], v[rord[2]]];
                if doexposure {
                    for k in 0..3 {
                        col[k] *= exposure[k];
                    }
                }
                *px = col;
            }
            s.pos += need;
            for (c, p) in colrs.iter_mut().zip(&scan) {
                *c = float_to_rgbe(*p);
            }
            encode_scanline(&colrs, &mut buf);
            out.write_all(&buf).map_err(werr)?;
            continue;
        }
        for x in 0..len {
            if !o.dataonly {
                for s in streams.iter_mut() {
                    s.int();
                    s.int();
                }
            }
            let got: Result<[f32; 3], usize> = if o.putprim == Prim::All {
                let mut v = [0f64; 3];
                let mut failed = None;
                for k in 0..3 {
                    let si = if streams.len() == 1 { 0 } else { k };
                    match get_one(&o, &mut streams[si], swap) {
                        Some(x) => v[k] = x,
                        None => {
                            failed = Some(si);
                            break;
                        }
                    }
                }
                match failed {
                    Some(si) => Err(si),
                    None => Ok([v[rord[0]] as f32, v[rord[1]] as f32, v[rord[2]] as f32]),
                }
            } else {
                get_one(&o, &mut streams[0], swap)
                    .map(|v| [v as f32; 3])
                    .ok_or(0)
            };
            let col = match got {
                Ok(c) => c,
                Err(si) => {
                    flush_partial(&buf, out);
                    return Err(read_error(&streams[si]));
                }
            };
            let mut col = col;
            if dogamma {
                for c in &mut col {
                    *c = (*c as f64).powf(o.gamcor) as f32;
                }
            }
            if doexposure {
                for k in 0..3 {
                    col[k] *= exposure[k];
                }
            }
            scan[x] = col;
            if o.uniq {
                buf.extend_from_slice(&float_to_rgbe(col));
            }
        }
        if !o.uniq {
            for (c, p) in colrs.iter_mut().zip(&scan) {
                *c = float_to_rgbe(*p);
            }
            encode_scanline(&colrs, &mut buf);
        }
        out.write_all(&buf).map_err(werr)?;
    }
    Ok(())
}

fn read_res(s: &mut ValueStream) -> Result<Resolution, PvalueError> {
    let rest = &s.data[s.pos.min(s.data.len())..];
    let limit = rest.len().min(31);
    let end = rest[..limit]
        .iter()
        .position(|&c| c == b'\n')
        .map(|p| p + 1)
        .unwrap_or(limit);
    let line = String::from_utf8_lossy(&rest[..end]).into_owned();
    s.pos += end;
    Resolution::parse(&line)
        .map_err(|e| PvalueError(format!("{}: missing resolution ({e})", s.label)))
}

/// Used by tests: the reverse stream reader accepts what fscanf accepts for plain numbers.
#[doc(hidden)]
pub fn parse_words_for_test(text: &str) -> Vec<f64> {
    let mut s = ValueStream {
        data: text.as_bytes().to_vec(),
        pos: 0,
        label: String::new(),
    };
    let mut v = Vec::new();
    while let Some(x) = s.real() {
        v.push(x);
    }
    v
}
