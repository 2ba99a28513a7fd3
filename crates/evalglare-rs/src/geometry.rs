//! View geometry exactly as evalglare's pictool computes it: Radiance's `setview`/`viewray`,
//! the per-pixel solid angle from the four corner rays, and the angles (sigma, tau, vertical
//! and horizontal) that the position index needs.
//!
//! evalglare merges glare sources by comparing `acos(dot(dir_a, dir_b)) * 2` with a search
//! radius, so which pixels join which source depends on the last bit of each direction.
//! This module therefore repeats Radiance's arithmetic operation by operation (its
//! `normalize` with the first-order shortcut near unit length, its cross product, its
//! fisheye formulas) instead of calling a generic view library.

use rad_cli::cfmt::{fmt_f, fmt_g};

/// A 3-vector of doubles, Radiance's `FVECT`.
pub type V3 = [f64; 3];

/// Radiance's `FTINY` for double-precision builds.
pub const FTINY: f64 = 1e-6;

/// Radiance's `PI` (math.h `M_PI`).
pub const PI: f64 = std::f64::consts::PI;

#[inline]
pub fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
pub fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Radiance's `normalize()` (fvect.c): near unit length it uses a first-order
/// approximation instead of a square root; returns the old length (0 leaves `v` alone).
/// In the arithmetic of evalglare 3.06's binary (a -ffast-math build): the squared length
/// summed as x^2 + (y^2 + z^2) and the approximation as (d + 1) * 0.5. pictool normalises
/// the view direction on every angle call, so its fixed point, and from it every pixel
/// direction and solid angle, depends on these last bits.
#[inline]
pub fn normalize(v: &mut V3) -> f64 {
    let mut d = v[0] * v[0] + (v[1] * v[1] + v[2] * v[2]);
    if d == 0.0 {
        return 0.0;
    }
    let len;
    if d <= 1.0 + FTINY && d >= 1.0 - FTINY {
        len = (d + 1.0) * 0.5;
        d = 2.0 - len;
    } else {
        len = d.sqrt();
        d = 1.0 / len;
    }
    v[0] *= d;
    v[1] *= d;
    v[2] *= d;
    len
}

/// Radiance's view types (`-vt?`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewKind {
    Perspective,
    Parallel,
    Cylindrical,
    Hemispherical,
    Angular,
    Planisphere,
}

impl ViewKind {
    /// The letter after `-vt`.
    pub fn letter(self) -> char {
        match self {
            ViewKind::Perspective => 'v',
            ViewKind::Parallel => 'l',
            ViewKind::Cylindrical => 'c',
            ViewKind::Hemispherical => 'h',
            ViewKind::Angular => 'a',
            ViewKind::Planisphere => 's',
        }
    }
}

/// sin(horiz / 2) and sin(vert / 2) as evalglare 3.06's `setview` takes them for -vth and
/// -vts views: one call of glibc's two-lane vector sine (its compiler vectorised the pair),
/// which differs from scalar sine in the last bits (see `mvec`).
fn half_size_sines(horiz: f64, vert: f64) -> [f64; 2] {
    crate::mvec::sin2([horiz * (PI / 360.), vert * (PI / 360.)])
}

/// A view with the derived vectors of Radiance's `setview`.
#[derive(Debug, Clone, PartialEq)]
pub struct EvalView {
    pub kind: ViewKind,
    pub vp: V3,
    pub vdir: V3,
    pub vup: V3,
    pub vdist: f64,
    pub horiz: f64,
    pub vert: f64,
    pub hoff: f64,
    pub voff: f64,
    pub vfore: f64,
    pub vaft: f64,
    pub hvec: V3,
    pub vvec: V3,
    pub hn2: f64,
    pub vn2: f64,
}

impl EvalView {
    /// An unset-up view from its command-line parameters.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        kind: ViewKind,
        vp: V3,
        vdir: V3,
        vup: V3,
        horiz: f64,
        vert: f64,
        hoff: f64,
        voff: f64,
        vfore: f64,
        vaft: f64,
    ) -> EvalView {
        EvalView {
            kind,
            vp,
            vdir,
            vup,
            vdist: 1.0,
            horiz,
            vert,
            hoff,
            voff,
            vfore,
            vaft,
            hvec: [0.0; 3],
            vvec: [0.0; 3],
            hn2: 0.0,
            vn2: 0.0,
        }
    }

    /// Radiance's `setview()`: normalise, derive `hvec`/`vvec`, check the view size.
    /// The error strings are Radiance's.
    pub fn setup(&mut self) -> Result<(), &'static str> {
        const ILL_HORIZ: &str = "illegal horizontal view size";
        const ILL_VERT: &str = "illegal vertical view size";
        if (self.vfore < -FTINY) | (self.vaft < -FTINY)
            || (self.vaft > FTINY) & (self.vaft <= self.vfore)
        {
            return Err("illegal fore/aft clipping plane");
        }
        if self.vdist <= FTINY {
            return Err("illegal view distance");
        }
        self.vdist *= normalize(&mut self.vdir);
        if self.vdist == 0.0 {
            return Err("zero view direction");
        }
        if normalize(&mut self.vup) == 0.0 {
            return Err("zero view up vector");
        }
        self.hvec = cross(&self.vdir, &self.vup);
        if normalize(&mut self.hvec) == 0.0 {
            return Err("view up parallel to view direction");
        }
        self.vvec = cross(&self.hvec, &self.vdir);
        if self.horiz <= FTINY {
            return Err(ILL_HORIZ);
        }
        if self.vert <= FTINY {
            return Err(ILL_VERT);
        }
        match self.kind {
            ViewKind::Parallel => {
                self.hn2 = self.horiz;
                self.vn2 = self.vert;
            }
            ViewKind::Perspective => {
                if self.horiz >= 180.0 - FTINY {
                    return Err(ILL_HORIZ);
                }
                if self.vert >= 180.0 - FTINY {
                    return Err(ILL_VERT);
                }
                self.hn2 = 2.0 * (self.horiz * (PI / 360.)).tan();
                self.vn2 = 2.0 * (self.vert * (PI / 360.)).tan();
            }
            ViewKind::Cylindrical => {
                if self.horiz > 360.0 + FTINY {
                    return Err(ILL_HORIZ);
                }
                if self.vert >= 180.0 - FTINY {
                    return Err(ILL_VERT);
                }
                self.hn2 = self.horiz * (PI / 180.0);
                self.vn2 = 2.0 * (self.vert * (PI / 360.)).tan();
            }
            ViewKind::Angular => {
                if self.horiz > 360.0 + FTINY {
                    return Err(ILL_HORIZ);
                }
                if self.vert > 360.0 + FTINY {
                    return Err(ILL_VERT);
                }
                self.hn2 = self.horiz * (PI / 180.0);
                self.vn2 = self.vert * (PI / 180.0);
            }
            ViewKind::Hemispherical => {
                if self.horiz > 180.0 + FTINY {
                    return Err(ILL_HORIZ);
                }
                if self.vert > 180.0 + FTINY {
                    return Err(ILL_VERT);
                }
                let [sh, sv] = half_size_sines(self.horiz, self.vert);
                self.hn2 = 2.0 * sh;
                self.vn2 = 2.0 * sv;
            }
            ViewKind::Planisphere => {
                if self.horiz >= 360.0 - FTINY {
                    return Err(ILL_HORIZ);
                }
                if self.vert >= 360.0 - FTINY {
                    return Err(ILL_VERT);
                }
                let [sh, sv] = half_size_sines(self.horiz, self.vert);
                let [ch, cv] =
                    crate::mvec::cos2([self.horiz * (PI / 360.), self.vert * (PI / 360.)]);
                self.hn2 = 2. * sh / (1.0 + ch);
                self.vn2 = 2. * sv / (1.0 + cv);
            }
        }
        if self.kind != ViewKind::Angular && self.kind != ViewKind::Planisphere {
            if self.kind != ViewKind::Cylindrical {
                for c in &mut self.hvec {
                    *c *= self.hn2;
                }
            }
            for c in &mut self.vvec {
                *c *= self.vn2;
            }
        }
        self.hn2 *= self.hn2;
        self.vn2 *= self.vn2;
        Ok(())
    }

    /// pictool's angle functions (`pict_get_hangle`, `pict_get_sigma` ...) normalise the
    /// view's vdir and vup in place on every call, after the pixel caches were made with
    /// the vectors `setup` left; this reaches the fixed point those calls settle on.
    /// Returns whether vdir changed (the rays of later pictool calls then differ from the
    /// cached ones in the last bits).
    pub fn settle(&mut self) -> bool {
        let before = self.vdir;
        for _ in 0..8 {
            let (d, u) = (self.vdir, self.vup);
            normalize(&mut self.vdir);
            normalize(&mut self.vup);
            if d == self.vdir && u == self.vup {
                break;
            }
        }
        before != self.vdir
    }

    /// Radiance's `viewray()` direction for image coordinates `x, y` in [0,1] from the
    /// bottom-left; `None` where Radiance returns -1 (outside a fisheye's circle).
    #[inline]
    pub fn ray(&self, x: f64, y: f64) -> Option<V3> {
        // evalglare 3.06's binary: (x - 0.5) + hoff, both coordinates in one SSE pair
        // (Radiance writes x += hoff - 0.5); the last bits differ for views with -vs/-vl.
        let mut x = (x - 0.5) + self.hoff;
        let mut y = (y - 0.5) + self.voff;
        let (vd, hv, vv) = (&self.vdir, &self.hvec, &self.vvec);
        match self.kind {
            ViewKind::Parallel => Some(*vd),
            ViewKind::Perspective => {
                let mut d = [
                    (x * hv[0] + y * vv[0]) + vd[0],
                    (x * hv[1] + y * vv[1]) + vd[1],
                    (x * hv[2] + y * vv[2]) + vd[2],
                ];
                normalize(&mut d);
                Some(d)
            }
            ViewKind::Hemispherical => {
                let r2 = x * x * self.hn2 + y * y * self.vn2;
                // Pixel corners that lie exactly on the fisheye's circle (lattice points such
                // as (0.14, 0.48)) round to either side of it; the reference keeps them on
                // both sides of the picture, so a rounding-sized excess is taken as on it.
                if r2 > 1.0 + 1e-15 {
                    return None;
                }
                let z = (1.0 - r2).max(0.0).sqrt();
                Some(comb(z, vd, x, hv, y, vv))
            }
            ViewKind::Cylindrical => {
                // evalglare 3.06's binary multiplies (pi/180 * horiz) * x (Radiance writes
                // x * horiz * (PI/180)) and takes sin and cos with one sincos call.
                let d = (PI / 180.0 * self.horiz) * x;
                let z = d.cos();
                let x = d.sin();
                let mut d = comb_cyl(z, vd, x, hv, y, vv);
                normalize(&mut d);
                Some(d)
            }
            ViewKind::Angular => {
                x *= (1.0 / 180.0) * self.horiz;
                y *= (1.0 / 180.0) * self.vert;
                let mut d = x * x + y * y;
                if d > 1.0 {
                    return None;
                }
                d = d.sqrt();
                let z = (PI * d).cos();
                d = if d <= FTINY {
                    PI
                } else {
                    (1.0 - z * z).sqrt() / d
                };
                x *= d;
                y *= d;
                Some(comb(z, vd, x, hv, y, vv))
            }
            ViewKind::Planisphere => {
                x *= self.hn2.sqrt();
                y *= self.vn2.sqrt();
                let d = x * x + y * y;
                let z = (1. - d) / (1. + d);
                x *= 1. + z;
                y *= 1. + z;
                Some(comb(z, vd, x, hv, y, vv))
            }
        }
    }

    /// The view as Radiance's `fprintview` writes it (after `VIEW=` in a header).
    pub fn to_options(&self) -> String {
        format!(
            " -vt{} -vp {} {} {} -vd {} {} {} -vu {} {} {} -vh {} -vv {} -vo {} -va {} -vs {} -vl {}",
            self.kind.letter(),
            fmt_g(self.vp[0], 7),
            fmt_g(self.vp[1], 7),
            fmt_g(self.vp[2], 7),
            fmt_g(self.vdir[0] * self.vdist, 7),
            fmt_g(self.vdir[1] * self.vdist, 7),
            fmt_g(self.vdir[2] * self.vdist, 7),
            fmt_g(self.vup[0], 5),
            fmt_g(self.vup[1], 5),
            fmt_g(self.vup[2], 5),
            fmt_g(self.horiz, 5),
            fmt_g(self.vert, 5),
            fmt_g(self.vfore, 5),
            fmt_g(self.vaft, 5),
            fmt_g(self.hoff, 5),
            fmt_g(self.voff, 5),
        )
    }
}

/// `z vd + x hv + y vv` summed as the reference binary does for the fisheye projections,
/// `(x hv + y vv) + z vd` (its compiler reordered Radiance's sum).
#[inline]
fn comb(z: f64, vd: &V3, x: f64, hv: &V3, y: f64, vv: &V3) -> V3 {
    [
        (x * hv[0] + y * vv[0]) + z * vd[0],
        (x * hv[1] + y * vv[1]) + z * vd[1],
        (x * hv[2] + y * vv[2]) + z * vd[2],
    ]
}

/// The cylindrical projection keeps Radiance's order `(z vd + x hv) + y vv`.
#[inline]
fn comb_cyl(z: f64, vd: &V3, x: f64, hv: &V3, y: f64, vv: &V3) -> V3 {
    [
        z * vd[0] + x * hv[0] + y * vv[0],
        z * vd[1] + x * hv[1] + y * vv[1],
        z * vd[2] + x * hv[2] + y * vv[2],
    ]
}

/// Pixel grid of a picture seen through a view, in pictool's coordinates: `x` from the left,
/// `y` from the BOTTOM row (pictool stores the standard -Y +X picture bottom-up).
#[derive(Debug, Clone, Copy)]
pub struct Grid<'v> {
    pub view: &'v EvalView,
    pub nx: usize,
    pub ny: usize,
}

impl Grid<'_> {
    /// Direction through the centre of pixel (x, y) (pictool `pict_get_dir`).
    #[inline]
    pub fn dir(&self, x: usize, y: usize) -> Option<V3> {
        self.view.ray(
            (x as f64 + 0.5) / self.nx as f64,
            (y as f64 + 0.5) / self.ny as f64,
        )
    }

    /// Solid angle of pixel (x, y) (pictool `pict_get_sangle`): the spherical quadrilateral
    /// through the four corner rays. pictool locates the corners without flipping y, so the
    /// solid angle of row y is the one of row ny-1-y (identical for vertically symmetric
    /// views); reproduced on purpose. 0 if a corner ray fails, -1 on pictool's "Normal error".
    pub fn solid_angle(&self, x: usize, y: usize) -> f64 {
        let nxf = self.nx as f64;
        let nyf = self.ny as f64;
        let pc0 = (x as f64 + 0.5) / nxf;
        let pc1 = ((self.ny - 1 - y) as f64 + 0.5) / nyf;
        let hpx = 0.5 / nxf;
        let hpy = 0.5 / nyf;
        let a0 = pc0 - hpx;
        let a1 = pc1 - hpy;
        let b0 = a0 + 2.0 * hpx;
        let b1 = a1 + 2.0 * hpy;
        let v = self.view;
        let c00 = v.ray(a0, a1);
        let c01 = v.ray(a0, b1);
        let c11 = v.ray(b0, b1);
        let c10 = v.ray(b0, a1);
        let (Some(n0), Some(n1), Some(n2), Some(n3)) = (
            plane_normal(c00, c01),
            plane_normal(c01, c11),
            plane_normal(c11, c10),
            plane_normal(c10, c00),
        ) else {
            return 0.0;
        };
        let n = [n0, n1, n2, n3];
        let a: [f64; 4] = std::array::from_fn(|i| dot(&n[i], &n[(i + 1) % 4]).acos());
        // pictool sums `ang += M_PI - a` four times and subtracts 2 pi; evalglare 3.06's
        // binary (a -ffast-math build) folds that into 4 pi - (a0 + a1) - (a2 + a3) - 2 pi.
        // The last bits of a pixel's solid angle decide on which pixel the weighted centre
        // of a source lying along one row or column lands.
        let ang = ((4.0 * PI - (a[0] + a[1])) - (a[2] + a[3])) - 2.0 * PI;
        if (ang > 2.0 * PI) || ang < 0.0 {
            eprintln!(
                "Normal error in pict_get_sangle {} {} {}",
                fmt_f(ang, 6),
                x,
                y
            );
            return -1.0;
        }
        ang
    }
}

/// pictool `splane_normal`: normal of the plane through the origin and two corner rays;
/// a failed corner ray leaves a zero vector, which makes the normal zero.
#[inline]
fn plane_normal(e1: Option<V3>, e2: Option<V3>) -> Option<V3> {
    let e1 = e1.unwrap_or([0.0; 3]);
    let n = e2.unwrap_or([0.0; 3]);
    let e2 = [n[0] - e1[0], n[1] - e1[1], n[2] - e1[2]];
    let mut n = cross(&e1, &e2);
    if normalize(&mut n) == 0.0 {
        None
    } else {
        Some(n)
    }
}

/// The four angles of a direction relative to the view that the position index uses
/// (pictool `pict_get_vangle`, `pict_get_hangle`, `pict_get_sigma`, `pict_get_tau`).
#[derive(Debug, Clone, Copy)]
pub struct Angles {
    /// Vertical angle above the line of sight (radians, negative below).
    pub phi: f64,
    /// Horizontal angle (radians).
    pub teta: f64,
    /// Angle from the line of sight (radians).
    pub sigma: f64,
    /// Angle from the vertical plane, as the Guth formula needs it (radians).
    pub tau: f64,
}

/// Angles of direction `d` for a view with (normalised) `vdir` and `vup`.
#[inline]
pub fn angles(vdir: &V3, vup: &V3, d: &V3) -> Angles {
    let hv = cross(vdir, vup);
    let vv = cross(vdir, &hv);
    let phi = dot(&vv, d).acos() - (PI / 2.0);
    let teta = (PI / 2.0) - dot(&hv, d).acos();
    let sigma = dot(vdir, d).acos();
    Angles {
        phi,
        teta,
        sigma,
        tau: tau_of(vdir, vup, d, sigma),
    }
}

/// pictool `pict_get_sigma`: angle from the line of sight.
#[inline]
pub fn sigma_of(vdir: &V3, d: &V3) -> f64 {
    dot(vdir, d).acos()
}

#[inline]
fn tau_of(vdir: &V3, vup: &V3, d: &V3, s: f64) -> f64 {
    let mut hv = *d;
    normalize(&mut hv);
    let c = s.cos();
    for h in &mut hv {
        *h /= c;
    }
    let mut hv = [hv[0] - vdir[0], hv[1] - vdir[1], hv[2] - vdir[2]];
    normalize(&mut hv);
    dot(vup, &hv).acos()
}

/// The smallest cosine `t` with `acos(t) * 2 <= r` under this machine's `acos`, so that
/// evalglare's test `acos(dot) * 2 <= r` becomes `dot >= t && dot <= 1` with identical
/// outcomes (including `acos` of a dot product that rounds above 1, which is NaN and fails).
pub fn cos_threshold(r: f64) -> f64 {
    let within = |d: f64| d.acos() * 2.0 <= r;
    if !within(1.0) {
        // r < 0 or NaN: nothing is within.
        return f64::INFINITY;
    }
    if within(-1.0) {
        return -1.0;
    }
    // Bisection on the ordered bit patterns of [-1, 1]: acos is monotonic.
    let key = |d: f64| -> i64 {
        let b = d.to_bits() as i64;
        if b < 0 {
            i64::MIN - b
        } else {
            b
        }
    };
    let unkey = |k: i64| -> f64 {
        if k < 0 {
            f64::from_bits((i64::MIN - k) as u64)
        } else {
            f64::from_bits(k as u64)
        }
    };
    let mut lo = key(-1.0); // not within
    let mut hi = key(1.0); // within
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if within(unkey(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    unkey(hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fisheye() -> EvalView {
        let mut v = EvalView::new(
            ViewKind::Angular,
            [0.0; 3],
            [0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0],
            180.0,
            180.0,
            0.0,
            0.0,
            0.0,
            0.0,
        );
        v.setup().unwrap();
        v
    }

    #[test]
    fn fisheye_solid_angles_sum_to_a_hemisphere() {
        // A 180-degree angular fisheye covers exactly 2 pi sr; pixels cut by the circle are
        // counted fully or not at all, so 200x200 pixels leave ~1e-2 relative error.
        let v = fisheye();
        let g = Grid {
            view: &v,
            nx: 200,
            ny: 200,
        };
        let mut s = 0.0;
        for x in 0..200 {
            for y in 0..200 {
                if let Some(d) = g.dir(x, y) {
                    if dot(&d, &v.vdir) >= 0.0 {
                        let o = g.solid_angle(x, y);
                        if o > 0.0 {
                            s += o;
                        }
                    }
                }
            }
        }
        assert!((s / (2.0 * PI) - 1.0).abs() < 1e-2, "{s}");
    }

    #[test]
    fn cos_threshold_matches_acos_test() {
        for &r in &[0.2f64, 0.2f32 as f64, 0.4, 1.2, 3.0] {
            let t = cos_threshold(r);
            assert!(t.acos() * 2.0 <= r);
            let below = f64::from_bits(t.to_bits() - if t > 0.0 { 1 } else { 0 });
            if below != t {
                assert!(below.acos() * 2.0 > r);
            }
        }
    }
}
