//! RGBE/XYZE pixel encoding (Radiance's `setcolr` / `colr_color`) and the one place
//! where brightness and luminance of Radiance RGB are defined.

/// Luminous efficacy of Radiance's uniform white, lm/W (`WHTEFFICACY` in color.h).
pub const WHITE_EFFICACY: f64 = 179.0;

// Nominal CRT primaries and equal-energy white of Radiance's color.h; the brightness
// coefficients below are derived from them with the same expressions (and so the same
// double rounding) as the CIE_rf/CIE_gf/CIE_bf macros, giving .265074126, .670114631,
// .064788360 (color.h's comment of .265074126 ... is stale; these are the compiled
// values) -- the "0.265 0.670 0.065" everyone quotes.
const X_R: f64 = 0.640;
const Y_R: f64 = 0.330;
const X_G: f64 = 0.290;
const Y_G: f64 = 0.600;
const X_B: f64 = 0.150;
const Y_B: f64 = 0.060;
const X_W: f64 = 1. / 3.;
const Y_W: f64 = 1. / 3.;
const CIE_D: f64 = X_R * (Y_G - Y_B) + X_G * (Y_B - Y_R) + X_B * (Y_R - Y_G);
const CIE_C_RD: f64 = (1. / Y_W) * (X_W * (Y_G - Y_B) - Y_W * (X_G - X_B) + X_G * Y_B - X_B * Y_G);
const CIE_C_GD: f64 = (1. / Y_W) * (X_W * (Y_B - Y_R) - Y_W * (X_B - X_R) - X_R * Y_B + X_B * Y_R);
const CIE_C_BD: f64 = (1. / Y_W) * (X_W * (Y_R - Y_G) - Y_W * (X_R - X_G) + X_R * Y_G - X_G * Y_R);

/// Weights of R, G, B in Radiance's `bright()`: the Y row of its RGB->XYZ matrix.
pub const RGB_TO_Y: [f64; 3] = [
    Y_R * CIE_C_RD / CIE_D,
    Y_G * CIE_C_GD / CIE_D,
    Y_B * CIE_C_BD / CIE_D,
];

/// The standard primaries (x, y) of red, green, blue and white (`stdprims`).
pub const STD_PRIMARIES: [[f64; 2]; 4] = [[X_R, Y_R], [X_G, Y_G], [X_B, Y_B], [X_W, Y_W]];

/// Radiance's `bright()`: photometric brightness of an RGB radiance, W/sr/m2 weighted.
#[inline]
pub fn bright(rgb: [f32; 3]) -> f64 {
    RGB_TO_Y[0] * rgb[0] as f64 + RGB_TO_Y[1] * rgb[1] as f64 + RGB_TO_Y[2] * rgb[2] as f64
}

/// Luminance in cd/m2 of a Radiance RGB radiance: `179 * bright(rgb)` (Radiance's
/// `luminance()` macro). The only definition in the workspace.
#[inline]
pub fn luminance(rgb: [f32; 3]) -> f64 {
    WHITE_EFFICACY * bright(rgb)
}

/// Split a positive finite double into mantissa in [0.5, 1) and exponent (C's frexp).
#[inline]
pub fn frexp(d: f64) -> (f64, i32) {
    let bits = d.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // Subnormal: scale into the normal range first.
        let (m, e) = frexp(d * f64::from_bits(0x4350_0000_0000_0000)); // 2^54
        return (m, e - 54);
    }
    let m = f64::from_bits((bits & !(0x7ff << 52)) | (1022 << 52));
    (m, biased - 1022)
}

/// C's conversion of a double in [0, 256] to `unsigned char` as x86-64 compilers emit
/// it (through int, so an exact 256.0 wraps to 0 as in Radiance's setcolr).
#[inline]
fn to_byte(v: f64) -> u8 {
    (v as i32) as u8
}

/// Encode a colour as RGBE exactly as Radiance's `setcolr()`: common exponent from
/// the largest component, mantissas truncated (not rounded), negatives to 0.
#[inline]
pub fn float_to_rgbe(c: [f32; 3]) -> [u8; 4] {
    let (r, g, b) = (c[0] as f64, c[1] as f64, c[2] as f64);
    let mut d = if r > g { r } else { g };
    if b > d {
        d = b;
    }
    if d <= 1e-32 || d.is_nan() {
        return [0, 0, 0, 0];
    }
    if d.is_infinite() {
        return [255, 255, 255, 255];
    }
    let (m, e) = frexp(d);
    let d = m * 256.0 / d;
    let comp = |v: f64| if v > 0.0 { to_byte(v * d) } else { 0 };
    [comp(r), comp(g), comp(b), (e + 128) as u8]
}

/// 2^(e-136) for every exponent byte: the scale of `colr_color()`.
static EXP_SCALE: [f32; 256] = {
    let mut t = [0.0f32; 256];
    let mut e = 1;
    while e < 256 {
        // 2^(e-136) as an f32 bit pattern; e-136 ranges over [-135, 119].
        let p = e as i32 - 136;
        t[e] = if p >= -126 {
            f32::from_bits(((p + 127) as u32) << 23)
        } else {
            f32::from_bits(1u32 << (p + 149))
        };
        e += 1;
    }
    t
};

/// Decode RGBE to floats as Radiance's `colr_color()`: mantissa + 0.5 times 2^(e-136)
/// (exact in f32, so this equals the C double computation stored to float).
#[inline]
pub fn rgbe_to_float(c: [u8; 4]) -> [f32; 3] {
    if c[3] == 0 {
        return [0.0; 3];
    }
    let f = EXP_SCALE[c[3] as usize];
    [
        (c[0] as f32 + 0.5) * f,
        (c[1] as f32 + 0.5) * f,
        (c[2] as f32 + 0.5) * f,
    ]
}

#[cfg(test)]
#[allow(clippy::excessive_precision)] // expected values are printed %.17g digits
mod tests {
    use super::*;

    #[test]
    fn brightness_weights_are_radiances_derived_values() {
        // printf("%.17g") of CIE_rf, CIE_gf, CIE_bf from a C program including Radiance's
        // color.h (gcc, x86-64): the same double expressions, so bit-identical.
        assert_eq!(RGB_TO_Y[0], 0.26510582010582007);
        assert_eq!(RGB_TO_Y[1], 0.67010582010581987);
        assert_eq!(RGB_TO_Y[2], 0.064788359788359784);
        // Weights of a white-balanced system sum to 1 (rounding only: 1e-12).
        assert!((RGB_TO_Y.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn white_is_179_cd_per_m2() {
        // luminance(1,1,1) = 179 * sum of weights = 179 (rounding only).
        assert!((luminance([1.0, 1.0, 1.0]) - 179.0).abs() < 1e-9);
    }

    #[test]
    fn setcolr_of_one_is_128_128_128_129() {
        // WHTCOLR of color.h is {128,128,128,COLXS+1}: exact, by hand.
        assert_eq!(float_to_rgbe([1.0, 1.0, 1.0]), [128, 128, 128, 129]);
        assert_eq!(float_to_rgbe([0.0, 0.0, 0.0]), [0, 0, 0, 0]);
        assert_eq!(float_to_rgbe([-1.0, 0.5, 0.0]), [0, 128, 0, 128]);
        // 1.5 -> frexp 0.75*2^1 -> 192 at exponent 129; 0.1*256/2 = 12.8 truncates to 12.
        assert_eq!(float_to_rgbe([1.5, 0.1, 0.0]), [192, 12, 0, 129]);
    }

    #[test]
    fn colr_color_adds_half_a_step() {
        // (128+0.5) * 2^(129-136) = 1.00390625 exactly.
        assert_eq!(rgbe_to_float([128, 128, 128, 129]), [1.00390625; 3]);
        assert_eq!(rgbe_to_float([5, 6, 7, 0]), [0.0; 3]);
        // Smallest exponent: 0.5 * 2^-135 is representable as an f32 subnormal.
        assert_eq!(rgbe_to_float([0, 0, 1, 1])[2], 1.5 * 2f32.powi(-135));
        assert_eq!(rgbe_to_float([255, 0, 0, 255])[0], 255.5 * 2f32.powi(119));
    }

    #[test]
    fn every_normalised_rgbe_survives_decode_encode() {
        // A normalised RGBE (largest mantissa >= 128) decodes to (m+.5)2^k; setcolr maps
        // it back to m exactly: checked for every exponent and a sweep of mantissas.
        // Exponents below 24 give values under setcolr's 1e-32 floor (checked below).
        for e in 24..=255u8 {
            for m in (128..=255u8).step_by(7) {
                for o in [0u8, 1, 64, 127] {
                    let c = [m, o, m / 2, e];
                    assert_eq!(float_to_rgbe(rgbe_to_float(c)), c, "{c:?}");
                }
            }
        }
        // 255.5 * 2^(23-136) = 2.46e-32 > 1e-32 survives; 255.5 * 2^(20-136) = 3.1e-33 is black.
        assert_eq!(
            float_to_rgbe(rgbe_to_float([255, 0, 0, 23])),
            [255, 0, 0, 23]
        );
        assert_eq!(float_to_rgbe(rgbe_to_float([255, 0, 0, 20])), [0, 0, 0, 0]);
    }
}
