//! pcomb: combine Radiance pictures through .cal expressions (Radiance's src/px/pcomb.c),
//! with its options (-h -w -x -y -e -f before the inputs; -o -s -c before each input),
//! header (every input's lines echoed after its name, the command line, the first valid
//! view, FORMAT=), picture functions (from [`rad_picexpr`]) and output (negatives
//! clamped to 0). Output rows are computed in parallel; pixels equal the reference's.

use std::io::Write;

use rad_expr::{Evaluator, Program, Warnings};
use rad_picexpr::{InputPicture, PictureFunctions, PixelContext};
use rad_picture::headerio::args_line;
use rad_picture::scanline::encode_scanline;
use rad_picture::{float_to_rgbe, Resolution, View};
use rayon::prelude::*;

use crate::input::{self, glob_match};
use crate::ToolError;

/// pcomb's MAXINP.
const MAX_INPUTS: usize = 1024;
/// Radiance's PICFMT, the pattern every picture format matches.
const PICTURE_FORMAT: &str = "32-bit_rle_???e";
const XYZE_FORMAT: &str = "32-bit_rle_xyze";

/// One input's coefficients as given before it.
#[derive(Debug, Clone, Copy)]
struct Coefficients {
    coef: [f32; 3],
    original: bool,
}

impl Default for Coefficients {
    fn default() -> Self {
        Coefficients {
            coef: [1.0; 3],
            original: false,
        }
    }
}

/// The header being built and what the inputs' headers set.
struct HeaderState {
    out: Vec<u8>,
    echo: bool,
    format: String,
    first_view: Option<View>,
}

fn usage(argv0: &str) -> ToolError {
    ToolError::new(format!(
        "Usage: {argv0} [-w][-h][-ff][-x xr][-y yr][-e expr][-f file] [ [-o][-s f][-c r g b] hdr ..]"
    ))
}

/// Run pcomb with its whole command line (`argv[0]` first), writing the picture to `out`.
pub fn run(argv: &[String], out: &mut dyn Write) -> Result<(), ToolError> {
    let mut header = Vec::new();
    let r = run_with_header(argv, out, &mut header);
    if r.is_err() && !header.is_empty() {
        // Radiance's pcomb has written its header so far when it quits.
        let _ = out.write_all(&header);
        let _ = out.flush();
    }
    r
}

fn run_with_header(
    argv: &[String],
    out: &mut dyn Write,
    pending: &mut Vec<u8>,
) -> Result<(), ToolError> {
    let argv0 = argv.first().map(String::as_str).unwrap_or("pcomb");
    // First pass (pcomb's main): the options before the inputs; their values are used
    // after the inputs are read, when the constants they may refer to are known.
    let mut nowarn = false;
    let mut echo = true;
    let mut float_out = false;
    let mut a = 1;
    while a < argv.len() {
        let arg = argv[a].as_bytes();
        if arg.first() != Some(&b'-') {
            break;
        }
        match arg.get(1) {
            // 6.0a's -ff: float output (its usage lists it; the 2019 source does not have it)
            Some(b'f') if arg.get(2) == Some(&b'f') => {
                float_out = true;
                a += 1
            }
            Some(b'x' | b'y' | b'f' | b'e') => a += 2,
            Some(b'w') => {
                nowarn = !nowarn;
                a += 1
            }
            Some(b'h') => {
                echo = !echo;
                a += 1
            }
            _ => break,
        }
    }
    let first_input = a.min(argv.len());
    if a > argv.len() {
        return Err(usage(argv0));
    }
    let mut header = HeaderState {
        out: Vec::new(),
        echo,
        format: PICTURE_FORMAT.to_string(),
        first_view: None,
    };
    header.out.extend_from_slice(b"#?RADIANCE\n");
    header
        .out
        .extend_from_slice(rad_picture::header::capdate_lines().as_bytes());
    let mut inputs: Vec<InputPicture> = Vec::new();
    let mut next = Coefficients::default();
    let mut a = first_input;
    while a < argv.len() {
        *pending = header.out.clone();
        if inputs.len() >= MAX_INPUTS {
            return Err(ToolError::new(format!("{argv0}: too many picture files")));
        }
        let arg = &argv[a];
        let source = if let Some(opt) = arg.strip_prefix('-') {
            match opt.as_bytes().first() {
                None => "-",
                Some(b'o') => {
                    next.original = true;
                    a += 1;
                    continue;
                }
                Some(b's') => {
                    let f = rad_cli::cnum::atof(argv.get(a + 1).ok_or_else(|| usage(argv0))?);
                    for c in &mut next.coef {
                        *c = (*c as f64 * f) as f32;
                    }
                    a += 2;
                    continue;
                }
                Some(b'c') => {
                    if a + 3 >= argv.len() {
                        return Err(usage(argv0));
                    }
                    for (i, c) in next.coef.iter_mut().enumerate() {
                        *c = (*c as f64 * rad_cli::cnum::atof(&argv[a + 1 + i])) as f32;
                    }
                    a += 4;
                    continue;
                }
                Some(_) => return Err(usage(argv0)),
            }
        } else {
            arg.as_str()
        };
        let pic = read_input(source, next, &inputs, &mut header, nowarn);
        let pic = pic.inspect_err(|_| pending.clone_from(&header.out))?;
        inputs.push(pic);
        next = Coefficients::default();
        a += 1;
    }
    let xyz = header.format == XYZE_FORMAT;
    *pending = header.out.clone();
    // init() and the second pass over the leading options: -x, -y, -e, -f in order.
    let mut prog = Program::new();
    prog.set_fold_constants(true);
    prog.set_allow_outputs(false);
    let warnings = if nowarn {
        Warnings::Count
    } else {
        Warnings::Print
    };
    prog.set_parse_warnings(warnings);
    let funcs = PictureFunctions::install(&mut prog, &inputs, xyz);
    let expr_error = |e: rad_expr::ExprError| ToolError::new(format!("{argv0}: {e}"));
    let mut a = 1;
    while a < first_input {
        let opt = argv[a].as_bytes()[1];
        if matches!(opt, b'w' | b'h') || argv[a].as_bytes().get(2..3) == Some(b"f") && opt == b'f' {
            a += 1;
            continue;
        }
        let value = &argv[a + 1];
        match opt {
            b'x' | b'y' => {
                let v = constant_value(&mut prog, &inputs, xyz, value).map_err(expr_error)?;
                prog.define_constant(if opt == b'x' { "xres" } else { "yres" }, v);
            }
            b'f' => {
                let path = rad_expr::find_file(value).ok_or_else(|| {
                    ToolError::new(format!("{argv0}: cannot find file '{value}'"))
                })?;
                let text = std::fs::read(&path)
                    .map_err(|e| ToolError::new(format!("{value}: {}", input::io_message(&e))))?;
                prog.load_str(&String::from_utf8_lossy(&text), &path.to_string_lossy())
                    .map_err(expr_error)?;
            }
            b'e' => prog.load_str(value, "-e").map_err(expr_error)?,
            _ => {}
        }
        a += 2;
    }
    let xres = resolution_value(&mut prog, &inputs, xyz, "xres").map_err(expr_error)?;
    let yres = resolution_value(&mut prog, &inputs, xyz, "yres").map_err(expr_error)?;
    if xres <= 0 || yres <= 0 {
        return Err(ToolError::new(format!(
            "{argv0}: illegal output resolution"
        )));
    }
    let (xres, yres) = (xres as usize, yres as usize);
    // complete the header
    pending.clear();
    header.out.extend_from_slice(args_line(argv).as_bytes());
    if let Some(v) = &header.first_view {
        header
            .out
            .extend_from_slice(format!("VIEW={}\n", v.to_options()).as_bytes());
    }
    if float_out {
        // one component when the output is the brightness `lo`
        let ncomp = if prog.var_slot("lo").is_some() { 1 } else { 3 };
        let lines = format!("NROWS={yres}\nNCOLS={xres}\nNCOMP={ncomp}\nBigEndian=0\n");
        header.out.extend_from_slice(lines.as_bytes());
        let pos = rad_picture::headerio::stdout_offset().map(|p| p + header.out.len() as u64);
        let line = rad_picture::headerio::format_line("float", pos);
        header.out.extend_from_slice(line.as_bytes());
        header.out.push(b'\n');
    } else {
        // 6.0a writes FORMAT= always (32-bit_rle_rgbe when no input named one)
        let format = if header.format == PICTURE_FORMAT {
            "32-bit_rle_rgbe"
        } else {
            header.format.as_str()
        };
        header
            .out
            .extend_from_slice(format!("FORMAT={format}\n\n").as_bytes());
        header
            .out
            .extend_from_slice(Resolution::standard(xres, yres).to_line().as_bytes());
    }
    let write_err = |e: std::io::Error| ToolError::new(format!("write error: {e}"));
    out.write_all(&header.out).map_err(write_err)?;
    let form = OutputForm {
        xres,
        yres,
        warnings,
        float_out,
    };
    let rows =
        combine(&prog, funcs, &inputs, xyz, form).map_err(|e| ToolError::new(e.to_string()))?;
    let mut err = std::io::stderr().lock();
    for (bytes, warned) in rows {
        for w in warned {
            let _ = writeln!(err, "{w}");
        }
        out.write_all(&bytes).map_err(write_err)?;
    }
    out.flush().map_err(write_err)
}

/// calcomp's eval() of a -x/-y value, with the constants known at that point.
fn constant_value(
    prog: &mut Program,
    inputs: &[InputPicture],
    xyz: bool,
    text: &str,
) -> Result<f64, rad_expr::ExprError> {
    let id = prog.compile_expr(text, "-x/-y")?;
    let ctx = PixelContext::new(inputs, xyz);
    let mut ev = Evaluator::with_host(prog, &ctx);
    ev.eval_expr(id)
}

/// `varvalue(name) + .5` truncated to int, as pcomb sizes its output.
fn resolution_value(
    prog: &mut Program,
    inputs: &[InputPicture],
    xyz: bool,
    name: &str,
) -> Result<i64, rad_expr::ExprError> {
    let v = constant_value(prog, inputs, xyz, name)?;
    let v = v + 0.5;
    Ok(if v.is_nan() || v >= 2147483648.0 || v <= -2147483649.0 {
        i64::from(i32::MIN)
    } else {
        v as i64
    })
}

/// Open one input, echo its header, and decode its pixels times its coefficients
/// (pcomb's checkfile and the reading half of advance).
fn read_input(
    source: &str,
    coefficients: Coefficients,
    earlier: &[InputPicture],
    header: &mut HeaderState,
    nowarn: bool,
) -> Result<InputPicture, ToolError> {
    let name = input::source_name(source).to_string();
    let data = input::read_source(source)?;
    if header.echo {
        header.out.extend_from_slice(name.as_bytes());
        header.out.extend_from_slice(b":\n");
    }
    let (lines, pos) = input::header_lines(&data);
    let mut exposure = [1.0f32; 3];
    let mut pixel_aspect = 1.0f32;
    let mut view = View::default();
    let mut got_view = false;
    let mut wrong_format = 0;
    // 6.0a's float matrices (FORMAT=float, NCOMP= 1 or 3, NROWS= and NCOLS= for the
    // size): pcomb.c's infloat, -1 until the header says otherwise
    let mut infloat: i64 = -1;
    let (mut nrows, mut ncols) = (0i32, 0i32);
    for line in lines {
        if line.starts_with(b"#?") {
            continue;
        }
        let exposure_line = line.starts_with(b"EXPOSURE=") || line.starts_with(b"COLORCORR=");
        if let Some(fmt) = input::format_of(line) {
            if glob_match(&header.format, &fmt) {
                wrong_format = 0;
                header.format = fmt;
            } else if fmt == "float" {
                infloat = -infloat;
            } else {
                wrong_format = if glob_match(PICTURE_FORMAT, &fmt) {
                    1
                } else {
                    -1
                };
            }
            continue;
        }
        if let Some(big) = rad_picture::headerio::big_endian_value(line) {
            if big {
                return Err(ToolError::new(format!(
                    "{name}: unsupported input byte ordering"
                )));
            }
            continue;
        }
        if let Some(v) = line.strip_prefix(b"NROWS=") {
            nrows = rad_cli::cnum::atoi(v);
            continue;
        }
        if let Some(v) = line.strip_prefix(b"NCOLS=") {
            ncols = rad_cli::cnum::atoi(v);
            continue;
        }
        if let Some(v) = line.strip_prefix(b"NCOMP=") {
            infloat = infloat.wrapping_mul(rad_cli::cnum::atoi(v) as i64);
        }
        let text = String::from_utf8_lossy(line);
        let text = text.trim_end_matches('\n');
        if let Some(v) = text.strip_prefix("EXPOSURE=") {
            let d = rad_cli::cnum::atof(v);
            for c in &mut exposure {
                *c = (*c as f64 * d) as f32;
            }
        } else if let Some(v) = text.strip_prefix("COLORCORR=") {
            let mut rest = v;
            for c in &mut exposure {
                let (x, used) = rad_cli::cnum::strtod(rest);
                *c *= x as f32;
                rest = &rest[used.min(rest.len())..];
            }
        } else if let Some(v) = text.strip_prefix("PIXASPECT=") {
            pixel_aspect = (pixel_aspect as f64 * rad_cli::cnum::atof(v)) as f32;
        } else if rad_picture::view::is_view_line(text) && view.scan_view_lenient(text) > 0 {
            got_view = true;
        }
        // 6.0a's pcomb -o leaves the input's exposure lines out of its header
        if header.echo && !(coefficients.original && exposure_line) {
            header.out.push(b'\t');
            header.out.extend_from_slice(line);
        }
    }
    if infloat <= 0 {
        infloat = 0;
    } else if infloat != 3 && infloat != 1 {
        return Err(ToolError::new(format!(
            "{name}: unsupported number of components"
        )));
    }
    if wrong_format < 0 {
        return Err(ToolError::new(format!(
            "{name}: not a Radiance picture or float matrix"
        )));
    }
    if wrong_format > 0 && !nowarn {
        eprintln!("{name}: warning -- incompatible picture format");
    }
    let view = if got_view && view.setup().is_ok() {
        if header.first_view.is_none() {
            header.first_view = Some(view.clone());
        }
        Some(view)
    } else {
        None
    };
    // NROWS= and NCOLS= give the size (in the standard order) without a resolution line
    let given = (ncols > 0 && nrows > 0)
        .then(|| (Resolution::standard(ncols as usize, nrows as usize), pos));
    let Some((resolution, pos)) = given.or_else(|| input::resolution_at(&data, pos)) else {
        return Err(ToolError::new(format!("{name}: bad picture size")));
    };
    let (scanlen, nscans) = (resolution.scanlen(), resolution.numscans());
    if let Some(first) = earlier.first() {
        if first.scanlen != scanlen || first.nscans != nscans {
            return Err(ToolError::new(format!("{name}: resolution mismatch")));
        }
    }
    let mut pixels = if infloat > 0 {
        input::float_pixels(&data, pos, scanlen * nscans, infloat as usize)
    } else {
        input::decode_pixels(&data, pos, scanlen, nscans).ok()
    }
    .ok_or_else(|| ToolError::new(format!("{name}: read error")))?;
    let mut coef = coefficients.coef;
    if coefficients.original {
        for (c, e) in coef.iter_mut().zip(exposure) {
            *c /= e;
        }
        exposure = [1.0; 3];
    }
    if coef != [1.0; 3] {
        pixels.par_iter_mut().with_min_len(4096).for_each(|p| {
            for (v, c) in p.iter_mut().zip(coef) {
                *v *= c;
            }
        });
    }
    Ok(InputPicture {
        name,
        resolution,
        view,
        pixel_aspect,
        exposure,
        pixels,
        scanlen,
        nscans,
    })
}

/// The output picture's size and form.
#[derive(Debug, Clone, Copy)]
struct OutputForm {
    xres: usize,
    yres: usize,
    warnings: Warnings,
    /// 6.0a's -ff: raw floats instead of RGBE.
    float_out: bool,
}

/// One output scanline's bytes and the warnings met computing it.
type Scanline = (Vec<u8>, Vec<String>);

/// Compute every output scanline (top first), RGBE run-length encoded.
fn combine(
    prog: &Program,
    funcs: PictureFunctions,
    inputs: &[InputPicture],
    xyz: bool,
    form: OutputForm,
) -> Result<Vec<Scanline>, rad_expr::ExprError> {
    let OutputForm {
        xres,
        yres,
        warnings,
        float_out,
    } = form;
    let colour = ["ro", "go", "bo"].map(|n| prog.var_slot(n));
    let brightness = prog.var_slot("lo");
    let (xmax, ymax) = inputs
        .first()
        .map(|p| (p.scanlen, p.nscans))
        .unwrap_or((0, 0));
    // pcomb's advance(): the input column under each output column
    let xscans: Vec<i64> = (0..xres)
        .map(|xpos| ((xpos as f64 + 0.5) * xmax as f64 / xres as f64) as i64)
        .collect();
    (0..yres)
        .into_par_iter()
        .map_init(
            || {
                (
                    PixelContext::new(inputs, xyz),
                    vec![[0f32; 3]; xres],
                    vec![[0u8; 4]; xres],
                )
            },
            |(ctx, scan, colrs), row| {
                let ctx: &PixelContext<'_> = ctx;
                let mut ev = Evaluator::with_host(prog, ctx);
                // warnings printed in scanline order after the rows are computed
                ev.set_warnings(if warnings == Warnings::Print {
                    Warnings::Collect
                } else {
                    warnings
                });
                let ypos = (yres - 1 - row) as i64;
                // pcomb's advance(): the input row under the output row
                let yscan = ((ypos as f64 + 0.5) * ymax as f64 / yres as f64) as i64;
                for ((xpos, px), &xscan) in scan.iter_mut().enumerate().zip(xscans.iter()) {
                    funcs.move_to(&mut ev, ctx, xpos as i64, ypos, xscan, yscan);
                    if let Some(lo) = brightness {
                        let d = ev.var(lo)?;
                        *px = [if d < 0.0 && !float_out { 0.0 } else { d as f32 }; 3];
                        continue;
                    }
                    for j in 0..3 {
                        let d = match colour[j] {
                            Some(id) => ev.var(id)?,
                            None => {
                                let mut d = 0.0f64;
                                for pic in inputs {
                                    let scan = pic.nscans - 1 - yscan as usize;
                                    d += pic.pixels[scan * pic.scanlen + xscan as usize][j] as f64;
                                }
                                d
                            }
                        };
                        // pcomb: `if (d < 0.0) d = 0.0;` (a NaN passes through); 6.0a's
                        // -ff float output keeps negative values
                        px[j] = if d < 0.0 && !float_out { 0.0 } else { d as f32 };
                    }
                }
                if float_out {
                    let ncomp = if brightness.is_some() { 1 } else { 3 };
                    let mut bytes = Vec::with_capacity(xres * 4 * ncomp);
                    for p in scan.iter() {
                        for v in &p[..ncomp] {
                            bytes.extend_from_slice(&v.to_le_bytes());
                        }
                    }
                    return Ok((bytes, ev.take_warnings()));
                }
                for (c, p) in colrs.iter_mut().zip(scan.iter()) {
                    *c = float_to_rgbe(*p);
                }
                let mut bytes = Vec::with_capacity(xres * 4);
                encode_scanline(colrs, &mut bytes);
                Ok((bytes, ev.take_warnings()))
            },
        )
        .collect()
}
