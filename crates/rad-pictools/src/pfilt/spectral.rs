//! Hyperspectral pictures in pfilt (6.0a's `FORMAT=Radiance_spectra` with `NCOMP=` and
//! `WAVELENGTH_SPLITS=`): the spectral sampling as 6.0a's color.c sets it up
//! (setspectrsamp: the samples nearest the RGB peaks give the brightness), the RGB band
//! of each sample (setscolor, which spreads an RGB exposure or star colour over the
//! samples, in the order of 6.0a's vectorised loop), the band means of a spectrum
//! (scolor2color, for the star patterns' colours), and the flat common-exponent pixels
//! (NCOMP mantissas and one exponent, no run-length encoding) read and written.

use rad_cli::cnum::strtod;

/// color.h's MAXCSAMP: the most samples 6.0a keeps (a larger NCOMP is cut to it).
pub const MAXCSAMP: usize = 24;

/// The peak wavelengths of Radiance's RGB primaries (setspectrsamp's PKWL, nm).
const PEAKS: [f32; 3] = [607.0, 553.0, 469.0];

/// One spectral pixel as pfilt holds it (Radiance's SCOLOR, floats; samples past the
/// picture's count stay unused).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spectrum(pub [f32; MAXCSAMP]);

impl Default for Spectrum {
    fn default() -> Self {
        Spectrum([0.0; MAXCSAMP])
    }
}

/// A picture's spectral sampling (6.0a's NCSAMP, CNDX and WLPART after setspectrsamp).
#[derive(Debug, Clone, PartialEq)]
pub struct Sampling {
    /// Samples per pixel.
    pub nc: usize,
    /// The longest wavelength, the red/green and green/blue splits, the shortest (nm).
    pub wlpart: [f32; 4],
    /// The samples standing for red, green and blue (pbright's CNDX).
    pub cndx: [usize; 3],
    /// The RGB band (0, 1, 2) of each sample, as setscolor assigns it.
    pub bands: [u8; MAXCSAMP],
}

impl Sampling {
    /// setspectrsamp: None where 6.0a returns -1 (fewer than 3 samples, or a range under
    /// 50 nm). Wavelengths given the wrong way round are swapped; outside the RGB peaks
    /// the splits are set at thirds of the range.
    pub fn new(ncomp: i32, wlpart: [f32; 4]) -> Option<Sampling> {
        if ncomp < 3 {
            return None;
        }
        let mut w = wlpart;
        if w[0] < w[3] {
            w.swap(0, 3);
        }
        if w[0] - w[3] < 50.0 {
            return None;
        }
        let nc = (ncomp as usize).min(MAXCSAMP);
        let cndx;
        if w[3] >= PEAKS[2] || w[0] <= PEAKS[0] {
            w[1] = w[0] + 0.333333f32 * (w[3] - w[0]);
            w[2] = w[0] + 0.666667f32 * (w[3] - w[0]);
            cndx = [0, nc / 3, nc * 2 / 3];
        } else {
            w[1] = 588.0;
            w[2] = 480.0;
            if nc == 3 {
                cndx = [0, 1, 2];
            } else {
                let mut c = [0usize; 3];
                let mut best = [0.0f64; 3];
                for i in (0..nc).rev() {
                    let cwl = (i as f32 + 0.5) / nc as f32 * (w[3] - w[0]) + w[0];
                    for j in (0..3).rev() {
                        if ((cwl - PEAKS[j]) as f64).abs() < (best[j] - PEAKS[j] as f64).abs() {
                            best[j] = cwl as f64;
                            c[j] = i;
                        }
                    }
                }
                cndx = c;
            }
        }
        Some(Sampling {
            nc,
            wlpart: w,
            cndx,
            bands: bands(nc, &w),
        })
    }

    /// scolor2color: the mean of each band's samples, walking the sample centres from
    /// the longest wavelength (a band is left when a centre falls below its split).
    pub fn to_rgb(&self, s: &[f32]) -> [f32; 3] {
        let w = &self.wlpart;
        let step = ((w[3] - w[0]) as f64) / self.nc as f64;
        let mut cwl = 0.5 * step + w[0] as f64;
        let mut col = [0f32; 3];
        let (mut j, mut n) = (0usize, 0i32);
        for &v in &s[..self.nc] {
            // j stops at blue: 6.0a compares with WLPART[3] there, never above a centre
            if j < 2 && cwl < w[j + 1] as f64 {
                if n > 1 {
                    col[j] /= n as f32;
                }
                j += 1;
                n = 0;
            }
            col[j] += v;
            n += 1;
            cwl += step;
        }
        if n > 1 {
            col[j] /= n as f32;
        }
        col
    }

    /// The bytes of one pixel in the file (NCOMP mantissas and the exponent).
    pub fn pixel_bytes(&self) -> usize {
        self.nc + 1
    }

    /// freadsscan's conversion of one stored pixel: (mantissa + 0.5) * 2^(exponent-136).
    pub fn decode(&self, bytes: &[u8]) -> Spectrum {
        let mut s = Spectrum::default();
        let f = exponent_scale(bytes[self.nc]);
        for (v, &m) in s.0.iter_mut().zip(&bytes[..self.nc]) {
            *v = (m as f32 + 0.5) * f;
        }
        s
    }

    /// scolor2scolr: the common exponent of the largest sample, each sample's mantissa
    /// truncated (0 for samples not above 0), all in float as 6.0a's binary does it.
    pub fn encode(&self, s: &Spectrum, out: &mut Vec<u8>) {
        let v = &s.0[..self.nc];
        let mut p = v[self.nc - 1];
        for &x in v[..self.nc - 1].iter().rev() {
            // maxps keeps the second operand when either is NaN
            p = if p > x { p } else { x };
        }
        if (p as f64) <= 1e-32 || p.is_nan() {
            out.extend(std::iter::repeat_n(0u8, self.nc + 1));
            return;
        }
        let (m, e) = rad_picture::color::frexp(p as f64);
        let d = (m * 256.0 / p as f64) as f32;
        for &x in v {
            out.push(if x > 0.0 { c_byte(x * d) } else { 0 });
        }
        out.push((e + 128) as u8);
    }
}

/// C's `(int)` of a float stored in an unsigned char (cvttss2si, then the low byte).
#[inline]
fn c_byte(v: f32) -> u8 {
    // out of range and NaN give INT_MIN, whose low byte is 0
    if !(-2147483648.0..2147483648.0).contains(&v) {
        0
    } else {
        v as i32 as u8
    }
}

/// 2^(e-136), 0 for e = 0 (color.c's cxponent).
#[inline]
fn exponent_scale(e: u8) -> f32 {
    if e == 0 {
        return 0.0;
    }
    let p = e as i32 - 136;
    if p >= -126 {
        f32::from_bits(((p + 127) as u32) << 23)
    } else {
        f32::from_bits(1u32 << (p + 149))
    }
}

/// setscolor's band of each sample: red at or above the red/green split, green at or
/// above the green/blue split, blue below. 6.0a's compiled loop steps the sample centres
/// two at a time in pairs (each lane adding twice the step), 4 samples per group, and
/// the rest from `(groups*4)*step + first centre` one step at a time; the centres are
/// computed the same way here so that a centre on a split falls on the same side.
fn bands(nc: usize, w: &[f32; 4]) -> [u8; MAXCSAMP] {
    let mut b = [0u8; MAXCSAMP];
    if nc == 3 {
        b[..3].copy_from_slice(&[0, 1, 2]);
        return b;
    }
    let band = |cwl: f64| -> u8 {
        if cwl >= w[1] as f64 {
            0
        } else if cwl >= w[2] as f64 {
            1
        } else {
            2
        }
    };
    let step = ((w[3] - w[0]) as f64) / nc as f64;
    let cwl0 = 0.5 * step + w[0] as f64;
    let grouped = nc & !3;
    let twice = step + step;
    let mut pair = [cwl0, step + cwl0];
    for k in 0..grouped / 2 {
        b[2 * k] = band(pair[0]);
        b[2 * k + 1] = band(pair[1]);
        pair = [pair[0] + twice, pair[1] + twice];
    }
    let mut cwl = grouped as f64 * step + cwl0;
    for v in b.iter_mut().take(nc).skip(grouped) {
        *v = band(cwl);
        cwl += step;
    }
    b
}

/// `sscanf(s, "%f %f %f %f")` into `w`, as 6.0a's wlsplitval: the numbers read are
/// stored, the rest of `w` kept. Returns how many were read.
pub fn scan_floats(s: &[u8], w: &mut [f32]) -> usize {
    let mut pos = 0;
    for (k, x) in w.iter_mut().enumerate() {
        let (d, n) = strtod(&s[pos..]);
        if n == 0 {
            return k;
        }
        let word = &s[pos..pos + n];
        // scanf rounds a decimal number straight to float
        *x = std::str::from_utf8(word)
            .ok()
            .and_then(|t| {
                t.trim_start_matches(|c: char| c.is_ascii_whitespace())
                    .parse()
                    .ok()
            })
            .unwrap_or(d as f32);
        pos += n;
    }
    w.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standard_range_puts_the_brightness_on_the_samples_nearest_the_peaks() {
        let s = Sampling::new(8, [780.0, 588.0, 480.0, 380.0]).unwrap();
        // centres 755 705 655 605 555 505 455 405: 605 for red, 555 green, 455 blue
        assert_eq!(s.cndx, [3, 4, 6]);
        assert_eq!(&s.bands[..8], &[0, 0, 0, 0, 1, 1, 2, 2]);
        assert_eq!(
            s.to_rgb(&[1.0, 1.0, 1.0, 5.0, 2.0, 4.0, 3.0, 1.0]),
            [2.0, 3.0, 2.0]
        );
        assert!(Sampling::new(2, [780.0, 588.0, 480.0, 380.0]).is_none());
        assert!(Sampling::new(4, [600.0, 0.0, 0.0, 560.0]).is_none());
        let r = Sampling::new(6, [380.0, 0.0, 0.0, 780.0]).unwrap();
        assert_eq!(r.wlpart, [780.0, 588.0, 480.0, 380.0]);
    }

    #[test]
    fn pixels_round_trip_through_the_common_exponent() {
        let s = Sampling::new(5, [780.0, 588.0, 480.0, 380.0]).unwrap();
        let bytes = [200u8, 10, 0, 128, 255, 130];
        let px = s.decode(&bytes);
        let mut out = Vec::new();
        s.encode(&px, &mut out);
        assert_eq!(out, bytes);
    }
}
