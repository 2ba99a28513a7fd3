//! The `rtrace` program: Radiance's rtmain.c/rtrace.c command line, input formats
//! (-fa -ff -fd), output specification letters (-o...), header, -x/-y record counting and
//! flushing, -I/-i irradiance, -ld distance limits, threads (-n) with output in input order.

pub mod diagnostics;

use crate::ambient::engine::{AmbientEngine, AmbientHook};
use crate::ambient::mix;
use crate::geometry::FTINY;
use crate::options::RenderOptions;
use crate::ray::{Color, Eval, HitObj, Ray};
use crate::renderer::Renderer;
use crate::scene::{Scene, OVOID};
use crate::scene_input;
use glam::DVec3;
use rayon::prelude::*;
use std::io::{BufWriter, Read, Write};

/// The SOFTWARE= identification this project writes.
pub fn software_id() -> String {
    format!(
        "RADIANCE 6.0a lastmod (rtrace-rs {})",
        env!("CARGO_PKG_VERSION")
    )
}

/// One output specification letter (rtrace -o).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Out {
    Org,
    Dir,
    Value,
    Contrib,
    Weight,
    Coef,
    Dist,
    Len,
    Coords,
    Point,
    Normal,
    UNormal,
    Surface,
    Modifier,
    Material,
    Mirrored,
    Unmirrored,
    MirDist,
    UnmirDist,
    Tilde,
}

/// rtrace's settings besides the rendering options.
#[derive(Debug, Clone)]
pub struct RtraceSettings {
    pub nproc: usize,
    pub hresolu: i64,
    pub vresolu: i64,
    pub inform: u8,
    pub outform: u8,
    pub outvals: String,
    pub imm_irrad: bool,
    pub lim_dist: bool,
    pub header: bool,
    pub warnings: bool,
    pub errfile: Option<String>,
}

impl Default for RtraceSettings {
    fn default() -> Self {
        RtraceSettings {
            nproc: 1,
            hresolu: 0,
            vresolu: 0,
            inform: b'a',
            outform: b'a',
            outvals: "v".into(),
            imm_irrad: false,
            lim_dist: false,
            header: true,
            warnings: true,
            errfile: None,
        }
    }
}

fn parse_outvals(s: &str) -> Result<(Vec<Out>, bool, usize), String> {
    if s.is_empty() {
        return Err("empty output specification".into());
    }
    let mut v = Vec::new();
    let mut castonly = true;
    let mut ncomp = 0;
    for c in s.chars() {
        let (o, n, cast) = match c {
            'o' => (Out::Org, 3, true),
            'd' => (Out::Dir, 3, true),
            'r' => (Out::Mirrored, 3, false),
            'R' => (Out::MirDist, 1, false),
            'x' => (Out::Unmirrored, 3, false),
            'X' => (Out::UnmirDist, 1, false),
            'v' => (Out::Value, 3, false),
            'V' => (Out::Contrib, 3, false),
            'l' => (Out::Dist, 1, false),
            'c' => (Out::Coords, 2, true),
            'L' => (Out::Len, 1, true),
            'p' => (Out::Point, 3, true),
            'n' => (Out::Normal, 3, false),
            'N' => (Out::UNormal, 3, true),
            's' => (Out::Surface, 1, true),
            'w' => (Out::Weight, 1, true),
            'W' => (Out::Coef, 3, false),
            'm' => (Out::Modifier, 1, true),
            'M' => (Out::Material, 1, true),
            '~' => (Out::Tilde, 0, true),
            't' | 'T' => {
                return Err("trace output (-ot, -oT) is not supported by this rtrace".into())
            }
            _ => return Err(format!("unrecognized output option '{c}'")),
        };
        v.push(o);
        ncomp += n;
        castonly &= cast;
    }
    Ok((v, castonly, ncomp))
}

/// Parse rtrace's command line (argv including the program name). Returns the options,
/// settings and the octree (scene) argument, and the number of leading words printed in
/// the header (Radiance printargs(i, argv)).
/// `@file` and `$VARIABLE` arguments are expanded in `argv` where rtmain.c expands them
/// (each option position and the octree's).
pub fn parse_args(
    argv: &mut Vec<String>,
) -> Result<(RenderOptions, RtraceSettings, String, usize), String> {
    let mut ro = RenderOptions::default();
    let mut st = RtraceSettings::default();
    let mut i = 1;
    let bad = |a: &str| format!("command line error at '{a}'");
    let mut expander = rad_cli::expandarg::Expander::new(argv.len());
    loop {
        if let Err(e) = expander.expand_at(argv, i) {
            rad_cli::expandarg::exit_system(e);
        }
        if i >= argv.len() {
            break;
        }
        let argv: &[String] = argv;
        let a = &argv[i];
        if !a.starts_with('-') || a.len() < 2 {
            break;
        }
        if a == "-version" {
            println!("{}", software_id());
            std::process::exit(0);
        }
        if a == "-defaults" || a == "-help" {
            print!("{}", defaults_text(&ro, &st));
            std::process::exit(0);
        }
        match ro.parse_option(&argv[i..]) {
            Ok(Some(n)) => {
                i += n + 1;
                continue;
            }
            Ok(None) => {}
            Err(e) => return Err(e.to_string()),
        }
        let b = a.as_bytes();
        let needs = |i: usize| -> Result<&String, String> { argv.get(i + 1).ok_or_else(|| bad(a)) };
        match b[1] {
            b'n' if a.len() == 2 => {
                let v = needs(i)?;
                let n: i64 = v.parse().map_err(|_| bad(a))?;
                if n <= 0 {
                    return Err("bad number of processes".into());
                }
                st.nproc = n as usize;
                i += 1;
            }
            b'x' if a.len() == 2 => {
                st.hresolu = needs(i)?.parse().map_err(|_| bad(a))?;
                i += 1;
            }
            b'y' if a.len() == 2 => {
                st.vresolu = needs(i)?.parse().map_err(|_| bad(a))?;
                i += 1;
            }
            b'w' => st.warnings = rad_cli::bool_switch(a, 2, st.warnings).ok_or_else(|| bad(a))?,
            b'e' if a.len() == 2 => {
                st.errfile = Some(needs(i)?.clone());
                i += 1;
            }
            b'l' if b.get(2) == Some(&b'd') => {
                st.lim_dist = rad_cli::bool_switch(a, 3, st.lim_dist).ok_or_else(|| bad(a))?
            }
            b'I' => {
                st.imm_irrad = rad_cli::bool_switch(a, 2, st.imm_irrad).ok_or_else(|| bad(a))?
            }
            b'f' => {
                let inf = *b.get(2).ok_or_else(|| bad(a))?;
                if !matches!(inf, b'a' | b'f' | b'd') {
                    return Err(bad(a));
                }
                st.inform = inf;
                match b.get(3) {
                    None => st.outform = inf,
                    Some(&c) if matches!(c, b'a' | b'f' | b'd' | b'c') && a.len() == 4 => {
                        st.outform = c
                    }
                    _ => return Err(bad(a)),
                }
            }
            b'o' => st.outvals = a[2..].to_string(),
            b'h' => st.header = rad_cli::bool_switch(a, 2, st.header).ok_or_else(|| bad(a))?,
            b't' => {
                // trace include/exclude lists only matter for -ot output, refused above
                needs(i)?;
                i += 1;
            }
            _ => return Err(bad(a)),
        }
        i += 1;
    }
    if i >= argv.len() {
        return Err("missing octree argument".into());
    }
    // one octree as Radiance; several .rad files are this project's extension
    if i != argv.len() - 1 && !argv[i..].iter().all(|f| f.ends_with(".rad")) {
        return Err(bad(&argv[i]));
    }
    Ok((ro, st, argv[i..].join("\u{1}"), i))
}

fn defaults_text(ro: &RenderOptions, st: &RtraceSettings) -> String {
    let pm = |b: bool| if b { '+' } else { '-' };
    let mut s = String::new();
    s += &format!(
        "-w{}\t\t\t\t# warning messages {}\n",
        pm(st.warnings),
        if st.warnings { "on" } else { "off" }
    );
    if st.imm_irrad {
        s += "-I+\t\t\t\t# immediate irradiance on\n";
    }
    s += &format!(
        "-n {:<2}\t\t\t\t# number of rendering processes\n",
        st.nproc
    );
    s += &format!("-x {:<9}\t\t\t# flush interval\n", st.hresolu);
    s += &format!("-y {:<9}\t\t\t# y resolution\n", st.vresolu);
    s += &format!(
        "-ld{}\t\t\t\t# limit distance {}\n",
        pm(st.lim_dist),
        if st.lim_dist { "on" } else { "off" }
    );
    s += &format!(
        "-h{}\t\t\t\t# {}output header\n",
        pm(st.header),
        if st.header { "" } else { "no " }
    );
    s += &format!(
        "-f{}{}\t\t\t\t# format input/output = {}/{}\n",
        st.inform as char,
        st.outform as char,
        formstr(st.inform),
        formstr(st.outform)
    );
    s += &format!("-o{:<9}\t\t\t# output {}\n", st.outvals, "value");
    s += "-pRGB\t\t\t\t# standard RGB color output\n";
    s += &ro.defaults_text();
    s
}

fn formstr(f: u8) -> &'static str {
    match f {
        b'a' => "ascii",
        b'f' => "float",
        b'd' => "double",
        b'c' => "32-bit_rle_rgbe",
        _ => "unknown",
    }
}

/// Buffered ray input in the -f formats. The serial part only finds record boundaries
/// (fixed-size records for -ff/-fd, every sixth whitespace-separated word for -fa); the
/// numbers are parsed by the worker threads, chunk by chunk.
struct RayInput<R: Read> {
    r: R,
    fmt: u8,
    buf: Vec<u8>,
    /// start of the unconsumed input in `buf`
    pos: usize,
    eof: bool,
    /// end offsets (in `buf`) of the complete records found since `pos`
    ends: Vec<usize>,
    /// where the boundary scan resumes, words seen of the current record, and whether
    /// one of its direction words is certainly nonzero (-fa)
    scan_at: usize,
    nwords: usize,
    dir_nonzero: bool,
}

fn is_ws(c: u8) -> bool {
    c.is_ascii_whitespace()
}

/// Could this -fa word be a number whose square underflows to zero (so that the ray is
/// a zero-direction flush request)? Conservative: a word under 60 characters with a
/// nonzero digit before any exponent, and an exponent of at most two digits, is at
/// least 1e-157 in magnitude, whose square is still a nonzero double. (So the usual
/// `%e` directions of vwrays or rcalc, with exponents such as e-01, are not flushes,
/// and such input is traced in parallel blocks.)
fn maybe_tiny(w: &[u8]) -> bool {
    if w.len() >= 60 {
        return true;
    }
    let (mantissa, exponent) = match w.iter().position(|c| matches!(c, b'e' | b'E')) {
        Some(k) => (&w[..k], &w[k + 1..]),
        None => (w, &w[..0]),
    };
    if !mantissa.iter().any(|c| matches!(c, b'1'..=b'9')) {
        return true;
    }
    let exp_digits = exponent.iter().filter(|c| c.is_ascii_digit()).count();
    exponent.first() == Some(&b'-') && exp_digits > 2
}

impl<R: Read> RayInput<R> {
    fn rec_size(&self) -> usize {
        if self.fmt == b'f' {
            24
        } else {
            48
        }
    }

    /// Drop the consumed input and forget the boundaries found so far.
    fn consume(&mut self, nrec: usize) {
        if nrec > 0 {
            self.pos = self.ends[nrec - 1];
        }
        self.buf.drain(..self.pos);
        self.pos = 0;
        self.ends.clear();
        self.scan_at = 0;
        self.nwords = 0;
        self.dir_nonzero = false;
    }

    /// Find record boundaries in the buffered bytes; true once a record that may be a
    /// zero-direction flush request was found (it ends the block, so that rtrace answers
    /// a flush without waiting for more input).
    fn scan(&mut self, want: usize) -> bool {
        let len = self.buf.len();
        if self.fmt != b'a' {
            let rs = self.rec_size();
            while self.ends.len() < want && self.scan_at + rs <= len {
                let d = self.scan_at + rs / 2;
                let dir = bin_vec(self.fmt, &self.buf[d..d + rs / 2]);
                self.scan_at += rs;
                self.ends.push(self.scan_at);
                if dir.length() == 0.0 {
                    return true;
                }
            }
            return false;
        }
        let b = &self.buf;
        let mut i = self.scan_at;
        while self.ends.len() < want {
            while i < len && is_ws(b[i]) {
                i += 1;
            }
            if i >= len {
                self.scan_at = i;
                return false;
            }
            let s = i;
            while i < len && !is_ws(b[i]) {
                i += 1;
            }
            if i == len && !self.eof {
                // the word may continue in the next read
                self.scan_at = s;
                return false;
            }
            self.nwords += 1;
            if self.nwords > 3 && !maybe_tiny(&b[s..i]) {
                self.dir_nonzero = true;
            }
            self.scan_at = i;
            if self.nwords == 6 {
                self.ends.push(i);
                self.nwords = 0;
                let flush = !self.dir_nonzero;
                self.dir_nonzero = false;
                if flush {
                    return true;
                }
            }
        }
        false
    }

    /// Read until `want` complete records are buffered, a possible flush request was
    /// found, or the input ends; returns the number of complete records.
    fn fill(&mut self, want: usize) -> usize {
        loop {
            if self.scan(want) || self.ends.len() >= want || self.eof {
                return self.ends.len();
            }
            let old = self.buf.len();
            self.buf.resize(old + (1 << 20), 0);
            match self.r.read(&mut self.buf[old..]) {
                Ok(0) => {
                    self.buf.truncate(old);
                    self.eof = true;
                }
                Ok(n) => self.buf.truncate(old + n),
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => self.buf.truncate(old),
                Err(_) => {
                    self.buf.truncate(old);
                    self.eof = true;
                }
            }
        }
    }
}

/// A binary vector (-ff: 12 bytes, -fd: 24 bytes, little-endian).
fn bin_vec(fmt: u8, b: &[u8]) -> DVec3 {
    let mut v = [0.0; 3];
    if fmt == b'f' {
        for (x, c) in v.iter_mut().zip(b.chunks_exact(4)) {
            *x = f32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64;
        }
    } else {
        for (x, c) in v.iter_mut().zip(b.chunks_exact(8)) {
            let mut a = [0u8; 8];
            a.copy_from_slice(c);
            *x = f64::from_le_bytes(a);
        }
    }
    DVec3::from_array(v)
}

/// One -fa record (six words) from `b` at `*at`; None at a word that is not a number
/// (Radiance getvec fails there and rtrace stops reading).
fn ascii_ray(b: &[u8], at: &mut usize) -> Option<(DVec3, DVec3)> {
    let mut v = [0.0; 6];
    for x in &mut v {
        let mut i = *at;
        while i < b.len() && is_ws(b[i]) {
            i += 1;
        }
        let s = i;
        while i < b.len() && !is_ws(b[i]) {
            i += 1;
        }
        *at = i;
        *x = parse_isflt(std::str::from_utf8(&b[s..i]).ok()?)?;
    }
    Some((DVec3::new(v[0], v[1], v[2]), DVec3::new(v[3], v[4], v[5])))
}

/// Radiance's isflt() + atof(): a word that is a real number.
fn parse_isflt(w: &str) -> Option<f64> {
    let ok = !w.is_empty()
        && w.bytes()
            .all(|c| c.is_ascii_digit() || matches!(c, b'+' | b'-' | b'.' | b'e' | b'E'));
    if !ok {
        return None;
    }
    w.parse::<f64>().ok()
}

/// Records per work unit of the ambient calculation (-ab > 0). The units, not the
/// threads, decide which rays see which new cache values, so the results are the same
/// for any -n; smaller units share values sooner (as one Radiance process does at once),
/// larger ones cost fewer merges. The units of a pass do not see each other's new
/// values, so a pass must be short for the cache to fill as Radiance's does: with 8
/// units of 256 rays, 256 x 256 view rays of the PV scene made twice the reference's
/// values (2043 against 999-1031); with 4 of 32, 1046-1089, within the reference's
/// run-to-run scatter plus 5 % (scripts/check-ambient-cache-counts.sh), and faster.
const AMBIENT_UNIT_RAYS: usize = 32;
/// Work units per pass: values made in a pass join the cache at its end.
const AMBIENT_PASS_UNITS: usize = 4;

/// How a chunk of records ended.
#[derive(Clone, Copy, PartialEq, Eq)]
enum ChunkEnd {
    /// all its records were rays
    Full,
    /// at a zero direction: Radiance's flush request, printed as an empty record
    Flush,
    /// at a word that is not a number: the end of the input
    Stop,
}

/// One worker's share of a block of input, with its output bytes; reused block after
/// block so that the hot loop does not allocate.
struct Chunk {
    out: Vec<u8>,
    line: String,
    bin: Vec<u8>,
    /// records consumed, including a flush request that ended the chunk
    used: usize,
    nrays: usize,
    end: ChunkEnd,
    /// the last ray's origin and (unit) direction, for a following flush record
    last: Option<(DVec3, DVec3)>,
    bad_dir: bool,
}

impl Chunk {
    fn new() -> Self {
        Chunk {
            out: Vec::new(),
            line: String::new(),
            bin: Vec::new(),
            used: 0,
            nrays: 0,
            end: ChunkEnd::Full,
            last: None,
            bad_dir: false,
        }
    }
}

/// What the chunks need besides their input bytes.
struct Job<'a> {
    ren: &'a Renderer,
    outs: &'a [Out],
    inform: u8,
    outform: u8,
    imm: bool,
    castonly: bool,
    lim_dist: bool,
    /// With the ambient calculation: each ray's random numbers come from this seed and
    /// the ray's index in the input alone (AmbientEngine::begin_path), whatever thread
    /// traces it.
    path_seed: Option<u64>,
}

impl Job<'_> {
    /// Parse, trace and format `nrec` records from `b` into `c`; `first` is the index of
    /// the first record in the whole input.
    fn run(
        &self,
        b: &[u8],
        nrec: usize,
        first: u64,
        c: &mut Chunk,
        t: &mut crate::renderer::Tracer,
    ) {
        c.out.clear();
        c.used = 0;
        c.nrays = 0;
        c.end = ChunkEnd::Full;
        c.last = None;
        c.bad_dir = false;
        let ren = self.ren;
        let mut at = 0;
        let rs = if self.inform == b'f' { 24 } else { 48 };
        while c.used < nrec {
            let (org, dir) = if self.inform == b'a' {
                match ascii_ray(b, &mut at) {
                    Some(r) => r,
                    None => {
                        c.end = ChunkEnd::Stop;
                        return;
                    }
                }
            } else {
                let r = &b[c.used * rs..(c.used + 1) * rs];
                (
                    bin_vec(self.inform, &r[..rs / 2]),
                    bin_vec(self.inform, &r[rs / 2..]),
                )
            };
            c.used += 1;
            let len = dir.length();
            if len == 0.0 {
                c.end = ChunkEnd::Flush;
                return;
            }
            let (d, dmax) = if !len.is_finite() || !org.is_finite() {
                c.bad_dir = true;
                (DVec3::ZERO, 0.0)
            } else {
                (dir / len, if self.lim_dist { len } else { 0.0 })
            };
            c.nrays += 1;
            c.last = Some((org, d));
            let mut r = if self.imm {
                let mut r = ren.primary_ray(org + d * 1.1e-4, -d, 0.0);
                r.eval = Eval::Irradiance;
                r
            } else {
                let mut r = ren.primary_ray(org, d, dmax);
                if self.castonly {
                    r.eval = Eval::Cast;
                }
                r
            };
            if d.length() == 0.0 {
                // NaN input: no hit, zero value
                r.ro = HitObj::None;
            } else {
                if let Some(seed) = self.path_seed {
                    let index = first + c.used as u64 - 1;
                    AmbientEngine::begin_path(t, mix(seed, index));
                }
                t.rayvalue(&mut r);
            }
            // writing to a Vec cannot fail
            let _ = print_record(
                &mut c.out,
                &mut c.line,
                &mut c.bin,
                self.outs,
                self.outform,
                ren,
                &r,
            );
        }
    }
}

/// Load the `-ap` photon maps as 6.0a's ray_init_pmap does (its warnings printed, a
/// system error such as a missing file exits with status 2), None without `-ap`.
pub fn photon_maps(
    ro: &RenderOptions,
    octname: &str,
) -> Result<Option<std::sync::Arc<rad_pmap::PhotonMaps>>, String> {
    // 6.0a compares the maps' age with the octree's; scene files given instead of an
    // octree (an extension of ours) are not compared
    let octree = crate::photon::is_octree(octname).then_some(octname);
    match crate::photon::load_maps(ro, octree, &mut |w| diagnostics::warning(&w)) {
        Ok(m) => Ok(m),
        Err(e) if e.is_system() => rad_cli::expandarg::exit_system(e),
        Err(e) => Err(e.to_string()),
    }
}

pub fn main(argv: &[String]) -> Result<(), String> {
    let mut argv = argv.to_vec();
    let (ro, st, octname, nhead) = parse_args(&mut argv)?;
    let argv = &argv[..];
    diagnostics::set_warnings(st.warnings);
    for w in &ro.pmap_warnings {
        diagnostics::warning(w);
    }
    if let Some(f) = &st.errfile {
        // -e: from here on every message goes to the end of that file (rtmain.c)
        diagnostics::redirect_stderr(f, argv)?;
    }
    if st.outform == b'c' && (st.outvals.len() != 1 || !"vrx".contains(st.outvals.as_str())) {
        return Err("color format only with -ov, -or, -ox".into());
    }
    let (outs, castonly, ncomp) = parse_outvals(&st.outvals)?;
    let irrad = ro.do_irrad || st.imm_irrad;
    if outs.contains(&Out::Contrib) && ro.ambounce > 0 && (ro.ambacc > FTINY || ro.ambssamp > 0) {
        diagnostics::warning("-otV accuracy depends on -aa 0 -as 0");
    }
    if irrad && castonly {
        return Err("-I+ and -i+ options require some value output".into());
    }
    // rtrace's setrtoutput() warns so, once per output letter concerned: V and W are
    // only meaningful in trace mode, r R x X not with irradiance
    for o in &outs {
        if matches!(o, Out::Contrib | Out::Coef) {
            diagnostics::warning("-oVW options require trace mode");
        }
        if irrad
            && matches!(
                o,
                Out::Mirrored | Out::MirDist | Out::Unmirrored | Out::UnmirDist
            )
        {
            diagnostics::warning("-orRxX options incompatible with -I+ and -i+");
        }
    }
    let (prims, oct_header) = if octname.contains('\u{1}') {
        let files: Vec<String> = octname.split('\u{1}').map(String::from).collect();
        (
            scene_input::load_files(&files).map_err(|e| e.to_string())?,
            Vec::new(),
        )
    } else {
        scene_input::load_scene_arg(&octname).map_err(|e| e.to_string())?
    };
    // the shadow cache's cube comes from the primitives, which the scene then takes over
    let cube = if ro.shadow_cache {
        Some(crate::shadow_cache::octree_cube(&octname, &prims)?)
    } else {
        None
    };
    let scene = Scene::build_owned(prims).map_err(|e| e.to_string())?;
    if st.warnings {
        for w in &scene.warnings {
            crate::rtrace::diagnostics::warning(w);
        }
        if !castonly && !crate::source::found_sources(&scene, ro.ambounce) {
            crate::rtrace::diagnostics::warning("no light sources found");
        }
    }
    // -ab > 0: the same ambient calculation as rpict, with its pass protocol (see
    // AMBIENT_UNIT_RAYS), so that the results do not depend on -n.
    let engine = if ro.ambounce > 0 {
        // A new -af file's header names the scene (the .rad files, or the octree).
        let scene_name = octname.replace('\u{1}', " ");
        Some(AmbientEngine::new(&ro, &scene, &scene_name).map_err(|e| e.to_string())?)
    } else {
        None
    };
    let inner: Box<dyn crate::renderer::AmbientCalc> = match &engine {
        Some(e) => Box::new(AmbientHook(e.clone())),
        None => Box::new(crate::renderer::ConstantAmbient {
            ambval: glam::DVec3::from_array(ro.ambval),
        }),
    };
    let mut ren = match photon_maps(&ro, &octname)? {
        Some(maps) => {
            let rules = crate::photon::PhotonRules::of(&maps, ro.ambounce);
            let amb = crate::photon::PhotonAmbient::new(maps, inner, ro.ambounce);
            Renderer::with_photon_rules(scene, ro, Box::new(amb), rules)
        }
        None => Renderer::with_ambient(scene, ro, inner),
    };
    if let Some(cube) = cube {
        ren.enable_shadow_cache(cube);
    }
    let stdout = std::io::stdout();
    let mut out = BufWriter::with_capacity(1 << 16, stdout.lock());
    let werr = |e: std::io::Error| format!("write error: {e}");
    if st.header {
        let mut h = String::from("#?RADIANCE\n");
        for l in &oct_header {
            h += l;
            h.push('\n');
        }
        let prog = std::path::Path::new(&argv[0])
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "rtrace".into());
        let mut words = vec![prog];
        words.extend(argv[1..nhead].iter().map(|w| {
            if w.contains(char::is_whitespace) {
                format!("\"{w}\"")
            } else {
                w.clone()
            }
        }));
        h += &words.join(" ");
        h.push('\n');
        h += &format!("SOFTWARE= {}\n", software_id());
        h += &rad_picture::header::capdate_lines();
        if ncomp > 0 {
            h += &format!("NCOMP={ncomp}\n");
        }
        if st.outform == b'f' || st.outform == b'd' {
            h += "BigEndian=0\n";
        }
        h += &format!("FORMAT={}", formstr(st.outform));
        if st.outform != b'a' {
            // Radiance 6.0a pads the FORMAT line of binary output so that the data
            // start on an 8-byte boundary (checked against the reference's header)
            while !(h.len() + 2).is_multiple_of(8) {
                h.push(' ');
            }
        }
        h += "\n\n";
        out.write_all(h.as_bytes()).map_err(werr)?;
    }
    if st.hresolu > 0 && st.vresolu > 0 {
        writeln!(out, "-Y {:8} +X {:8}", st.vresolu, st.hresolu).map_err(werr)?;
    }
    let mut vcount: u64 = if st.hresolu > 1 {
        (st.hresolu * st.vresolu.max(0)) as u64
    } else {
        st.vresolu.max(0) as u64
    };
    let counted = vcount > 0;
    let flush_every = if st.vresolu == 0 || st.hresolu <= 1 {
        st.hresolu.max(0) as usize
    } else {
        0
    };
    let batch = if flush_every > 0 {
        flush_every.min(1 << 16)
    } else {
        1 << 16
    };
    // one tracer per thread for the whole run (Radiance keeps its source hit statistics
    // per process), and one pool; each batch is split into one chunk per tracer
    let mut tracers: Vec<crate::renderer::Tracer> = (0..st.nproc.max(1))
        .map(|i| ren.tracer(i as u64 * 7919 + 1))
        .collect();
    let pool = if st.nproc > 1 {
        Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(st.nproc)
                .build()
                .map_err(|e| e.to_string())?,
        )
    } else {
        None
    };
    let mut last = (DVec3::ZERO, DVec3::ZERO);
    let mut line = String::new();
    let mut bin: Vec<u8> = Vec::new();
    let mut since_flush = 0usize;
    let stdin = std::io::stdin();
    let mut input = RayInput {
        r: stdin.lock(),
        fmt: st.inform,
        buf: Vec::new(),
        pos: 0,
        eof: false,
        ends: Vec::new(),
        scan_at: 0,
        nwords: 0,
        dir_nonzero: false,
    };
    let job = Job {
        ren: &ren,
        outs: &outs,
        inform: st.inform,
        outform: st.outform,
        imm: st.imm_irrad,
        castonly,
        lim_dist: st.lim_dist,
        path_seed: engine.as_ref().map(|_| 0x7274_7261_6365),
    };
    let nchunks = tracers.len();
    let mut chunks: Vec<Chunk> = (0..nchunks.max(AMBIENT_PASS_UNITS))
        .map(|_| Chunk::new())
        .collect();
    // Index in the input of the first record of the current block.
    let mut first_record = 0u64;
    let mut spans: Vec<(usize, usize, usize)> = Vec::with_capacity(nchunks);
    let mut warned_zero = false;
    let mut stopped = false;
    loop {
        if counted && vcount == 0 {
            break;
        }
        let mut want = batch;
        if counted {
            want = want.min(vcount.min(usize::MAX as u64) as usize);
        }
        if flush_every > 0 {
            // end blocks on the -x flush points, so that each interval is written at once
            want = want.min(flush_every - since_flush % flush_every);
        }
        let nrec = input.fill(want);
        if nrec == 0 {
            break;
        }
        // split the block at record boundaries, one chunk per tracer
        let per = if pool.is_some() && nrec > 32 {
            nrec.div_ceil(nchunks)
        } else {
            nrec
        };
        spans.clear();
        for k in 0..nrec.div_ceil(per) {
            let a = k * per;
            let e = ((k + 1) * per).min(nrec);
            let from = if a == 0 { input.pos } else { input.ends[a - 1] };
            spans.push((from, input.ends[e - 1], e - a));
        }
        let data = &input.buf[..];
        let job_ref = &job;
        let mut used = 0;
        let mut nrays = 0;
        let mut end = ChunkEnd::Full;
        if let Some(engine) = &engine {
            // Work units of a fixed number of records, whatever -n; each pass of units
            // sees the cache as of its start plus its own values, and the new values
            // join the cache (and the -af file) in input order after the pass.
            spans.clear();
            let mut a = 0;
            while a < nrec {
                let e = (a + AMBIENT_UNIT_RAYS).min(nrec);
                let from = if a == 0 { input.pos } else { input.ends[a - 1] };
                spans.push((from, input.ends[e - 1], e - a));
                a = e;
            }
            let mut unit_first = first_record;
            'passes: for pass in spans.chunks(AMBIENT_PASS_UNITS) {
                let firsts: Vec<u64> = pass
                    .iter()
                    .scan(unit_first, |f, &(_, _, n)| {
                        let here = *f;
                        *f += n as u64;
                        Some(here)
                    })
                    .collect();
                let npass = pass.len();
                let trace_unit = |c: &mut Chunk, &(a, e, n): &(usize, usize, usize), f: u64| {
                    engine.begin_unit();
                    let mut t = ren.tracer(f.wrapping_mul(7919) + 1);
                    job_ref.run(&data[a..e], n, f, c, &mut t);
                    engine.end_unit()
                };
                let locals: Vec<crate::ambient::AmbientLocal> = match &pool {
                    Some(pool) if npass > 1 => pool.install(|| {
                        chunks[..npass]
                            .par_iter_mut()
                            .with_max_len(1)
                            .zip(pass.par_iter())
                            .zip(firsts.par_iter())
                            .map(|((c, sp), &f)| trace_unit(c, sp, f))
                            .collect()
                    }),
                    _ => chunks[..npass]
                        .iter_mut()
                        .zip(pass.iter())
                        .zip(firsts.iter())
                        .map(|((c, sp), &f)| trace_unit(c, sp, f))
                        .collect(),
                };
                let mut kept = Vec::with_capacity(npass);
                for (c, l) in chunks[..npass].iter().zip(locals) {
                    out.write_all(&c.out).map_err(werr)?;
                    used += c.used;
                    nrays += c.nrays;
                    unit_first += c.used as u64;
                    kept.push(l);
                    if let Some(l) = c.last {
                        last = l;
                    }
                    if c.bad_dir && st.warnings && !warned_zero {
                        crate::rtrace::diagnostics::warning("zero ray direction in localhit");
                        warned_zero = true;
                    }
                    if c.end != ChunkEnd::Full {
                        end = c.end;
                        break;
                    }
                }
                engine.merge(kept).map_err(|e| e.to_string())?;
                if end != ChunkEnd::Full {
                    break 'passes;
                }
            }
        } else {
            let nspan = spans.len();
            if let (Some(pool), true) = (&pool, nspan > 1) {
                pool.install(|| {
                    chunks[..nspan]
                        .par_iter_mut()
                        .zip(tracers.par_iter_mut())
                        .zip(spans[..nspan].par_iter())
                        .for_each(|((c, t), &(a, e, n))| job_ref.run(&data[a..e], n, 0, c, t));
                });
            } else {
                let (a, e, n) = spans[0];
                job.run(&data[a..e], n, 0, &mut chunks[0], &mut tracers[0]);
            }
            // write the chunks in input order up to the first that ended early
            for c in &chunks[..nspan] {
                out.write_all(&c.out).map_err(werr)?;
                used += c.used;
                nrays += c.nrays;
                if let Some(l) = c.last {
                    last = l;
                }
                if c.bad_dir && st.warnings && !warned_zero {
                    crate::rtrace::diagnostics::warning("zero ray direction in localhit");
                    warned_zero = true;
                }
                if c.end != ChunkEnd::Full {
                    end = c.end;
                    break;
                }
            }
        }
        first_record += used as u64;
        input.consume(used);
        if counted {
            vcount -= used as u64;
        }
        let before = since_flush;
        since_flush += nrays;
        if flush_every > 0 && since_flush / flush_every > before / flush_every {
            out.flush().map_err(werr)?;
        }
        match end {
            ChunkEnd::Full => {}
            ChunkEnd::Flush => {
                // bogusray(): an empty record with the previous ray's origin/direction
                let mut b = ren.primary_ray(last.0, last.1, 0.0);
                b.rop = last.0;
                print_record(&mut out, &mut line, &mut bin, &outs, st.outform, &ren, &b)
                    .map_err(werr)?;
                out.flush().map_err(werr)?;
                since_flush = 0;
            }
            ChunkEnd::Stop => {
                stopped = true;
                break;
            }
        }
    }
    out.flush().map_err(werr)?;
    if let Some(e) = &engine {
        e.sync().map_err(|e| e.to_string())?;
    }
    // binary input that ends inside a record (Radiance getvec reads part of a vector)
    let partial =
        st.inform != b'a' && !stopped && !(counted && vcount == 0) && input.buf.len() > input.pos;
    if st.warnings && (partial || (counted && vcount > 0)) {
        crate::rtrace::diagnostics::warning("unexpected EOF on input");
    }
    // The scene goes with the process, as Radiance's does: freeing a large one object by
    // object costs a good part of building it (the suite's inst.oct, 10,000 texfuncs).
    drop(tracers);
    std::mem::forget(ren);
    Ok(())
}

fn put_reals(line: &mut String, bin: &mut Vec<u8>, fmt: u8, v: &[f64]) {
    match fmt {
        b'a' => {
            // printf("%e") straight into the reused line (no String per number)
            for x in v {
                rad_cli::cfmt::write_e(line, *x, 6);
                line.push('\t');
            }
        }
        b'f' => {
            for x in v {
                bin.extend_from_slice(&(*x as f32).to_le_bytes());
            }
        }
        b'd' => {
            for x in v {
                bin.extend_from_slice(&x.to_le_bytes());
            }
        }
        _ => {
            // RGBE colour (Radiance setcolr)
            let c = rgbe(v[0], v[1], v[2]);
            bin.extend_from_slice(&c);
        }
    }
}

/// Radiance setcolr(): RGB to 4-byte RGBE.
pub fn rgbe(r: f64, g: f64, b: f64) -> [u8; 4] {
    let d = r.max(g).max(b);
    if d <= 1e-32 {
        return [0; 4];
    }
    // frexp
    let e = d.log2().floor() as i32 + 1;
    let mut m = d / 2f64.powi(e);
    let mut e = e;
    if m >= 1.0 {
        m /= 2.0;
        e += 1;
    }
    let s = m * 256.0 / d;
    let f = |x: f64| if x > 0.0 { (x * s) as u8 } else { 0 };
    [f(r), f(g), f(b), (e + 128) as u8]
}

fn put_name(line: &mut String, bin: &mut Vec<u8>, fmt: u8, s: &str) {
    if fmt == b'a' {
        line.push_str(s);
        line.push('\t');
    } else {
        bin.extend_from_slice(s.as_bytes());
        bin.push(b'\t');
    }
}

/// Radiance raycontrib(r, PRIMARY) for a primary ray (rtrace -oV, -oW): its coefficient
/// times the extinction of the medium along it (`-me`, or a mist the ray started in), so
/// that with a medium -oW is not 1. Like 6.0a it warns once when the medium scatters.
fn ray_contrib(r: &Ray) -> Color {
    static WARNED_PM: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    if crate::ray::bright(r.albedo) > FTINY
        && !WARNED_PM.swap(true, std::sync::atomic::Ordering::Relaxed)
    {
        diagnostics::warning("ray contribution calculation does not support participating media");
    }
    let re = r.cext * r.rot;
    r.rcoef * crate::renderer::extinction(re)
}

fn print_record(
    out: &mut impl Write,
    line: &mut String,
    bin: &mut Vec<u8>,
    outs: &[Out],
    fmt: u8,
    ren: &Renderer,
    r: &Ray,
) -> std::io::Result<()> {
    line.clear();
    bin.clear();
    let scene = &ren.scene;
    let ro = match r.ro {
        HitObj::Obj(o) => Some(o as usize),
        _ => None,
    };
    for o in outs {
        match o {
            Out::Org => put_reals(line, bin, fmt, &r.org.to_array()),
            Out::Dir => put_reals(line, bin, fmt, &r.dir.to_array()),
            Out::Value => put_reals(line, bin, fmt, &r.rcol.to_array()),
            Out::Contrib => put_reals(line, bin, fmt, &(ray_contrib(r) * r.rcol).to_array()),
            Out::Weight => put_reals(line, bin, fmt, &[r.rweight]),
            Out::Coef => put_reals(line, bin, fmt, &ray_contrib(r).to_array()),
            Out::Dist => put_reals(line, bin, fmt, &[r.distance()]),
            Out::Len => put_reals(line, bin, fmt, &[r.rot]),
            Out::Coords => put_reals(line, bin, fmt, &r.uv),
            Out::Point => put_reals(line, bin, fmt, &r.rop.to_array()),
            Out::Normal => {
                let n = if ro.is_none() {
                    DVec3::ZERO
                } else {
                    r.perturbed_normal().0
                };
                put_reals(line, bin, fmt, &n.to_array())
            }
            Out::UNormal => {
                let n = if ro.is_none() {
                    DVec3::ZERO
                } else if r.rflips & 1 == 1 {
                    -r.ron
                } else {
                    r.ron
                };
                put_reals(line, bin, fmt, &n.to_array())
            }
            Out::Surface => put_name(
                line,
                bin,
                fmt,
                ro.map(|o| scene.objects[o].name.as_str()).unwrap_or("*"),
            ),
            Out::Modifier => {
                let s = match ro {
                    None => "*",
                    Some(o) => {
                        let m = scene.objects[o].modifier;
                        if m == OVOID {
                            "void"
                        } else {
                            scene.objects[m as usize].name.as_str()
                        }
                    }
                };
                put_name(line, bin, fmt, s)
            }
            Out::Material => {
                let s = match ro {
                    None => "*",
                    Some(o) => {
                        let m = scene.named_material(o);
                        if m == OVOID {
                            "void"
                        } else {
                            scene.objects[m as usize].name.as_str()
                        }
                    }
                };
                put_name(line, bin, fmt, s)
            }
            Out::Mirrored => put_reals(line, bin, fmt, &r.mcol.to_array()),
            Out::Unmirrored => put_reals(line, bin, fmt, &(r.rcol - r.mcol).to_array()),
            Out::MirDist => put_reals(line, bin, fmt, &[r.rmt]),
            Out::UnmirDist => put_reals(line, bin, fmt, &[r.rxt]),
            Out::Tilde => {
                if fmt == b'a' {
                    line.push_str("~\t")
                } else {
                    bin.extend_from_slice(b"~\t")
                }
            }
        }
    }
    if fmt == b'a' {
        line.push('\n');
        out.write_all(line.as_bytes())
    } else {
        out.write_all(bin)
    }
}

#[cfg(test)]
mod tests {
    use super::maybe_tiny;

    /// Block ends only where a direction word could square to zero: vwrays' `%e`
    /// directions are not flushes; zeros, long words and huge negative exponents may be.
    #[test]
    fn direction_words_that_may_flush() {
        for w in [
            "-5.75523e-01",
            "2.41869e-01",
            "1",
            "0.5",
            "1.5E-05",
            "3e-99",
            "-0.0001",
        ] {
            assert!(!maybe_tiny(w.as_bytes()), "{w}");
        }
        for w in [
            "0", "0.000", "-0e5", "0e-15", "1e-200", "2e-100", "+0.0E+00",
        ] {
            assert!(maybe_tiny(w.as_bytes()), "{w}");
        }
        assert!(maybe_tiny("0.".repeat(40).as_bytes()));
    }
}
