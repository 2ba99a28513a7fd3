//! pcomb's picture functions for Radiance's .cal expressions, in one place for every tool
//! that evaluates expressions over pictures (pcomb, and falsecolor's custom -r/-g/-b
//! expressions, which its script hands to pcomb).
//!
//! [`PictureFunctions::install`] defines in a [`Program`] what pcomb's `init()` defines:
//! the constants `PI nfiles xmax ymax WE xres yres`, the variables `x y` (set per pixel),
//! the constant functions `re(n) ge(n) be(n) le(n) pa(n)` and the per-pixel functions
//! `ri(n) gi(n) bi(n) li(n)` (each with optional x and y offsets), `Ox(n) Oy(n) Oz(n)
//! Dx(n) Dy(n) Dz(n) T(n)` (the view ray of the current pixel) and `S(n)` (its solid
//! angle). A [`PixelContext`] over the [`InputPicture`]s evaluates them for one output
//! pixel at a time; each thread keeps its own.
//!
//! ```
//! use rad_expr::{Evaluator, Program};
//! use rad_picexpr::{InputPicture, PictureFunctions, PixelContext};
//! let pic = InputPicture::from_rows("a", 2, 1, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
//! let inputs = [pic];
//! let mut prog = Program::new();
//! let funcs = PictureFunctions::install(&mut prog, &inputs, false);
//! prog.load_str("ro = ri(1, 1, 0) + x;", "-e").unwrap();
//! let ro = prog.var_slot("ro").unwrap();
//! let ctx = PixelContext::new(&inputs, false);
//! let mut ev = Evaluator::with_host(&prog, &ctx);
//! funcs.move_to(&mut ev, &ctx, 0, 0, 0, 0);
//! assert_eq!(ev.var(ro).unwrap(), 4.0);
//! ```

use std::sync::atomic::{AtomicI64, AtomicU64, AtomicUsize, Ordering::Relaxed};
use std::sync::Mutex;

use rad_expr::{DomainError, Evaluator, HostFunctions, Program, Slot};
use rad_picture::{bright, DVec3, Resolution, View, ViewType, WHITE_EFFICACY};

/// pcomb's scanline window: y offsets reach at most 64 rows down and 62 rows up
/// (pcomb.c WINSIZ 127, MIDSCN 64; its clamps of `ri(n, dx, dy)`).
const WINDOW_BELOW: i64 = 64;
const WINDOW_ABOVE: i64 = 62;

/// Radiance's FTINY.
const FTINY: f64 = 1e-6;

/// One input picture as pcomb holds it: its pixels in file order (scanline 0 first),
/// already multiplied by the -s/-c coefficients, and what its header recorded.
#[derive(Debug, Clone)]
pub struct InputPicture {
    pub name: String,
    pub resolution: Resolution,
    /// The view of the header, set up; None if the header had none or it was not valid.
    pub view: Option<View>,
    /// Product of the PIXASPECT= values (a float in pcomb).
    pub pixel_aspect: f32,
    /// Product of the EXPOSURE= values and COLORCORR= triples per channel (pcomb's `expos`).
    pub exposure: [f32; 3],
    /// Pixels of scanline `s`, position `p` at `s * scanlen + p`.
    pub pixels: Vec<[f32; 3]>,
    /// Scanline length and number of scanlines.
    pub scanlen: usize,
    pub nscans: usize,
}

impl InputPicture {
    /// A picture in the standard orientation (-Y h +X w) without header values.
    pub fn from_rows(name: &str, width: usize, height: usize, pixels: Vec<[f32; 3]>) -> Self {
        InputPicture {
            name: name.to_string(),
            resolution: Resolution::standard(width, height),
            view: None,
            pixel_aspect: 1.0,
            exposure: [1.0; 3],
            pixels,
            scanlen: width,
            nscans: height,
        }
    }

    /// The pixel at scanline position `pos` of the row `row_up` counted from the bottom
    /// (pcomb's yscan).
    #[inline]
    fn pixel(&self, pos: i64, row_up: i64) -> [f32; 3] {
        let scan = self.nscans as i64 - 1 - row_up;
        self.pixels[scan as usize * self.scanlen + pos as usize]
    }
}

/// The slots and host functions of an installed program.
#[derive(Debug, Clone, Copy)]
pub struct PictureFunctions {
    x: Slot,
    y: Slot,
}

/// Host function indices, in the order [`PictureFunctions::install`] defines them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Func {
    Exposure(usize),
    BrightExposure,
    Aspect,
    Colour(usize),
    Bright,
    Ray(usize),
    SolidAngle,
}

const FUNCS: &[(&str, Func)] = &[
    ("re", Func::Exposure(0)),
    ("ge", Func::Exposure(1)),
    ("be", Func::Exposure(2)),
    ("le", Func::BrightExposure),
    ("pa", Func::Aspect),
    ("ri", Func::Colour(0)),
    ("gi", Func::Colour(1)),
    ("bi", Func::Colour(2)),
    ("li", Func::Bright),
    ("Ox", Func::Ray(0)),
    ("Oy", Func::Ray(1)),
    ("Oz", Func::Ray(2)),
    ("Dx", Func::Ray(3)),
    ("Dy", Func::Ray(4)),
    ("Dz", Func::Ray(5)),
    ("T", Func::Ray(6)),
    ("S", Func::SolidAngle),
];

impl PictureFunctions {
    /// Define pcomb's constants, functions and pixel variables (pcomb.c init()); `xyz`
    /// when the pictures are XYZE (then `li` is Y and `WE` is 1). `xres` and `yres`
    /// default to the input size and may be redefined afterwards (-x, -y, -e, -f).
    pub fn install(prog: &mut Program, inputs: &[InputPicture], xyz: bool) -> PictureFunctions {
        let (xmax, ymax) = inputs
            .first()
            .map(|p| (p.scanlen as f64, p.nscans as f64))
            .unwrap_or((0.0, 0.0));
        prog.define_constant("PI", std::f64::consts::PI);
        prog.define_constant("nfiles", inputs.len() as f64);
        prog.define_constant("xmax", xmax);
        prog.define_constant("ymax", ymax);
        for (name, _) in FUNCS {
            prog.define_host_function(name);
        }
        prog.define_constant("WE", if xyz { 1.0 } else { WHITE_EFFICACY });
        prog.define_constant("xres", xmax);
        prog.define_constant("yres", ymax);
        PictureFunctions {
            x: prog.define_external("x"),
            y: prog.define_external("y"),
        }
    }

    /// Move to output pixel (`xpos`, `ypos`) (y counted up from the bottom), reading
    /// input pixel (`xscan`, `yscan`): sets `x`, `y` and the context's position.
    #[inline]
    pub fn move_to(
        &self,
        ev: &mut Evaluator<'_>,
        ctx: &PixelContext<'_>,
        xpos: i64,
        ypos: i64,
        xscan: i64,
        yscan: i64,
    ) {
        ctx.xscan.store(xscan, Relaxed);
        ctx.yscan.store(yscan, Relaxed);
        // every input has the first one's size (pcomb refuses others)
        if let Some(first) = ctx.inputs.first() {
            let scan = first.nscans as i64 - 1 - yscan;
            let at = scan * first.scanlen as i64 + xscan;
            ctx.at.store(at as usize, Relaxed);
        }
        // a new pixel: what the caches hold is stale (pcomb's eclock)
        // (a load and a store, not fetch_add: each thread has its own context, and a
        // locked add per pixel costs more than the rest of move_to)
        ctx.pixel
            .store(ctx.pixel.load(Relaxed).wrapping_add(1), Relaxed);
        ev.set(self.x, xpos as f64);
        ev.set(self.y, ypos as f64);
    }
}

/// A ray of a pixel: origin, direction, distance (pcomb's l_ray values).
type PixelRay = (DVec3, DVec3, f64);

/// The state pcomb's picture functions read for one output pixel (atomics and a
/// mutex only so that it is `Sync`: each thread keeps its own).
pub struct PixelContext<'a> {
    inputs: &'a [InputPicture],
    xyz: bool,
    xscan: AtomicI64,
    yscan: AtomicI64,
    /// Where the pixel at (xscan, yscan) is in every input's `pixels`.
    at: AtomicUsize,
    /// Counts the pixels moved to; cache entries of an earlier count are stale.
    pixel: AtomicU64,
    /// Per input, the current pixel's ray and solid angle once computed (pcomb caches
    /// them by eclock): (pixel count, input, value).
    ray_cache: Mutex<Vec<(u64, usize, PixelRay)>>,
    solid_angle_cache: Mutex<Vec<(u64, usize, f64)>>,
}

impl<'a> PixelContext<'a> {
    pub fn new(inputs: &'a [InputPicture], xyz: bool) -> Self {
        PixelContext {
            inputs,
            xyz,
            xscan: AtomicI64::new(0),
            yscan: AtomicI64::new(0),
            at: AtomicUsize::new(0),
            pixel: AtomicU64::new(0),
            ray_cache: Mutex::new(Vec::new()),
            solid_angle_cache: Mutex::new(Vec::new()),
        }
    }

    /// pcomb's brightness of a pixel: Radiance's bright() or, for XYZE, Y.
    #[inline]
    fn brightness(&self, c: [f32; 3]) -> f64 {
        if self.xyz {
            c[1] as f64
        } else {
            bright(c)
        }
    }

    /// The file index of argument 1, or None for a domain error; `Some(None)` for n = 0,
    /// where every function gives the number of files.
    fn file_index(&self, d: f64) -> Result<Option<usize>, DomainError> {
        let n = self.inputs.len() as f64;
        if d <= -0.5 || d >= n + 0.5 || d.is_nan() {
            return Err(DomainError);
        }
        if d < 0.5 {
            return Ok(None);
        }
        Ok(Some((d - 0.5) as usize))
    }

    /// `ri(n, dx, dy)`'s pixel with pcomb's rounding and clamping of the offsets.
    #[inline(always)]
    fn neighbour(&self, pic: &InputPicture, args: &[f64]) -> [f32; 3] {
        if args.len() < 2 {
            return pic.pixels[self.at.load(Relaxed)];
        }
        self.offset_neighbour(pic, args)
    }

    #[inline(never)]
    fn offset_neighbour(&self, pic: &InputPicture, args: &[f64]) -> [f32; 3] {
        let (xscan, yscan) = (self.xscan.load(Relaxed), self.yscan.load(Relaxed));
        let (xmax, ymax) = (pic.scanlen as i64, pic.nscans as i64);
        let mut xoff = 0i64;
        let mut yoff = 0i64;
        if let Some(&d) = args.get(1) {
            if d < 0.0 {
                xoff = c_int(d - 0.5);
                if xscan + xoff < 0 {
                    xoff = -xscan;
                }
            } else {
                xoff = c_int(d + 0.5);
                if xscan + xoff >= xmax {
                    xoff = xmax - 1 - xscan;
                }
            }
        }
        if let Some(&d) = args.get(2) {
            if d < 0.0 {
                yoff = c_int(d - 0.5).max(-WINDOW_BELOW);
                if yscan + yoff < 0 {
                    yoff = -yscan;
                }
            } else {
                yoff = c_int(d + 0.5).min(WINDOW_ABOVE);
                if yscan + yoff >= ymax {
                    yoff = ymax - 1 - yscan;
                }
            }
        }
        pic.pixel(xscan + xoff, yscan + yoff)
    }

    /// pcomb's l_ray for input `f`: origin, direction, distance (-1 outside the view).
    fn ray(&self, f: usize) -> Result<PixelRay, DomainError> {
        // pcomb's l_ray sets errno only when it computes: a second call in the same
        // pixel of a picture without a view gives the cached values without a warning.
        let now = self.pixel.load(Relaxed);
        if let Some(r) = cached(&self.ray_cache, now, f) {
            return Ok(r);
        }
        let pic = &self.inputs[f];
        let outside = (DVec3::ZERO, DVec3::ZERO, -1.0);
        let (r, ok) = match &pic.view {
            None => (outside, false),
            Some(v) => {
                let scan = pic.nscans as i64 - 1 - self.yscan.load(Relaxed);
                let (lx, ly) = pic
                    .resolution
                    .pix2loc_signed(self.xscan.load(Relaxed), scan);
                (v.ray_with_limit(lx, ly).unwrap_or(outside), true)
            }
        };
        store(&self.ray_cache, now, f, r);
        if ok {
            Ok(r)
        } else {
            Err(DomainError)
        }
    }

    /// pcomb's l_psize: the solid angle of the current pixel of input `f`, from the cross
    /// product of the direction differences to the next pixel right and up.
    fn solid_angle(&self, f: usize) -> Result<f64, DomainError> {
        let now = self.pixel.load(Relaxed);
        if let Some(s) = cached(&self.solid_angle_cache, now, f) {
            return Ok(s);
        }
        let pic = &self.inputs[f];
        let Some(view) = &pic.view else {
            // as l_psize: a domain error the first time, the cached 0 afterwards
            store(&self.solid_angle_cache, now, f, 0.0);
            return Err(DomainError);
        };
        let mut size = 0.0;
        if view.vtype != ViewType::Parallel {
            let (_, dir0, dist) = self.ray(f)?;
            if dist >= -FTINY {
                let (xscan, yscan) = (self.xscan.load(Relaxed), self.yscan.load(Relaxed));
                let ymax = pic.nscans as i64;
                let (lxx, lxy) = pic.resolution.pix2loc_signed(xscan + 1, ymax - 1 - yscan);
                let (lyx, lyy) = pic.resolution.pix2loc_signed(xscan, ymax - yscan);
                let rx = view.ray_with_limit(lxx, lxy);
                let ry = view.ray_with_limit(lyx, lyy);
                if let (Some((_, dx, tx)), Some((_, dy, ty))) = (rx, ry) {
                    if tx >= -FTINY && ty >= -FTINY {
                        let c = (dx - dir0).cross(dy - dir0);
                        size = (c.x * c.x + c.y * c.y + c.z * c.z).sqrt();
                    }
                }
            }
        }
        store(&self.solid_angle_cache, now, f, size);
        Ok(size)
    }
}

/// The value cached for input `f` at pixel count `now`, if any.
fn cached<T: Copy>(cache: &Mutex<Vec<(u64, usize, T)>>, now: u64, f: usize) -> Option<T> {
    let c = cache.lock().unwrap_or_else(|e| e.into_inner());
    c.iter().find(|(p, i, _)| *p == now && *i == f).map(|e| e.2)
}

/// Cache `value` for input `f` at pixel count `now`, dropping stale entries.
fn store<T: Copy>(cache: &Mutex<Vec<(u64, usize, T)>>, now: u64, f: usize, value: T) {
    let mut c = cache.lock().unwrap_or_else(|e| e.into_inner());
    c.retain(|(p, _, _)| *p == now);
    c.push((now, f, value));
}

/// C's `(int)x` on x86-64 (INT_MIN for NaN and values out of range).
fn c_int(x: f64) -> i64 {
    if x.is_nan() || x >= 2147483648.0 || x <= -2147483649.0 {
        i64::from(i32::MIN)
    } else {
        x as i64
    }
}

impl HostFunctions for PixelContext<'_> {
    fn call(&self, index: u16, args: &[f64]) -> Result<f64, DomainError> {
        let (_, func) = FUNCS[index as usize];
        let d = *args.first().ok_or(DomainError)?;
        let Some(f) = self.file_index(d)? else {
            return Ok(self.inputs.len() as f64);
        };
        let pic = &self.inputs[f];
        Ok(match func {
            Func::Exposure(c) => pic.exposure[c] as f64,
            Func::BrightExposure => self.brightness(pic.exposure),
            Func::Aspect => pic.pixel_aspect as f64,
            Func::Colour(c) => self.neighbour(pic, args)[c] as f64,
            Func::Bright => self.brightness(self.neighbour(pic, args)),
            Func::Ray(i) => {
                let (o, dir, dist) = self.ray(f)?;
                match i {
                    0..=2 => o[i],
                    3..=5 => dir[i - 3],
                    _ => dist,
                }
            }
            Func::SolidAngle => self.solid_angle(f)?,
        })
    }
}
