//! The picture reduction test/renders/Makefile applies before comparing renders
//! (`pfilt -1 -r 1 -x 128 -y 128 -pa 1`): a box reduction and pfilt's one-pass Gaussian.

use super::*;

/// Shrink a picture to `width` x `height` by averaging the input pixels each output
/// pixel covers (box filter; fractional coverage at the edges is weighted).
pub fn reduce_box(pic: &Picture, width: usize, height: usize) -> Picture {
    let mut out = Picture {
        header: pic.header.clone(),
        width,
        height,
        pixels: vec![[0.0; 3]; width * height],
    };
    if width == 0 || height == 0 || pic.width == 0 || pic.height == 0 {
        return out;
    }
    let sx = pic.width as f64 / width as f64;
    let sy = pic.height as f64 / height as f64;
    for oy in 0..height {
        let (y0, y1) = (oy as f64 * sy, (oy + 1) as f64 * sy);
        for ox in 0..width {
            let (x0, x1) = (ox as f64 * sx, (ox + 1) as f64 * sx);
            let mut acc = [0f64; 3];
            let mut wsum = 0.0;
            let mut y = y0.floor() as usize;
            while (y as f64) < y1 && y < pic.height {
                let wy = (y1.min(y as f64 + 1.0) - y0.max(y as f64)).max(0.0);
                let mut x = x0.floor() as usize;
                while (x as f64) < x1 && x < pic.width {
                    let wx = (x1.min(x as f64 + 1.0) - x0.max(x as f64)).max(0.0);
                    let w = wx * wy;
                    let p = pic.get(x, y);
                    for k in 0..3 {
                        acc[k] += w * p[k] as f64;
                    }
                    wsum += w;
                    x += 1;
                }
                y += 1;
            }
            if wsum > 0.0 {
                out.set(
                    ox,
                    oy,
                    [
                        (acc[0] / wsum) as f32,
                        (acc[1] / wsum) as f32,
                        (acc[2] / wsum) as f32,
                    ],
                );
            }
        }
    }
    out
}

/// Output size of Radiance's `pfilt -x ncols -y nrows [-pa outaspect]` for an input of
/// xres x yres with pixel aspect `inpaspect` (1 for square pixels): the -pa fit of
/// pfilt.c (outaspect <= .01 leaves the size as asked).
pub fn pfilt_output_size(
    xres: usize,
    yres: usize,
    ncols: usize,
    nrows: usize,
    outaspect: f64,
    inpaspect: f64,
) -> (usize, usize) {
    let (mut nc, mut nr) = (ncols as i64, nrows as i64);
    if outaspect > 0.01 {
        let d = inpaspect * yres as f64 / xres as f64 / outaspect;
        if d * nc as f64 > nr as f64 {
            nc = (nr as f64 / d) as i64;
        } else {
            nr = (nc as f64 * d) as i64;
        }
    }
    (nc.max(0) as usize, nr.max(0) as usize)
}

/// Radiance's single-pass Gaussian reduction `pfilt -1 -r rad -x ncols -y nrows`
/// (pf3.c dogauss, float arithmetic as there): each output pixel is the normalised
/// Gaussian-weighted sum of the input pixels within 2 rad output pixels. With
/// `pfilt_output_size(.., 1.0, 1.0)` this is test/renders' `pfilt -1 -r 1 -x 128 -y 128
/// -pa 1` before radcompare. The picture is taken in the standard (-Y +X) order.
pub fn pfilt_gauss(pic: &Picture, ncols: usize, nrows: usize, rad: f64) -> Picture {
    let (xres, yres) = (pic.width, pic.height);
    let mut out = Picture {
        header: pic.header.clone(),
        width: ncols,
        height: nrows,
        pixels: vec![[0.0; 3]; ncols * nrows],
    };
    if ncols == 0 || nrows == 0 || xres == 0 || yres == 0 {
        return out;
    }
    let x_c = ncols as f64 / xres as f64;
    let y_r = nrows as f64 / yres as f64;
    let mut rad = if rad <= 1e-6 { 0.6 } else { rad };
    if nrows >= yres && ncols >= xres {
        rad *= (y_r + x_c) / 2.0;
    }
    const CHECKRAD: f64 = 2.0;
    let xrad = (CHECKRAD * rad / x_c + 1.0) as i64;
    let yrad = (CHECKRAD * rad / y_r + 1.0) as i64;
    // initmask(): the lookup table of exp(-r^2) in steps of 0.05, flat inside d.
    let gtabsiz = (444.0 * CHECKRAD * CHECKRAD) as usize;
    let d = x_c * y_r * 0.25 / (rad * rad);
    let mut table = vec![0f32; gtabsiz];
    table[0] = (-d).exp() as f32;
    for (x, t) in table.iter_mut().enumerate().skip(1) {
        *t = if x as f64 * 0.05 <= d {
            (-d).exp() as f32
        } else {
            (-(x as f64) * 0.05).exp() as f32
        };
    }
    let look = |v: f64| -> f32 {
        let i = (20. * v + 0.5) as usize;
        table.get(i).copied().unwrap_or(0.0)
    };
    // Radiance 6's scalescolor converts the factor to float first.
    for r in 0..nrows {
        let ycent = ((r as f64 + 0.5) * yres as f64 / nrows as f64) as i64;
        for c in 0..ncols {
            let xcent = ((c as f64 + 0.5) * xres as f64 / ncols as f64) as i64;
            let mut wsum = 1e-6f64;
            let mut csum = [0f32; 3];
            for y in (ycent - yrad)..=(ycent + yrad) {
                if y < 0 {
                    continue;
                }
                if y >= yres as i64 {
                    break;
                }
                let dy = (y_r * (y as f64 + 0.5) - (r as f64 + 0.5)) / rad;
                for x in (xcent - xrad)..=(xcent + xrad) {
                    if x < 0 || x >= xres as i64 {
                        continue;
                    }
                    let dx = (x_c * (x as f64 + 0.5) - (c as f64 + 0.5)) / rad;
                    let weight = look(dx * dx + dy * dy);
                    wsum += weight as f64;
                    let p = pic.get(x as usize, y as usize);
                    for k in 0..3 {
                        csum[k] += p[k] * weight;
                    }
                }
            }
            let f = (1.0 / wsum) as f32;
            out.set(c, r, [csum[0] * f, csum[1] * f, csum[2] * f]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_reduction_averages_covered_pixels() {
        let mut p = Picture::new(4, 2);
        for (i, px) in p.pixels.iter_mut().enumerate() {
            *px = [i as f32; 3];
        }
        // 4x2 -> 2x1: (0+1+4+5)/4 = 2.5 and (2+3+6+7)/4 = 4.5, by hand.
        let r = reduce_box(&p, 2, 1);
        assert_eq!(r.pixels, vec![[2.5; 3], [4.5; 3]]);
        // 4x2 -> 3x1: first pixel covers x in [0, 4/3): (0+4) + (1+5)/3 over 2*(4/3).
        let r = reduce_box(&p, 3, 1);
        assert!((r.pixels[0][0] as f64 - (4.0 + 6.0 / 3.0) / (8.0 / 3.0)).abs() < 1e-6);
    }
}
