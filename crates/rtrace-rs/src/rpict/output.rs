//! The picture as rpict writes it: the standard primaries line, the RGBE encoding of
//! scanlines (setcolr, with an SSE2 form) on the rendering threads, and -z distances.

use super::frame::Rgbf;
use super::*;

/// The standard primaries line rpict writes (fputprims(stdprims)).
pub(super) const PRIMARIES_LINE: &str =
    "PRIMARIES= 0.6400 0.3300 0.2900 0.6000 0.1500 0.0600 0.3333 0.3333";

/// A strip's rows as RGBE scanline bytes (fwritescan) and distances (rpict -z).
pub(super) struct EncodedStrip {
    pub(super) bytes: Vec<u8>,
    pub(super) zbytes: Vec<u8>,
    /// The row's RGBE bytes, component by component (red, green, blue, exponent).
    pub(super) planes: [Vec<u8>; 4],
    pub(super) nrows: usize,
}

/// Encodes strips on the rendering threads; the buffers of strips already written are
/// handed back and used again, so that a picture costs a few strips' memory.
pub(super) struct Scanlines {
    pub(super) use_z: bool,
    pub(super) spare: std::sync::Mutex<Vec<EncodedStrip>>,
}

impl Scanlines {
    pub(super) fn give_back(&self, strip: EncodedStrip) {
        if let Ok(mut s) = self.spare.lock() {
            s.push(strip);
        }
    }
}

impl StripSink for Scanlines {
    type Strip = EncodedStrip;
    fn start(&self) -> EncodedStrip {
        let spare = self.spare.lock().ok().and_then(|mut s| s.pop());
        let mut s = spare.unwrap_or(EncodedStrip {
            bytes: Vec::new(),
            zbytes: Vec::new(),
            planes: Default::default(),
            nrows: 0,
        });
        s.bytes.clear();
        s.zbytes.clear();
        s.nrows = 0;
        s
    }
    fn row(&self, s: &mut EncodedStrip, row: &[Rgbf], z: &[f32]) {
        let [r, g, b, e] = &mut s.planes;
        for p in [&mut *r, &mut *g, &mut *b, &mut *e] {
            p.resize(row.len(), 0);
        }
        rgbe_planes(row, [r, g, b, e]);
        rad_picture::scanline::encode_scanline_planes([r, g, b, e], &mut s.bytes);
        if self.use_z {
            s.zbytes.extend(z.iter().flat_map(|v| v.to_ne_bytes()));
        }
        s.nrows += 1;
    }
}

/// Radiance's setcolr() (as rad_picture::float_to_rgbe) without its division: with
/// frexp(d) = (m, e), setcolr scales by m * 256 / d, which is exactly 2^(8 - e), and
/// scaling an f32 by a power of two is exact, so this gives the same bytes.
/// The largest f32 not above 1e-32 (f64), float_to_rgbe's black limit: `d as f64 <=
/// 1e-32` exactly when `d <= BLACK_LIMIT` (widening is exact and keeps the order).
pub(super) const BLACK_LIMIT: f32 = {
    let t = 1e-32f64 as f32;
    if t as f64 <= 1e-32 {
        t
    } else {
        f32::from_bits(t.to_bits() - 1)
    }
};

#[inline]
pub(super) fn rgbe(c: Rgbf) -> [u8; 4] {
    let [r, g, b] = c;
    let mut d = if r > g { r } else { g };
    if b > d {
        d = b;
    }
    // d > 1e-32 is a normal f32 (or infinite): frexp's exponent e is the biased
    // exponent less 126, and the scale 2^(8 - e) has the biased exponent 261 - biased.
    // Computed for every pixel and chosen from at the end (no branches to mispredict).
    let biased = (d.to_bits() >> 23) & 0xff;
    let scale = f32::from_bits((261u32.wrapping_sub(biased) & 0xff) << 23);
    // 0 <= v * scale < 256 for 0 < v <= d; the saturating cast makes the negative,
    // zero and NaN components 0, as setcolr's (v > 0 ? v * scale : 0) does.
    let px = [
        (r * scale) as u8,
        (g * scale) as u8,
        (b * scale) as u8,
        (biased + 2) as u8,
    ];
    // float_to_rgbe makes NaN black too.
    let black = d <= BLACK_LIMIT || d.is_nan();
    if black {
        [0, 0, 0, 0]
    } else if biased == 0xff {
        [255, 255, 255, 255]
    } else {
        px
    }
}

/// [`rgbe`] of every pixel of `row` into the four planes (each `row.len()` long), in
/// blocks of 8 pixels taken apart into components first, so that the compiler makes
/// vector code of the arithmetic (the same bytes as `rgbe`, pixel by pixel).
pub(super) fn rgbe_planes(row: &[Rgbf], planes: [&mut [u8]; 4]) {
    const N: usize = 8;
    let [pr, pg, pb, pe] = planes;
    let (pr, pg, pb, pe) = (
        &mut pr[..row.len()],
        &mut pg[..row.len()],
        &mut pb[..row.len()],
        &mut pe[..row.len()],
    );
    // SAFETY: SSE2 is part of every x86_64 target (its baseline), so the function's
    // target features are always there.
    #[cfg(target_arch = "x86_64")]
    let done = unsafe { rgbe_planes_sse2(row, [&mut *pr, &mut *pg, &mut *pb, &mut *pe]) };
    #[cfg(not(target_arch = "x86_64"))]
    let done = 0;
    let (row, pr, pg, pb, pe) = (
        &row[done..],
        &mut pr[done..],
        &mut pg[done..],
        &mut pb[done..],
        &mut pe[done..],
    );
    let blocks = row.len() / N * N;
    let chunks = row[..blocks]
        .chunks_exact(N)
        .zip(pr.chunks_exact_mut(N))
        .zip(pg.chunks_exact_mut(N))
        .zip(pb.chunks_exact_mut(N))
        .zip(pe.chunks_exact_mut(N));
    for ((((px, r8), g8), b8), e8) in chunks {
        let mut c = [[0f32; N]; 3];
        for (k, p) in px.iter().enumerate() {
            c[0][k] = p[0];
            c[1][k] = p[1];
            c[2][k] = p[2];
        }
        let mut out = [[0u8; N]; 4];
        for k in 0..N {
            let (r, g, b) = (c[0][k], c[1][k], c[2][k]);
            let mut d = if r > g { r } else { g };
            if b > d {
                d = b;
            }
            let biased = (d.to_bits() >> 23) & 0xff;
            let scale = f32::from_bits((261u32.wrapping_sub(biased) & 0xff) << 23);
            // v * scale clamped to [0, 255] (NaN and negatives to 0, as rgbe's
            // saturating cast; a pixel's largest component scales below 256), then
            // floored with float adds only (a float-to-int conversion's NaN and range
            // fix-ups keep the loop scalar): adding 2^23 rounds to the nearest integer,
            // one less when that rounded up; the low bits of 2^23 + n are n.
            let comp = |v: f32| {
                const BIG: f32 = 8_388_608.0;
                let v = v * scale;
                let v = if v > 0.0 { v } else { 0.0 };
                let v = if v < 255.0 { v } else { 255.0 };
                let w = v + BIG;
                let w = if w - BIG > v { w - 1.0 } else { w };
                w.to_bits() as u8
            };
            let black = d <= BLACK_LIMIT || d.is_nan();
            let inf = biased == 0xff;
            // All ones where the pixel is infinite, all zeros where black.
            let keep = if black { 0u8 } else { 0xff };
            let force = if inf && !black { 0xffu8 } else { 0 };
            out[0][k] = (comp(r) & keep) | force;
            out[1][k] = (comp(g) & keep) | force;
            out[2][k] = (comp(b) & keep) | force;
            out[3][k] = ((biased + 2) as u8 & keep) | force;
        }
        r8.copy_from_slice(&out[0]);
        g8.copy_from_slice(&out[1]);
        b8.copy_from_slice(&out[2]);
        e8.copy_from_slice(&out[3]);
    }
    for k in blocks..row.len() {
        [pr[k], pg[k], pb[k], pe[k]] = rgbe(row[k]);
    }
}

/// The 8-pixel blocks of [`rgbe_planes`] with SSE2 (every x86_64 has it): the
/// components taken apart by shuffles rather than one by one, the same operations
/// as `rgbe` in four lanes (maxps picks as `if a > b { a } else { b }` does, NaN
/// included; the clamped products are floored by truncation, exact for 0..=255);
/// returns the number of pixels done (a multiple of 8).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "sse2")]
pub(super) fn rgbe_planes_sse2(row: &[Rgbf], planes: [&mut [u8]; 4]) -> usize {
    use std::arch::x86_64::*;
    const N: usize = 8;
    let [pr, pg, pb, pe] = planes;
    let blocks = row.len() / N * N;
    let flat = row[..blocks].as_flattened();
    let zero = _mm_setzero_ps();
    let top = _mm_set1_ps(255.0);
    let black = _mm_set1_ps(BLACK_LIMIT);
    let ff = _mm_set1_epi32(0xff);
    let c261 = _mm_set1_epi32(261);
    let two = _mm_set1_epi32(2);
    // Four pixels: their (red, green, blue, exponent) bytes as four lanes of i32 each.
    let four = |p: &[f32; 12]| -> [__m128i; 4] {
        // SAFETY: `p` holds 12 floats, read as three groups of four.
        let (a, b, c) = unsafe {
            (
                _mm_loadu_ps(p.as_ptr()),
                _mm_loadu_ps(p.as_ptr().add(4)),
                _mm_loadu_ps(p.as_ptr().add(8)),
            )
        };
        // a = r0 g0 b0 r1, b = g1 b1 r2 g2, c = b2 r3 g3 b3
        let t1 = _mm_shuffle_ps::<0b00_01_00_10>(b, c); // b2 . c1 .
        let r = _mm_shuffle_ps::<0b10_00_11_00>(a, t1); // a0 a3 b2 c1
        let t2 = _mm_shuffle_ps::<0b00_00_00_01>(a, b); // a1 . b0 .
        let t3 = _mm_shuffle_ps::<0b00_10_00_11>(b, c); // b3 . c2 .
        let g = _mm_shuffle_ps::<0b10_00_10_00>(t2, t3); // a1 b0 b3 c2
        let t4 = _mm_shuffle_ps::<0b00_01_00_10>(a, b); // a2 . b1 .
        let t5 = _mm_shuffle_ps::<0b00_11_00_00>(c, c); // c0 . c3 .
        let bl = _mm_shuffle_ps::<0b10_00_10_00>(t4, t5); // a2 b1 c0 c3
        let d = _mm_max_ps(bl, _mm_max_ps(r, g));
        let biased = _mm_and_si128(_mm_srli_epi32::<23>(_mm_castps_si128(d)), ff);
        let scale = _mm_castsi128_ps(_mm_slli_epi32::<23>(_mm_and_si128(
            _mm_sub_epi32(c261, biased),
            ff,
        )));
        // All ones where the pixel is kept (d > the black limit, NaN not); 255 where
        // it is kept and infinite.
        let keep = _mm_castps_si128(_mm_cmpgt_ps(d, black));
        let force = _mm_and_si128(_mm_and_si128(keep, _mm_cmpeq_epi32(biased, ff)), ff);
        let comp = |v: __m128| {
            let v = _mm_min_ps(_mm_max_ps(_mm_mul_ps(v, scale), zero), top);
            _mm_or_si128(_mm_and_si128(_mm_cvttps_epi32(v), keep), force)
        };
        let e = _mm_and_si128(_mm_add_epi32(biased, two), ff);
        [
            comp(r),
            comp(g),
            comp(bl),
            _mm_or_si128(_mm_and_si128(e, keep), force),
        ]
    };
    for (k, px) in flat.chunks_exact(3 * N).enumerate() {
        let (Ok(p0), Ok(p1)) = (
            <&[f32; 12]>::try_from(&px[..12]),
            <&[f32; 12]>::try_from(&px[12..]),
        ) else {
            return k * N;
        };
        let [r0, g0, b0, e0] = four(p0);
        let [r1, g1, b1, e1] = four(p1);
        // Lanes of 0..=255 (0xff for the forced ones) pack exactly into bytes.
        let rg = _mm_packus_epi16(_mm_packs_epi32(r0, r1), _mm_packs_epi32(g0, g1));
        let be = _mm_packus_epi16(_mm_packs_epi32(b0, b1), _mm_packs_epi32(e0, e1));
        let lo = |v: __m128i| (_mm_cvtsi128_si64(v) as u64).to_le_bytes();
        let hi = |v: __m128i| lo(_mm_srli_si128::<8>(v));
        let o = k * N;
        pr[o..o + N].copy_from_slice(&lo(rg));
        pg[o..o + N].copy_from_slice(&hi(rg));
        pb[o..o + N].copy_from_slice(&lo(be));
        pe[o..o + N].copy_from_slice(&hi(be));
    }
    blocks
}

#[cfg(test)]
mod tests {
    use super::*;

    /// rgbe() must give rad_picture::float_to_rgbe's bytes (Radiance setcolr) exactly:
    /// random colours over the whole f32 exponent range, plus the edge cases.
    #[test]
    fn rgbe_matches_setcolr_bytes() {
        let mut rng = SampleRng::new(7);
        let mut all = Vec::new();
        let mut check = |c: Rgbf| {
            assert_eq!(rgbe(c), rad_picture::float_to_rgbe(c), "colour {c:?}");
            all.push(c);
        };
        for v in [
            0.0,
            -1.0,
            BLACK_LIMIT,
            f32::from_bits(BLACK_LIMIT.to_bits() + 1),
            1e-32,
            1.0001e-32,
            1e-38,
            0.5,
            1.0,
            255.999,
            256.0,
            f32::MAX,
            f32::INFINITY,
            f32::NAN,
        ] {
            check([v, 0.0, 0.0]);
            check([0.5, v, 0.25]);
            check([v, v, v]);
        }
        for _ in 0..200_000 {
            let e = (rng.next() * 200.0 - 110.0) as i32;
            let mut c = [0f32; 3];
            for x in c.iter_mut() {
                let m = rng.next() * 2.0 - 0.2;
                *x = (m * 2f64.powi(e)) as f32;
            }
            check(c);
        }
        // The blocked conversion of whole rows gives rgbe's bytes, the special values
        // in every position of a block and in the tail (an odd length).
        all.push([1.0, 2.0, 3.0]);
        let mut planes = [(); 4].map(|_| vec![0u8; all.len()]);
        let [r, g, b, e] = &mut planes;
        rgbe_planes(&all, [r, g, b, e]);
        for (k, c) in all.iter().enumerate() {
            let got = [planes[0][k], planes[1][k], planes[2][k], planes[3][k]];
            assert_eq!(got, rgbe(*c), "pixel {k} colour {c:?}");
        }
    }
}
