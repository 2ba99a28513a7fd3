//! A tensor tree's colour as 6.0a carries it (bsdf_t.c): CIE u' and v' trees beside the Y
//! tree, each of its own resolution. The Lambertian part is taken out per channel of the
//! sharpened RGB space (bsdf_t.c subtract_min_RGB): the smallest R, G and B over the Y
//! tree's leaves, each leaf coloured by the u', v' averaged over it; then every u' and v'
//! leaf is recoloured to the chromaticity of what is left there.
//!
//! 6.0a rebuilds the u' and v' trees of an isotropic (3D) tree without the unused half of
//! its incident coordinate, and the rebuilt tree, holding empty branches there, is then
//! dropped whole (SDsimplifyTre returns nothing for a tree with an empty branch): the
//! component is left with its Y tree and the colours of the three sharpened primaries,
//! and its lookups give one channel, so they take the first primary's chromaticity (a
//! saturated red, checkBSDF's "Color: 0"). Reproduced as it is: the non-diffuse part of a
//! coloured isotropic tree that has a Lambertian part is red in 6.0a and here.

use crate::color::{self, Xy};
use crate::tree::Tree;

/// The u' and v' trees of a coloured component.
#[derive(Debug, Clone)]
pub struct UvTrees {
    pub u: Tree,
    pub v: Tree,
}

/// Radiance's FHUGE: the start of a running minimum.
const FHUGE: f64 = 1e10;

/// CIE (x, y) of (u', v') (bsdf_t.c SDyuv2rgb's first step); white where v' gives no
/// chromaticity (a zero or unreadable entry, where 6.0a would divide by zero).
pub fn uv_chroma(u: f64, v: f64) -> Xy {
    let d = 1.0 / (6.0 * u - 16.0 * v + 12.0);
    let xy = [9.0 * u * d, 4.0 * v * d];
    if xy[1] > 0.0 && xy[0].is_finite() && xy[1].is_finite() {
        xy
    } else {
        color::WHITE
    }
}

/// Sharpened RGB of luminance `y` at (u', v'), in f32 as bsdf_t.c keeps it.
fn yuv_to_sharp(y: f64, u: f64, v: f64) -> [f32; 3] {
    color::to_sharp(uv_chroma(u, v), y).map(|c| c as f32)
}

/// The box [cmin, cmin + csiz) of a leaf, None for a leaf in the unused half of an
/// isotropic tree (6.0a skips those).
fn leaf_box(ndim: usize, cmin: &[f64; 4], csiz: f64) -> Option<[f64; 4]> {
    if ndim == 3 && cmin[0] + 0.5 * csiz >= 0.5 {
        return None;
    }
    Some(cmin.map(|c| c + csiz))
}

/// New u' (`want_u`) or v' for each leaf of `tree` (one of `uv`): the chromaticity of
/// the leaf's sharpened RGB less `min` (each channel kept at 1e-5 x Y or more), the leaf's
/// Y and other coordinate averaged over it (bsdf_t.c adjust_utree, adjust_vtree).
fn recoloured(y: &Tree, uv: &UvTrees, want_u: bool, min: [f32; 3]) -> Vec<(usize, f32)> {
    let tree = if want_u { &uv.u } else { &uv.v };
    let mut out = Vec::new();
    tree.leaves(&mut |k, cmin, csiz| {
        let Some(cmax) = leaf_box(y.ndim, cmin, csiz) else {
            return;
        };
        let own = tree.value_at(k) as f64;
        let yval = y.avg(cmin, &cmax);
        let rgb = if want_u {
            yuv_to_sharp(yval, own, uv.v.avg(cmin, &cmax))
        } else {
            yuv_to_sharp(yval, uv.u.avg(cmin, &cmax), own)
        };
        let floor = (1e-5 * yval) as f32;
        let left = [0, 1, 2].map(|c| {
            let d = rgb[c] - min[c];
            if d < floor {
                floor
            } else {
                d
            }
        });
        let (xy, _) = color::from_sharp(left.map(f64::from));
        let den = -2.0 * xy[0] + 12.0 * xy[1] + 3.0;
        let w = if want_u {
            4.0 * xy[0] / den
        } else {
            9.0 * xy[1] / den
        };
        out.push((k, w as f32));
    });
    out
}

/// The colour of a tensor-tree component after its Lambertian part is out.
#[derive(Debug, Clone)]
pub enum TreeColour {
    /// CIE u' and v' trees.
    Uv(Box<UvTrees>),
    /// Every value of this chromaticity (6.0a's isotropic trees that lost their colour
    /// trees: the first sharpened primary).
    Fixed(Xy),
}

/// The chromaticity 6.0a gives a one-channel value of a coloured tree: its first
/// sharpened primary's (bsdf_t.c tt_RGB_prim[0], the component's cspec[0]).
pub fn first_primary() -> Xy {
    color::from_sharp([1.0, 0.0, 0.0]).0
}

/// Take the smallest colour out of a coloured tree as its Lambertian part (bsdf_t.c
/// subtract_min_RGB): returns its hemispherical CIE Y and chromaticity, 0 (and nothing
/// changed) where it is at or below 0.01/pi, and the colour left to the tree.
pub fn subtract_min_rgb(y: &mut Tree, mut uv: UvTrees) -> (f64, Xy, TreeColour) {
    let mut min = [FHUGE as f32; 3];
    {
        let yt: &Tree = y;
        yt.leaves(&mut |k, cmin, csiz| {
            let Some(cmax) = leaf_box(yt.ndim, cmin, csiz) else {
                return;
            };
            let rgb = yuv_to_sharp(
                yt.value_at(k) as f64,
                uv.u.avg(cmin, &cmax),
                uv.v.avg(cmin, &cmax),
            );
            for c in 0..3 {
                if rgb[c] < min[c] {
                    min[c] = rgb[c];
                }
            }
        });
    }
    let (xy, ymin) = color::from_sharp(min.map(f64::from));
    // (a tree with no leaves leaves the minimum at FHUGE)
    if ymin >= 0.5 * FHUGE || ymin <= 0.01 / std::f64::consts::PI {
        return (0.0, color::WHITE, TreeColour::Uv(Box::new(uv)));
    }
    let lamb = std::f64::consts::PI * ymin;
    let colour = if y.ndim == 3 {
        // 6.0a's rebuilt trees are dropped (the module's note)
        TreeColour::Fixed(first_primary())
    } else {
        // both new trees from the old ones (and the Y tree before its minimum is out),
        // then both replaced
        let new_u = recoloured(y, &uv, true, min);
        let new_v = recoloured(y, &uv, false, min);
        for (k, w) in new_u {
            uv.u.values_mut()[k] = w;
        }
        for (k, w) in new_v {
            uv.v.values_mut()[k] = w;
        }
        TreeColour::Uv(Box::new(uv))
    };
    let ym = ymin as f32;
    for v in y.values_mut() {
        *v = (*v - ym).max(0.0);
    }
    (lamb, xy, colour)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uv_of_white_is_white() {
        // u', v' of x = y = 1/3: 4/19, 9/19
        let xy = uv_chroma(4.0 / 19.0, 9.0 / 19.0);
        assert!((xy[0] - 1.0 / 3.0).abs() < 1e-12 && (xy[1] - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(uv_chroma(0.0, 0.0), color::WHITE);
    }

    #[test]
    fn grey_trees_give_a_grey_lambertian_part() {
        // a uniform 4D tree of Y 0.1 at white: the whole of it is Lambertian (pi x 0.1 to
        // the 4-digit agreement of the sharpening matrices), nothing left but 1e-5 x Y
        let mut y = Tree::parse("{0.1}", 4, &mut 0).unwrap();
        let uv = UvTrees {
            u: Tree::parse("{0.2105263}", 4, &mut 0).unwrap(),
            v: Tree::parse("{0.4736842}", 4, &mut 0).unwrap(),
        };
        let (lamb, xy, c) = subtract_min_rgb(&mut y, uv);
        assert!(matches!(c, TreeColour::Uv(_)));
        assert!((lamb / std::f64::consts::PI - 0.1).abs() < 1e-4, "{lamb}");
        assert!((xy[0] - 1.0 / 3.0).abs() < 1e-3 && (xy[1] - 1.0 / 3.0).abs() < 1e-3);
        assert!(y.lookup(&[0.5; 4]).0 < 1e-4);
    }
}
