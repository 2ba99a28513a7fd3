//! The colour of BSDF values as 6.0a carries it (ccolor.c, bsdf_m.c): a value is CIE Y
//! with a chromaticity (x, y); a Klems file's CIE-X and CIE-Z matrices give each entry its
//! chromaticity, and the Lambertian part is taken out per channel of the "sharpened" RGB
//! space (ccolor.c XYZtoSharp), where a minimum of each primary can be subtracted without
//! leaving the gamut.

/// CIE (x, y) chromaticity.
pub type Xy = [f64; 2];

/// Equal-energy white, the chromaticity of a grey value (ccolor.c c_dfcolor).
pub const WHITE: Xy = [1.0 / 3.0, 1.0 / 3.0];

/// XYZ to sharpened RGB (ccolor.c XYZtoSharp, float there).
const XYZ_TO_SHARP: [[f64; 3]; 3] = [
    [1.2694, -0.0988, -0.1706],
    [-0.8364, 1.8006, 0.0357],
    [0.0297, -0.0315, 1.0018],
];

/// Sharpened RGB to XYZ (ccolor.c XYZfromSharp).
const XYZ_FROM_SHARP: [[f64; 3]; 3] = [
    [0.8156, 0.0472, 0.1372],
    [0.3791, 0.5769, 0.0440],
    [-0.0123, 0.0167, 0.9955],
];

/// CIE XYZ of chromaticity `xy` at luminance `y` (ccyrgb.c ccy2rgb's first half).
pub fn xyz(xy: Xy, y: f64) -> [f64; 3] {
    let d = xy[0] / xy[1];
    [d * y, y, (1.0 / xy[1] - d - 1.0) * y]
}

/// Chromaticity of an XYZ triple, white where it has no sum.
pub fn chroma_of(xyz: [f64; 3]) -> Xy {
    let s = xyz[0] + xyz[1] + xyz[2];
    if s > 0.0 {
        [xyz[0] / s, xyz[1] / s]
    } else {
        WHITE
    }
}

fn mat(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
}

/// Sharpened RGB of chromaticity `xy` at luminance `y` (ccolor.c c_toSharpRGB).
pub fn to_sharp(xy: Xy, y: f64) -> [f64; 3] {
    mat(&XYZ_TO_SHARP, xyz(xy, y))
}

/// Chromaticity and luminance of a sharpened RGB triple (ccolor.c c_fromSharpRGB: white
/// where the luminance is at or below 1e-6).
pub fn from_sharp(rgb: [f64; 3]) -> (Xy, f64) {
    let v = mat(&XYZ_FROM_SHARP, rgb);
    if v[1] <= 1e-6 {
        return (WHITE, v[1]);
    }
    (chroma_of(v), v[1])
}

/// The chromaticities 6.0a may store for `xy` (ccolor.c c_encodeChroma: u' and v' in
/// steps of 1/410, each rounded up or down at random, c_decodeChroma back to x, y): the
/// lattice points around it, one or both ways in each coordinate.
pub fn encodings(xy: Xy) -> impl Iterator<Item = Xy> {
    const UV_NORMF: f64 = 410.0;
    let df = UV_NORMF / (-2.0 * xy[0] + 12.0 * xy[1] + 3.0);
    let steps = |t: f64| {
        let f = t.floor();
        let lo = f.clamp(0.0, 255.0);
        let hi = if t > f {
            (f + 1.0).clamp(0.0, 255.0)
        } else {
            lo
        };
        [lo, hi]
    };
    let (us, vs) = (steps(4.0 * xy[0] * df), steps(9.0 * xy[1] * df));
    (0..4).map(move |k| {
        let (up, vp) = (us[k & 1] / UV_NORMF, vs[k >> 1] / UV_NORMF);
        let d = 1.0 / (6.0 * up - 16.0 * vp + 12.0);
        [9.0 * up * d, 4.0 * vp * d]
    })
}

/// The luminance of one unit of each sharpened primary (bsdf_m.c mtx_RGB_coef).
pub fn sharp_luminance() -> [f64; 3] {
    XYZ_FROM_SHARP[1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sharp_round_trip_keeps_chromaticity_and_luminance() {
        // the two matrices are 4-digit inverses of each other: 1e-3 is their agreement
        for xy in [WHITE, [0.64, 0.33], [0.3, 0.6], [0.15, 0.06]] {
            let (back, y) = from_sharp(to_sharp(xy, 0.7));
            assert!((y - 0.7).abs() < 1e-3, "{xy:?}: Y {y}");
            assert!((back[0] - xy[0]).abs() < 1e-3 && (back[1] - xy[1]).abs() < 1e-3);
        }
    }

    #[test]
    fn white_is_equal_xyz() {
        let v = xyz(WHITE, 2.0);
        assert!(v.iter().all(|c| (c - 2.0).abs() < 1e-12));
    }
}
