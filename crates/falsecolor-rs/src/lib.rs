//! False-colour luminance pictures with legend, contours and bands, a drop-in for
//! Radiance's falsecolor.
//!
//! Radiance's falsecolor is a Perl script that writes .cal files for pcomb, draws the
//! legend's numbers with psign and glues the pieces together with pcompos. This crate
//! does the same work in one process, stage by stage, keeping each stage's arithmetic
//! and rounding (double-precision calcomp expressions with pcomb's parse-time constant
//! reduction, float scanlines, RGBE between stages, Perl's `%.15g` numbers, integer font
//! rasterisation of helvet.fnt) so that the output has the same pixels.
//!
//! Options are the script's: `-i` `-p` `-ip` `-s` (`a` for automatic, as phisto) `-n`
//! `-l` `-log` `-m` `-d` `-lw` `-lh` `-cl` `-cb` `-cp` `-e` `-r` `-g` `-b` `-pal`
//! `-palettes`, matched as the script matches them; `--png FILE` is an addition.
//! Plain palette calls (`def_red(v)` ...) are evaluated natively; other -r/-g/-b
//! expressions go through rad-expr with the script's .cal definitions (pcomb's picture
//! functions `li()`, `ri()` ... are not available to them; `v`, its neighbours, `x`, `y`
//! and the background `ra`, `ga`, `ba` are).
//!
//! Where this differs from the script, on purpose: `-s` 0 or negative, `-n` 0 or 1,
//! `-log` 0 or negative, unknown palettes, XYZE pictures and options without their value
//! are refused with a message (the script divides by zero, maps linearly, or lets pcomb
//! or pcompos fail with an empty picture); `-lw`/`-lh` above 16384 and `-n` above 1000
//! are refused; the output header holds our command line instead of the nested headers
//! of the script's intermediate files.
//!
//! ```no_run
//! use falsecolor_rs::{options::Options, render, Inputs};
//! let opts = Options::parse(&["-log".into(), "4".into()]).unwrap();
//! let raw = rad_picture::RawPicture::read(std::path::Path::new("scene.hdr")).unwrap();
//! let pic = falsecolor_rs::colr::Source::from_raw(raw);
//! let font = falsecolor_rs::font::helvet().unwrap();
//! let out = render(&opts, &Inputs { picture: &pic, background: None }, &font).unwrap();
//! # let _ = out;
//! ```

pub mod autoscale;
pub mod colr;
pub mod compose;
pub mod custom;
pub mod extrema;
pub mod font;
pub mod legend;
pub mod mapping;
pub mod numfmt;
pub mod options;
pub mod palette;
mod palette_tables;
pub mod png;

use colr::{colr_color, setcolr, ColrImage, Source, BLACK};
use compose::{canvas_size, compose_into, Layer};
use font::Font;
pub use legend::text_lines;
use legend::{check_size, legend, palettes_picture, LegendScale};
use mapping::{store, MapParams, Neighbourhood, PaletteFunctions};
use options::{Options, Scale};
use rad_cli::cfmt::perl_number;
use rad_cli::cnum::{atof, atoi};
use rad_picture::Picture;
use rayon::prelude::*;
use std::fmt;
use std::io::Write;

/// Why a false-colour picture could not be made.
#[derive(Debug)]
pub enum FalsecolorError {
    Options(options::OptionError),
    Picture(rad_picture::PictureError),
    Font(font::FontError),
    /// A custom -r/-g/-b expression that does not compile or evaluate.
    Expression(String),
    /// A legend piece or the whole picture would be unreasonably large.
    TooLarge(String),
    /// An XYZE picture, which falsecolor's pipeline refuses.
    Format {
        file: String,
    },
    /// The background picture's size differs (pcomb's "resolution mismatch").
    ResolutionMismatch {
        file: String,
    },
    Io {
        file: String,
        error: std::io::Error,
    },
}

impl fmt::Display for FalsecolorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FalsecolorError::Options(e) => e.fmt(f),
            FalsecolorError::Picture(e) => e.fmt(f),
            FalsecolorError::Font(e) => e.fmt(f),
            FalsecolorError::Expression(e) => write!(f, "{e}"),
            FalsecolorError::TooLarge(what) => write!(f, "{what}"),
            FalsecolorError::Format { file } => write!(
                f,
                "{file}: an XYZE picture; falsecolor maps RGBE pictures (convert with ra_xyze -r)"
            ),
            FalsecolorError::ResolutionMismatch { file } => {
                write!(f, "{file}: resolution mismatch with the mapped picture")
            }
            FalsecolorError::Io { file, error } => write!(f, "{file}: {error}"),
        }
    }
}

impl std::error::Error for FalsecolorError {}

impl From<options::OptionError> for FalsecolorError {
    fn from(e: options::OptionError) -> Self {
        FalsecolorError::Options(e)
    }
}
impl From<rad_picture::PictureError> for FalsecolorError {
    fn from(e: rad_picture::PictureError) -> Self {
        FalsecolorError::Picture(e)
    }
}
impl From<font::SignTooLarge> for FalsecolorError {
    fn from(e: font::SignTooLarge) -> Self {
        FalsecolorError::TooLarge(e.to_string())
    }
}
impl From<font::FontError> for FalsecolorError {
    fn from(e: font::FontError) -> Self {
        FalsecolorError::Font(e)
    }
}

/// Where the colour outside contour lines and bands comes from (pcomb's `ra`, `ga`, `ba`).
#[derive(Clone, Copy)]
pub enum Background<'a> {
    /// No -p: black.
    Black,
    /// -ip, or -p naming the -i picture: the mapped picture itself.
    Same,
    /// -p another picture.
    Other(&'a Source),
}

/// The pictures falsecolor reads.
pub struct Inputs<'a> {
    pub picture: &'a Source,
    /// The -p picture when it is a different file from -i; `None` with -ip or without -p.
    pub background: Option<&'a Source>,
}

/// The exposure pcomb's `le(1)` reports: `bright()` of the product (in float) of the
/// header's EXPOSURE= values and COLORCORR= triples.
pub fn header_exposure(lines: &[String]) -> [f32; 3] {
    let mut e = [1.0f32; 3];
    for l in lines {
        if let Some(v) = l.strip_prefix("EXPOSURE=") {
            let d = atof(v);
            for c in e.iter_mut() {
                *c = (*c as f64 * d) as f32;
            }
        } else if let Some(v) = l.strip_prefix("COLORCORR=") {
            let cc: Vec<f32> = v.split_whitespace().map(|w| atof(w) as f32).collect();
            if cc.len() >= 3 {
                for k in 0..3 {
                    e[k] *= cc[k];
                }
            }
        }
    }
    e
}

/// How the mapping expressions are evaluated: natively when they are the script's plain
/// palette calls `<pal>_<chan>(v)`, otherwise through rad-expr.
pub(crate) enum Mapper {
    Native(PaletteFunctions),
    Custom(Box<custom::CustomProgram>),
}

impl Mapper {
    pub(crate) fn new(
        opts: &Options,
        scale_text: &str,
        exprs: &[String; 3],
        constants: &[(&str, f64)],
        inputs: &[(&str, &colr::Source)],
    ) -> Result<Mapper, FalsecolorError> {
        if let Some(p) = PaletteFunctions::recognise([&opts.red, &opts.green, &opts.blue]) {
            return Ok(Mapper::Native(p));
        }
        Ok(Mapper::Custom(Box::new(custom::CustomProgram::new(
            opts,
            scale_text,
            [&exprs[0], &exprs[1], &exprs[2]],
            constants,
            inputs
                .iter()
                .map(|(name, pic)| custom::input_picture(name, pic))
                .collect(),
        )?)))
    }

    /// The picture functions' per-thread state, for custom expressions.
    pub(crate) fn context(&self) -> Option<rad_picexpr::PixelContext<'_>> {
        match self {
            Mapper::Native(_) => None,
            Mapper::Custom(p) => Some(p.context()),
        }
    }

    pub(crate) fn evaluator<'a>(
        &'a self,
        ctx: Option<&'a rad_picexpr::PixelContext<'a>>,
    ) -> Option<custom::CustomEvaluator<'a>> {
        match (self, ctx) {
            (Mapper::Custom(p), Some(ctx)) => Some(p.evaluator(ctx)),
            _ => None,
        }
    }

    /// The stored colour of one pixel at pcomb's (x, y).
    #[inline]
    pub(crate) fn pixel(
        &self,
        ev: &mut Option<custom::CustomEvaluator<'_>>,
        params: &MapParams,
        nb: &Neighbourhood,
        background: [f32; 3],
        xy: (usize, usize),
    ) -> Result<[f32; 3], String> {
        match (self, ev) {
            (Mapper::Native(f), _) => Ok(params.colour(f, nb, background)),
            (Mapper::Custom(_), Some(e)) => {
                Ok(store(e.pixel(nb, background, xy.0 as f64, xy.1 as f64)?))
            }
            (Mapper::Custom(_), None) => Err("no evaluator for the custom expressions".into()),
        }
    }
}

/// The script's textual rewrite of each `v` in a mapping expression for -cl/-cb
/// (`(v-1/ndivs)*ndivs/(ndivs-1)`) or -cp (`seg2(v)`), including Perl's `split`
/// dropping what follows the last `v`... when nothing does.
pub fn rewrite_expression(expr: &str, opts: &Options) -> String {
    let repl = if opts.contours.is_some() {
        "(v-1/ndivs)*ndivs/(ndivs-1)"
    } else if opts.posterize {
        "seg2(v)"
    } else {
        return expr.to_string();
    };
    // Perl's split drops trailing empty fields, so a final "v" vanishes.
    let mut parts: Vec<&str> = expr.split('v').collect();
    while parts.last().is_some_and(|p| p.is_empty()) {
        parts.pop();
    }
    parts.join(repl)
}

/// Make the false-colour picture (legend included) the way falsecolor does.
pub fn render(
    opts: &Options,
    inputs: &Inputs<'_>,
    font: &Font,
) -> Result<ColrImage, FalsecolorError> {
    if opts.show_palettes {
        return Ok(palettes_picture(font));
    }
    let pic = inputs.picture;
    if let Some(bg) = inputs.background {
        if bg.width != pic.width || bg.height != pic.height {
            return Err(FalsecolorError::ResolutionMismatch {
                file: opts.background.clone().unwrap_or_default(),
            });
        }
    }
    let background = match (&opts.background, inputs.background) {
        (None, _) => Background::Black,
        (Some(_), Some(b)) => Background::Other(b),
        (Some(_), None) => Background::Same,
    };
    // The scale as pasted into pc0.cal (text) and as the legend numbers use it (number).
    let (scale_cal, scale_num) = match &opts.scale {
        Scale::Fixed(n) => (n.value, n.value),
        Scale::Auto => {
            let s = autoscale::auto_scale(pic, opts.mult.value);
            (atof(&perl_number(s)), s)
        }
    };
    let params = MapParams::new(
        opts.ndivs.value,
        opts.decades.as_ref().map(|d| d.value),
        opts.contours,
        opts.posterize,
    );
    let exprs = [
        rewrite_expression(&opts.red, opts),
        rewrite_expression(&opts.green, opts),
        rewrite_expression(&opts.blue, opts),
    ];
    let scale_text = match &opts.scale {
        Scale::Fixed(n) => n.text.clone(),
        Scale::Auto => perl_number(scale_num),
    };
    let (w, h) = (pic.width as f64, pic.height as f64);
    let nfiles = if inputs.background.is_some() {
        2.0
    } else {
        1.0
    };
    let pic_constants = [
        ("xres", w),
        ("yres", h),
        ("xmax", w),
        ("ymax", h),
        ("nfiles", nfiles),
        ("WE", rad_picture::WHITE_EFFICACY),
    ];
    // the script's pcomb inputs: the picture, then the -p picture if it is another file
    let mut pcomb_inputs = vec![("picture", pic)];
    if let Some(b) = inputs.background {
        pcomb_inputs.push(("background", b));
    }
    let mapper = Mapper::new(opts, &scale_text, &exprs, &pic_constants, &pcomb_inputs)?;
    let expos = header_exposure(&pic.header.lines);
    let norm = opts.mult.value / scale_cal / colr::bright(expos);

    let (legwidth, legheight) = opts.legend_size();
    let (scol, slab) = if legwidth.value > 0.0 {
        let leg = LegendScale {
            scale: scale_num,
            scale_text: &scale_text,
            width: legwidth.value,
            height: legheight.value,
        };
        legend(opts, &params, &exprs, &leg, font)?
    } else {
        // The script's stand-ins, `pcomb -x 1 -y 1 -e lo=1`, so its last command stays.
        let white = setcolr(1.0, 1.0, 1.0);
        (
            ColrImage::filled(1, 1, white),
            ColrImage::filled(1, 1, white),
        )
    };
    // `pcomb -e "lo=1-gi(1)"`: the labels inverted, for the drop shadow.
    let mut slabinv = slab.clone();
    for p in slabinv.pixels.iter_mut() {
        let d = 1.0 - colr_color(*p)[1] as f64;
        let d = if d < 0.0 { 0.0 } else { d };
        *p = setcolr(d, d, d);
    }
    let ndivs = opts.ndivs.value;
    let sh0 = if opts.has_zero() {
        -(legheight.value / ndivs / 2.0).floor()
    } else {
        -(legheight.value / ndivs * 1.5).floor()
    };
    let legx = i64::from(atoi(&legwidth.text)).max(0);
    let legend_layers = [
        Layer::at(&scol, 0, i64::from(atoi(&perl_number(sh0)))),
        Layer {
            below: Some(0.1),
            ..Layer::at(&slabinv, 2, -1)
        },
        Layer {
            above: Some(0.5),
            ..Layer::at(&slab, 0, 0)
        },
    ];
    let marks = if opts.extrema {
        extrema::extrema_labels(pic, opts, legwidth.value, font)?
    } else {
        Vec::new()
    };
    let mark_layers: Vec<Layer<'_>> = marks
        .iter()
        .map(|(img, x, y)| Layer::at(img, *x, *y))
        .collect();
    // pcompos' order: legend, then the picture at (legwidth, 0), then the extrema
    // labels; the picture is mapped straight into the composed output.
    let mut extents: Vec<_> = legend_layers
        .iter()
        .chain(&mark_layers)
        .map(|l| (l.x, l.y, l.picture.width, l.picture.height))
        .collect();
    extents.push((legx, 0, pic.width, pic.height));
    let (cw, ch) = canvas_size(&extents);
    check_size(cw, ch, "the composed picture", 2 * rad_picture::MAX_PIXELS)?;
    let mut canvas = ColrImage::filled(cw, ch, BLACK);
    compose_into(&mut canvas, &legend_layers);
    map_picture(
        pic,
        background,
        &params,
        &mapper,
        norm,
        &mut canvas,
        legx as usize,
    )?;
    compose_into(&mut canvas, &mark_layers);
    Ok(canvas)
}

/// The falsecolor picture proper (pcomb with pc0.cal and pc1.cal), written into the
/// composed output with its lower-left corner at (`x0`, 0).
fn map_picture(
    pic: &Source,
    background: Background<'_>,
    params: &MapParams,
    mapper: &Mapper,
    norm: f64,
    canvas: &mut ColrImage,
    x0: usize,
) -> Result<(), FalsecolorError> {
    let (w, h) = (pic.width, pic.height);
    let v_of = |c: [f32; 3]| params.map(colr::bright(c) * norm);
    // isconta (and custom expressions) read the neighbours' v, pcomb's li(1,dx,dy) with
    // offsets clamped at the picture's edges: each band of rows then first computes v
    // for its rows and the one above and below.
    let neighbours = matches!(params.contours, Some(options::Contours::Lines))
        || matches!(mapper, Mapper::Custom(_));
    if w == 0 || h == 0 {
        return Ok(());
    }
    const BAND: usize = 16;
    let cw = canvas.width;
    let first = (canvas.height - h) * cw;
    let result: Result<(), String> = canvas.pixels[first..]
        .par_chunks_mut(cw * BAND)
        .enumerate()
        .try_for_each(|(band, cband)| {
            let r0 = band * BAND;
            let nrows = cband.len() / cw;
            // Rows lo..hi of v (clamped to the picture) around this band.
            let lo = r0.saturating_sub(1);
            let hi = (r0 + nrows + 1).min(h);
            let v: Vec<f64> = if neighbours {
                pic.colrs[lo * w..hi * w]
                    .iter()
                    .map(|&c| v_of(colr_color(c)))
                    .collect()
            } else {
                Vec::new()
            };
            let vat = |row: usize, x: usize| v[(row - lo) * w + x];
            let ctx = mapper.context();
            let mut ev = mapper.evaluator(ctx.as_ref());
            for (k, crow) in cband.chunks_mut(cw).enumerate() {
                let row = r0 + k;
                let orow = &mut crow[x0..x0 + w];
                let up = if row > 0 { row - 1 } else { row };
                let down = if row + 1 < h { row + 1 } else { row };
                for (x, o) in orow.iter_mut().enumerate() {
                    let i = row * w + x;
                    let nb = if neighbours {
                        Neighbourhood {
                            v: vat(row, x),
                            left: vat(row, x.saturating_sub(1)),
                            right: vat(row, (x + 1).min(w - 1)),
                            above: vat(up, x),
                            below: vat(down, x),
                        }
                    } else {
                        let v = v_of(pic.color(i));
                        Neighbourhood {
                            v,
                            left: v,
                            right: v,
                            above: v,
                            below: v,
                        }
                    };
                    let bg = match background {
                        Background::Black => [0.0; 3],
                        Background::Same => pic.color(i),
                        Background::Other(b) => b.color(i),
                    };
                    let c = mapper.pixel(&mut ev, params, &nb, bg, (x, h - 1 - row))?;
                    *o = setcolr(c[0] as f64, c[1] as f64, c[2] as f64);
                }
            }
            Ok(())
        });
    result.map_err(FalsecolorError::Expression)
}

/// The composed picture as rad-picture floats (exact: every COLR round-trips).
pub fn to_picture(img: &ColrImage, header_lines: Vec<String>) -> Picture {
    let mut p = Picture::new(img.width, img.height);
    p.pixels = img.pixels.iter().map(|&c| colr_color(c)).collect();
    for l in header_lines {
        p.header.push_line(l);
    }
    p
}

/// Read a picture argument ("-" is stdin).
fn read_picture(name: &str) -> Result<Source, FalsecolorError> {
    let raw = if name == "-" {
        let mut data = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut data).map_err(|e| {
            FalsecolorError::Io {
                file: "<stdin>".into(),
                error: e,
            }
        })?;
        rad_picture::RawPicture::from_bytes(&data, "<stdin>")?
    } else {
        rad_picture::RawPicture::read(std::path::Path::new(name))?
    };
    if raw.header.format == rad_picture::Format::Xyze {
        // Radiance's falsecolor cannot either: pcompos stops with "incompatible input
        // format" when the XYZE picture meets the RGBE legend.
        return Err(FalsecolorError::Format {
            file: if name == "-" {
                "<stdin>".into()
            } else {
                name.into()
            },
        });
    }
    Ok(Source::from_raw(raw))
}

/// The whole falsecolor command: options, pictures in, RGBE picture to stdout (and the
/// PNG of `--png`).
pub fn cli_main(args: Vec<String>) -> Result<(), FalsecolorError> {
    let opts = Options::parse(&args)?;
    let font = font::helvet()?;
    let img = if opts.show_palettes {
        palettes_picture(&font)
    } else {
        let pic = read_picture(&opts.picture)?;
        let other = match &opts.background {
            Some(b) if *b != opts.picture => Some(read_picture(b)?),
            _ => None,
        };
        render(
            &opts,
            &Inputs {
                picture: &pic,
                background: other.as_ref(),
            },
            &font,
        )?
    };
    let mut command = String::from("falsecolor");
    for a in &args {
        command.push(' ');
        command.push_str(a);
    }
    if let Some(png) = &opts.png {
        png::write_png(&img, std::path::Path::new(png))?;
    }
    let stdout = std::io::stdout();
    write_rgbe(&img, &[command], &mut stdout.lock()).map_err(|e| FalsecolorError::Io {
        file: "<stdout>".into(),
        error: e,
    })
}

/// Write the picture as a Radiance RGBE file (see [`rgbe_bytes`]), band by band.
pub fn write_rgbe(
    img: &ColrImage,
    header_lines: &[String],
    w: &mut impl Write,
) -> std::io::Result<()> {
    let mut header = rad_picture::Header::default();
    for l in header_lines {
        header.push_line(l.clone());
    }
    w.write_all(&header.to_bytes())?;
    w.write_all(
        rad_picture::Resolution::standard(img.width, img.height)
            .to_line()
            .as_bytes(),
    )?;
    if img.width > 0 {
        // Bands of scanlines are encoded in parallel, a few at a time, and written in order.
        let band = img.width * 32;
        for group in img.pixels.chunks(band * 8) {
            let encoded: Vec<Vec<u8>> = group
                .par_chunks(band)
                .map(|rows| {
                    let mut buf = Vec::with_capacity(rows.len() * 4);
                    for row in rows.chunks(img.width) {
                        rad_picture::scanline::encode_scanline(row, &mut buf);
                    }
                    buf
                })
                .collect();
            for b in encoded {
                w.write_all(&b)?;
            }
        }
    }
    w.flush()
}

/// The picture as a Radiance RGBE file: header with the given lines, standard
/// resolution line, run-length encoded scanlines (rad-picture's encoder).
pub fn rgbe_bytes(img: &ColrImage, header_lines: &[String]) -> Vec<u8> {
    let mut out = Vec::new();
    // Writing to a Vec cannot fail.
    let _ = write_rgbe(img, header_lines, &mut out);
    out
}
