//! pfilt: anti-alias, resize and expose a Radiance picture (Radiance's src/px/pfilt.c,
//! pf2.c and pf3.c as 6.0a builds them): -x -y (sizes, or /N), -p -c (pixel aspect), -e
//! -er -eg -eb (exposure, +/- stops), -1 -2 (one pass, or a first pass that sets the
//! exposure to a mean brightness of 0.5 and finds the hot pixels), -h -n -s -a (star
//! patterns), -b -r -m (box, Gaussian and threshold filters); the input's header echoed,
//! the command line, PIXASPECT, EXPOSURE and COLORCORR as 6.0a writes them.
//!
//! The box and Gaussian filters run scanline-parallel in batches of output rows; each
//! output pixel is the same sum of the same products as in 6.0a (see [`kernel`]), so
//! the output is byte-identical. The -m threshold filter scatters into shared output
//! rows and runs serially. -t and -f balance the exposure for a lamp's colour from the
//! lamp table ([`crate::lamps`]). Not implemented: hyperspectral input (NCOMP above 3),
//! refused with a message.

mod kernel;
mod spectral;

use std::collections::VecDeque;
use std::io::Write;

use rad_cli::cnum::{atof, atoi};
use rad_picture::scanline::{decode_scanline_with, encode_scanline, Planes};
use rad_picture::view::{is_view_line, ViewType};
use rad_picture::{float_to_rgbe, rgbe_to_float, Resolution, View};
use rayon::prelude::*;

use crate::lamps::LampTable;
use crate::ToolError;
use kernel::{c_int, Brightness, Gaussian, Geometry, HotPixel, Pixel, Threshold, FTINY};
use spectral::{Sampling, Spectrum};

/// Radiance's header line buffer (header.c's MAXLINE).
const MAXLINE: usize = 2048;
/// Scanlines run along x (Radiance's YMAJOR).
const YMAJOR: u8 = 4;
/// pf2.c's AVGLVL: the mean brightness the two-pass exposure aims at.
const AVGLVL: f64 = 0.5;
/// pfilt.c's THRESHRAD: the -m filter's largest spread, in output pixels per radius.
const THRESHRAD: f64 = 5.0;
/// Our limit on one scanline, in or out (6.0a has none and mallocs it; a scanline of
/// 2^26 pixels is 800 MB of floats, and a window of them is held).
const MAX_SCANLINE: i64 = 1 << 26;
/// Output pixels computed per parallel batch (at most; a batch is at least one row).
const BATCH_PIXELS: i64 = 1 << 22;

/// The command line's settings (pfilt.c's globals before the input is read).
#[derive(Debug, Clone)]
struct Options {
    ncols: i32,
    nrows: i32,
    x_c: f64,
    y_r: f64,
    correct_aspect: bool,
    out_aspect: f64,
    exposure: Pixel,
    /// -t: the index in argv of the lamp type (its word and the next are what 6.0a's
    /// matcher reads).
    lamp_type: Option<usize>,
    /// -f: the lamp table (None when -f is the last word).
    lamp_file: Option<String>,
    single_pass: bool,
    npts: i32,
    spread: f64,
    avghot: bool,
    hotlvl: f64,
    rad: f64,
    thresh: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            ncols: 0,
            nrows: 0,
            x_c: 1.0,
            y_r: 1.0,
            correct_aspect: false,
            out_aspect: 0.0,
            exposure: [1.0; 3],
            lamp_type: None,
            lamp_file: Some("lamp.tab".to_string()),
            single_pass: false,
            npts: 0,
            spread: 1e-4,
            avghot: false,
            hotlvl: 100.0,
            rad: 0.0,
            thresh: 0.0,
        }
    }
}

/// Radiance's fixargv0: the program name without its directory.
fn progname(argv: &[String]) -> String {
    let a = argv.first().map(String::as_str).unwrap_or("pfilt");
    a.rsplit('/').next().unwrap_or(a).to_string()
}

/// Parse the options as pfilt.c's main loop does; returns them and the index of the
/// first word that is not an option.
fn parse_options(argv: &[String], prog: &str) -> Result<(Options, usize), ToolError> {
    let mut o = Options::default();
    // 6.0a dereferences the missing word (a crash); we say what is missing
    let need = |i: usize| -> Result<&str, ToolError> {
        argv.get(i).map(String::as_str).ok_or_else(|| {
            ToolError::new(format!(
                "{prog}: fatal - missing value after {}",
                argv[i - 1]
            ))
        })
    };
    let unknown = |a: &str| ToolError::new(format!("{prog}: unknown option: {a}"));
    let mut i = 1;
    while i < argv.len() {
        let a = argv[i].as_bytes();
        if a.first() != Some(&b'-') {
            break;
        }
        match a.get(1).copied().unwrap_or(0) {
            b'x' | b'y' => {
                i += 1;
                let v = need(i)?;
                let (size, ratio) = if a[1] == b'x' {
                    (&mut o.ncols, &mut o.x_c)
                } else {
                    (&mut o.nrows, &mut o.y_r)
                };
                if let Some(div) = v.strip_prefix('/') {
                    *ratio = 1.0 / atof(div);
                    *size = 0;
                } else {
                    *size = atoi(v);
                }
            }
            b'c' => o.correct_aspect = !o.correct_aspect,
            b'p' => {
                i += 1;
                o.out_aspect = atof(need(i)?);
            }
            b'e' => {
                let v = need(i + 1)?;
                // pow(2, x) compiles to exp2(x) in 6.0a
                let d = if v.starts_with('+') || v.starts_with('-') {
                    atof(v).exp2()
                } else {
                    atof(v)
                };
                // 6.0a's compiled test also refuses NaN
                if !(1e-20..=1e20).contains(&d) {
                    return Err(ToolError::new(format!("{prog}: exposure out of range")));
                }
                let channels: &[usize] = match a.get(2) {
                    None => &[0, 1, 2],
                    Some(b'r') => &[0],
                    Some(b'g') => &[1],
                    Some(b'b') => &[2],
                    Some(_) => return Err(unknown(&argv[i])),
                };
                for &j in channels {
                    o.exposure[j] = (o.exposure[j] as f64 * d) as f32;
                }
                i += 1;
            }
            b'f' => {
                i += 1;
                o.lamp_file = argv.get(i).cloned();
            }
            b't' => {
                i += 1;
                // a missing word leaves 6.0a's lamptype NULL: no lamp look-up
                o.lamp_type = (i < argv.len()).then_some(i);
            }
            b'1' => o.single_pass = true,
            b'2' => o.single_pass = false,
            b'n' => {
                i += 1;
                o.npts = atoi(need(i)?) / 2;
            }
            b's' => {
                i += 1;
                o.spread = atof(need(i)?);
            }
            b'a' => o.avghot = !o.avghot,
            b'h' => {
                i += 1;
                o.hotlvl = atof(need(i)?);
            }
            b'r' => {
                i += 1;
                o.rad = atof(need(i)?);
            }
            b'm' => {
                i += 1;
                o.thresh = atof(need(i)?);
                if o.rad <= FTINY {
                    o.rad = 0.6;
                }
            }
            b'b' => {
                o.rad = 0.0;
                o.thresh = 0.0;
            }
            _ => return Err(unknown(&argv[i])),
        }
        i += 1;
    }
    Ok((o, i))
}

/// -t: divide the exposure by the lamp's colour from the lamp table (pfilt.c's main; a
/// channel of 1e-4 or less is left alone). `t` is the lamp type's index in argv.
fn balance_for_lamp(o: &mut Options, argv: &[String], t: usize) -> Result<(), ToolError> {
    let table = match &o.lamp_file {
        Some(f) => LampTable::load(f).map_err(|e| ToolError::new(e.to_string()))?,
        // frlibopen(NULL): no table
        None => LampTable::default(),
    };
    // the lamp type as 6.0a's matcher sees it: a C string, and after its NUL the next
    // word of argv (read when the type is empty)
    let mut subject = argv[t].as_bytes().to_vec();
    subject.push(0);
    if let Some(next) = argv.get(t + 1) {
        subject.extend_from_slice(next.as_bytes());
        subject.push(0);
    }
    let Some(lamp) = table.find_in(&subject, 0) else {
        return Err(ToolError::new(format!("{}: unknown lamp type", argv[t])));
    };
    for (e, &c) in o.exposure.iter_mut().zip(&lamp) {
        if c as f64 > 1e-4 {
            *e /= c;
        }
    }
    Ok(())
}

/// What the input's header says (pfilt.c's headline).
struct HeaderInfo {
    pixel_aspect: f64,
    exposure: f64,
    ncomp: i32,
    /// WAVELENGTH_SPLITS= (6.0a's default WLPART when absent).
    wlpart: [f32; 4],
    wrong_format: bool,
    spectral: bool,
    bright: Brightness,
    view: Option<View>,
}

/// Read the header as Radiance's getheader does (lines through fgets of MAXLINE bytes,
/// longer lines in pieces), echoing every piece to `echo`; returns what it says and the
/// offset where the resolution line is read.
fn read_header(data: &[u8], echo: &mut Vec<u8>) -> (HeaderInfo, usize) {
    let mut info = HeaderInfo {
        pixel_aspect: 1.0,
        exposure: 1.0,
        ncomp: 3,
        wlpart: [780.0, 588.0, 480.0, 380.0],
        wrong_format: false,
        spectral: false,
        bright: Brightness::Rgb,
        view: None,
    };
    let mut view = View::default();
    let mut got_view = false;
    // getheader gives up (having consumed it) when the first byte is not printable
    match data.first() {
        Some(&c) if (0x20..0x7f).contains(&c) => {}
        Some(_) => return (info, 1),
        None => return (info, 0),
    }
    let mut pos = 0;
    // fgets's buffer holds MAXLINE-1 bytes; getheader keeps MAXLINE-2 and pushes the
    // next byte back (a NUL when the line filled exactly MAXLINE-2 bytes)
    let mut pushed_nul = false;
    let mut piece = Vec::with_capacity(MAXLINE);
    loop {
        piece.clear();
        if pushed_nul {
            piece.push(0);
            pushed_nul = false;
        }
        while piece.len() < MAXLINE - 1 && pos < data.len() {
            let c = data[pos];
            pos += 1;
            piece.push(c);
            if c == b'\n' {
                break;
            }
        }
        if piece.is_empty() {
            return (finish_view(info, view, got_view), pos);
        }
        let at = usize::from(piece[0] == b'\r');
        if piece.get(at) == Some(&b'\n') {
            return (finish_view(info, view, got_view), pos);
        }
        if piece.len() >= MAXLINE - 1 && piece[MAXLINE - 2] != b'\n' {
            piece.truncate(MAXLINE - 2);
            pos -= 1;
        } else if piece.len() == MAXLINE - 2 {
            pushed_nul = true;
        }
        // the C string ends at the first NUL (fputs and the tests below stop there)
        let line = match piece.iter().position(|&c| c == 0) {
            Some(n) => &piece[..n],
            None => &piece[..],
        };
        echo.extend_from_slice(line);
        let text = String::from_utf8_lossy(line);
        if let Some(v) = text.strip_prefix("PIXASPECT=") {
            info.pixel_aspect *= atof(v);
        } else if let Some(v) = text.strip_prefix("EXPOSURE=") {
            info.exposure *= atof(v);
        } else if let Some(v) = text.strip_prefix("NCOMP=") {
            info.ncomp = atoi(v);
        } else if line.starts_with(b"WAVELENGTH_SPLITS=") {
            spectral::scan_floats(&line[18..], &mut info.wlpart);
        } else if let Some(fmt) = rad_picture::header::format_value(text.trim_end_matches('\n')) {
            info.wrong_format = false;
            info.spectral = false;
            match fmt {
                "32-bit_rle_rgbe" => info.bright = Brightness::Rgb,
                "32-bit_rle_xyze" => info.bright = Brightness::Xyz,
                "Radiance_spectra" => info.spectral = true,
                f => info.wrong_format = !crate::input::glob_match("32-bit_rle_???e", f),
            }
        } else if is_view_line(&text) && view.scan_view_lenient(&text) > 0 {
            got_view = true;
        }
    }
}

fn finish_view(mut info: HeaderInfo, view: View, got_view: bool) -> HeaderInfo {
    if got_view {
        info.view = Some(view);
    }
    info
}

/// fgetsresolu: the resolution line read with fgets into 32 bytes.
fn read_resolution(data: &[u8], pos: usize) -> Option<(Resolution, usize)> {
    let rest = data.get(pos..)?;
    let n = rest
        .iter()
        .take(31)
        .position(|&c| c == b'\n')
        .map(|i| i + 1)
        .unwrap_or(rest.len().min(31));
    if n == 0 {
        return None;
    }
    let line = &rest[..n];
    let line = match line.iter().position(|&c| c == 0) {
        Some(z) => &line[..z],
        None => line,
    };
    let r = Resolution::parse(&String::from_utf8_lossy(line)).ok()?;
    if r.xres > i32::MAX as usize || r.yres > i32::MAX as usize {
        return None;
    }
    Some((r, pos + n))
}

/// Run pfilt with its whole command line (`argv[0]` first), writing the picture to `out`.
pub fn run(argv: &[String], out: &mut dyn Write) -> Result<(), ToolError> {
    let r = run_inner(argv, None, out, None);
    finish(argv, out, r)
}

/// pfilt on `picture` as its standard input (the fuzz target's entry), refusing outputs
/// of more than `max_output_pixels` (so that a fuzzed `-x 99999` stays quick).
pub fn run_on_bytes(
    argv: &[String],
    picture: &[u8],
    out: &mut dyn Write,
    max_output_pixels: u64,
) -> Result<(), ToolError> {
    let r = run_inner(argv, Some(picture), out, Some(max_output_pixels));
    finish(argv, out, r)
}

fn finish(argv: &[String], out: &mut dyn Write, r: Result<(), ToolError>) -> Result<(), ToolError> {
    let flushed = out.flush();
    r?;
    flushed.map_err(|e| ToolError::new(format!("{}: write error: {e}", progname(argv))))
}

fn write_err(prog: &str) -> impl Fn(std::io::Error) -> ToolError + '_ {
    move |e| ToolError::new(format!("{prog}: write error in pass2: {e}"))
}

fn run_inner(
    argv: &[String],
    stdin: Option<&[u8]>,
    out: &mut dyn Write,
    max_output_pixels: Option<u64>,
) -> Result<(), ToolError> {
    let prog = progname(argv);
    let (mut o, first) = parse_options(argv, &prog)?;
    if let Some(t) = o.lamp_type {
        balance_for_lamp(&mut o, argv, t)?;
    }
    let data = if let (Some(bytes), true) = (stdin, first == argv.len()) {
        bytes.to_vec()
    } else if first == argv.len() {
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut v).map_err(|e| {
            ToolError::new(format!("{prog}: fatal - cannot read standard input: {e}"))
        })?;
        v
    } else if first + 1 == argv.len() {
        let name = &argv[first];
        match std::fs::File::open(name) {
            Ok(mut f) => {
                let mut v = Vec::new();
                // a directory opens but does not read: Radiance then finds no header
                let _ = std::io::Read::read_to_end(&mut f, &mut v);
                v
            }
            Err(_) => {
                return Err(ToolError::new(format!(
                    "{prog}: can't open file \"{name}\""
                )))
            }
        }
    } else {
        return Err(ToolError::new(format!("{prog}: bad # file arguments")));
    };
    let mut header = Vec::new();
    let (info, pos) = read_header(&data, &mut header);
    let werr = write_err(&prog);
    out.write_all(&header).map_err(&werr)?;
    if info.wrong_format {
        return Err(ToolError::new(format!(
            "{prog}: input must be a Radiance picture"
        )));
    }
    // 6.0a: a spectral format with NCOMP 3 or less, or NCOMP above 3 without it, or a
    // sampling setspectrsamp refuses
    let sampling = match Sampling::new(info.ncomp, info.wlpart) {
        Some(s) if info.spectral == (info.ncomp > 3) => s,
        _ => return Err(ToolError::new(format!("{prog}: bad number of components"))),
    };
    let bright = if info.spectral {
        Brightness::Spectral(sampling.cndx)
    } else {
        info.bright
    };
    o.hotlvl *= info.exposure;
    // printargs: the options, not the file name
    let mut words: Vec<String> = argv[..first.min(argv.len())].to_vec();
    if let Some(w) = words.first_mut() {
        *w = prog.clone();
    }
    out.write_all(rad_picture::headerio::args_line(&words).as_bytes())
        .map_err(&werr)?;
    let Some((res, pos)) = read_resolution(&data, pos) else {
        return Err(ToolError::new(format!("{prog}: bad picture size")));
    };
    let order = res.orient;
    let xres = res.scanlen() as i32;
    let mut yres = res.numscans() as i32;
    let mut inpaspect = info.pixel_aspect;
    if order & YMAJOR == 0 {
        inpaspect = 1.0 / inpaspect;
    }
    let wrap = info.view.as_ref().is_some_and(|v| {
        v.vtype == ViewType::Cylindrical && v.horiz >= 360.0 - FTINY && order & YMAJOR != 0
    });
    if o.ncols <= 0 {
        o.ncols = c_int(o.x_c * xres as f64 + 0.5);
    }
    if o.nrows <= 0 {
        o.nrows = c_int(o.y_r * yres as f64 + 0.5);
    }
    if o.out_aspect > 0.01 {
        // 6.0a computes inpaspect*yres/xres/outaspect as (inpaspect*yres)/(outaspect*xres)
        let d = (inpaspect * yres as f64) / (o.out_aspect * xres as f64);
        let dn = o.ncols as f64 * d;
        if dn > o.nrows as f64 {
            o.ncols = c_int(o.nrows as f64 / d);
        } else {
            o.nrows = c_int(dn);
        }
    }
    let (ncols, mut nrows) = (o.ncols, o.nrows);
    if let Some(max) = max_output_pixels {
        if ncols as i64 * nrows as i64 > max as i64 {
            return Err(ToolError::new(format!(
                "{prog}: fatal - {ncols} x {nrows} is over the limit of {max} pixels"
            )));
        }
    }
    let x_c = ncols as f64 / xres as f64;
    let mut y_r = nrows as f64 / yres as f64;
    if ncols as i64 > MAX_SCANLINE || xres as i64 > MAX_SCANLINE {
        return Err(ToolError::new(format!(
            "{prog}: fatal - scanlines of {} pixels are over this pfilt's limit of {MAX_SCANLINE}",
            (ncols as i64).max(xres as i64)
        )));
    }

    // pass 1: the mean brightness and the hot pixels
    let mut status = 0u8;
    let (mut avgbrt, mut npix) = (AVGLVL, 1i64);
    let mut hot: Vec<HotPixel> = Vec::new();
    if !o.single_pass {
        let first = Pass1 {
            data: &data,
            pos,
            xres,
            yres,
            bright,
            hotlvl: o.hotlvl,
            avghot: o.avghot,
            npts: o.npts,
        };
        let r = if info.spectral {
            first.run(&SpectralCodec(&sampling))
        } else {
            first.run(&RgbeCodec)
        };
        (avgbrt, npix, hot) = (r.avgbrt, r.npix, r.hot);
        if let Some(i) = r.partial {
            nrows = (nrows as i64 * i as i64 / yres as i64) as i32;
            if nrows <= 0 {
                return Err(ToolError::new(format!("{prog}: empty frame")));
            }
            eprintln!(
                "{prog}: warning - partial frame ({}%)",
                (100 * i as i64 / yres as i64) as i32
            );
            yres = i;
            y_r = nrows as f64 / yres as f64;
            status = 1;
        }
    }
    // pass2init
    if npix == 0 {
        return Err(ToolError::new(format!(
            "{prog}: picture too dark or too bright"
        )));
    }
    avgbrt /= npix as f64;
    let s = AVGLVL / avgbrt;
    let mut exposure = o.exposure;
    for e in &mut exposure {
        *e = (*e as f64 * s) as f32;
    }
    let sum_sq = xres as f64 * xres as f64 + yres as f64 * yres as f64;
    let spread_factor = (o.spread / (kernel::rgb_bright(exposure) * o.hotlvl)) * (sum_sq * 0.25);

    // scan2init: the filter's radii, then the rest of the header
    if ncols == 0 || nrows == 0 {
        // 6.0a divides by it (SIGFPE)
        return Err(ToolError::new(format!(
            "{prog}: fatal - output resolution {ncols} x {nrows} has a zero side"
        )));
    }
    let xbrad = xres / ncols / 2 + 1;
    let ybrad = yres / nrows / 2 + 1;
    let mut rad = o.rad;
    let mut g = Geometry {
        xres,
        yres,
        ncols,
        nrows,
        x_c,
        y_r,
        xbrad,
        ybrad,
        xrad: xbrad,
        yrad: ybrad,
        wrap,
    };
    // 6.0a's compiled `thresh > FTINY` also holds for NaN
    let threshold = o.thresh > FTINY || o.thresh.is_nan();
    let mut gauss = None;
    let mut orad = 0i32;
    if rad > FTINY {
        if nrows >= yres && ncols >= xres {
            rad = (rad * 0.5) * (y_r + x_c);
        }
        if threshold {
            orad = c_int(rad * kernel::CHECKRAD * THRESHRAD + 1.0);
            g.xrad = c_int(orad as f64 / x_c + xbrad as f64);
            g.yrad = c_int(orad as f64 / y_r + ybrad as f64);
        } else {
            g.xrad = c_int(rad * kernel::CHECKRAD / x_c + 1.0);
            g.yrad = c_int(rad * kernel::CHECKRAD / y_r + 1.0);
        }
        gauss = Some(Gaussian::new(rad, x_c, y_r, threshold));
    } else if threshold {
        // 6.0a runs its threshold filter without the tables (-r 0 after -m): a crash
        return Err(ToolError::new(format!(
            "{prog}: fatal - -m needs a filter radius (-r) above 0"
        )));
    }
    let barsize = (g.yrad as i64) * 2 + 1;
    let obarsize = if threshold { orad as i64 * 2 + 1 } else { 0 };
    // 6.0a's mallocs of negative sizes fail; huge windows we refuse the same way
    if barsize <= 0 || ncols < 0 || obarsize < 0 || orad as i64 > (1 << 10) {
        return Err(ToolError::new(format!("{prog}: out of memory")));
    }
    let mut tail = Vec::new();
    if !o.correct_aspect {
        let d = if order & YMAJOR != 0 {
            x_c / y_r
        } else {
            y_r / x_c
        };
        if !(0.995..=1.005).contains(&d) {
            tail.extend_from_slice(
                format!("PIXASPECT={}\n", rad_cli::cfmt::fmt_f(d, 6)).as_bytes(),
            );
        }
    }
    let d = kernel::rgb_bright(exposure);
    let feq = |a: f64, b: f64| a >= 0.98 * b && a <= 1.02 * b;
    if !feq(d, 1.0) {
        tail.extend_from_slice(format!("EXPOSURE={}\n", rad_cli::cfmt::fmt_e(d, 4)).as_bytes());
    }
    let inv = 1.0 / d;
    let cc = exposure.map(|e| (e as f64 * inv) as f32 as f64);
    if !feq(cc[0], cc[1]) || !feq(cc[1], cc[2]) {
        tail.extend_from_slice(
            format!(
                "COLORCORR= {} {} {}\n",
                rad_cli::cfmt::fmt_f(cc[0], 6),
                rad_cli::cfmt::fmt_f(cc[1], 6),
                rad_cli::cfmt::fmt_f(cc[2], 6)
            )
            .as_bytes(),
        );
    }
    tail.push(b'\n');
    tail.extend_from_slice(resolution_line(order, ncols, nrows).as_bytes());
    out.write_all(&tail).map_err(&werr)?;
    if nrows < 0 {
        return status_result(status);
    }
    let mut sink = |bytes: &[u8]| out.write_all(bytes).map_err(&werr);
    let second = Pass2 {
        data: &data,
        pos,
        hot: &hot,
        spread_factor,
        exposure,
        g: &g,
        gauss: gauss.as_ref(),
        threshold: threshold.then_some((o.thresh, orad)),
        bright,
    };
    let truncated = if info.spectral {
        second.run(&SpectralCodec(&sampling), &mut sink)?
    } else {
        second.run(&RgbeCodec, &mut sink)?
    };
    if let Some(y) = truncated {
        return Err(ToolError::new(format!(
            "{prog}: truncated input (y={})",
            yres as i64 - 1 - y
        )));
    }
    status_result(status)
}

fn status_result(status: u8) -> Result<(), ToolError> {
    if status == 0 {
        Ok(())
    } else {
        // the partial frame's warning has been printed; 6.0a exits with 1
        Err(ToolError {
            message: String::new(),
            status,
        })
    }
}

/// resolu2str with C ints (6.0a prints a negative size as it is).
fn resolution_line(order: u8, ncols: i32, nrows: i32) -> String {
    let s = |flag: u8| if order & flag != 0 { '-' } else { '+' };
    if order & YMAJOR != 0 {
        format!("{}Y {:8} {}X {:8}\n", s(2), nrows, s(1), ncols)
    } else {
        format!("{}X {:8} {}Y {:8}\n", s(1), nrows, s(2), ncols)
    }
}

/// How the picture's pixels are stored: RGBE or XYZE scanlines (run-length encoded,
/// [`RgbeCodec`]) or spectral ones (flat, [`SpectralCodec`]).
trait Codec: Sync {
    /// The pixel as the filters hold it.
    type P: kernel::Samples;
    /// A stored scanline.
    type Raw: Default + Send + Sync;
    /// Read the next stored scanline of `xres` pixels at `data[*pos..]`.
    fn read(
        &self,
        data: &[u8],
        pos: &mut usize,
        xres: usize,
        raw: &mut Self::Raw,
        planes: &mut Planes,
    ) -> bool;
    /// The scanline as floats.
    fn decode(&self, raw: &Self::Raw, out: &mut Vec<Self::P>);
    /// Write a scanline of floats (`colrs` a scratch buffer).
    fn encode(&self, row: &[Self::P], colrs: &mut Vec<[u8; 4]>, out: &mut Vec<u8>);
    /// The RGB of a pixel (a star pattern's colour; 6.0a's scolor_color).
    fn rgb(&self, p: &Self::P) -> Pixel;
    /// The RGB channel of each sample (6.0a's setscolor).
    fn bands(&self) -> &[u8];
}

/// RGBE and XYZE pictures.
struct RgbeCodec;

impl Codec for RgbeCodec {
    type P = Pixel;
    type Raw = Vec<[u8; 4]>;
    fn read(
        &self,
        data: &[u8],
        pos: &mut usize,
        xres: usize,
        raw: &mut Self::Raw,
        planes: &mut Planes,
    ) -> bool {
        raw.clear();
        decode_scanline_with(data, pos, xres, raw, planes).is_ok()
    }
    fn decode(&self, raw: &Self::Raw, out: &mut Vec<Pixel>) {
        out.clear();
        out.extend(raw.iter().map(|&c| rgbe_to_float(c)));
    }
    fn encode(&self, row: &[Pixel], colrs: &mut Vec<[u8; 4]>, out: &mut Vec<u8>) {
        colrs.clear();
        colrs.extend(row.iter().map(|&p| float_to_rgbe(p)));
        out.clear();
        encode_scanline(colrs, out);
    }
    fn rgb(&self, p: &Pixel) -> Pixel {
        *p
    }
    fn bands(&self) -> &[u8] {
        &[0, 1, 2]
    }
}

/// Hyperspectral pictures (FORMAT=Radiance_spectra): NCOMP mantissas and an exponent a
/// pixel, stored flat (6.0a's freadscolrs and fwritescolrs for more than 3 samples).
struct SpectralCodec<'a>(&'a Sampling);

impl Codec for SpectralCodec<'_> {
    type P = Spectrum;
    type Raw = Vec<u8>;
    fn read(
        &self,
        data: &[u8],
        pos: &mut usize,
        xres: usize,
        raw: &mut Vec<u8>,
        _: &mut Planes,
    ) -> bool {
        let n = xres * self.0.pixel_bytes();
        let Some(bytes) = data.get(*pos..*pos + n) else {
            return false;
        };
        raw.clear();
        raw.extend_from_slice(bytes);
        *pos += n;
        true
    }
    fn decode(&self, raw: &Vec<u8>, out: &mut Vec<Spectrum>) {
        out.clear();
        out.extend(
            raw.chunks_exact(self.0.pixel_bytes())
                .map(|b| self.0.decode(b)),
        );
    }
    fn encode(&self, row: &[Spectrum], _: &mut Vec<[u8; 4]>, out: &mut Vec<u8>) {
        out.clear();
        for p in row {
            self.0.encode(p, out);
        }
    }
    fn rgb(&self, p: &Spectrum) -> Pixel {
        self.0.to_rgb(&p.0)
    }
    fn bands(&self) -> &[u8] {
        &self.0.bands
    }
}

/// What pass 1 found: the sum and count of the pixels in the mean brightness, the hot
/// pixels (in 6.0a's list order), and the scanline at which the input ended, if early.
struct Pass1Result {
    avgbrt: f64,
    npix: i64,
    hot: Vec<HotPixel>,
    partial: Option<i32>,
}

/// pfilt.c's pass1 and pf2.c's pass1scan.
struct Pass1<'a> {
    data: &'a [u8],
    pos: usize,
    xres: i32,
    yres: i32,
    bright: Brightness,
    hotlvl: f64,
    avghot: bool,
    npts: i32,
}

impl Pass1<'_> {
    fn run<C: Codec>(&self, codec: &C) -> Pass1Result {
        let mut r = Pass1Result {
            avgbrt: 0.0,
            npix: 0,
            hot: Vec::new(),
            partial: None,
        };
        let mut rng = rad_cli::rand48::Rand48::default();
        let mut p = self.pos;
        let mut raw = C::Raw::default();
        let mut row = Vec::with_capacity(self.xres as usize);
        let mut planes = Planes::default();
        for i in 0..self.yres {
            if !codec.read(self.data, &mut p, self.xres as usize, &mut raw, &mut planes) {
                r.partial = Some(i);
                break;
            }
            codec.decode(&raw, &mut row);
            for (x, px) in row.iter().enumerate() {
                let b = self.bright.of(kernel::Samples::s(px));
                if 0.0 >= b {
                    continue;
                }
                let is_hot = b >= self.hotlvl;
                if self.avghot || !is_hot {
                    r.avgbrt += b;
                    r.npix += 1;
                }
                if self.npts != 0 && is_hot {
                    r.hot.push(HotPixel {
                        val: codec.rgb(px),
                        x: x as i16,
                        y: i as i16,
                        slope: kernel::star_slope(&mut rng, self.npts),
                    });
                }
            }
        }
        // 6.0a's list is pushed at its head: the last found is drawn first
        r.hot.reverse();
        r
    }
}

/// Pass 2's inputs: the picture after its resolution line, the star patterns and
/// exposure, the filter and its geometry.
struct Pass2<'a> {
    data: &'a [u8],
    pos: usize,
    hot: &'a [HotPixel],
    spread_factor: f64,
    exposure: Pixel,
    g: &'a Geometry,
    gauss: Option<&'a Gaussian>,
    /// -m: the threshold and the output window radius.
    threshold: Option<(f64, i32)>,
    bright: Brightness,
}

impl Pass2<'_> {
    fn run<C: Codec>(
        &self,
        codec: &C,
        sink: &mut dyn FnMut(&[u8]) -> Result<(), ToolError>,
    ) -> Result<Option<i64>, ToolError> {
        let reader = ScanReader {
            codec,
            data: self.data,
            pos: self.pos,
            xres: self.g.xres,
            hot: self.hot,
            spread_factor: self.spread_factor,
            exposure: self.exposure,
            planes: Planes::default(),
            next: 0,
        };
        match (self.gauss, self.threshold) {
            (Some(gauss), Some((thresh, orad))) => {
                threshold_pass(self.g, gauss, thresh, orad, self.bright, reader, sink)
            }
            (gauss, _) => filter_pass(self.g, gauss, reader, sink),
        }
    }
}

/// The input scanlines in file order, decoded, with their star points and exposure
/// (pass2's freadsscan and pass2scan).
struct ScanReader<'a, C: Codec> {
    codec: &'a C,
    data: &'a [u8],
    pos: usize,
    xres: i32,
    hot: &'a [HotPixel],
    spread_factor: f64,
    exposure: Pixel,
    planes: Planes,
    /// The next scanline to read.
    next: i64,
}

impl<C: Codec> ScanReader<'_, C> {
    /// Read the next stored scanline into `raw` ([`Self::finish`] converts it).
    fn read_raw(&mut self, raw: &mut C::Raw) -> bool {
        let ok = self.codec.read(
            self.data,
            &mut self.pos,
            self.xres as usize,
            raw,
            &mut self.planes,
        );
        if ok {
            self.next += 1;
        }
        ok
    }

    /// Convert scanline `y` to floats with its star points and exposure.
    fn finish(&self, raw: &C::Raw, y: i64, row: &mut Vec<C::P>) {
        self.codec.decode(raw, row);
        kernel::expose_scanline(
            row,
            y as i32,
            self.hot,
            self.spread_factor,
            self.exposure,
            self.codec.bands(),
        );
    }
}

/// One output scanline's working space, reused from batch to batch.
struct OutRow<P> {
    pixels: Vec<P>,
    colrs: Vec<[u8; 4]>,
    bytes: Vec<u8>,
}

impl<P> Default for OutRow<P> {
    fn default() -> Self {
        OutRow {
            pixels: Vec::new(),
            colrs: Vec::new(),
            bytes: Vec::new(),
        }
    }
}

/// The centre of output pixel `i` of `n` on an input of `res` (`(i+.5)*res/n`).
#[inline]
fn centre(i: i64, res: i32, n: i32) -> i32 {
    c_int((i as f64 + 0.5) * res as f64 / n as f64)
}

/// Pass 2 with the box or Gaussian filter: output rows in parallel batches over a window
/// of input scanlines. Returns the scanline at which the input ended early, if it did
/// (the rows before it written, as 6.0a has).
fn filter_pass<C: Codec>(
    g: &Geometry,
    gauss: Option<&Gaussian>,
    mut reader: ScanReader<'_, C>,
    sink: &mut dyn FnMut(&[u8]) -> Result<(), ToolError>,
) -> Result<Option<i64>, ToolError> {
    let (nrows, ncols) = (g.nrows as i64, g.ncols as i64);
    let batch = (BATCH_PIXELS / ncols.max(1)).clamp(1, 256);
    // the window: scanlines base.. of the input, as floats
    let mut base = 0i64;
    let mut window: VecDeque<Vec<C::P>> = VecDeque::new();
    let mut spare: Vec<Vec<C::P>> = Vec::new();
    let mut fresh: Vec<C::Raw> = Vec::new();
    let mut outrows: Vec<OutRow<C::P>> = (0..batch).map(|_| OutRow::default()).collect();
    let codec = reader.codec;
    let xcents: Vec<i32> = (0..ncols).map(|c| centre(c, g.xres, g.ncols)).collect();
    let mut r0 = 0i64;
    while r0 < nrows {
        let mut r1 = (r0 + batch).min(nrows);
        // read what the batch's last row needs (6.0a reads up to ycent+yrad)
        let want = (centre(r1 - 1, g.yres, g.nrows) as i64 + g.yrad as i64).min(g.yres as i64 - 1);
        let mut nfresh = 0;
        let mut failed = None;
        while reader.next <= want {
            if fresh.len() <= nfresh {
                fresh.push(C::Raw::default());
            }
            if !reader.read_raw(&mut fresh[nfresh]) {
                failed = Some(reader.next);
                break;
            }
            nfresh += 1;
        }
        let first_fresh = reader.next - nfresh as i64;
        // convert the new scanlines in parallel
        let mut rows: Vec<Vec<C::P>> = (0..nfresh)
            .map(|_| spare.pop().unwrap_or_default())
            .collect();
        rows.par_iter_mut()
            .zip(fresh[..nfresh].par_iter())
            .enumerate()
            .for_each(|(k, (row, colrs))| reader.finish(colrs, first_fresh + k as i64, row));
        window.extend(rows);
        if let Some(y) = failed {
            // only the rows whose scanlines were all read
            let mut r = r0;
            while r < r1 && centre(r, g.yres, g.nrows) as i64 + (g.yrad as i64) < y {
                r += 1;
            }
            r1 = r;
        }
        let win = &window;
        let row_of = |y: i64| -> &[C::P] { &win[(y - base) as usize] };
        let xc = &xcents;
        outrows[..(r1 - r0) as usize]
            .par_iter_mut()
            .enumerate()
            .for_each(|(k, o)| {
                let r = r0 + k as i64;
                let ycent = centre(r, g.yres, g.nrows);
                o.pixels.clear();
                for (c, &xcent) in xc.iter().enumerate() {
                    let p = match gauss {
                        Some(gs) => gs.filter(g, &row_of, xcent, ycent, c as i32, r as i32),
                        None => g.box_filter(&row_of, xcent, ycent, c as i32, r as i32),
                    };
                    o.pixels.push(p);
                }
                codec.encode(&o.pixels, &mut o.colrs, &mut o.bytes);
            });
        for o in &outrows[..(r1 - r0) as usize] {
            sink(&o.bytes)?;
        }
        if failed.is_some() {
            return Ok(failed);
        }
        r0 = r1;
        // drop the scanlines no later row needs
        if r0 < nrows {
            let keep = centre(r0, g.yres, g.nrows) as i64 - g.yrad as i64;
            while base < keep && !window.is_empty() {
                if let Some(v) = window.pop_front() {
                    spare.push(v);
                }
                base += 1;
            }
        }
    }
    Ok(None)
}

/// Pass 2 with the -m threshold filter, serially as 6.0a: its ring of `barsize` input
/// scanlines (a scanline read into the slot of an older one replaces it, also for the
/// box averages of rows ahead), the box-filtered brightness of the output rows around the
/// current one, and the output rows that input pixels are spread into.
fn threshold_pass<C: Codec>(
    g: &Geometry,
    gauss: &Gaussian,
    thresh: f64,
    orad: i32,
    bright: Brightness,
    mut reader: ScanReader<'_, C>,
    sink: &mut dyn FnMut(&[u8]) -> Result<(), ToolError>,
) -> Result<Option<i64>, ToolError> {
    let (nrows, ncols) = (g.nrows as i64, g.ncols as usize);
    let barsize = (g.yrad as i64 * 2 + 1).min(g.yres as i64).max(1) as usize;
    let obarsize = (orad as usize) * 2 + 1;
    let codec = reader.codec;
    let mut scanin: Vec<Vec<C::P>> = vec![Vec::new(); barsize];
    let blank = vec![C::P::default(); g.xres as usize];
    let mut grey: Vec<Vec<f32>> = vec![vec![0.0; ncols]; obarsize];
    let mut outbar: Vec<Vec<C::P>> = vec![vec![C::P::default(); ncols]; obarsize];
    let mut filt = Threshold::new(thresh, orad);
    let mut raw = C::Raw::default();
    let mut encoded = Vec::new();
    let mut rgbe = Vec::new();
    let mut next_sync = 0i64;
    let orad = orad as i64;
    let mut emit = |row: &[C::P], sink: &mut dyn FnMut(&[u8]) -> Result<(), ToolError>| {
        codec.encode(row, &mut rgbe, &mut encoded);
        sink(&encoded)
    };
    for r in 0..nrows {
        let ycent = centre(r, g.yres, g.nrows) as i64;
        while reader.next <= ycent + g.yrad as i64 && reader.next < g.yres as i64 {
            if !reader.read_raw(&mut raw) {
                return Ok(Some(reader.next));
            }
            let y = reader.next - 1;
            let slot = (y as usize) % barsize;
            let mut row = std::mem::take(&mut scanin[slot]);
            reader.finish(&raw, y, &mut row);
            scanin[slot] = row;
        }
        let row_of = |y: i64| -> &[C::P] {
            let s = &scanin[(y as usize) % barsize];
            if s.is_empty() {
                &blank
            } else {
                s
            }
        };
        // scan2sync: box averages of the rows up to r+orad, their output rows zeroed
        while next_sync <= r + orad && next_sync < nrows {
            let ybot = centre(next_sync, g.yres, g.nrows);
            let slot = (next_sync as usize) % obarsize;
            for (c, v) in grey[slot].iter_mut().enumerate() {
                let xcent = centre(c as i64, g.xres, g.ncols);
                let p = g.box_filter(&row_of, xcent, ybot, c as i32, next_sync as i32);
                *v = bright.of(kernel::Samples::s(&p)) as f32;
            }
            outbar[slot].iter_mut().for_each(|p| *p = C::P::default());
            next_sync += 1;
        }
        for c in 0..ncols {
            let xcent = centre(c as i64, g.xres, g.ncols);
            filt.filter(
                g,
                gauss,
                bright,
                &row_of,
                &grey,
                &mut outbar,
                xcent,
                ycent as i32,
                c as i32,
                r as i32,
            );
        }
        if r - orad >= 0 {
            emit(&outbar[((r - orad) as usize) % obarsize], sink)?;
        }
    }
    // scan2flush: the last orad rows (6.0a indexes before its buffer when there are
    // fewer output rows than orad; we write the rows there are)
    for r in (nrows - orad).max(0)..nrows {
        emit(&outbar[(r as usize) % obarsize], sink)?;
    }
    Ok(None)
}
