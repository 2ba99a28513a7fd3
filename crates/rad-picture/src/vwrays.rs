//! vwrays: the rays of a view or a picture's pixels, as Radiance's src/util/vwrays.c
//! makes them for rtrace: origin and direction (scaled to the aft clipping distance
//! when there is one, zero for pixels outside the view), in ASCII `%.5e`, float or
//! double, for every pixel in scanline order or for the pixel positions read from the
//! standard input (-i), with pixel jitter (-pj) and depth of field (-pd) drawn from
//! drand48 as Radiance's are; -d prints the resolution rtrace should use. Depth buffers
//! (a second file after the picture) are not read.

use std::io::{BufRead, Write};

use glam::DVec3;
use rad_cli::rand48::Rand48;

use crate::resolution::Resolution;
use crate::view::{normaspect, View, ViewType, FTINY};

/// How rays are written (-fa, -ff, -fd).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum RayFormat {
    Ascii,
    Float,
    Double,
}

/// A failure, worded as vwrays words it (printed as is, exit status 1).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VwraysError(pub String);

impl std::fmt::Display for VwraysError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

struct Vwrays {
    view: View,
    res: Resolution,
    format: RayFormat,
    jitter: f64,
    aperture: f64,
    repeat: i64,
    rng: Rand48,
    /// The stratified jitter of repeated rays (-c with -pj).
    strata: Strata,
    unbuffered: bool,
    buf: Vec<u8>,
}

/// Run vwrays with its command line (`argv[0]` first).
pub fn run(
    argv: &[String],
    stdin: &mut dyn BufRead,
    out: &mut dyn Write,
) -> Result<(), VwraysError> {
    let prog = argv.first().map(String::as_str).unwrap_or("vwrays");
    let usage = || {
        VwraysError(format!(
            "Usage: {prog} [ -i -u -f{{a|f|d}} -c rept | -d ] {{ view opts .. | picture [zbuf] }}"
        ))
    };
    if argv.len() < 2 {
        return Err(usage());
    }
    let mut w = Vwrays {
        view: View::default(),
        res: Resolution::standard(512, 512),
        format: RayFormat::Ascii,
        jitter: 0.0,
        aperture: 0.0,
        repeat: 1,
        rng: Rand48::default(),
        strata: Strata::default(),
        unbuffered: false,
        buf: Vec::with_capacity(1 << 16),
    };
    let mut pixel_aspect = 1.0;
    let mut bad_type = false;
    let (mut dims_only, mut from_stdin) = (false, false);
    let mut i = 1;
    let value = |i: usize| argv.get(i).map(String::as_str).ok_or_else(usage);
    while i < argv.len() && argv[i].starts_with('-') {
        let a = argv[i].as_bytes();
        match a.get(1) {
            Some(b'f') => {
                w.format = match a.get(2) {
                    Some(b'a') => RayFormat::Ascii,
                    Some(b'f') => RayFormat::Float,
                    Some(b'd') => RayFormat::Double,
                    _ => return Err(usage()),
                }
            }
            Some(b'v') => {
                if a.get(2) == Some(&b'f') {
                    i += 1;
                    let file = value(i)?;
                    if w.view.read_view_file(file).is_err() {
                        return Err(VwraysError(format!("{file}: no view in file")));
                    }
                } else {
                    let words: Vec<&str> = argv[i..argv.len().min(i + 4)]
                        .iter()
                        .map(String::as_str)
                        .collect();
                    match w.view.parse_option_words(&words) {
                        Ok(Some(n)) => i += n - 1,
                        // 6.0a's getviewopt takes any -vt letter; setview then refuses it
                        _ if a.get(2) == Some(&b't') && a.len() == 4 => bad_type = true,
                        _ => return Err(usage()),
                    }
                }
            }
            Some(b'd') => dims_only = true,
            Some(b'x' | b'y') => {
                i += 1;
                let n = rad_cli::cnum::atoi(value(i)?);
                let x = a[1] == b'x';
                if n <= 0 {
                    let which = if x { "x" } else { "y" };
                    return Err(VwraysError(format!("{prog}: bad {which} resolution")));
                }
                if x {
                    w.res.xres = n as usize;
                } else {
                    w.res.yres = n as usize;
                }
            }
            Some(b'c') => {
                i += 1;
                w.repeat = i64::from(rad_cli::cnum::atoi(value(i)?));
            }
            Some(b'p') => {
                let which = a.get(2).copied();
                if !matches!(which, Some(b'a' | b'j' | b'd')) {
                    return Err(usage());
                }
                i += 1;
                let v = rad_cli::cnum::atof(value(i)?);
                match which {
                    Some(b'a') => pixel_aspect = v,
                    Some(b'j') => w.jitter = v,
                    _ => w.aperture = v,
                }
            }
            Some(b'i') => from_stdin = true,
            Some(b'u') => w.unbuffered = true,
            _ => return Err(usage()),
        }
        i += 1;
    }
    if i + 2 < argv.len() {
        return Err(usage());
    }
    let picture = argv.get(i);
    if let Some(pic) = picture {
        if !view_from_picture(pic, &mut w.view, &mut w.res) {
            return Err(VwraysError(format!("{pic}: no view in picture")));
        }
        if !dims_only && i + 1 < argv.len() {
            return Err(VwraysError(format!(
                "{prog}: depth buffers ({}) are not supported by this vwrays",
                argv[i + 1]
            )));
        }
    }
    if bad_type {
        return Err(VwraysError(format!("{prog}: unknown view type")));
    }
    w.view
        .setup()
        .map_err(|e| VwraysError(format!("{prog}: {e}")))?;
    if picture.is_none() {
        let (_, x, y) = normaspect(
            w.view.aspect(),
            pixel_aspect,
            w.res.xres as i64,
            w.res.yres as i64,
        );
        w.res.xres = x.max(0) as usize;
        w.res.yres = y.max(0) as usize;
    }
    let io = |e: std::io::Error| VwraysError(format!("{prog}: write error: {e}"));
    if dims_only {
        // 6.0a's vwrays -d prints no -ld (the 2021 source adds it)
        writeln!(out, "-x {} -y {}", w.res.xres, w.res.yres).map_err(io)?;
        return Ok(());
    }
    // 6.0a's vwrays: initurand(1024) when -c repeats jittered rays (its lrand48 calls come
    // from the same stream as the jitter's drand48, so they go first here as well)
    if w.repeat > 1 && w.jitter > FTINY {
        w.strata = Strata::new(1024, &mut w.rng);
    }
    if from_stdin {
        w.pixel_rays(stdin, out, prog)?;
    } else {
        w.all_rays(out).map_err(io)?;
    }
    out.flush().map_err(io)
}

/// Radiance's viewfile with a resolution: the view of a picture's header and its
/// resolution line; false if either is missing.
fn view_from_picture(file: &str, view: &mut View, res: &mut Resolution) -> bool {
    let Ok(f) = std::fs::File::open(file) else {
        return false;
    };
    let mut r = std::io::BufReader::new(f);
    let mut found = 0;
    let ok = crate::headerio::read_header(&mut r, &mut |line| {
        let text = String::from_utf8_lossy(line);
        let text = text.trim_end();
        if crate::view::is_view_line(text) {
            found += view.scan_view_lenient(text);
        }
        Ok(())
    });
    if ok.is_err() || found == 0 {
        return false;
    }
    let mut line = Vec::new();
    if r.read_until(b'\n', &mut line).is_err() {
        return false;
    }
    match Resolution::parse(String::from_utf8_lossy(&line).trim_end()) {
        Ok(rr) => {
            *res = rr;
            true
        }
        Err(_) => false,
    }
}

impl Vwrays {
    /// vwrays' jitterloc as 6.0a has it: two drand48 values for single rays; for -c
    /// repeats a point of Schlick's 2-D stratification of the next stratified sample
    /// (urand(n) then multisamp), so the repeats of a pixel spread over it.
    fn jitter_loc(&mut self, loc: &mut (f64, f64)) {
        if self.jitter <= FTINY {
            return;
        }
        let (s0, s1) = if self.repeat == 1 {
            let s0 = self.rng.drand48();
            (s0, self.rng.drand48())
        } else {
            let u = self.strata.next(&mut self.rng);
            multisamp2(u, &mut self.rng)
        };
        loc.0 += self.jitter * (0.5 - s0) / self.res.xres as f64;
        loc.1 += self.jitter * (0.5 - s1) / self.res.yres as f64;
    }

    /// The ray of image location `loc` as vwrays writes it (zeros outside the view).
    fn ray(&mut self, loc: (f64, f64)) -> (DVec3, DVec3) {
        let zero = (DVec3::ZERO, DVec3::ZERO);
        let Some((mut org, mut dir, d)) = self.view.ray_with_limit(loc.0, loc.1) else {
            return zero;
        };
        if d < -FTINY
            || !jitter_aperture(&mut org, &mut dir, &self.view, self.aperture, &mut self.rng)
        {
            return zero;
        }
        if d > FTINY {
            dir = DVec3::new(dir.x * d, dir.y * d, dir.z * d);
        }
        (org, dir)
    }

    fn put(&mut self, o: DVec3, d: DVec3, out: &mut dyn Write) -> std::io::Result<()> {
        let v = [o.x, o.y, o.z, d.x, d.y, d.z];
        match self.format {
            RayFormat::Ascii => {
                let mut s = String::with_capacity(80);
                for (k, x) in v.iter().enumerate() {
                    rad_cli::cfmt::write_e(&mut s, *x, 5);
                    s.push(if k == 5 { '\n' } else { ' ' });
                }
                self.buf.extend_from_slice(s.as_bytes());
            }
            RayFormat::Float => {
                for x in v {
                    self.buf.extend_from_slice(&(x as f32).to_ne_bytes());
                }
            }
            RayFormat::Double => {
                for x in v {
                    self.buf.extend_from_slice(&x.to_ne_bytes());
                }
            }
        }
        if self.buf.len() >= 1 << 16 {
            out.write_all(&self.buf)?;
            self.buf.clear();
        }
        Ok(())
    }

    /// vwrays' putrays: every pixel in file order, `repeat` rays each.
    fn all_rays(&mut self, out: &mut dyn Write) -> std::io::Result<()> {
        for sc in 0..self.res.numscans() {
            for si in 0..self.res.scanlen() {
                for _ in 0..self.repeat.max(0) {
                    let mut loc = self.res.pix2loc(si, sc);
                    self.jitter_loc(&mut loc);
                    let (o, d) = self.ray(loc);
                    self.put(o, d, out)?;
                }
            }
        }
        out.write_all(&self.buf)?;
        self.buf.clear();
        Ok(())
    }

    /// vwrays' pix2rays: pixel positions `px py` from the input (fscanf "%lf %lf").
    fn pixel_rays(
        &mut self,
        input: &mut dyn BufRead,
        out: &mut dyn Write,
        prog: &str,
    ) -> Result<(), VwraysError> {
        let io = |e: std::io::Error| VwraysError(format!("{prog}: {e}"));
        let mut text = Vec::new();
        input.read_to_end(&mut text).map_err(io)?;
        let mut pos = 0;
        let next = |pos: &mut usize| -> Option<f64> {
            let (v, used) = rad_cli::cnum::strtod(&text[*pos..]);
            if used == 0 {
                return None;
            }
            *pos += used;
            Some(v)
        };
        while let Some(px) = next(&mut pos) {
            let Some(py) = next(&mut pos) else { break };
            let (px, py) = (px + 0.5, py + 0.5);
            let start = (px / self.res.xres as f64, py / self.res.yres as f64);
            let mut loc = start;
            let mut c = self.repeat;
            while c > 0 {
                c -= 1;
                self.jitter_loc(&mut loc);
                let (o, d) = self.ray(loc);
                self.put(o, d, out).map_err(io)?;
                if c > 0 {
                    loc = start;
                }
            }
            if self.unbuffered {
                out.write_all(&self.buf).map_err(io)?;
                self.buf.clear();
                out.flush().map_err(io)?;
            }
        }
        out.write_all(&self.buf).map_err(io)?;
        self.buf.clear();
        // fscanf stopped before the end of the input: not a number where one belongs
        if text[pos..].iter().any(|c| !rad_cli::cnum::is_c_space(*c)) {
            return Err(VwraysError(format!("{prog}: expected px py on input")));
        }
        Ok(())
    }
}

/// Radiance's square2disk: the concentric map of [0,1]^2 onto the unit disk.
fn square_to_disk(seedx: f64, seedy: f64) -> (f64, f64) {
    use std::f64::consts::PI;
    let a = 2.0 * seedx - 1.0;
    let b = 2.0 * seedy - 1.0;
    let (r, phi) = if a > -b {
        if a > b {
            (a, (PI / 4.0) * (b / a))
        } else {
            (b, (PI / 4.0) * (2.0 - (a / b)))
        }
    } else if a < b {
        (-a, (PI / 4.0) * (4.0 + (b / a)))
    } else if b != 0.0 {
        (-b, (PI / 4.0) * (6.0 - (a / b)))
    } else {
        (-b, 0.0)
    };
    let r = r * 0.9999999999999;
    (r * phi.cos(), r * phi.sin())
}

/// Radiance's normalize as the -ffast-math vwrays binary computes it: the squared length
/// summed x^2 + (z^2 + y^2) (read from its machine code; the first-order shortcut near
/// unit length is the same value either way it is written).
fn normalize_as_vwrays(v: &mut DVec3) -> f64 {
    let d = v.x * v.x + (v.z * v.z + v.y * v.y);
    if d == 0.0 {
        return 0.0;
    }
    let (len, inv) = if (1.0 - FTINY..=1.0 + FTINY).contains(&d) {
        let len = (d + 1.0) * 0.5;
        (len, 2.0 - len)
    } else {
        let len = d.sqrt();
        (len, 1.0 / len)
    };
    *v = DVec3::new(v.x * inv, v.y * inv, v.z * inv);
    len
}

/// Radiance's urand(): stratified numbers in [0, 1) from a random permutation of
/// `mask + 1` strata (initurand), one stratum after another; plain drand48 without a table.
#[derive(Debug, Default)]
struct Strata {
    perm: Vec<u16>,
    mask: usize,
    count: usize,
}

impl Strata {
    /// initurand(size): the permutation of the smallest power of two at least `size`,
    /// built bit by bit from lrand48's bit 14.
    fn new(size: usize, rng: &mut Rand48) -> Strata {
        let Some(mut left) = size.checked_sub(1).filter(|&n| n > 0) else {
            return Strata::default();
        };
        let mut order = 1;
        loop {
            left >>= 1;
            if left == 0 || order == 16 {
                break;
            }
            order += 1;
        }
        let mask = (1usize << order) - 1;
        let mut perm = vec![0u16; mask + 1];
        for n in 1..=order {
            let offset = 1usize << (n - 1);
            for i in (0..offset).rev() {
                perm[i] <<= 1;
                perm[i + offset] = perm[i];
                if rng.lrand48() & 0x4000 != 0 {
                    perm[i] += 1;
                } else {
                    perm[i + offset] += 1;
                }
            }
        }
        Strata {
            perm,
            mask,
            count: 0,
        }
    }

    /// urand(count++).
    fn next(&mut self, rng: &mut Rand48) -> f64 {
        let i = self.count;
        self.count = self.count.wrapping_add(1);
        if self.mask == 0 {
            return rng.drand48();
        }
        let stratum = f64::from(self.perm[i & self.mask]);
        (stratum + rng.drand48()) / (self.mask as f64 + 1.0)
    }
}

/// Radiance's multisamp(t, 2, r): the 1-D sample r spread over two dimensions by 8 levels
/// of a binary space partitioning curve (Schlick), each coordinate then jittered within
/// its 1/256 cell (the second coordinate's random number drawn first).
fn multisamp2(r: f64, rng: &mut Rand48) -> (f64, f64) {
    let mut r = r;
    let mut ti = [0i32; 2];
    for _ in 0..8 {
        let s = r * 4.0;
        let k = s as i32;
        r = s - f64::from(k);
        ti[1] = 2 * ti[1] + ((k >> 1) & 1);
        ti[0] = 2 * ti[0] + (k & 1);
    }
    let t1 = (f64::from(ti[1]) + rng.drand48()) * (1.0 / 256.0);
    let t0 = (f64::from(ti[0]) + rng.drand48()) * (1.0 / 256.0);
    (t0, t1)
}

/// Radiance's jitteraperture as the 6.0a binary has it: the ray origin moved to a random
/// point of an aperture of diameter `dia` around the view point (not the ray's own
/// origin), aimed at the ray's point at the view distance; then, with fore clipping
/// (-vo), moved forward along the new direction (by vfore over its cosine to the view
/// direction for perspective views). False when the new direction has no length. The
/// order of the floating point operations is the -ffast-math binary's (read from its
/// machine code): for perspective views the first component scales by the view distance
/// and the cosine one after the other, the other two by their product.
fn jitter_aperture(org: &mut DVec3, dir: &mut DVec3, v: &View, dia: f64, rng: &mut Rand48) -> bool {
    if dia <= FTINY {
        return true;
    }
    // square2disk(df, frandom(), frandom()) takes its arguments right to left
    let sy = rng.drand48();
    let sx = rng.drand48();
    let (mut d0, mut d1) = square_to_disk(sx, sy);
    d0 = d0 * 0.5 * dia;
    d1 = d1 * 0.5 * dia;
    let d = dir.to_array();
    let (vp, vd, hv, vv) = (
        v.vp.to_array(),
        v.vd.to_array(),
        v.hvec.to_array(),
        v.vvec.to_array(),
    );
    let mut no = [0.0; 3];
    let mut nd = [0.0; 3];
    if matches!(v.vtype, ViewType::Perspective | ViewType::Parallel) {
        let mut adj = 1.0;
        if v.vtype == ViewType::Perspective {
            adj /= (d[0] * vd[0] + d[1] * vd[1]) + d[2] * vd[2];
        }
        d0 /= v.hn2.sqrt();
        d1 /= v.vn2.sqrt();
        for i in 0..3 {
            no[i] = (d0 * hv[i] + d1 * vv[i]) + vp[i];
            let ahead = if i == 0 {
                (v.vdist * d[0]) * adj
            } else {
                d[i] * (v.vdist * adj)
            };
            nd[i] = (ahead + vp[i]) - no[i];
        }
    } else {
        let dfd = (dia * (std::f64::consts::PI / 4.0)) * (0.5 - rng.drand48());
        if !matches!(v.vtype, ViewType::Angular | ViewType::Planisphere) {
            if v.vtype != ViewType::Cylindrical {
                d0 /= v.hn2.sqrt();
            }
            d1 /= v.vn2.sqrt();
        }
        for i in 0..3 {
            no[i] = (d0 * hv[i] + d1 * vv[i]) + (dfd * vd[i] + vp[i]);
            nd[i] = (v.vdist * d[i] + vp[i]) - no[i];
        }
    }
    let mut ndir = DVec3::from_array(nd);
    if normalize_as_vwrays(&mut ndir) == 0.0 {
        *org = DVec3::from_array(no);
        *dir = ndir;
        return false;
    }
    if v.fore > FTINY {
        let n = ndir.to_array();
        let mut t = v.fore;
        if v.vtype == ViewType::Perspective {
            t /= (vd[0] * n[0] + n[1] * vd[1]) + n[2] * vd[2];
        }
        for i in 0..3 {
            no[i] += n[i] * t;
        }
    }
    *org = DVec3::from_array(no);
    *dir = ndir;
    true
}
