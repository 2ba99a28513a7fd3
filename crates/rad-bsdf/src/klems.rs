//! Klems matrices (bsdf_m.c's rectangular BSDFs): the angle bases (LBNL/Klems Full, Half,
//! Quarter, and bases a file defines), the direction <-> patch index maps of the four
//! hemisphere sides, the projected solid angle of a patch, and one matrix of BSDF values
//! with every incident direction's cumulative distribution made once at load time (so a
//! lookup or a sample never allocates).

use crate::color::{self, Xy};
use crate::geom::multi_sample;
use glam::DVec3;
use std::f64::consts::PI;

/// An angle basis: latitude rings from the normal out, each split into `nphis` patches.
#[derive(Debug, Clone, PartialEq)]
pub struct Basis {
    pub name: String,
    /// Lower polar bound of each ring in degrees; one more entry (90) closes the last.
    pub theta_min: Vec<f32>,
    /// Patches per ring (0 for the closing entry).
    pub nphis: Vec<u32>,
    /// Index of each ring's first patch.
    first: Vec<u32>,
    /// Each patch's ring.
    ring_of: Vec<u16>,
    /// Projected solid angle of a patch of each ring.
    ring_ohm: Vec<f64>,
}

impl Basis {
    /// A basis from its rings (lower bound, patch count) and the upper bound of the last.
    pub fn new(name: &str, rings: &[(f32, u32)], top: f32) -> Basis {
        let mut theta_min: Vec<f32> = rings.iter().map(|r| r.0).collect();
        let mut nphis: Vec<u32> = rings.iter().map(|r| r.1).collect();
        theta_min.push(top);
        nphis.push(0);
        let mut first = Vec::with_capacity(rings.len());
        let mut ring_of = Vec::new();
        let mut ring_ohm = Vec::with_capacity(rings.len());
        let sq = |x: f64| x * x;
        for (li, &(t, n)) in rings.iter().enumerate() {
            first.push(ring_of.len() as u32);
            ring_of.extend(std::iter::repeat_n(li as u16, n as usize));
            let (t0, t1) = (
                (PI / 180.0 * t as f64).cos(),
                (PI / 180.0 * theta_min[li + 1] as f64).cos(),
            );
            ring_ohm.push(PI * (sq(t0) - sq(t1)) / n as f64);
        }
        Basis {
            name: name.to_string(),
            theta_min,
            nphis,
            first,
            ring_of,
            ring_ohm,
        }
    }

    /// The three bases of LBNL's WINDOW as Radiance 6.0a defines them (bsdf_m.c's
    /// abase_list).
    pub fn standard() -> [Basis; 3] {
        [
            Basis::new(
                "LBNL/Klems Full",
                &[
                    (0.0, 1),
                    (5.0, 8),
                    (15.0, 16),
                    (25.0, 20),
                    (35.0, 24),
                    (45.0, 24),
                    (55.0, 24),
                    (65.0, 16),
                    (75.0, 12),
                ],
                90.0,
            ),
            Basis::new(
                "LBNL/Klems Half",
                // 6.0a's table, 77 patches (its bsdf2klems -h writes these bounds and
                // 77 x 77 matrices; newer sources have 73)
                &[
                    (0.0, 1),
                    (6.5, 8),
                    (19.5, 12),
                    (32.5, 16),
                    (45.5, 20),
                    (58.5, 12),
                    (71.5, 8),
                ],
                90.0,
            ),
            Basis::new(
                "LBNL/Klems Quarter",
                // 6.0a's own table (its bsdf2klems -q writes these bounds), not the later
                // 46/66 of newer sources
                &[(0.0, 1), (9.0, 8), (27.0, 12), (45.0, 12), (63.0, 8)],
                90.0,
            ),
        ]
    }

    pub fn len(&self) -> usize {
        self.ring_of.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ring_of.is_empty()
    }

    /// Projected solid angle of patch `i` (bsdf_m.c io_getohm), -1 for no patch.
    pub fn ohm(&self, i: Option<usize>) -> f64 {
        match i {
            Some(i) if i < self.len() => self.ring_ohm[self.ring_of[i] as usize],
            _ => -1.0,
        }
    }

    /// The patch of a direction leaving the front (bsdf_m.c fo_getndx).
    fn front_out_index(&self, v: DVec3) -> Option<usize> {
        if v.z < 0.0 || v.z > 1.00001 {
            return None;
        }
        let pol = 180.0 / PI * v.z.min(1.0).acos();
        let mut azi = 180.0 / PI * v.y.atan2(v.x);
        if azi < 0.0 {
            azi += 360.0;
        }
        let mut li = 1;
        while self.theta_min[li] as f64 <= pol {
            if self.nphis[li] == 0 {
                return None;
            }
            li += 1;
        }
        li -= 1;
        let n = self.nphis[li];
        let mut ndx = ((1.0 / 360.0) * azi * n as f64 + 0.5) as u32;
        if ndx >= n {
            ndx = 0;
        }
        Some((self.first[li] + ndx) as usize)
    }

    /// A direction leaving the front in patch `ndxr`'s integer part, placed in the patch
    /// by its fraction (bsdf_m.c fo_getvec).
    fn front_out_vector(&self, ndxr: f64, jitter: &mut dyn FnMut() -> f64) -> Option<DVec3> {
        if ndxr < 0.0 {
            return None;
        }
        let ndx = ndxr as usize;
        if ndx >= self.len() {
            return None;
        }
        let li = self.ring_of[ndx] as usize;
        let k = ndx - self.first[li] as usize;
        let rx = multi_sample(ndxr - ndx as f64, jitter);
        let sq = |x: f64| x * x;
        let d = (1.0 - rx[0]) * sq((PI / 180.0 * self.theta_min[li] as f64).cos())
            + rx[0] * sq((PI / 180.0 * self.theta_min[li + 1] as f64).cos());
        let z = d.sqrt();
        let azi = 2.0 * PI * (k as f64 + rx[1] - 0.5) / self.nphis[li] as f64;
        let s = (1.0 - z * z).max(0.0).sqrt();
        Some(DVec3::new(azi.cos() * s, azi.sin() * s, z))
    }
}

/// Which side of the surface a basis describes, and whether it is the incident or the
/// exiting one (bsdf_m.c's fi/bi/fo/bo functions): each maps a direction to the front
/// exiting hemisphere by sign changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    FrontIn,
    BackIn,
    FrontOut,
    BackOut,
}

impl Side {
    fn to_front_out(self, v: DVec3) -> DVec3 {
        match self {
            Side::FrontIn => DVec3::new(-v.x, -v.y, v.z),
            Side::BackIn => -v,
            Side::FrontOut => v,
            Side::BackOut => DVec3::new(v.x, v.y, -v.z),
        }
    }
}

/// One BSDF matrix: `values[o * ninc + i]` for incident patch i and exiting patch o.
#[derive(Debug, Clone)]
pub struct Matrix {
    pub inb: Basis,
    pub outb: Basis,
    pub in_side: Side,
    pub out_side: Side,
    pub values: Vec<f32>,
    /// Each entry's chromaticity (CIE x, y; same layout as `values`) where the file gives
    /// CIE-X and CIE-Z matrices too (bsdf_m.c encode_chroma); None for a grey matrix.
    pub chroma: Option<Vec<[f32; 2]>>,
    /// Per incident patch, nout + 1 cumulative sums of value x exiting projected solid angle.
    fwd_cum: Vec<f64>,
    /// Per exiting patch (reciprocity), ninc + 1 cumulative sums over incident patches.
    rev_cum: Vec<f64>,
}

/// A cumulative distribution of a matrix: forward from an incident patch, or reversed
/// (reciprocity) from an exiting one.
#[derive(Debug, Clone, Copy)]
pub struct MatrixCdf {
    pub index: usize,
    pub reverse: bool,
}

impl Matrix {
    pub fn ninc(&self) -> usize {
        self.inb.len()
    }
    pub fn nout(&self) -> usize {
        self.outb.len()
    }

    /// A matrix of zeros whose cumulative distributions are made by [`Matrix::finish`].
    pub fn new(inb: Basis, outb: Basis, in_side: Side, out_side: Side) -> Matrix {
        let n = inb.len() * outb.len();
        Matrix {
            inb,
            outb,
            in_side,
            out_side,
            values: vec![0.0; n],
            chroma: None,
            fwd_cum: Vec::new(),
            rev_cum: Vec::new(),
        }
    }

    #[inline]
    pub fn value(&self, o: usize, i: usize) -> f32 {
        self.values[o * self.ninc() + i]
    }

    pub fn in_index(&self, v: DVec3) -> Option<usize> {
        self.inb.front_out_index(self.in_side.to_front_out(v))
    }
    pub fn out_index(&self, v: DVec3) -> Option<usize> {
        self.outb.front_out_index(self.out_side.to_front_out(v))
    }

    /// Make the cumulative distributions (after the values are final).
    pub fn finish(&mut self) {
        let (ni, no) = (self.ninc(), self.nout());
        let mut fwd = Vec::with_capacity(ni * (no + 1));
        for i in 0..ni {
            let mut c = 0.0;
            fwd.push(0.0);
            for o in 0..no {
                c += self.value(o, i) as f64 * self.outb.ohm(Some(o));
                fwd.push(c);
            }
        }
        let mut rev = Vec::with_capacity(no * (ni + 1));
        for o in 0..no {
            let mut c = 0.0;
            rev.push(0.0);
            for i in 0..ni {
                c += self.value(o, i) as f64 * self.inb.ohm(Some(i));
                rev.push(c);
            }
        }
        self.fwd_cum = fwd;
        self.rev_cum = rev;
    }

    /// The non-diffuse value for a pair of directions, trying reciprocity when neither
    /// fits its basis (SDgetMtxBSDF); None where this matrix has nothing.
    pub fn lookup(&self, inv: DVec3, outv: DVec3) -> Option<f32> {
        Some(self.values[self.entry(inv, outv)?])
    }

    /// Projected solid angles of the patches of `v1` (exiting) and `v2` (incident),
    /// swapped by reciprocity when neither fits (SDqueryMtxProjSA's first half).
    pub fn proj_sa(&self, v1: DVec3, v2: Option<DVec3>) -> (f64, f64) {
        let w = v2.unwrap_or(v1);
        let mut out_psa = self.outb.ohm(self.out_index(v1));
        let mut inc_psa = self.inb.ohm(self.in_index(w));
        if v2.is_some() && out_psa <= 0.0 && inc_psa <= 0.0 {
            inc_psa = self.outb.ohm(self.out_index(w));
            out_psa = self.inb.ohm(self.in_index(v1));
        }
        (inc_psa, out_psa)
    }

    /// The distribution for incident direction `v` (SDgetMtxCDist) and its total.
    pub fn cdist(&self, v: DVec3) -> Option<(MatrixCdf, f64)> {
        let cdf = if let Some(i) = self.in_index(v) {
            MatrixCdf {
                index: i,
                reverse: false,
            }
        } else {
            MatrixCdf {
                index: self.out_index(v)?,
                reverse: true,
            }
        };
        let c = self.cum(cdf);
        Some((cdf, c[c.len() - 1]))
    }

    fn cum(&self, cdf: MatrixCdf) -> &[f64] {
        if cdf.reverse {
            let n = self.ninc() + 1;
            &self.rev_cum[cdf.index * n..(cdf.index + 1) * n]
        } else {
            let n = self.nout() + 1;
            &self.fwd_cum[cdf.index * n..(cdf.index + 1) * n]
        }
    }

    /// A direction drawn from distribution `cdf` by `randx` in [0,1) (SDsampMtxCDist).
    pub fn sample(
        &self,
        cdf: MatrixCdf,
        randx: f64,
        jitter: &mut dyn FnMut() -> f64,
    ) -> Option<DVec3> {
        let c = self.cum(cdf);
        let total = c[c.len() - 1];
        let target = randx * total;
        // the last patch whose cumulative start is at or below the target
        let n = c.len() - 1;
        let (mut lo, mut hi) = (0usize, n);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if target >= c[mid] {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let span = c[lo + 1] - c[lo];
        let frac = if span > 0.0 {
            ((target - c[lo]) / span).clamp(0.0, 0.999999999)
        } else {
            0.5
        };
        let (basis, side) = if cdf.reverse {
            (&self.inb, self.in_side)
        } else {
            (&self.outb, self.out_side)
        };
        let v = basis.front_out_vector(lo as f64 + frac, jitter)?;
        Some(side.to_front_out(v))
    }

    /// Minimum projected solid angle of any patch and the largest directional
    /// hemispherical value (bsdf_m.c get_extrema).
    pub fn extrema(&self) -> (f64, f64) {
        let mut min_psa = PI;
        for o in 0..self.nout() {
            min_psa = min_psa.min(self.outb.ohm(Some(o)));
        }
        if self.inb != self.outb {
            for i in 0..self.ninc() {
                min_psa = min_psa.min(self.inb.ohm(Some(i)));
            }
        }
        let mut max_hemi: f64 = 0.0;
        for i in 0..self.ninc() {
            let mut hemi = 0.0;
            for o in 0..self.nout() {
                hemi += self.outb.ohm(Some(o)) * self.value(o, i) as f64;
            }
            max_hemi = max_hemi.max(hemi);
        }
        (min_psa, max_hemi)
    }

    /// Give every entry the chromaticity of its CIE-X, Y (`values`) and CIE-Z values
    /// (bsdf_m.c encode_chroma: white where the three add to nothing).
    pub fn set_chroma(&mut self, x: &[f32], z: &[f32]) {
        let c = self
            .values
            .iter()
            .zip(x.iter().zip(z))
            .map(|(&y, (&x, &z))| {
                let xy = color::chroma_of([x as f64, y as f64, z as f64]);
                [xy[0] as f32, xy[1] as f32]
            })
            .collect();
        self.chroma = Some(c);
    }

    /// The chromaticity of entry `k` (white for a grey matrix).
    fn chroma_at(&self, k: usize) -> Xy {
        self.chroma
            .as_ref()
            .map_or(color::WHITE, |c| [c[k][0] as f64, c[k][1] as f64])
    }

    /// The index of the entry for a pair of directions, by reciprocity when neither fits.
    fn entry(&self, inv: DVec3, outv: DVec3) -> Option<usize> {
        let (mut i, mut o) = (self.in_index(inv), self.out_index(outv));
        if i.is_none() && o.is_none() {
            i = self.in_index(outv);
            o = self.out_index(inv);
        }
        Some(o? * self.ninc() + i?)
    }

    /// The value of a pair of directions as CIE XYZ (SDgetMtxBSDF with mBSDF_color).
    pub fn lookup_xyz(&self, inv: DVec3, outv: DVec3) -> Option<[f64; 3]> {
        let k = self.entry(inv, outv)?;
        Some(color::xyz(self.chroma_at(k), self.values[k] as f64))
    }

    /// The chromaticity of a pair of directions' entry; None for a grey matrix.
    pub fn lookup_chroma(&self, inv: DVec3, outv: DVec3) -> Option<Xy> {
        self.chroma.as_ref()?;
        Some(self.chroma_at(self.entry(inv, outv)?))
    }

    /// Take the smallest value out of every entry as a diffuse part; returns its
    /// hemispherical value, pi x the minimum, and its chromaticity (bsdf_m.c
    /// subtract_min; nothing below 0.01/pi is worth it). A coloured matrix loses the
    /// smallest amount of each sharpened RGB primary found in any entry, and each entry
    /// keeps the chromaticity of what is left of it.
    pub fn subtract_min(&mut self) -> (f64, Xy) {
        let Some(chroma) = self.chroma.as_mut() else {
            let ymin = self.values.iter().copied().fold(f32::MAX, f32::min);
            if ymin as f64 <= 0.01 / PI {
                return (0.0, color::WHITE);
            }
            for v in &mut self.values {
                *v -= ymin;
            }
            return (PI * ymin as f64, color::WHITE);
        };
        let k = color::sharp_luminance();
        let sharp = |y: f32, c: [f32; 2]| color::to_sharp([c[0] as f64, c[1] as f64], y as f64);
        // 6.0a finds the minimum among the entries' stored chromaticities, each rounded
        // to its lattice at random: over thousands of entries of the same colour that is
        // the lowest of the lattice points around it, per channel (checkBSDF of a file
        // whose Lambertian Z is 9.0 % prints 8.9 %)
        let mut min = [f64::MAX; 3];
        for (&y, &c) in self.values.iter().zip(chroma.iter()) {
            for q in color::encodings([c[0] as f64, c[1] as f64]) {
                let s = color::to_sharp(q, y as f64);
                for ch in 0..3 {
                    min[ch] = min[ch].min(s[ch] * k[ch]);
                }
            }
        }
        let ymin = min[0] + min[1] + min[2];
        if ymin <= 0.01 / PI {
            return (0.0, color::WHITE);
        }
        for (y, c) in self.values.iter_mut().zip(chroma.iter_mut()) {
            let s = sharp(*y, *c);
            let rest = [0, 1, 2].map(|ch| (s[ch] * k[ch] - min[ch]) / k[ch]);
            let (xy, ry) = color::from_sharp(rest);
            if ry > 1e-5 {
                *c = [xy[0] as f32, xy[1] as f32];
            }
            *y -= ymin as f32;
        }
        let (xy, _) = color::from_sharp([0, 1, 2].map(|ch| min[ch] / k[ch]));
        (PI * ymin, xy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_basis_patches_sum_to_pi() {
        // the projected solid angles of a hemisphere's patches add up to pi (to f64 rounding)
        for b in Basis::standard() {
            let s: f64 = (0..b.len()).map(|i| b.ohm(Some(i))).sum();
            assert!((s - PI).abs() < 1e-9, "{}: {s}", b.name);
        }
        assert_eq!(Basis::standard().map(|b| b.len()), [145, 77, 41]);
    }

    #[test]
    fn patch_vectors_map_back_to_their_patch() {
        let b = &Basis::standard()[0];
        let mut j = || 0.5;
        for i in 0..b.len() {
            let v = b.front_out_vector(i as f64 + 0.37, &mut j).unwrap();
            assert_eq!(b.front_out_index(v), Some(i));
        }
    }
}
