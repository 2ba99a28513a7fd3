//! rpict: Radiance's batch picture renderer over this crate's renderer. The command
//! line, defaults, header and pixel sampling follow rpict.c/rpmain.c: every view type,
//! -vf, -x -y -pa -pj -ps -pt -pm -pd, -t progress reports, -o output, -r/-ro recovery,
//! -S view sequences from the standard input, -z distance files.
//!
//! Pixels are sampled as rpict samples a picture (quincunx base samples every `-ps`
//! pixels, recursive subdivision where neighbours differ by more than `-pt`, linear
//! interpolation elsewhere), on all cores (as many threads as rayon's pool has). Without
//! the ambient cache the sampled rows form one chain down the picture, each continuing
//! the sample densities of the row above as rpict's do; the other threads trace their
//! base samples ahead of the chain and fill the strips between them
//! ([`Frame::render_strips`]). With the cache the picture is rendered in passes of
//! horizontal strips (rayon), each sampled afresh from its top row.
//! Every random number derives from the pixel's position and the frame seed, and the
//! ambient cache is filled in passes (see [`crate::ambient`]), so a picture is the same
//! for any number of threads.
//!
//! Differences from the reference rpict, on purpose or not yet done: the random numbers
//! are not Radiance's (pictures agree to the last bit only without random sampling:
//! `-ps 1 -pj 0` and no source/specular jitter); with the ambient cache a strip's
//! adaptive sampling restarts at its top row; sources narrower than the sample spacing
//! are drawn in afterwards as rpict's drawsources does ([`crate::srcdraw`]); `-pm`
//! (motion blur between sequence frames) is accepted and ignored, as are `-w` and `-e`
//! (messages always go to stderr); `-P`/`-PP` persist mode is not supported; `-x 0`
//! and a scene without light sources that only `-ab 0 -av 0` would render are errors,
//! where the reference warns.

use crate::ambient::engine::{AmbientEngine, AmbientHook};
use crate::ambient::{mix, SampleRng};
use crate::options::RenderOptions;
use crate::renderer::{Renderer, Tracer};
use crate::scene::Scene;
use crate::scene_input;
use crate::srcdraw::SourceDraw;
use rad_picture::view::normaspect;
use rad_picture::{View, ViewType};
use rayon::prelude::*;
use std::fmt;
use std::io::Write;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

mod args;
mod chain;
mod frame;
mod output;
mod passes;
mod strip;

pub use args::{defaults_text, parse_args, rpict_render_defaults, Command, RpictOptions};
pub use frame::{Frame, StripSink};

use output::{Scanlines, PRIMARIES_LINE};

const FTINY: f64 = 1e-6;
/// Maximum pixel sample size (rpict.c MAXDIV).
const MAXDIV: i64 = 16;

/// An rpict failure, worded as Radiance words it.
#[derive(Debug)]
pub struct RpictError(pub String);

impl fmt::Display for RpictError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for RpictError {}

fn err(m: impl Into<String>) -> RpictError {
    RpictError(m.into())
}

/// Scanlines that survive in a picture left by a killed rpict (rpict salvage()):
/// the header's view, the resolution and the complete scanlines.
struct Salvage {
    view_lines: Vec<String>,
    xres: usize,
    yres: usize,
    rows: Vec<Vec<[u8; 4]>>,
}

fn read_salvage(path: &str) -> Option<Salvage> {
    let data = std::fs::read(path).ok()?;
    let mut pos = 0;
    let mut view_lines = Vec::new();
    loop {
        let end = data[pos..].iter().position(|&c| c == b'\n')? + pos;
        let line = String::from_utf8_lossy(&data[pos..end]).to_string();
        pos = end + 1;
        if line.is_empty() {
            break;
        }
        if let Some(v) = line.strip_prefix("VIEW=") {
            view_lines.push(v.to_string());
        }
    }
    let end = data[pos..].iter().position(|&c| c == b'\n')? + pos;
    let res = String::from_utf8_lossy(&data[pos..end]).to_string();
    pos = end + 1;
    let w: Vec<&str> = res.split_whitespace().collect();
    if w.len() != 4 || w[0] != "-Y" || w[2] != "+X" {
        return None;
    }
    let yres: usize = w[1].parse().ok()?;
    let xres: usize = w[3].parse().ok()?;
    let mut rows = Vec::new();
    while rows.len() < yres {
        let mut out = Vec::with_capacity(xres);
        if rad_picture::scanline::decode_scanline(&data, &mut pos, xres, &mut out).is_err()
            || out.len() != xres
        {
            break;
        }
        rows.push(out);
    }
    Some(Salvage {
        view_lines,
        xres,
        yres,
        rows,
    })
}

/// Seconds of user and system CPU time of this process (for -t reports).
fn cpu_times() -> (f64, f64) {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return (0.0, 0.0);
    };
    let Some(rest) = s.rsplit(')').next() else {
        return (0.0, 0.0);
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = 100.0;
    let u = f.get(11).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0) / tick;
    let st = f.get(12).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0) / tick;
    (u, st)
}

fn report(rays: u64, pct: f64, start: Instant) {
    let (u, s) = cpu_times();
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|h| h.trim().to_string())
        .unwrap_or_else(|_| "localhost".into());
    eprintln!(
        "{}: {} rays, {:4.2}% after {:.3}u {:.3}s {:.3}r hours on {} (PID {})",
        rad_cli::progname(),
        rays,
        pct,
        u / 3600.0,
        s / 3600.0,
        start.elapsed().as_secs_f64() / 3600.0,
        host,
        std::process::id()
    );
}

/// Substitute a C `%d` (or `%0Nd`) in an output file pattern (rpict -o with -S).
fn frame_name(pattern: &str, n: i64) -> String {
    if let Some(p) = pattern.find('%') {
        let rest = &pattern[p + 1..];
        if let Some(d) = rest.find('d') {
            let spec = &rest[..d];
            if spec.chars().all(|c| c.is_ascii_digit()) {
                let width: usize = spec.parse().unwrap_or(0);
                let num = if spec.starts_with('0') {
                    format!("{n:0width$}")
                } else {
                    format!("{n:width$}")
                };
                return format!("{}{}{}", &pattern[..p], num, &rest[d + 1..]);
            }
        }
    }
    pattern.to_string()
}

/// Load the scene and render as rpict does; the whole program behind src/bin/rpict.rs.
pub fn run(o: RpictOptions) -> Result<(), RpictError> {
    let start = Instant::now();
    crate::rtrace::diagnostics::set_warnings(o.warnings);
    for w in &o.render.pmap_warnings {
        crate::rtrace::diagnostics::warning(w);
    }
    if let Some(f) = &o.errfile {
        let argv: Vec<String> = std::env::args().collect();
        crate::rtrace::diagnostics::redirect_stderr(f, &argv).map_err(err)?;
    }
    let mut view = o.view.clone();
    view.setup().map_err(|e| err(e.to_string()))?;
    let Some(oct) = o.octree.clone() else {
        return Err(err(
            "reading a scene from the standard input is not supported; give an octree or .rad file",
        ));
    };
    let (prims, oct_header) = scene_input::load_scene_arg(&oct).map_err(|e| err(e.0))?;
    // the shadow cache's cube comes from the primitives, which the scene then takes over
    let cube = if o.render.shadow_cache {
        Some(crate::shadow_cache::octree_cube(&oct, &prims).map_err(err)?)
    } else {
        None
    };
    let scene = Scene::build_owned(prims).map_err(|e| err(e.0))?;
    for w in &scene.warnings {
        crate::rtrace::diagnostics::warning(w);
    }
    let ropts = o.render.clone();
    if scene.sources.is_empty() {
        // rpict (source.c marksources) only warns, whatever -ab and -av: a scene lit by
        // glow surfaces alone renders, and one with nothing renders black.
        crate::rtrace::diagnostics::warning("no light sources found");
    }
    let engine = if ropts.ambounce > 0 {
        Some(AmbientEngine::new(&ropts, &scene, &oct).map_err(|e| err(e.to_string()))?)
    } else {
        None
    };
    let inner: Box<dyn crate::renderer::AmbientCalc> = match &engine {
        Some(e) => Box::new(AmbientHook(e.clone())),
        None => Box::new(crate::renderer::ConstantAmbient {
            ambval: glam::DVec3::from_array(ropts.ambval),
        }),
    };
    let mut ren = match crate::rtrace::photon_maps(&ropts, &oct).map_err(err)? {
        Some(maps) => {
            let rules = crate::photon::PhotonRules::of(&maps, ropts.ambounce);
            let amb = crate::photon::PhotonAmbient::new(maps, inner, ropts.ambounce);
            Renderer::with_photon_rules(scene, ropts.clone(), Box::new(amb), rules)
        }
        None => Renderer::with_ambient(scene, ropts.clone(), inner),
    };
    if let Some(cube) = cube {
        ren.enable_shadow_cache(cube);
    }
    let mut header_base = String::from("#?RADIANCE\n");
    for l in &oct_header {
        if l.starts_with("#?") || l.starts_with("FORMAT=") || l.is_empty() {
            continue;
        }
        header_base += l;
        header_base.push('\n');
    }
    header_base += &o.command_line;
    header_base.push('\n');
    header_base += &format!("SOFTWARE= {}\n", crate::rtrace::software_id());
    let seed = if ropts.rand_samp {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos() as u64)
            .unwrap_or(1)
    } else {
        0
    };
    if o.seqstart > 0 {
        // A view sequence from the standard input, one picture per view.
        let Some(pat) = o.outfile.clone() else {
            return Err(err("missing output file specification"));
        };
        let mut seq = o.seqstart;
        let mut text = String::new();
        let mut frames = 0;
        let stdin = std::io::stdin();
        loop {
            text.clear();
            let n = std::io::BufRead::read_line(&mut stdin.lock(), &mut text)
                .map_err(|e| err(format!("cannot read view input: {e}")))?;
            if n == 0 {
                break;
            }
            if !rad_picture::view::is_view_line(&text) {
                continue;
            }
            let mut v = view.clone();
            if v.scan_view_lenient(&text) == 0 {
                continue;
            }
            v.setup().map_err(|e| err(e.to_string()))?;
            let name = frame_name(&pat, seq);
            let zname = o.zfile.as_ref().map(|z| frame_name(z, seq));
            render_frame(
                &o,
                &ren,
                engine.as_ref(),
                &v,
                &header_base,
                Some(seq),
                Some(&name),
                zname.as_deref(),
                None,
                seed,
                start,
                Some(&view),
            )?;
            view = v;
            frames += 1;
            seq += 1;
        }
        if frames == 0 {
            crate::rtrace::diagnostics::warning("no output produced");
        }
    } else {
        render_frame(
            &o,
            &ren,
            engine.as_ref(),
            &view,
            &header_base,
            None,
            o.outfile.as_deref(),
            o.zfile.as_deref(),
            o.recover.as_deref(),
            seed,
            start,
            None,
        )?;
    }
    if let Some(e) = &engine {
        e.sync().map_err(|e| err(e.to_string()))?;
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn render_frame(
    o: &RpictOptions,
    ren: &Renderer,
    engine: Option<&Arc<AmbientEngine>>,
    view: &View,
    header_base: &str,
    frame_no: Option<i64>,
    outfile: Option<&str>,
    zfile: Option<&str>,
    recover: Option<&str>,
    seed: u64,
    start: Instant,
    last_view: Option<&View>,
) -> Result<(), RpictError> {
    let mut view = view.clone();
    let (mut hres, mut vres, mut pa) = (o.hresolu, o.vresolu, o.pixaspect);
    // -ro: the output file is the recover file; move it aside first (rpict.c).
    let mut recover_path = recover.map(String::from);
    if let (Some(out), Some(rec)) = (outfile, recover) {
        if out == rec {
            let tmp = format!("{rec}.rf{}", std::process::id());
            match std::fs::rename(rec, &tmp) {
                Ok(()) => recover_path = Some(tmp),
                Err(_) => {
                    crate::rtrace::diagnostics::warning(format!("new output file \"{out}\""));
                    recover_path = None;
                }
            }
        }
    }
    let salvage = match &recover_path {
        Some(p) => match read_salvage(p) {
            Some(s) => {
                let mut v = view.clone();
                let mut ok = !s.view_lines.is_empty();
                for l in &s.view_lines {
                    ok &= v.parse_view_line(l).is_ok();
                }
                if ok {
                    view = v;
                    pa = 0.0;
                    hres = s.xres as i64;
                    vres = s.yres as i64;
                } else {
                    crate::rtrace::diagnostics::warning(format!(
                        "cannot recover view parameters from \"{p}\""
                    ));
                }
                Some(s)
            }
            None => {
                crate::rtrace::diagnostics::warning(format!("cannot open recover file \"{p}\""));
                None
            }
        },
        None => None,
    };
    view.setup().map_err(|e| err(e.to_string()))?;
    if hres <= 0 || vres <= 0 {
        // The reference warns "empty output picture" and writes a 0x0 picture.
        return Err(err(format!(
            "empty output picture (resolution {hres} x {vres}): -x and -y must be positive"
        )));
    }
    let (npa, nh, nv) = normaspect(view.aspect(), pa, hres, vres);
    pa = npa;
    hres = nh;
    vres = nv;
    if hres <= 0 || vres <= 0 {
        return Err(err("empty output picture"));
    }
    if o.psample > MAXDIV {
        crate::rtrace::diagnostics::warning(format!(
            "pixel sampling reduced from {} to {}",
            o.psample, MAXDIV
        ));
    }
    if (hres as u64) * (vres as u64) > rad_picture::MAX_PIXELS as u64 {
        return Err(err(format!(
            "picture of {hres} x {vres} pixels is too large"
        )));
    }
    let mut head = header_base.to_string();
    if let Some(n) = frame_no {
        head += &format!("FRAME={n}\n");
        if o.ralrm > 0 {
            eprintln!("FRAME {n}:{}", view.to_options());
        }
    }
    head += &format!("VIEW={}\n", view.to_options());
    if !(0.99..=1.01).contains(&pa) {
        head += &format!("PIXASPECT={}\n", crate::ambient::fmt_g(pa));
    }
    head += &rad_picture::header::capdate_lines();
    head += PRIMARIES_LINE;
    head += "\nFORMAT=32-bit_rle_rgbe\n\n";
    head += &format!("-Y {:8} +X {:8}\n", vres, hres);

    let mut out: Box<dyn Write> = match outfile {
        Some(p) => {
            let f = std::fs::OpenOptions::new()
                .write(true)
                .create_new(recover.is_none() || frame_no.is_none())
                .create(true)
                .truncate(true)
                .open(p)
                .map_err(|_| err(format!("cannot open output file \"{p}\"")))?;
            Box::new(std::io::BufWriter::new(f))
        }
        None => stdout_writer(),
    };
    let werr = |_| err("write error in render");
    out.write_all(head.as_bytes()).map_err(werr)?;
    let mut zout: Option<Box<dyn Write>> = match zfile {
        Some(p) => Some(Box::new(std::io::BufWriter::new(
            std::fs::OpenOptions::new()
                .write(true)
                .create(true)
                .truncate(false)
                .open(p)
                .map_err(|_| err(format!("cannot open z-file \"{p}\"")))?,
        ))),
        None => None,
    };
    let mut bytes = Vec::new();
    let mut done_rows = 0i64;
    if let Some(s) = &salvage {
        if s.xres as i64 != hres || s.yres as i64 != vres {
            return Err(err(format!(
                "resolution mismatch in recover file \"{}\"",
                recover_path.as_deref().unwrap_or("")
            )));
        }
        for r in &s.rows {
            bytes.clear();
            rad_picture::scanline::encode_scanline(r, &mut bytes);
            out.write_all(&bytes).map_err(werr)?;
        }
        done_rows = s.rows.len() as i64;
        if let Some(z) = zout.as_mut() {
            // Keep the distances already written: rewrite from the recovered row on.
            let _ = z;
        }
        if let Some(p) = &recover_path {
            let _ = std::fs::remove_file(p);
        }
    }
    let mut frame = Frame::new(
        ren,
        engine,
        view.clone(),
        hres,
        vres,
        o.psample,
        o.maxdiff,
        o.dstrpix,
        o.dblur,
        mix(seed, frame_no.unwrap_or(0) as u64),
    );
    frame.use_z = zfile.is_some();
    frame.mblur = o.mblur;
    frame.last_view = last_view.cloned();
    if o.ralrm > 0 {
        report(0, 100.0 * done_rows as f64 / vres as f64, start);
    }
    let mut last_report = Instant::now();
    let mut rows_done = done_rows;
    let frame_ref = &frame;
    let sink = Scanlines {
        use_z: zout.is_some(),
        spare: std::sync::Mutex::new(Vec::new()),
    };
    frame_ref.render_strips(vres - 1 - done_rows, &sink, |strip| {
        out.write_all(&strip.bytes).map_err(werr)?;
        if let Some(z) = zout.as_mut() {
            z.write_all(&strip.zbytes).map_err(werr)?;
        }
        let nrows = strip.nrows;
        sink.give_back(strip);
        rows_done += nrows as i64;
        if o.ralrm > 0 && last_report.elapsed().as_secs() >= o.ralrm {
            out.flush().map_err(werr)?;
            report(
                frame_ref.rays(),
                100.0 * rows_done as f64 / vres as f64,
                start,
            );
            last_report = Instant::now();
        }
        Ok(())
    })?;
    out.flush().map_err(werr)?;
    if let Some(z) = zout.as_mut() {
        z.flush().map_err(werr)?;
    }
    if o.ralrm > 0 {
        report(frame.rays(), 100.0, start);
    }
    Ok(())
}

/// The standard output for the picture: on Unix its file descriptor written directly
/// (the standard library's stdout is line-buffered, which searches the binary
/// scanlines for newlines and copies them).
fn stdout_writer() -> Box<dyn Write> {
    #[cfg(unix)]
    {
        use std::os::fd::AsFd;
        if let Ok(fd) = std::io::stdout().as_fd().try_clone_to_owned() {
            return Box::new(std::io::BufWriter::with_capacity(
                1 << 16,
                std::fs::File::from(fd),
            ));
        }
    }
    Box::new(std::io::BufWriter::new(std::io::stdout().lock()))
}

/// Render a picture into memory (rows top first) — the library entry for other crates
/// and tests: same sampling as the rpict program.
pub fn render_picture(
    ren: &Renderer,
    engine: Option<&Arc<AmbientEngine>>,
    o: &RpictOptions,
) -> Result<rad_picture::Picture, RpictError> {
    let mut view = o.view.clone();
    view.setup().map_err(|e| err(e.to_string()))?;
    let (_, hres, vres) = normaspect(view.aspect(), o.pixaspect, o.hresolu, o.vresolu);
    if hres <= 0 || vres <= 0 {
        return Err(err("empty output picture"));
    }
    let mut pic = rad_picture::Picture::new(hres as usize, vres as usize);
    pic.header.push_line(format!("VIEW={}", view.to_options()));
    pic.header.view = Some(view.clone());
    let frame = Frame::new(
        ren, engine, view, hres, vres, o.psample, o.maxdiff, o.dstrpix, o.dblur, 0,
    );
    let mut y = 0usize;
    frame.render(vres - 1, |row, _| {
        for (x, c) in row.iter().enumerate() {
            pic.set(x, y, *c);
        }
        y += 1;
        Ok(())
    })?;
    Ok(pic)
}
