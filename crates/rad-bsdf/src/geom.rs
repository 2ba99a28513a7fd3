//! The direction mappings the BSDF library shares: Shirley-Chiu's square-to-disk map and its
//! inverse (the tensor tree's coordinates), SDmultiSamp's walk along 6.0a's Hilbert curve that
//! turns one random variable into a stratified point in the unit square, and rotation
//! about the surface normal.

use glam::DVec3;
use std::f64::consts::{FRAC_PI_4, PI};

/// Map a point of [0,1]^2 to the unit disk (Shirley & Chiu 1997, as disk2square.c maps it,
/// with its radius shrunk by 1e-13 so that the rim stays inside).
pub fn square_to_disk(sx: f64, sy: f64) -> (f64, f64) {
    let a = 2.0 * sx - 1.0;
    let b = 2.0 * sy - 1.0;
    let (r, phi) = if a > -b {
        if a > b {
            (a, FRAC_PI_4 * (b / a))
        } else {
            (b, FRAC_PI_4 * (2.0 - a / b))
        }
    } else if a < b {
        (-a, FRAC_PI_4 * (4.0 + b / a))
    } else {
        (
            -b,
            if b != 0.0 {
                FRAC_PI_4 * (6.0 - a / b)
            } else {
                0.0
            },
        )
    };
    let r = r * 0.9999999999999;
    (r * phi.cos(), r * phi.sin())
}

/// The inverse of [`square_to_disk`].
pub fn disk_to_square(dx: f64, dy: f64) -> [f64; 2] {
    let r = (dx * dx + dy * dy).sqrt();
    let mut phi = dy.atan2(dx);
    if phi < -FRAC_PI_4 {
        phi += 2.0 * PI;
    }
    let (a, b) = if phi < FRAC_PI_4 {
        (r, phi * r / FRAC_PI_4)
    } else if phi < 3.0 * FRAC_PI_4 {
        (-(phi - PI / 2.0) * r / FRAC_PI_4, r)
    } else if phi < 5.0 * FRAC_PI_4 {
        (-r, (phi - PI) * -r / FRAC_PI_4)
    } else {
        (-(phi - 3.0 * PI / 2.0) * -r / FRAC_PI_4, -r)
    };
    [
        a * (0.5 / 0.9999999999999) + 0.5,
        b * (0.5 / 0.9999999999999) + 0.5,
    ]
}

/// Bits per coordinate of the Hilbert walk of [`multi_sample`] (bsdf.c SDmultiSamp: the
/// 63 usable bits of its 64-bit index shared by two coordinates).
const MULTI_SAMPLE_BITS: u32 = 31;

/// One random variable in [0,1) as a point of the unit square, stratified along 6.0a's
/// Hilbert curve as bsdf.c's SDmultiSamp does for two dimensions, jittered within its
/// cell by `jitter` (a uniform random number source; y's jitter drawn first, as there).
pub fn multi_sample(x: f64, jitter: &mut dyn FnMut() -> f64) -> [f64; 2] {
    let x = x.clamp(0.0, 0.999999999999999);
    let index = (x * (1u64 << (2 * MULTI_SAMPLE_BITS)) as f64) as u64;
    let (cx, cy) = crate::hilbert::index_to_cell(MULTI_SAMPLE_BITS, index);
    let scale = 1.0 / (1u64 << MULTI_SAMPLE_BITS) as f64;
    let jy = jitter();
    let jx = jitter();
    [scale * (cx as f64 + jx), scale * (cy as f64 + jy)]
}

/// Rotate `v` about the unit axis `axis` by `theta` radians (Radiance's spinvector()).
pub fn spin(v: DVec3, axis: DVec3, theta: f64) -> DVec3 {
    let (s, c) = theta.sin_cos();
    if s == 0.0 && c == 1.0 {
        return v;
    }
    let d = v.dot(axis) * (1.0 - c);
    v * c + axis * d + axis.cross(v) * s
}

/// A direction on the hemisphere from a point of the unit square (uniform in projected
/// solid angle), below the surface when `front` is false.
pub fn square_to_hemisphere(sq: [f64; 2], front: bool) -> DVec3 {
    let (x, y) = square_to_disk(sq[0], sq[1]);
    let z2 = 1.0 - x * x - y * y;
    let z = if z2 > 0.0 { z2.sqrt() } else { 0.0 };
    DVec3::new(x, y, if front { z } else { -z })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disk_and_square_maps_invert_each_other() {
        // round trip to 1e-9 (the maps are exact inverses up to f64 rounding and the
        // 1e-13 shrink, which cancels)
        for i in 0..50 {
            for j in 0..50 {
                let (sx, sy) = ((i as f64 + 0.5) / 50.0, (j as f64 + 0.5) / 50.0);
                let (dx, dy) = square_to_disk(sx, sy);
                let s = disk_to_square(dx, dy);
                assert!((s[0] - sx).abs() < 1e-9 && (s[1] - sy).abs() < 1e-9);
            }
        }
    }
}
