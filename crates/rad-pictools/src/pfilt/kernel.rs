//! pfilt's arithmetic: the brightness of a pixel, the star patterns of bright pixels, the
//! box and Gaussian filters and the Gaussian table, each in the order of floating point
//! operations that Radiance 6.0a's pfilt executes as compiled (gcc -O2 -ffast-math: some
//! products and sums are reassociated and a division by the radius became a product with
//! its reciprocal; the comments say where), so that the pixels come out identical.

use std::f64::consts::PI;

/// Radiance's FTINY.
pub const FTINY: f64 = 1e-6;
/// pf3.c's CHECKRAD: the Gaussian is summed out to this many output pixel radii.
pub const CHECKRAD: f64 = 2.0;
/// pf3.c's RSCA (sqrt(4/PI), rounded as pf3.c writes it).
const RSCA: f64 = 1.13;
/// pf3.c's threshold and radius proximity goals of the -m search.
const TEPS: f64 = 0.2;
const REPS: f64 = 0.1;

/// Brightness weights of R, G, B (Radiance's CIE_rf, CIE_gf, CIE_bf).
const CR: f64 = rad_picture::color::RGB_TO_Y[0];
const CG: f64 = rad_picture::color::RGB_TO_Y[1];
const CB: f64 = rad_picture::color::RGB_TO_Y[2];

/// One RGB (or XYZ) pixel as pfilt holds it (Radiance's COLOR, floats).
pub type Pixel = [f32; 3];

/// A pixel's samples as the filters see them: RGB's 3, or a spectrum's (6.0a's SCOLOR;
/// every operation is per sample, so the filters are the same code for both).
pub trait Samples: Copy + Default + Send + Sync + 'static {
    fn s(&self) -> &[f32];
    fn s_mut(&mut self) -> &mut [f32];
}

impl Samples for Pixel {
    #[inline(always)]
    fn s(&self) -> &[f32] {
        self
    }
    #[inline(always)]
    fn s_mut(&mut self) -> &mut [f32] {
        self
    }
}

impl Samples for super::spectral::Spectrum {
    #[inline(always)]
    fn s(&self) -> &[f32] {
        &self.0
    }
    #[inline(always)]
    fn s_mut(&mut self) -> &mut [f32] {
        &mut self.0
    }
}

/// C's conversion of a double to int as x86-64 does it (cvttsd2si): truncation, and
/// INT_MIN for NaN and for values out of range.
#[inline]
pub fn c_int(v: f64) -> i32 {
    if v.is_nan() || v >= 2147483648.0 || v <= -2147483649.0 {
        i32::MIN
    } else {
        v as i32
    }
}

/// How pfilt measures a pixel's brightness: RGB's luminance weights, XYZ's Y, or a
/// spectrum's samples nearest the RGB peaks (given) with the RGB weights.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Brightness {
    Rgb,
    Xyz,
    Spectral([usize; 3]),
}

impl Brightness {
    /// pfilt's rgb_bright / xyz_bright / spec_bright. 6.0a's compiled `bright()` and
    /// `pbright()` add the red and blue products first, then the green one.
    #[inline]
    pub fn of(self, c: &[f32]) -> f64 {
        match self {
            Brightness::Rgb => rgb_bright([c[0], c[1], c[2]]),
            Brightness::Xyz => c[1] as f64,
            Brightness::Spectral([r, g, b]) => rgb_bright([c[r], c[g], c[b]]),
        }
    }
}

/// Radiance's `bright()` of an RGB colour, summed as 6.0a's pfilt sums it.
#[inline]
pub fn rgb_bright(c: Pixel) -> f64 {
    CG * c[1] as f64 + (CR * c[0] as f64 + CB * c[2] as f64)
}

/// One bright pixel that radiates a star pattern (pf2.c's HOTPIX): its colour, position
/// (stored as C shorts, so they wrap past 32767 as 6.0a's do) and the slope of its
/// diffraction line.
#[derive(Debug, Clone, Copy)]
pub struct HotPixel {
    pub val: Pixel,
    pub x: i16,
    pub y: i16,
    pub slope: f32,
}

/// The slope of a new hot pixel's star point: pf2.c's `tan(PI*(0.5-(irandom(npts)+.5)/npts))`
/// with irandom's `(lrand48()*npts) >> 31`.
pub fn star_slope(rng: &mut rad_cli::rand48::Rand48, npts: i32) -> f32 {
    let r = (rng.lrand48().wrapping_mul(npts as i64)) >> 31;
    let t = (r as f64 + 0.5) / npts as f64;
    ((0.5 - t) * PI).tan() as f32
}

/// pf2.c's pass2scan on one input scanline `y`: add the star points of every hot pixel
/// (`hot` in the order of 6.0a's list, the last found first), then scale by the exposure.
/// `bands` gives the RGB channel of each sample (6.0a's setscolor spreads the RGB
/// colours of the stars and of the exposure over a spectrum's samples).
pub fn expose_scanline<P: Samples>(
    scan: &mut [P],
    y: i32,
    hot: &[HotPixel],
    spread_factor: f64,
    exposure: Pixel,
    bands: &[u8],
) {
    let xres = scan.len() as i32;
    for hp in hot {
        let slope = hp.slope as f64;
        let (hx, hy) = (hp.x as i32, hp.y as i32);
        let dy = (y as i64 - hy as i64) as f64;
        let (xmin, xmax) = if slope > FTINY {
            (
                c_int((dy - 0.5) / slope + hx as f64),
                c_int((dy + 0.5) / slope + hx as f64),
            )
        } else if slope < -FTINY {
            (
                c_int((dy + 0.5) / slope + hx as f64),
                c_int((dy - 0.5) / slope + hx as f64),
            )
        } else if y == hy {
            (0, xres - 1)
        } else {
            continue;
        };
        let xmin = xmin.max(0);
        let xmax = xmax.min(xres - 1);
        let mut x = xmin;
        while x <= xmax {
            star_point(scan[x as usize].s_mut(), x, y, hp, spread_factor, bands);
            x += 1;
        }
    }
    let exposure: Vec<f32> = bands.iter().map(|&b| exposure[b as usize]).collect();
    for p in scan.iter_mut() {
        for (v, e) in p.s_mut().iter_mut().zip(&exposure) {
            *v *= e;
        }
    }
}

/// pf2.c's starpoint: the hot pixel's value, faded with the square of the distance beyond
/// the spread radius.
#[inline]
fn star_point(fcol: &mut [f32], x: i32, y: i32, hp: &HotPixel, spread_factor: f64, bands: &[u8]) {
    let dx = (x as i64 - hp.x as i64) as f64;
    let dy = (y as i64 - hp.y as i64) as f64;
    let d2 = dx * dx + dy * dy;
    if d2 > spread_factor {
        let f = spread_factor / d2;
        if f < FTINY {
            return;
        }
        let val = hp.val.map(|h| (h as f64 * f) as f32);
        for (v, &b) in fcol.iter_mut().zip(bands) {
            *v += val[b as usize];
        }
    } else if d2 > FTINY {
        for (v, &b) in fcol.iter_mut().zip(bands) {
            *v += hp.val[b as usize];
        }
    }
}

/// The geometry both filters share: input and output sizes, their ratios, the search
/// radii, and whether the filter wraps around a 360 degree cylindrical view.
#[derive(Debug, Clone)]
pub struct Geometry {
    pub xres: i32,
    pub yres: i32,
    pub ncols: i32,
    pub nrows: i32,
    pub x_c: f64,
    pub y_r: f64,
    pub xbrad: i32,
    pub ybrad: i32,
    pub xrad: i32,
    pub yrad: i32,
    pub wrap: bool,
}

impl Geometry {
    /// The input pixel `x` of a scanline, wrapped when the filter wraps; None when it
    /// falls outside and the filter does not wrap.
    #[inline]
    fn column(&self, x: i64) -> Option<usize> {
        wrapped_index(x, self.xres as i64, self.wrap)
    }

    /// The output pixel `c` of a scanline, wrapped as [`Geometry::column`] wraps.
    #[inline]
    fn out_column(&self, c: i64) -> Option<usize> {
        wrapped_index(c, self.ncols as i64, self.wrap)
    }

    /// The input pixels of rows `y0 ..= y1` and columns `x0 ..= x1`, as pf3.c's dobox,
    /// dogauss and dothresh walk them: rows above the picture are skipped and the first
    /// row below it ends the walk; `row(y)` may skip a row, end the walk, or give what
    /// `pixel` needs of it; columns wrap as [`Geometry::column`] says (or are skipped);
    /// `pixel(state, x, column)` may end its row ([`Step::Stop`]).
    #[inline(always)]
    fn walk<R>(
        &self,
        (y0, y1): (i64, i64),
        (x0, x1): (i64, i64),
        mut row: impl FnMut(i64) -> Step<R>,
        mut pixel: impl FnMut(&R, i64, usize) -> Step<()>,
    ) {
        let mut y = y0;
        while y <= y1 {
            if y < 0 {
                y += 1;
                continue;
            }
            if y >= self.yres as i64 {
                break;
            }
            let state = match row(y) {
                Step::Skip => {
                    y += 1;
                    continue;
                }
                Step::Stop => break,
                Step::Take(state) => state,
            };
            let mut x = x0;
            while x <= x1 {
                if let Some(col) = self.column(x) {
                    if let Step::Stop = pixel(&state, x, col) {
                        break;
                    }
                }
                x += 1;
            }
            y += 1;
        }
    }

    /// The input pixels under output pixel (`c`, `r`), centred on input (`xcent`,
    /// `ycent`): pf3.c's box of dobox and dothresh, the pixels whose centre offset
    /// from the output pixel's, in output pixels, is in [-0.5, 0.5) on both axes.
    /// `row(y)` gives what `pixel` needs of input scanline `y`.
    #[inline(always)]
    fn walk_box<R>(
        &self,
        (xcent, ycent): (i64, i64),
        (c, r): (i32, i32),
        mut row: impl FnMut(i64) -> R,
        mut pixel: impl FnMut(&R, i64, usize),
    ) {
        let y_off = -0.5 - r as f64;
        let x_off = -0.5 - c as f64;
        // 6.0a: `y_r*y - (r+.5)` computed as y*y_r + (-0.5-r), the same number
        let offset = |v: i64, scale: f64, off: f64, cent: i64| {
            let d = if scale < 1.0 {
                v as f64 * scale + off
            } else {
                (v - cent) as f64
            };
            if d < -0.5 {
                Step::Skip
            } else if d >= 0.5 {
                Step::Stop
            } else {
                Step::Take(())
            }
        };
        self.walk(
            (ycent + 1 - self.ybrad as i64, ycent + self.ybrad as i64),
            (xcent + 1 - self.xbrad as i64, xcent + self.xbrad as i64),
            |y| match offset(y, self.y_r, y_off, ycent) {
                Step::Take(()) => Step::Take(row(y)),
                Step::Skip => Step::Skip,
                Step::Stop => Step::Stop,
            },
            |state, x, col| {
                let step = offset(x, self.x_c, x_off, xcent);
                if let Step::Take(()) = step {
                    pixel(state, x, col);
                }
                step
            },
        );
    }

    /// pf3.c's dobox: the mean of the input pixels under output pixel (`c`, `r`), centred
    /// on input (`xcent`, `ycent`). `row(y)` gives input scanline `y`.
    pub fn box_filter<'a, P: Samples>(
        &self,
        row: &impl Fn(i64) -> &'a [P],
        xcent: i32,
        ycent: i32,
        c: i32,
        r: i32,
    ) -> P {
        let mut wsum = 0i64;
        let mut csum = P::default();
        self.walk_box((xcent as i64, ycent as i64), (c, r), row, |scan, _, col| {
            wsum += 1;
            for (a, &v) in csum.s_mut().iter_mut().zip(scan[col].s()) {
                *a += v;
            }
        });
        if wsum > 1 {
            let f = (1.0 / wsum as f64) as f32;
            for v in csum.s_mut() {
                *v *= f;
            }
        }
        csum
    }
}

/// Index `x` of a row of `res` pixels, brought in by one row's width when `wrap` (None
/// outside the row otherwise).
#[inline]
fn wrapped_index(x: i64, res: i64, wrap: bool) -> Option<usize> {
    let offs = if x < 0 {
        res
    } else if x >= res {
        -res
    } else {
        0
    };
    if offs != 0 && !wrap {
        return None;
    }
    // a window wider than the picture wraps more than once (6.0a reads outside its
    // scanline there)
    Some((x + offs).rem_euclid(res) as usize)
}

/// What a window walk does with a row or a pixel: pass it by, stop (the rest of the
/// row, or the walk), or take it (with what is known of it).
enum Step<T> {
    Skip,
    Stop,
    Take(T),
}

/// The Gaussian filter (pfilt -r) and its table (pf3.c's initmask and lookgauss).
#[derive(Debug, Clone)]
pub struct Gaussian {
    pub rad: f64,
    /// 1/rad: 6.0a's compiled dogauss multiplies the x offsets by it instead of dividing.
    inv_rad: f64,
    pub table: Vec<f32>,
}

impl Gaussian {
    /// pf3.c's initmask: exp(-x/20) tabulated in steps of 1/20 of the squared distance,
    /// flat inside the output pixel; with `normalise` (the -m threshold filter) scaled by
    /// the filter's integral.
    pub fn new(rad: f64, x_c: f64, y_r: f64, normalise: bool) -> Gaussian {
        let size = c_int(CHECKRAD * CHECKRAD * 444.0).max(1) as usize;
        let mut table = vec![0f32; size];
        let xy = y_r * x_c;
        let rr = rad * rad;
        let d = xy * 0.25 / rr;
        let e0 = (-d).exp();
        table[0] = e0 as f32;
        for x in 1..size {
            table[x] = if d < x as f64 * 0.05 || d.is_nan() {
                ((-(x as i64)) as f64 * 0.05).exp() as f32
            } else {
                table[0]
            };
        }
        if normalise {
            // the integral: the plateau, then rings of width 0.1 (6.0a multiplies the
            // ring's exp() by its radius first, then by 0.2*PI)
            let mut n = PI * d * e0;
            let limit = CHECKRAD * RSCA;
            let mut r = d.sqrt() + 0.05;
            while limit >= r {
                let t = (-(r * r)).exp() * r;
                r += 0.1;
                n += t * 0.6283185307179586;
            }
            let n = xy / (rr * n);
            for v in &mut table {
                *v = (*v as f64 * n) as f32;
            }
        }
        Gaussian {
            rad,
            inv_rad: 1.0 / rad,
            table,
        }
    }

    /// pf3.c's lookgauss of a squared distance. 6.0a reads past the end of its table for
    /// distances beyond about 9.4 radii (only with radii far below the output pixel);
    /// there the Gaussian is below 1e-38 and we take 0.
    #[inline]
    pub fn look(&self, d2: f64) -> f32 {
        let i = c_int(d2 * 20.0 + 0.5);
        if i < 0 {
            return 0.0;
        }
        self.table.get(i as usize).copied().unwrap_or(0.0)
    }

    /// pf3.c's dogauss: the Gaussian-weighted mean of the input pixels around output
    /// pixel (`c`, `r`).
    pub fn filter<'a, P: Samples>(
        &self,
        g: &Geometry,
        row: &impl Fn(i64) -> &'a [P],
        xcent: i32,
        ycent: i32,
        c: i32,
        r: i32,
    ) -> P {
        let mut wsum = FTINY;
        let mut csum = P::default();
        let (xcent, ycent) = (xcent as i64, ycent as i64);
        let y_off = -0.5 - r as f64;
        let x_off = -0.5 - c as f64;
        g.walk(
            (ycent - g.yrad as i64, ycent + g.yrad as i64),
            (xcent - g.xrad as i64, xcent + g.xrad as i64),
            |y| {
                let dy = (g.y_r * (y as f64 + 0.5) + y_off) / self.rad;
                Step::Take((dy * dy, row(y)))
            },
            |&(dy2, scan), x, col| {
                let dx = ((x as f64 + 0.5) * g.x_c + x_off) * self.inv_rad;
                let w = self.look(dx * dx + dy2);
                wsum += w as f64;
                for (a, &v) in csum.s_mut().iter_mut().zip(scan[col].s()) {
                    *a += v * w;
                }
                Step::Take(())
            },
        );
        let f = (1.0 / wsum) as f32;
        for v in csum.s_mut() {
            *v *= f;
        }
        csum
    }
}

/// The -m threshold filter's state (pf3.c's dothresh, pickfilt and sumans): ring sums of
/// the box-filtered output brightness around the output pixel, and the weights of one
/// input pixel's spread.
pub struct Threshold {
    pub thresh: f64,
    pub orad: i32,
    ring_index: Vec<i16>,
    ring_sum: Vec<f32>,
    ring_weight: Vec<i16>,
    weights: Vec<f32>,
}

impl Threshold {
    pub fn new(thresh: f64, orad: i32) -> Threshold {
        let o = orad.max(0) as usize;
        let mut ring_index = vec![-1i16; 2 * o * o + 1];
        for (x, v) in ring_index.iter_mut().enumerate().take(o * o + 1) {
            *v = ((x as f64).sqrt()) as i32 as i16;
        }
        Threshold {
            thresh,
            orad,
            ring_index,
            ring_sum: vec![0.0; o + 1],
            ring_weight: vec![0; o + 1],
            weights: vec![0.0; (2 * o + 1) * (2 * o + 1)],
        }
    }

    /// pf3.c's dothresh for output pixel (`ccent`, `rcent`): spread each input pixel
    /// under it over the output window `out` (rows `rcent-orad ..= rcent+orad`, `out(r)`
    /// giving row r) with a radius that keeps its share at most `thresh`.
    #[allow(clippy::too_many_arguments)]
    pub fn filter<'a, P: Samples>(
        &mut self,
        g: &Geometry,
        gauss: &Gaussian,
        bright: Brightness,
        row: &impl Fn(i64) -> &'a [P],
        grey: &[Vec<f32>],
        out: &mut [Vec<P>],
        xcent: i32,
        ycent: i32,
        ccent: i32,
        rcent: i32,
    ) {
        let orad = self.orad as i64;
        self.ring_sum.iter_mut().for_each(|v| *v = 0.0);
        self.ring_weight.iter_mut().for_each(|v| *v = 0);
        let nrows = g.nrows as i64;
        let (ccent, rcent) = (ccent as i64, rcent as i64);
        for r in -orad..=orad {
            if rcent + r < 0 {
                continue;
            }
            if rcent + r >= nrows {
                break;
            }
            let gscan = &grey[(rcent + r).rem_euclid(grey.len() as i64) as usize];
            for c in -orad..=orad {
                let Some(col) = g.out_column(ccent + c) else {
                    continue;
                };
                let k = self.ring_index[(c * c + r * r) as usize];
                if k < 0 {
                    continue;
                }
                self.ring_sum[k as usize] += gscan[col];
                self.ring_weight[k as usize] += 1;
            }
        }
        g.walk_box(
            (xcent as i64, ycent as i64),
            (ccent as i32, rcent as i32),
            |y| (y, row(y)),
            |&(y, scan), x, col| {
                let pval = scan[col];
                let m = self.pick_filter(gauss, bright.of(pval.s()));
                self.spread(g, gauss, pval, x, y, rcent, ccent, m, out);
            },
        );
    }

    /// pf3.c's pickfilt: the radius multiplier m for an input pixel of brightness `p0`.
    fn pick_filter(&self, gauss: &Gaussian, p0: f64) -> f64 {
        let rad = gauss.rad;
        let orad = self.orad;
        let thresh = self.thresh;
        let g0 = gauss.table[0] as f64;
        let mut m = 1.0f64;
        let mut limit = [1.0, orad as f64 / rad / CHECKRAD];
        let mut ilimit = (4.0 / TEPS) as i32;
        loop {
            let mut i = c_int(RSCA * CHECKRAD * rad * m + 0.5);
            if i > orad {
                i = orad;
            }
            let (mut avg, mut wsum) = (0.0f64, 0.0f64);
            while i > 0 {
                i -= 1;
                let t = (i as f64 + 0.5) / (m * rad);
                let t = gauss.look(t * t) as f64;
                avg += t * self.ring_sum[i as usize] as f64;
                wsum += t * self.ring_weight[i as usize] as f64;
            }
            if avg < 1e-20 {
                return 1.0;
            }
            avg /= wsum;
            let denom = m * m / g0 - p0 / avg;
            if denom <= FTINY {
                if m >= limit[1] - REPS {
                    break;
                }
                m = limit[1];
                ilimit -= 1;
                if ilimit <= 0 {
                    break;
                }
                continue;
            }
            let num = (p0 / avg - 1.0).abs();
            let t = num / denom;
            if t <= thresh {
                if m <= limit[0] + REPS || (thresh - t) / thresh <= TEPS {
                    break;
                }
            } else if m >= limit[1] - REPS || (t - thresh) / thresh <= TEPS {
                break;
            }
            let previous = m;
            m = (g0 * (num / thresh + p0 / avg)).sqrt();
            if m < previous {
                if m <= limit[0] + FTINY {
                    m = 0.5 * (limit[0] + previous);
                }
                limit[1] = previous;
            } else {
                if m >= limit[1] - FTINY {
                    m = 0.5 * (limit[1] + previous);
                }
                limit[0] = previous;
            }
            ilimit -= 1;
            if ilimit <= 0 {
                break;
            }
        }
        m
    }

    /// pf3.c's sumans: add input pixel (`px`, `py`) of value `pval` to the output pixels
    /// around (`ccent`, `rcent`) with a Gaussian of radius m*rad, normalised over them.
    #[allow(clippy::too_many_arguments)]
    fn spread<P: Samples>(
        &mut self,
        g: &Geometry,
        gauss: &Gaussian,
        pval: P,
        px: i64,
        py: i64,
        rcent: i64,
        ccent: i64,
        m: f64,
        out: &mut [Vec<P>],
    ) {
        let rad = gauss.rad;
        let (ncols, nrows) = (g.ncols as i64, g.nrows as i64);
        let pc = g.x_c * (px as f64 + 0.5);
        let pr = g.y_r * (py as f64 + 0.5);
        let mut ksiz = c_int(CHECKRAD * m * rad + 1.0) as i64;
        if ksiz > self.orad as i64 {
            ksiz = self.orad as i64;
        }
        let mut norm = 0.0f64;
        let mut i = 0;
        for r in rcent - ksiz..=rcent + ksiz {
            if r < 0 {
                continue;
            }
            if r >= nrows {
                break;
            }
            let dy2 = (pr - (r as f64 + 0.5)) / (m * rad);
            let dy2 = dy2 * dy2;
            for c in ccent - ksiz..=ccent + ksiz {
                if !g.wrap {
                    if c < 0 {
                        continue;
                    }
                    if c >= ncols {
                        break;
                    }
                }
                let dx = (pc - (c as f64 + 0.5)) / (m * rad);
                let w = gauss.look(dx * dx + dy2);
                if let Some(slot) = self.weights.get_mut(i) {
                    *slot = w;
                }
                i += 1;
                norm += w as f64;
            }
        }
        let mut norm = 1.0 / norm;
        if g.x_c < 1.0 {
            norm *= g.x_c;
        }
        if g.y_r < 1.0 {
            norm *= g.y_r;
        }
        let mut i = 0;
        for r in rcent - ksiz..=rcent + ksiz {
            if r < 0 {
                continue;
            }
            if r >= nrows {
                break;
            }
            let nout = out.len() as i64;
            let scan = &mut out[r.rem_euclid(nout) as usize];
            for c in ccent - ksiz..=ccent + ksiz {
                let Some(col) = g.out_column(c) else {
                    continue;
                };
                let w = self.weights.get(i).copied().unwrap_or(0.0);
                i += 1;
                let f = (norm * w as f64) as f32;
                for (d, &v) in scan[col].s_mut().iter_mut().zip(pval.s()) {
                    *d += v * f;
                }
            }
        }
    }
}
