//! One strip's sampling and interpolation (rpict pixvalue, fillscanline, fillscanbar):
//! the jittered view rays, the -pt difference test (bigdiff and its quick SSE2 form),
//! the recursive subdivision and linear interpolation between samples.

use super::frame::{Bars, BaseSamples, BoundaryRow, Rgbf};
use super::*;

/// rpict's bigdiff(): some component differs by more than `md` relatively (all six
/// tests made, without branches: the same answer as stopping at the first).
#[inline]
pub(super) fn bigdiff(c1: &Rgbf, c2: &Rgbf, md: f64) -> bool {
    // Equal colours of no negative component never differ (0 > md * b fails for
    // b >= 0): the common case of a uniform surface or the black outside a fisheye.
    if c1 == c2 && c1.iter().all(|&v| v >= 0.0) {
        return false;
    }
    let test = |i: usize| {
        let (a, b) = (c1[i] as f64, c2[i] as f64);
        (a - b > md * b) | (b - a > md * a)
    };
    test(0) | test(1) | test(2)
}

/// A conservative single-precision form of [`bigdiff`] for four columns at once:
/// where it finds two colours close, bigdiff finds them close too, so the pixels
/// interpolated on its word are rpict's. Two components are close when the smaller
/// lies in [2^-100, 2^99] and |a - b| (rounded to f32) is at most md' * min(a, b),
/// md' = md (1 - 2^-18) rounded to f32, for 2^-20 <= md <= 1 (so the larger is at
/// most twice the smaller: no overflow, and every product is a normal number). The
/// f32 roundings (each under 2^-24 relative) then leave |a - b| < md min(a, b)
/// (1 - 2^-19), which bigdiff's double-precision tests (2^-53) cannot turn into a
/// difference. Colours it cannot judge (zeros, negatives, NaN) go to bigdiff itself.
#[derive(Clone, Copy)]
pub(super) struct QuietTest {
    pub(super) mdp: Option<f32>,
}

impl QuietTest {
    pub(super) fn new(md: f64) -> QuietTest {
        let ok = (2f64.powi(-20)..=1.0).contains(&md);
        QuietTest {
            mdp: ok.then(|| (md * (1.0 - 2f64.powi(-18))) as f32),
        }
    }

    /// Whether the colours `a` and `b` are certainly close (bigdiff false); false
    /// where the test cannot tell or is not available.
    #[inline(always)]
    pub(super) fn pair(&self, a: &Rgbf, b: &Rgbf) -> bool {
        match self.mdp {
            // SAFETY: SSE2 is part of every x86_64 target (its baseline).
            #[cfg(target_arch = "x86_64")]
            Some(mdp) => unsafe { quiet_pair_sse2(mdp, a, b) },
            _ => false,
        }
    }

    /// A bar of three rows over four columns (fillscanbar at -ps 4), its bottom `c0`
    /// and top `c3` rows given, without forced samples: the number of leading columns
    /// whose two midpoints fill_short would interpolate, their interpolations (as
    /// fill_midpoint makes them) in `v1` and `v2`; the other columns of `v1` and `v2`
    /// are left to be overwritten. 0 where the test is not available.
    #[inline]
    pub(super) fn bar3_columns(
        &self,
        c0: &[Rgbf],
        c3: &[Rgbf],
        v1: &mut [Rgbf],
        v2: &mut [Rgbf],
    ) -> usize {
        let Some(mdp) = self.mdp else { return 0 };
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: SSE2 is part of every x86_64 target (its baseline).
            unsafe { bar3_columns_sse2(mdp, c0, c3, v1, v2) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = (mdp, c0, c3, v1, v2);
            0
        }
    }
}

/// [`QuietTest::pair`] with SSE2: the three components in three lanes (the fourth
/// holds 1 in both, which is close).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "sse2")]
#[inline]
pub(super) fn quiet_pair_sse2(mdp: f32, a: &Rgbf, b: &Rgbf) -> bool {
    use std::arch::x86_64::*;
    let x = _mm_set_ps(1.0, a[2], a[1], a[0]);
    let y = _mm_set_ps(1.0, b[2], b[1], b[0]);
    let mn = _mm_min_ps(x, y);
    let in_range = _mm_and_ps(
        _mm_cmpge_ps(mn, _mm_set1_ps(2f32.powi(-100))),
        _mm_cmple_ps(mn, _mm_set1_ps(2f32.powi(99))),
    );
    let diff = _mm_and_ps(
        _mm_sub_ps(x, y),
        _mm_castsi128_ps(_mm_set1_epi32(0x7fff_ffff)),
    );
    let near = _mm_cmple_ps(diff, _mm_mul_ps(_mm_set1_ps(mdp), mn));
    _mm_movemask_ps(_mm_and_ps(in_range, near)) == 0xf
}

/// [`QuietTest::bar3_columns`] with SSE2: four pixels' components in the lanes of
/// three vectors, the interpolations in the same single-precision operations as
/// fill_midpoint (a product each, then the sum: no fused multiply-add).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "sse2")]
pub(super) fn bar3_columns_sse2(
    mdp: f32,
    c0: &[Rgbf],
    c3: &[Rgbf],
    v1: &mut [Rgbf],
    v2: &mut [Rgbf],
) -> usize {
    use std::arch::x86_64::*;
    let (Ok(c0), Ok(c3), Ok(v1), Ok(v2)) = (
        <&[Rgbf; 4]>::try_from(c0),
        <&[Rgbf; 4]>::try_from(c3),
        <&mut [Rgbf; 4]>::try_from(v1),
        <&mut [Rgbf; 4]>::try_from(v2),
    ) else {
        return 0;
    };
    // The tests and interpolations go component by component, so the pixels stay as
    // they lie in memory: 12 floats in three vectors (r0 g0 b0 r1 | g1 b1 r2 g2 |
    // b2 r3 g3 b3), only the verdict gathered per pixel.
    let load = |p: &[Rgbf; 4]| -> [__m128; 3] {
        let f = p.as_flattened();
        // SAFETY: `f` holds 12 floats, read as three groups of four.
        unsafe {
            [
                _mm_loadu_ps(f.as_ptr()),
                _mm_loadu_ps(f.as_ptr().add(4)),
                _mm_loadu_ps(f.as_ptr().add(8)),
            ]
        }
    };
    let lo = _mm_set1_ps(2f32.powi(-100));
    let hi = _mm_set1_ps(2f32.powi(99));
    let md = _mm_set1_ps(mdp);
    let abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fff_ffff));
    // Bit k: pixel k's components all close to `b`'s.
    let close = |a: &[__m128; 3], b: &[__m128; 3]| {
        let mut bits = 0u32;
        for k in 0..3 {
            let (x, y) = (a[k], b[k]);
            let mn = _mm_min_ps(x, y);
            let in_range = _mm_and_ps(_mm_cmpge_ps(mn, lo), _mm_cmple_ps(mn, hi));
            let diff = _mm_and_ps(_mm_sub_ps(x, y), abs_mask);
            let near = _mm_cmple_ps(diff, _mm_mul_ps(md, mn));
            bits |= (_mm_movemask_ps(_mm_and_ps(in_range, near)) as u32) << (4 * k);
        }
        // Component bits 3k, 3k + 1, 3k + 2 are pixel k's.
        let all = bits & (bits >> 1) & (bits >> 2);
        (all & 1) | ((all >> 2) & 2) | ((all >> 4) & 4) | ((all >> 6) & 8)
    };
    let lerp = |end: &[__m128; 3], start: &[__m128; 3], len: usize| {
        let ratio = SPAN_RATIO[len];
        let (r, q) = (_mm_set1_ps(ratio as f32), _mm_set1_ps((1.0 - ratio) as f32));
        [0, 1, 2].map(|k| _mm_add_ps(_mm_mul_ps(end[k], r), _mm_mul_ps(start[k], q)))
    };
    let (a0, a3) = (load(c0), load(c3));
    let m1 = close(&a0, &a3);
    let a1 = lerp(&a3, &a0, 3);
    let m2 = close(&a1, &a3);
    let a2 = lerp(&a3, &a1, 2);
    let store = |v: &[__m128; 3], out: &mut [Rgbf; 4]| {
        let f = out.as_flattened_mut();
        // SAFETY: `f` holds 12 floats, written as three groups of four.
        unsafe {
            _mm_storeu_ps(f.as_mut_ptr(), v[0]);
            _mm_storeu_ps(f.as_mut_ptr().add(4), v[1]);
            _mm_storeu_ps(f.as_mut_ptr().add(8), v[2]);
        }
    };
    store(&a1, v1);
    store(&a2, v2);
    (m1 & m2).trailing_ones().min(4) as usize
}

/// One strip's rendering state: its tracer and its rows.
pub(super) struct Strip<'f, 'r> {
    pub(super) frame: &'f Frame<'r>,
    pub(super) t: Tracer<'r>,
    /// The frame's -pt as a quick test of colours certainly not different.
    pub(super) quiet: QuietTest,
}

impl Strip<'_, '_> {
    /// rpict pixvalue(): trace the (jittered) view ray through pixel (x, y).
    #[inline(never)]
    pub(super) fn pixvalue(&mut self, x: i64, y: i64) -> (Rgbf, f32) {
        let f = self.frame;
        let seed = mix(f.seed, (y as u64) * (f.hres as u64) + x as u64);
        let mut rng = SampleRng::new(seed);
        let hpos = (x as f64 + 0.5 + f.dstrpix * (0.5 - rng.next())) / f.hres as f64;
        let vpos = (y as f64 + 0.5 + f.dstrpix * (0.5 - rng.next())) / f.vres as f64;
        let Some((mut org, mut dir, mut rmax)) = f.view.ray_with_limit(hpos, vpos) else {
            return ([0.0; 3], 0.0);
        };
        if f.mblur > FTINY {
            // rpict -pm: a random point in time between the previous view's ray through
            // the same image position and this view's.
            if let Some((lorg, ldir, lmax)) = f
                .last_view
                .as_ref()
                .and_then(|lv| lv.ray_with_limit(hpos, vpos))
            {
                let d = f.mblur * (0.5 - rng.next());
                rmax = (1.0 - d) * rmax + d * lmax;
                org = org * (1.0 - d) + lorg * d;
                dir = dir * (1.0 - d) + ldir * d;
                let l = dir.length();
                if l == 0.0 {
                    return ([0.0; 3], 0.0);
                }
                dir /= l;
            }
        }
        if f.dblur > FTINY && matches!(f.view.vtype, ViewType::Perspective | ViewType::Parallel) {
            // jitteraperture(): a random point on the aperture disk, aimed at the focus
            // at the view distance.
            let (dx, dy) = crate::ambient::square_to_disk(rng.next(), rng.next());
            let dx = dx * 0.5 * f.dblur / f.view.hn2.sqrt();
            let dy = dy * 0.5 * f.dblur / f.view.vn2.sqrt();
            let adj = if f.view.vtype == ViewType::Perspective {
                1.0 / dir.dot(f.view.vd)
            } else {
                1.0
            };
            let vc = f.view.vp + dir * (adj * f.view.vdist);
            org += f.view.hvec * dx + f.view.vvec * dy;
            let d = vc - org;
            let l = d.length();
            if l == 0.0 {
                return ([0.0; 3], 0.0);
            }
            dir = d / l;
        }
        if f.ren.ambient.keeps_path_state() {
            // 6.0a's rpict fills the cache in scan order, top row first, left to right.
            let order = f.order_base + ((f.vres - 1 - y) * f.hres + x) as u64;
            AmbientEngine::begin_path_at(&mut self.t, seed, order);
        } else {
            AmbientEngine::seed_path_rng(&mut self.t, seed);
        }
        let mut r = f.ren.primary_ray(org, dir, rmax);
        let c = self.t.trace_primary(&mut r);
        ([c.x as f32, c.y as f32, c.z as f32], r.distance() as f32)
    }

    /// rpict fillsample(): fill the points between `line[0]` and `line[len]` along x
    /// (`xlen` > 0) or y, sampling where they differ and interpolating elsewhere;
    /// returns the number of samples taken. `Z`: distances are kept in `z` (rpict -z),
    /// which is otherwise empty and never touched.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(super) fn fillsample<const Z: bool>(
        &mut self,
        line: &mut [Rgbf],
        z: &mut [f32],
        x: i64,
        y: i64,
        xlen: i64,
        ylen: i64,
        b: i64,
    ) -> i64 {
        let len = if xlen > 0 { xlen } else { ylen };
        match len {
            ..=1 => 0,
            2 | 3 => self.fill_short::<Z>(line, z, x, y, xlen, ylen, b),
            _ => self.fill_span::<Z>(line, z, x, y, xlen, ylen, b),
        }
    }

    /// fillsample over a span longer than 1: its midpoint, then its halves (those
    /// of length 1 have nothing inside).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn fill_span<const Z: bool>(
        &mut self,
        line: &mut [Rgbf],
        z: &mut [f32],
        x: i64,
        y: i64,
        xlen: i64,
        ylen: i64,
        b: i64,
    ) -> i64 {
        let len = if xlen > 0 { xlen } else { ylen };
        let h = (len >> 1) as usize;
        let mut ncut = self.fill_midpoint::<Z>(line, z, x, y, xlen, ylen, b);
        let (hx, hy) = (xlen >> 1, ylen >> 1);
        let zl = if Z { &mut z[..=h] } else { &mut [][..] };
        ncut += self.fillsample::<Z>(&mut line[..=h], zl, x, y, hx, hy, (b - 1) / 2);
        let zr = if Z { &mut z[h..] } else { &mut [][..] };
        ncut += self.fillsample::<Z>(
            &mut line[h..],
            zr,
            x + hx,
            y + hy,
            xlen - hx,
            ylen - hy,
            b / 2,
        );
        ncut
    }

    /// fill_span for spans of 2 and 3, without calls: the midpoint and, for 3, the
    /// midpoint of the second half (the first half is of length 1).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn fill_short<const Z: bool>(
        &mut self,
        line: &mut [Rgbf],
        z: &mut [f32],
        x: i64,
        y: i64,
        xlen: i64,
        ylen: i64,
        b: i64,
    ) -> i64 {
        let mut ncut = self.fill_midpoint::<Z>(line, z, x, y, xlen, ylen, b);
        if xlen == 3 || ylen == 3 {
            let zr = if Z { &mut z[1..] } else { &mut [][..] };
            let (hx, hy) = (xlen >> 1, ylen >> 1);
            ncut += self.fill_midpoint::<Z>(
                &mut line[1..],
                zr,
                x + hx,
                y + hy,
                xlen - hx,
                ylen - hy,
                b / 2,
            );
        }
        ncut
    }

    /// The midpoint of a span (fillsample's own step): sampled when forced (`b` > 0)
    /// or when the ends differ, else interpolated; 1 if sampled.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn fill_midpoint<const Z: bool>(
        &mut self,
        line: &mut [Rgbf],
        z: &mut [f32],
        x: i64,
        y: i64,
        xlen: i64,
        ylen: i64,
        b: i64,
    ) -> i64 {
        let len = if xlen > 0 { xlen } else { ylen };
        let l = len as usize;
        let h = l >> 1;
        let maxdiff = self.frame.maxdiff;
        let zdiff = Z && 2.0 * (z[0] - z[l]).abs() as f64 > maxdiff * (z[0] + z[l]) as f64;
        let (c0, cl) = (line[0], line[l]);
        if b > 0 || zdiff || (!self.quiet.pair(&c0, &cl) && bigdiff(&c0, &cl, maxdiff)) {
            let (c, d) = self.pixvalue(x + (xlen >> 1), y + (ylen >> 1));
            line[h] = c;
            if Z {
                z[h] = d;
            }
            1
        } else {
            // h / len, looked up for the short spans rpict's sampling makes (the same
            // f64 quotient, without a division per interpolated pixel).
            let ratio = if l < SPAN_RATIO.len() {
                SPAN_RATIO[l]
            } else {
                h as f64 / len as f64
            };
            let (r, q) = (ratio as f32, (1.0 - ratio) as f32);
            line[h] = [
                cl[0] * r + c0[0] * q,
                cl[1] * r + c0[1] * q,
                cl[2] * r + c0[2] * q,
            ];
            if Z {
                z[h] = (z[l] as f64 * ratio + z[0] as f64 * (1.0 - ratio)) as f32;
            }
            0
        }
    }

    /// The base samples fillscanline takes of row `y` (pixel 0, then every `xstep`
    /// from the zig-zag start, the last at the row's end), in its order, into `out`.
    pub(super) fn base_samples(&mut self, out: &mut BaseSamples, y: i64, odd: bool, xstep0: i64) {
        let xres = self.frame.hres;
        let mut xstep = xstep0;
        out.clear();
        out.reserve((xres / xstep0.max(1) + 3) as usize);
        out.push(self.pixvalue(0, y));
        let mut i = if odd { xstep } else { xstep / 2 };
        while i < xres - 1 + xstep {
            if i >= xres {
                xstep += xres - 1 - i;
                i = xres - 1;
            }
            out.push(self.pixvalue(i, y));
            i += xstep;
        }
    }

    /// rpict fillscanline(): base samples of row `y` with zig-zag quincunx starts.
    /// `base`: the base samples already traced ([`Strip::base_samples`]), else traced here.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn fillscanline<const Z: bool>(
        &mut self,
        scan: &mut [Rgbf],
        z: &mut [f32],
        sd: &mut Option<Vec<i64>>,
        nc: &mut u64,
        y: i64,
        xstep0: i64,
        base: Option<&[(Rgbf, f32)]>,
    ) {
        let xres = self.frame.hres;
        let mut xstep = xstep0;
        let mut bl = xstep;
        let mut b = xstep;
        let mut nbase = 0usize;
        let mut base_value = |st: &mut Self, x: i64| match base {
            Some(v) => {
                nbase += 1;
                v[nbase - 1]
            }
            None => st.pixvalue(x, y),
        };
        let (c, d) = base_value(self, 0);
        scan[0] = c;
        if Z {
            z[0] = d;
        }
        *nc += 1;
        let odd = *nc & 1 == 1;
        let mut k = 0usize;
        let mut i = if odd { xstep } else { xstep / 2 };
        while i < xres - 1 + xstep {
            if i >= xres {
                xstep += xres - 1 - i;
                i = xres - 1;
            }
            let (c, d) = base_value(self, i);
            scan[i as usize] = c;
            if Z {
                z[i as usize] = d;
            }
            if let Some(s) = sd.as_ref() {
                b = s[k].max(s[k + 1]);
            }
            b = if i <= xstep {
                self.fillsample::<Z>(&mut scan[..], &mut z[..], 0, y, i, 0, b / 2)
            } else {
                let s0 = (i - xstep) as usize;
                let zs = if Z { &mut z[s0..] } else { &mut [][..] };
                self.fillsample::<Z>(&mut scan[s0..], zs, i - xstep, y, xstep, 0, b / 2)
            };
            if let Some(s) = sd.as_mut() {
                s[k] = if odd { bl } else { b };
                k += 1;
            }
            bl = b;
            i += xstep;
        }
        if let Some(s) = sd.as_mut() {
            if odd {
                s[k] = bl;
            }
        }
    }

    /// rpict fillscanbar(): fill the rows between `bar[0]` (row y) and `bar[ysize]`.
    pub(super) fn fillscanbar<const Z: bool>(
        &mut self,
        bar: &mut [Vec<Rgbf>],
        zbar: &mut [Vec<f32>],
        y: i64,
        ysize: i64,
    ) {
        let xres = self.frame.hres as usize;
        let ys = ysize as usize;
        let mut vline = [[0f32; 3]; MAXDIV as usize + 1];
        let mut zline = [0f32; MAXDIV as usize + 1];
        let zlen = if Z { ys + 1 } else { 0 };
        let mut b = ysize;
        if !Z && ys == 3 {
            // rpict's default -ps 4 (bars of 3 rows), without distances: the same
            // steps over the bar's rows as slices (no row lookups per pixel).
            if let [r0, r1, r2, r3, ..] = bar {
                let (r0, r1, r2, r3) = (&r0[..xres], &mut r1[..xres], &mut r2[..xres], &r3[..xres]);
                let quiet = self.quiet;
                let mut i = 0;
                while i < xres {
                    if b / 2 == 0 && i + 4 <= xres {
                        // Four columns at once where neither midpoint is forced: those
                        // whose midpoints certainly do not differ are interpolated.
                        let (c0, c3) = (&r0[i..i + 4], &r3[i..i + 4]);
                        let (v1, v2) = (&mut r1[i..i + 4], &mut r2[i..i + 4]);
                        let n = quiet.bar3_columns(c0, c3, v1, v2);
                        if n > 0 {
                            b = 0;
                            i += n;
                            continue;
                        }
                    }
                    let mut v = [r0[i], [0f32; 3], [0f32; 3], r3[i]];
                    b = self.fill_short::<false>(&mut v, &mut [], i as i64, y, 0, ysize, b / 2);
                    r1[i] = v[1];
                    r2[i] = v[2];
                    i += 1;
                }
                return;
            }
        }
        for i in 0..xres {
            vline[0] = bar[0][i];
            vline[ys] = bar[ys][i];
            if Z {
                zline[0] = zbar[0][i];
                zline[ys] = zbar[ys][i];
            }
            // rpict's usual bar of 2 or 3 rows (-ps 2 to 4) without a call per column.
            b = if ys == 2 || ys == 3 {
                self.fill_short::<Z>(
                    &mut vline[..=ys],
                    &mut zline[..zlen],
                    i as i64,
                    y,
                    0,
                    ysize,
                    b / 2,
                )
            } else {
                self.fillsample::<Z>(
                    &mut vline[..=ys],
                    &mut zline[..zlen],
                    i as i64,
                    y,
                    0,
                    ysize,
                    b / 2,
                )
            };
            for j in 1..ys {
                bar[j][i] = vline[j];
            }
            if Z {
                for j in 1..ys {
                    zbar[j][i] = zline[j];
                }
            }
        }
    }

    /// rpict drawsources() on its bar of rows `ypos .. ypos + ystep`, into the rows
    /// `first .. first + bar.len()` of it that are given (`bar[0]` is row `first`).
    pub(super) fn draw_sources(
        &mut self,
        bar: &mut [Vec<Rgbf>],
        zbar: &mut [Vec<f32>],
        first: i64,
        (ypos, ystep): (i64, i64),
    ) {
        let f = self.frame;
        if f.srcdraw.is_empty() {
            return;
        }
        let z = if f.use_z { Some(zbar) } else { None };
        f.srcdraw.draw(
            &mut self.t,
            &f.view,
            f.hres,
            f.vres,
            bar,
            z,
            first,
            ypos,
            ystep,
        );
    }

    /// A shared row: rpict's fillscanline at row `y`, the `index`-th sampled row of the
    /// picture from the top (its zig-zag parity), and a copy with the small sources drawn.
    pub(super) fn boundary_row(&mut self, y: i64, index: i64) -> BoundaryRow {
        let f = self.frame;
        let w = f.hres as usize;
        let (hstep, _) = f.steps();
        let mut row = vec![[0f32; 3]; w];
        let mut z = vec![0f32; if f.use_z { w } else { 0 }];
        // rpict's sampdens has hres/hstep + 2 entries, but fillscanline reads one past
        // them on some rows (-ps 8 at 128 wide); that entry is fresh heap memory in C, a 0
        let mut sd = (hstep > 2).then(|| {
            let mut v = vec![hstep; (f.hres / hstep + 2) as usize];
            v.push(0);
            v
        });
        let mut nc = index as u64;
        if f.use_z {
            self.fillscanline::<true>(&mut row, &mut z, &mut sd, &mut nc, y, hstep, None);
        } else {
            self.fillscanline::<false>(&mut row, &mut z, &mut sd, &mut nc, y, hstep, None);
        }
        let mut drawn = vec![row.clone()];
        let mut drawn_z = vec![z.clone()];
        // rpict never draws into the picture's top row (drawsources covers each block
        // but its first row).
        if y < f.vres - 1 {
            self.draw_sources(&mut drawn, &mut drawn_z, y, f.bar_of_base(y));
        }
        BoundaryRow {
            row,
            z,
            sd,
            drawn: drawn.pop().unwrap_or_default(),
            drawn_z: drawn_z.pop().unwrap_or_default(),
        }
    }

    /// rpict render() between the shared rows `top` (row `y_top`, taken with its sources
    /// drawn) and `bottom` (row `y_bot`, interpolated from as sampled); `put` gets rows
    /// `y_top` down to `y_bot + 1`, and `y_bot` (drawn) too when `last`, top first, each
    /// with its distances (empty unless `Z`).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn render_strip<const Z: bool>(
        &mut self,
        y_top: i64,
        y_bot: i64,
        top: &BoundaryRow,
        bottom: &BoundaryRow,
        last: bool,
        interior: &mut [BoundaryRow],
        put: &mut impl FnMut(&[Rgbf], &[f32]),
    ) {
        thread_local! {
            /// The scanline bars of this thread's strips, kept from strip to strip.
            static BARS: std::cell::RefCell<Bars> =
                const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
        }
        let f = self.frame;
        let w = f.hres as usize;
        let zw = if Z { w } else { 0 };
        let (hstep, ystep0) = f.steps();
        let ps = f.psample as usize;
        let (mut bar, mut zbar) = BARS.with(|b| std::mem::take(&mut *b.borrow_mut()));
        // Every pixel of a bar row is written before it is read (fillscanline covers
        // the whole row, fillscanbar the rows between), so old contents do no harm.
        bar.resize_with(ps + 1, Vec::new);
        zbar.resize_with(ps + 1, Vec::new);
        for r in bar.iter_mut() {
            r.resize(w, [0f32; 3]);
        }
        for r in zbar.iter_mut() {
            r.resize(zw, 0f32);
        }
        let mut interior = interior;
        let mut sd = top.sd.clone();
        // The zig-zag parity continues from the top row's.
        let mut nc = ((f.vres - 1 - y_top) / ystep0 + 1) as u64;
        bar[0].copy_from_slice(&top.drawn);
        zbar[0].copy_from_slice(&top.drawn_z);
        let mut ystep = ystep0;
        let mut ypos = y_top - ystep;
        while ypos > y_bot - ystep {
            if ypos < y_bot {
                ystep += ypos - y_bot;
                ypos = y_bot;
            }
            let ys = ystep as usize;
            bar.swap(0, ys);
            zbar.swap(0, ys);
            if ypos == y_bot {
                bar[0].copy_from_slice(&bottom.row);
                zbar[0].copy_from_slice(&bottom.z);
            } else if let Some((row, rest)) = std::mem::take(&mut interior).split_first_mut() {
                // A sampled row of the picture's one chain (Frame::render_chained),
                // its buffers swapped in (the caller keeps the strip's old ones).
                std::mem::swap(&mut bar[0], &mut row.row);
                std::mem::swap(&mut zbar[0], &mut row.z);
                interior = rest;
            } else {
                let (b0, z0) = (&mut bar[0], &mut zbar[0]);
                self.fillscanline::<Z>(b0, z0, &mut sd, &mut nc, ypos, hstep, None);
            }
            self.fillscanbar::<Z>(&mut bar, &mut zbar, ypos, ystep);
            if ypos == y_bot {
                // The shared row gets its sources in its own copy (`drawn`).
                if ys > 1 {
                    let c_bar = (ypos, ystep);
                    self.draw_sources(&mut bar[1..ys], &mut zbar[1..ys], ypos + 1, c_bar);
                }
            } else {
                self.draw_sources(&mut bar[..ys], &mut zbar[..ys], ypos, (ypos, ystep));
            }
            for i in (1..=ys).rev() {
                put(&bar[i], &zbar[i]);
            }
            ypos -= ystep;
        }
        if last {
            put(&bottom.drawn, &bottom.drawn_z);
        }
        BARS.with(|b| *b.borrow_mut() = (bar, zbar));
    }
}

/// (len / 2) / len for the span lengths of fillsample (integer halving, as rpict).
pub(super) const SPAN_RATIO: [f64; 64] = {
    let mut t = [0.0; 64];
    let mut l = 1;
    while l < 64 {
        t[l] = (l / 2) as f64 / l as f64;
        l += 1;
    }
    t
};

#[cfg(test)]
mod tests {
    use super::*;

    /// The quiet tests (of a pair, and of the -ps 4 bars) never call close what
    /// bigdiff calls different, and the bars interpolate as fill_midpoint does:
    /// random colour pairs around the -pt thresholds (ratios within a few ulps of
    /// 1 + md, where the single and double precision tests part), over exponents
    /// near the ends of its range, and the special values; every pair is checked
    /// exactly (no tolerance).
    #[test]
    fn quiet_bar_columns_agree_with_bigdiff() {
        let mut rng = SampleRng::new(13);
        let (mut quiet_columns, mut quiet_pairs) = (0usize, 0usize);
        for &md in &[0.05, 0.1, 1.0, 2f64.powi(-20), 0.3] {
            let qt = QuietTest::new(md);
            let ratio1 = SPAN_RATIO[3];
            let (r1, q1) = (ratio1 as f32, (1.0 - ratio1) as f32);
            let special = [
                0.0,
                -0.0,
                -1.0,
                f32::NAN,
                f32::INFINITY,
                1e-38,
                1e-30,
                2e29,
                7e29,
            ];
            for _ in 0..40_000 {
                let mut c0 = [[0f32; 3]; 4];
                let mut c3 = [[0f32; 3]; 4];
                for j in 0..4 {
                    for k in 0..3 {
                        let e = (rng.next() * 220.0 - 110.0) as i32;
                        let a = (rng.next() + 0.5) * 2f64.powi(e);
                        // mostly within the threshold, some at it to a few ulps
                        let f = match (rng.next() * 4.0) as u32 {
                            0 => 1.0 + md * (rng.next() * 0.98),
                            1 => 1.0 + md * (1.0 + (rng.next() - 0.5) * 1e-6),
                            2 => 1.0 / (1.0 + md * (1.0 + (rng.next() - 0.5) * 1e-6)),
                            _ => 1.0 - md * rng.next() * 0.5,
                        };
                        c0[j][k] = a as f32;
                        c3[j][k] = (a * f) as f32;
                        if rng.next() < 0.01 {
                            c0[j][k] = special[(rng.next() * special.len() as f64) as usize];
                        }
                        if rng.next() < 0.01 {
                            c3[j][k] = special[(rng.next() * special.len() as f64) as usize];
                        }
                    }
                }
                for (a, b) in c0.iter().zip(&c3) {
                    if qt.pair(a, b) {
                        assert!(!bigdiff(a, b, md), "pair {a:?} {b:?} md {md}");
                        quiet_pairs += 1;
                    }
                }
                let (mut v1, mut v2) = ([[0f32; 3]; 4], [[0f32; 3]; 4]);
                let n = qt.bar3_columns(&c0, &c3, &mut v1, &mut v2);
                for j in 0..n {
                    // fill_midpoint's first and second midpoints of the bar column
                    let (a, b) = (c0[j], c3[j]);
                    assert!(!bigdiff(&a, &b, md), "{a:?} {b:?} md {md}");
                    let w1 = [0, 1, 2].map(|k| b[k] * r1 + a[k] * q1);
                    assert_eq!(v1[j], w1);
                    assert!(!bigdiff(&w1, &b, md), "{w1:?} {b:?} md {md}");
                    let w2 = [0, 1, 2].map(|k| b[k] * 0.5f32 + w1[k] * 0.5f32);
                    assert_eq!(v2[j], w2);
                }
                quiet_columns += n;
            }
        }
        // the test must see quiet columns (about half of them are by construction)
        assert!(quiet_columns > 10_000, "{quiet_columns}");
        assert!(quiet_pairs > 40_000, "{quiet_pairs}");
        // outside 2^-20 <= md <= 1 the test stands aside
        let (c, mut v) = ([[1f32; 3]; 4], [[0f32; 3]; 4]);
        let mut w = v;
        assert_eq!(QuietTest::new(1.5).bar3_columns(&c, &c, &mut v, &mut w), 0);
        assert_eq!(
            QuietTest::new(-0.05).bar3_columns(&c, &c, &mut v, &mut w),
            0
        );
    }
}
