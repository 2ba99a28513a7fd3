//! Light sources smaller than rpict's sample spacing, drawn into the picture after
//! adaptive sampling (Radiance rpict's drawsources pass, srcdraw.c), so that a sun or a
//! small luminaire between base samples is not lost.
//!
//! Each source's outline is projected into the image once per frame; sources whose
//! projected minimum width is at least the sample spacing are left to the sampling.
//! For every pixel a remaining outline overlaps, a shadow ray aimed at the source goes
//! through the centre of the overlap; if it reaches the source, the pixel is blended
//! with the source value by the covered fraction (or, when the pixel already holds the
//! source value, scaled by that fraction), exactly as srcdraw.c does.

use crate::ray::{bright, rtype};
use crate::renderer::{Renderer, Tracer};
use crate::source::{spot_out, LightKind, SDISTANT, SFLAT, SSPOT};
use glam::DVec3;
use rad_picture::view::VL_GOOD;
use rad_picture::{View, ViewType};

const FTINY: f64 = 1e-6;
const FHUGE: f64 = 1e10;
/// Vertex capacity of a clipped outline: a hexagon clipped by four half-planes.
const MAXVERT: usize = 10;

type Rgbf = [f32; 3];
type Poly = [[f64; 2]; MAXVERT];

/// One source's outline in image coordinates (0..1 both ways).
#[derive(Debug, Clone)]
struct SourcePoly {
    sn: usize,
    nv: usize,
    vl: Poly,
}

/// The sources of one frame that need drawing in (init_drawsources).
#[derive(Debug, Clone, Default)]
pub struct SourceDraw {
    polys: Vec<SourcePoly>,
}

#[derive(Clone, Copy)]
enum Clip {
    Above,
    Below,
    Right,
    Left,
}

#[inline]
fn inregion(p: [f64; 2], cv: f64, crit: Clip) -> bool {
    match crit {
        Clip::Above => p[1] < cv,
        Clip::Below => p[1] >= cv,
        Clip::Right => p[0] < cv,
        Clip::Left => p[0] >= cv,
    }
}

#[inline]
fn clipregion(a: [f64; 2], b: [f64; 2], cv: f64, crit: Clip) -> [f64; 2] {
    match crit {
        Clip::Above | Clip::Below => [a[0] + (cv - a[1]) / (b[1] - a[1]) * (b[0] - a[0]), cv],
        Clip::Right | Clip::Left => [cv, a[1] + (cv - a[0]) / (b[0] - a[0]) * (b[1] - a[1])],
    }
}

/// Sutherland-Hodgman clip of `vl[..nv]` to one half-plane.
fn hp_clip_poly(vl: &Poly, nv: usize, cv: f64, crit: Clip, out: &mut Poly) -> usize {
    if nv == 0 {
        return 0;
    }
    let mut nvo = 0usize;
    let mut push = |p: [f64; 2], nvo: &mut usize| {
        if *nvo < MAXVERT {
            out[*nvo] = p;
            *nvo += 1;
        }
    };
    let mut s = vl[nv - 1];
    for &p in &vl[..nv] {
        if inregion(p, cv, crit) {
            if !inregion(s, cv, crit) {
                push(clipregion(s, p, cv, crit), &mut nvo);
            }
            push(p, &mut nvo);
        } else if inregion(s, cv, crit) {
            push(clipregion(s, p, cv, crit), &mut nvo);
        }
        s = p;
    }
    nvo
}

/// Clip to the box [xl, xr] x [yb, ya] (in srcdraw.c's order: below, above, left, right).
fn box_clip_poly(
    vl: &Poly,
    nv: usize,
    xl: f64,
    xr: f64,
    yb: f64,
    ya: f64,
    out: &mut Poly,
) -> usize {
    let mut t = [[0.0; 2]; MAXVERT];
    let n = hp_clip_poly(vl, nv, yb, Clip::Below, &mut t);
    let n = hp_clip_poly(&t, n, ya, Clip::Above, out);
    let n = hp_clip_poly(out, n, xl, Clip::Left, &mut t);
    hp_clip_poly(&t, n, xr, Clip::Right, out)
}

/// Square of the polygon's minimum width, y scaled by `ar2` (srcdraw.c minw2).
fn minw2(vl: &Poly, nv: usize, ar2: f64) -> f64 {
    let mut w2min = FHUGE;
    let mut p0 = vl[nv - 1];
    for i in 0..nv {
        let p1 = vl[i];
        let d2 = (p1[0] - p0[0]) * (p1[0] - p0[0]) + (p1[1] - p0[1]) * (p1[1] - p0[1]) * ar2;
        let mut w2max = 0.0f64;
        for j in 1..nv - 1 {
            let p2 = vl[(i + j) % nv];
            let w = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
            let w2 = w * w * ar2 / d2;
            if w2 > w2max {
                w2max = w2;
            }
        }
        if w2max < w2min {
            w2min = w2max;
        }
        p0 = p1;
    }
    w2min
}

/// Vertex average, the point the ray goes through (srcdraw.c convex_center).
fn convex_center(vl: &Poly, nv: usize) -> [f64; 2] {
    let mut c = [0.0; 2];
    for p in &vl[..nv] {
        c[0] += p[0];
        c[1] += p[1];
    }
    [c[0] / nv as f64, c[1] / nv as f64]
}

fn poly_area(vl: &Poly, nv: usize) -> f64 {
    if nv < 3 {
        return 0.0;
    }
    let mut a = 0.0;
    let mut v0 = [vl[1][0] - vl[0][0], vl[1][1] - vl[0][1]];
    for p in &vl[2..nv] {
        let v1 = [p[0] - vl[0][0], p[1] - vl[0][1]];
        a += v0[0] * v1[1] - v0[1] * v1[0];
        v0 = v1;
    }
    a * if a >= 0.0 { 0.5 } else { -0.5 }
}

/// Drop vertices whose removal does not shrink the area (srcdraw.c convex_hull).
fn convex_hull(vl: &Poly, nv: usize, out: &mut Poly) -> usize {
    *out = *vl;
    let mut nvo = nv;
    let mut voa = poly_area(out, nvo);
    let mut i = 0i64;
    while (i as usize) < nvo {
        let iu = i as usize;
        let mut t = [[0.0; 2]; MAXVERT];
        t[..iu].copy_from_slice(&out[..iu]);
        let nvt = nvo - 1;
        t[iu..nvt].copy_from_slice(&out[iu + 1..nvo]);
        let vta = poly_area(&t, nvt);
        if vta >= voa {
            voa = vta;
            nvo = nvt;
            out[..nvo].copy_from_slice(&t[..nvo]);
            i -= 1;
        }
        i += 1;
    }
    nvo
}

/// The order of a source box's six silhouette corners, by its furthest corner.
const CUBEORD: [[u8; 6]; 8] = [
    [1, 3, 2, 6, 4, 5],
    [0, 4, 5, 7, 3, 2],
    [0, 1, 3, 7, 6, 4],
    [0, 1, 5, 7, 6, 2],
    [0, 2, 6, 7, 5, 1],
    [0, 4, 6, 7, 3, 1],
    [0, 2, 3, 7, 5, 4],
    [1, 5, 4, 6, 2, 3],
];

fn image_point(view: &View, p: DVec3) -> Option<[f64; 2]> {
    let (ip, fl) = view.loc_flags(p);
    (fl == VL_GOOD).then_some([ip.x, ip.y])
}

/// The image outline of source `s` (srcdraw.c sourcepoly); 0 vertices if none.
fn sourcepoly(s: &crate::source::SrcRec, view: &View, sp: &mut Poly) -> usize {
    let [su, sv, sw] = s.ss;
    if s.sflags & (SDISTANT | SFLAT) != 0 {
        if s.sflags & SDISTANT != 0 && (view.vtype == ViewType::Parallel || s.srad >= 0.05) {
            return 0;
        }
        if s.sflags & SFLAT != 0 && (s.sloc - view.vp).dot(s.snorm()) >= 0.0 {
            return 0;
        }
        for j in 0..4 {
            let su_sign = if j == 1 || j == 2 { 1.0 } else { -1.0 };
            let sv_sign = if j == 2 || j == 3 { 1.0 } else { -1.0 };
            let mut ap = s.sloc + su * su_sign + sv * sv_sign;
            if s.sflags & SDISTANT != 0 {
                ap = ap * (1.0 + view.fore) + view.vp;
            }
            match image_point(view, ap) {
                Some(p) => sp[j] = p,
                None => return 0,
            }
        }
        return 4;
    }
    let ap = s.sloc - view.vp;
    let dir = (ap.dot(su) > 0.0) as usize
        | ((ap.dot(sv) > 0.0) as usize) << 1
        | ((ap.dot(sw) > 0.0) as usize) << 2;
    let mut pt = [[0.0; 2]; MAXVERT];
    for (j, &c) in CUBEORD[dir].iter().enumerate() {
        let sg = |bit: u8| if c & bit != 0 { 1.0 } else { -1.0 };
        let ap = s.sloc + su * sg(1) + sv * sg(2) + sw * sg(4);
        match image_point(view, ap) {
            Some(p) => pt[j] = p,
            None => return 0,
        }
    }
    convex_hull(&pt, 6, sp)
}

/// rpict's bigdiff(): some component differs by more than `md` relatively.
#[inline]
fn bigdiff(c1: &Rgbf, c2: &Rgbf, md: f64) -> bool {
    (0..3).any(|i| {
        let (a, b) = (c1[i] as f64, c2[i] as f64);
        a - b > md * b || b - a > md * a
    })
}

impl SourceDraw {
    /// Find the sources of `ren` narrower in `view` than `psample` pixels of a picture
    /// `hres` wide (Radiance init_drawsources); illum sources are never drawn.
    pub fn new(ren: &Renderer, view: &View, hres: i64, psample: i64) -> SourceDraw {
        let scene = &ren.scene;
        let mut polys = Vec::new();
        for (sn, s) in scene.sources.iter().enumerate() {
            let mat = scene.objects[s.so as usize].material;
            let illum = scene
                .modifier(mat)
                .and_then(|m| m.light_info())
                .is_some_and(|(k, _)| k == LightKind::Illum);
            if illum {
                continue;
            }
            let mut sp = [[0.0; 2]; MAXVERT];
            let nsv = sourcepoly(s, view, &mut sp);
            if nsv == 0 {
                continue;
            }
            let mut cl = [[0.0; 2]; MAXVERT];
            let nsv = box_clip_poly(&sp, nsv, 0.0, 1.0, 0.0, 1.0, &mut cl);
            if nsv < 3 {
                continue;
            }
            let rad = psample as f64;
            if minw2(&cl, nsv, view.vn2 / view.hn2) > rad * rad / (hres * hres) as f64 {
                continue;
            }
            polys.push(SourcePoly {
                sn,
                nv: nsv,
                vl: cl,
            });
        }
        SourceDraw { polys }
    }

    /// Whether no source needs drawing.
    pub fn is_empty(&self) -> bool {
        self.polys.is_empty()
    }

    /// Draw the listed sources into rows `first_row .. first_row + pic.len()` (Radiance
    /// row numbers, `pic[0]` is row `first_row`) of a `hres` x `vres` picture, as
    /// Radiance drawsources() draws them into its bar of rows `y0 .. y0 + ysiz` (the
    /// outline is clipped to the whole bar, and its bounding box found there, even where
    /// the rows given are only part of it).
    /// `zbf`, when given (rpict -z), holds the rows' distances and is updated where a
    /// source is nearer.
    #[allow(clippy::too_many_arguments)]
    pub fn draw(
        &self,
        t: &mut Tracer,
        view: &View,
        hres: i64,
        vres: i64,
        pic: &mut [Vec<Rgbf>],
        mut zbf: Option<&mut [Vec<f32>]>,
        first_row: i64,
        y0: i64,
        ysiz: i64,
    ) {
        let ren = t.ren;
        let (x0, xsiz) = (0i64, hres);
        let (hr, vr) = (hres as f64, vres as f64);
        let nrows = pic.len() as i64;
        for sp in &self.polys {
            let mut spoly = [[0.0; 2]; MAXVERT];
            let nsv = box_clip_poly(
                &sp.vl,
                sp.nv,
                x0 as f64 / hr,
                (x0 + xsiz) as f64 / hr,
                y0 as f64 / vr,
                (y0 + ysiz) as f64 / vr,
                &mut spoly,
            );
            if nsv == 0 {
                continue;
            }
            // Bounding box of the clipped outline, in pixels. The reference rpict 6.0a
            // is built with reciprocal math: drawsources() tests `(double)ymax/vres <
            // y` as `ymax * (1/vres) < y`. Where y0 * (1/vres) is one unit in the last
            // place below y0/vres (row 209 of 384, for one), the outline's vertices
            // clipped to the bar's lower edge pass the test and set ymax to y0 - 1, and a
            // bar whose highest vertex is in its first row (each row at -ps 1) is left
            // undrawn when such a vertex comes last. Followed here for every bound.
            let (rhr, rvr) = (1.0 / hr, 1.0 / vr);
            let (mut xmin, mut xmax) = (x0 + xsiz, x0);
            let (mut ymin, mut ymax) = (y0 + ysiz, y0);
            for p in &spoly[..nsv] {
                if xmin as f64 * rhr > p[0] {
                    xmin = (p[0] * hr + FTINY) as i64;
                }
                if (xmax as f64 * rhr) < p[0] {
                    xmax = (p[0] * hr - FTINY) as i64;
                }
                if ymin as f64 * rvr > p[1] {
                    ymin = (p[1] * vr + FTINY) as i64;
                }
                if (ymax as f64 * rvr) < p[1] {
                    ymax = (p[1] * vr - FTINY) as i64;
                }
            }
            let (xmin, xmax) = (xmin.max(0), xmax.min(hres - 1));
            let (ymin, ymax) = (
                ymin.max(y0).max(first_row),
                ymax.min(y0 + ysiz - 1).min(first_row + nrows - 1),
            );
            let src = &t.srcs[sp.sn];
            let spot = if src.sflags & SSPOT != 0 {
                src.spot
            } else {
                None
            };
            for y in ymin..=ymax {
                for x in xmin..=xmax {
                    let mut ppoly = [[0.0; 2]; MAXVERT];
                    let npv = box_clip_poly(
                        &spoly,
                        nsv,
                        x as f64 / hr,
                        (x as f64 + 1.0) / hr,
                        y as f64 / vr,
                        (y as f64 + 1.0) / vr,
                        &mut ppoly,
                    );
                    if npv == 0 {
                        continue;
                    }
                    let cxy = convex_center(&ppoly, npv);
                    let Some((org, dir, rmax)) = view.ray_with_limit(cxy[0], cxy[1]) else {
                        continue;
                    };
                    let mut sr = ren.primary_ray(org, dir, rmax);
                    if let Some(s) = &spot {
                        if spot_out(&sr, s) {
                            continue;
                        }
                    }
                    sr.rtype = rtype::SHADOW;
                    sr.crtype = rtype::SHADOW;
                    sr.rsrc = sp.sn as i32;
                    t.nrays += 1;
                    t.rayvalue(&mut sr);
                    if bright(sr.rcol) <= FTINY {
                        continue; // missed or blocked
                    }
                    let w = poly_area(&ppoly, npv) * hr * vr;
                    let (row, col) = ((y - first_row) as usize, x as usize);
                    let scol = [sr.rcol.x as f32, sr.rcol.y as f32, sr.rcol.z as f32];
                    let px = &mut pic[row][col];
                    let nearer = match zbf.as_deref_mut() {
                        Some(z) if sr.rxt < 0.99 * z[row][col] as f64 => {
                            z[row][col] = sr.rxt as f32;
                            true
                        }
                        _ => false,
                    };
                    if !nearer && !bigdiff(&scol, px, 0.01) {
                        // The pixel was sampled on the source: keep its covered part.
                        for c in px.iter_mut() {
                            *c *= w as f32;
                        }
                        continue;
                    }
                    for k in 0..3 {
                        px[k] = px[k] * (1.0 - w) as f32 + scol[k] * w as f32;
                    }
                }
            }
        }
    }
}
