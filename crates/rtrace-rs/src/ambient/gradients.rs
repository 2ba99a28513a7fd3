//! The Hessian radii and the translational and rotational gradients of a new cache
//! value, from the triangulated hemisphere samples (Radiance 6.0a ambHessian,
//! ambdirgrad; Schwarzhaupt, Jensen & Jarosz 2012).

use super::*;

/// Roots of x^2 + b x + c for the Hessian eigenvalues: (count, roots).
pub(super) fn quadratic_roots(a: f64, b: f64, c: f64) -> (usize, [f64; 2]) {
    let first = if a < -FTINY {
        1
    } else if a > FTINY {
        0
    } else if b.abs() > FTINY {
        return (1, [-c / b, 0.0]);
    } else {
        return (0, [0.0; 2]);
    };
    let b = b * 0.5;
    let disc = b * b - a * c;
    if disc < -FTINY * FTINY {
        return (0, [0.0; 2]);
    }
    if disc <= FTINY * FTINY {
        return (1, [-b / a, 0.0]);
    }
    let disc = disc.sqrt();
    let mut r = [0.0; 2];
    r[first] = (-b - disc) / a;
    r[1 - first] = (-b + disc) / a;
    (2, r)
}

/// Vectors and coefficients of one edge for the Hessian/gradient (Radiance FFTRI), in
/// the tangent frame (u, v, n) of the hemisphere, where the normal is (0, 0, 1).
pub(super) struct FfTri {
    r_i: DVec3,
    r_i1: DVec3,
    e_i: DVec3,
    rcp: DVec3,
    ri2_ej2: DVec3,
    i1: f64,
    i2: f64,
    rdot_r: f64,
    rdot_r1: f64,
    dot_e: f64,
    rdot_e: f64,
    dot_er: f64,
    rdot_cp: f64,
}

/// The angle between two vectors from the sine and cosine of it: arcsine by its series
/// for the small angles of neighbouring hemisphere samples (error under 3e-12 relative
/// for a sine below 0.25), atan2 otherwise. Radiance takes acos of the cosine.
#[inline]
pub(super) fn vector_angle(sin_t: f64, cos_t: f64) -> f64 {
    if cos_t > 0.0 && sin_t < 0.25 {
        let x2 = sin_t * sin_t;
        let p = 143.0 / 10240.0;
        let p = p * x2 + 231.0 / 13312.0;
        let p = p * x2 + 63.0 / 2816.0;
        let p = p * x2 + 35.0 / 1152.0;
        let p = p * x2 + 5.0 / 112.0;
        let p = p * x2 + 3.0 / 40.0;
        let p = p * x2 + 1.0 / 6.0;
        sin_t * (1.0 + p * x2)
    } else {
        sin_t.atan2(cos_t)
    }
}

#[inline(always)]
pub(super) fn comp_fftri(sa: &[HemiSample], n0: usize, n1: usize) -> FfTri {
    let (s0, s1) = (&sa[n0], &sa[n1]);
    let r_i = s0.l;
    let r_i1 = s1.l;
    let e_i = r_i1 - r_i;
    let rcp = r_i.cross(r_i1);
    let cp2 = rcp.dot(rcp);
    let rcp_len = 1.0 / cp2.sqrt();
    let rdot_cp = rcp_len * rcp_len;
    let dot_e = e_i.dot(e_i);
    let dot_er = e_i.dot(r_i);
    let rdot_r = s0.rl2;
    let rdot_r1 = s1.rl2;
    let norm = s0.rl * s1.rl;
    let i1 = vector_angle(cp2 * rcp_len * norm, r_i.dot(r_i1) * norm) * rcp_len;
    let i2 = (e_i.dot(r_i1) * rdot_r1 - dot_er * rdot_r + dot_e * i1) * 0.5 * rdot_cp;
    let rdot_e = 1.0 / dot_e;
    let j2 = (0.5 * (rdot_r - rdot_r1) - dot_er * i2) * rdot_e;
    FfTri {
        r_i,
        r_i1,
        e_i,
        rcp,
        ri2_ej2: r_i * i2 + e_i * j2,
        i1,
        i2,
        rdot_r,
        rdot_r1,
        dot_e,
        rdot_e,
        dot_er,
        rdot_cp,
    }
}

/// The tangent-plane part (uu, uv, vv) of Radiance's comp_hessian 3x3 matrix: only its
/// projection on the hemisphere's u and v axes reaches the radii (ambHessian's
/// eigenvectors), and in the (u, v, n) frame that projection is the upper-left block.
/// Radiance's compose_matrix(a, b) is a b^T + b a^T.
#[inline(always)]
pub(super) fn comp_hessian(f: &FfTri) -> [f64; 3] {
    let d1 = f.rdot_r;
    let d2 = f.rdot_r1;
    let d3 = f.rdot_e;
    let d4 = f.dot_er;
    let i3 = (f.e_i.dot(f.r_i1) * d2 * d2 - d4 * d1 * d1 + 3.0 * f.dot_e * f.i2) * 0.25 * f.rdot_cp;
    let j3 = 0.25 * d3 * (d1 * d1 - d2 * d2) - d4 * d3 * i3;
    let k3 = d3 * (f.i2 - i3 * f.r_i.dot(f.r_i) - 2.0 * d4 * j3);
    // n x e_i with n = (0, 0, 1).
    let (nx, ny) = (-f.e_i.y, f.e_i.x);
    let (q, r, e) = (f.ri2_ej2, f.r_i, f.e_i);
    let dn = f.rcp.z;
    let dd2 = -dn * f.i2;
    let dd1 = 2.0 * dn;
    let c = -1.0 / PI;
    let m = |a: [f64; 2], b: [f64; 2]| {
        [
            2.0 * a[0] * b[0],
            a[0] * b[1] + a[1] * b[0],
            2.0 * a[1] * b[1],
        ]
    };
    let m1 = m([nx, ny], [q.x, q.y]);
    let m2 = m([r.x, r.y], [r.x, r.y]);
    let m3 = m([e.x, e.y], [e.x, e.y]);
    let m4 = m([r.x, r.y], [e.x, e.y]);
    let mut h = [0.0; 3];
    for k in 0..3 {
        let mut v = m1[k] + dd1 * (i3 * m2[k] + k3 * m3[k] + 2.0 * j3 * m4[k]);
        if k != 1 {
            v += dd2;
        }
        h[k] = v * c;
    }
    h
}

/// The tangent-plane components (u, v) of Radiance's comp_gradient.
#[inline(always)]
pub(super) fn comp_gradient(f: &FfTri) -> [f64; 2] {
    let f1 = 2.0 * f.rcp.z;
    let c = 0.5 / PI;
    [
        (-f.e_i.y * f.i1 + f.ri2_ej2.x * f1) * c,
        (f.e_i.x * f.i1 + f.ri2_ej2.y * f1) * c,
    ]
}

#[inline]
pub(super) fn acc3(h: &mut [f64; 3], a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], v: f64) {
    for k in 0..3 {
        h[k] += v * (a[k] + b[k] + c[k]);
    }
}

#[inline]
pub(super) fn neg3(h: &mut [f64; 3]) {
    for v in h.iter_mut() {
        *v = -*v;
    }
}

/// Y of the farthest of three samples (Radiance back_ambval).
#[inline(always)]
pub(super) fn back_ambval(sa: &[HemiSample], n1: usize, n2: usize, n3: usize) -> f64 {
    if sa[n1].d <= sa[n2].d {
        if sa[n1].d <= sa[n3].d {
            return sa[n1].y;
        }
        return sa[n3].y;
    }
    if sa[n2].d <= sa[n3].d {
        return sa[n2].y;
    }
    sa[n3].y
}

/// Radiance ambHessian: anisotropic radii and the translational gradient from the
/// triangulated hemisphere samples (Schwarzhaupt, Jensen & Jarosz 2012). The samples'
/// `l` must hold their positions in the (uv[0], uv[1], normal) frame.
#[allow(clippy::too_many_arguments)]
pub(super) fn amb_hessian(
    sa: &[HemiSample],
    ns: usize,
    uv: &mut [DVec3; 2],
    want_ra: bool,
    want_pg: bool,
    maxarad: f64,
    hessrow: &mut Vec<[f64; 3]>,
    gradrow: &mut Vec<[f64; 2]>,
) -> ([f64; 2], Option<[f64; 2]>) {
    let ai = |i: usize, j: usize| i * ns + j;
    hessrow.clear();
    gradrow.clear();
    if want_ra {
        hessrow.resize(ns - 1, [0.0; 3]);
    }
    if want_pg {
        gradrow.resize(ns - 1, [0.0; 2]);
    }
    let mut hessian = [0.0; 3];
    let mut gradient = [0.0; 2];
    for j in 0..ns - 1 {
        let f = comp_fftri(sa, ai(0, j), ai(0, j + 1));
        if want_ra {
            hessrow[j] = comp_hessian(&f);
        }
        if want_pg {
            gradrow[j] = comp_gradient(&f);
        }
    }
    for i in 0..ns - 1 {
        let f = comp_fftri(sa, ai(i, 0), ai(i + 1, 0));
        let mut hesscol = if want_ra { comp_hessian(&f) } else { [0.0; 3] };
        let mut gradcol = if want_pg { comp_gradient(&f) } else { [0.0; 2] };
        for j in 0..ns - 1 {
            let backg = back_ambval(sa, ai(i, j), ai(i, j + 1), ai(i + 1, j));
            let f = comp_fftri(sa, ai(i, j + 1), ai(i + 1, j));
            let mut hessdia = [0.0; 3];
            let mut graddia = [0.0; 2];
            if want_ra {
                hessdia = comp_hessian(&f);
                neg3(&mut hesscol);
                acc3(&mut hessian, &hessrow[j], &hessdia, &hesscol, backg);
            }
            if want_pg {
                graddia = comp_gradient(&f);
                for k in 0..2 {
                    gradcol[k] = -gradcol[k];
                    gradient[k] += (gradrow[j][k] + graddia[k] + gradcol[k]) * backg;
                }
            }
            let f = comp_fftri(sa, ai(i + 1, j + 1), ai(i + 1, j));
            if want_ra {
                hessrow[j] = comp_hessian(&f);
            }
            if want_pg {
                gradrow[j] = comp_gradient(&f);
            }
            let backg = back_ambval(sa, ai(i + 1, j + 1), ai(i + 1, j), ai(i, j + 1));
            let f = comp_fftri(sa, ai(i, j + 1), ai(i + 1, j + 1));
            if want_ra {
                hesscol = comp_hessian(&f);
                neg3(&mut hessdia);
                acc3(&mut hessian, &hessrow[j], &hessdia, &hesscol, backg);
                if i < ns - 2 {
                    neg3(&mut hessrow[j]);
                }
            }
            if want_pg {
                gradcol = comp_gradient(&f);
                for k in 0..2 {
                    graddia[k] = -graddia[k];
                    gradient[k] += (gradrow[j][k] + graddia[k] + gradcol[k]) * backg;
                    if i < ns - 2 {
                        gradrow[j][k] = -gradrow[j][k];
                    }
                }
            }
        }
    }
    let (u0, v0) = (uv[0], uv[1]);
    let mut ra = [0.0; 2];
    if want_ra {
        ra = eigenvectors(uv, hessian, maxarad);
    }
    // The gradient on the axes as eigenvectors() left them (u, v components in the
    // original frame; its normal component is orthogonal to both axes).
    let pg = want_pg.then(|| {
        let g = u0 * gradient[0] + v0 * gradient[1];
        [g.dot(uv[0]), g.dot(uv[1])]
    });
    (ra, pg)
}

/// Radii from the eigenvalues of the tangent-plane Hessian `h` = (uu, uv, vv), turning
/// `uv` to its principal axes (Radiance eigenvectors).
pub(super) fn eigenvectors(uv: &mut [DVec3; 2], h: [f64; 3], maxarad: f64) -> [f64; 2] {
    let (h00, h01, h11) = (h[0], h[1], h[2]);
    let h10 = h01;
    let (n, mut ev) = quadratic_roots(1.0, -h00 - h11, h00 * h11 - h01 * h10);
    if n == 1 {
        ev[1] = ev[0];
    }
    if n == 0 {
        return [maxarad; 2];
    }
    ev[0] = ev[0].abs();
    ev[1] = ev[1].abs();
    if ev[0] <= FTINY * FTINY || ev[1] <= FTINY * FTINY {
        return [maxarad; 2];
    }
    let (ra, slope1) = if ev[0] > ev[1] {
        (
            [(4.0 / ev[0]).sqrt().sqrt(), (4.0 / ev[1]).sqrt().sqrt()],
            ev[1],
        )
    } else {
        (
            [(4.0 / ev[1]).sqrt().sqrt(), (4.0 / ev[0]).sqrt().sqrt()],
            ev[0],
        )
    };
    if h01.abs() <= FTINY {
        return ra;
    }
    let slope1 = (slope1 - h00) / h01;
    let xmag1 = (1.0 / (1.0 + slope1 * slope1)).sqrt();
    let nb = uv[0] * xmag1 + uv[1] * (slope1 * xmag1);
    let na = uv[0] * (slope1 * xmag1) - uv[1] * xmag1;
    uv[0] = na;
    uv[1] = nb;
    ra
}

/// Radiance ambdirgrad: gradient of the value with respect to surface rotation.
pub(super) fn amb_dir_grad(
    sa: &[HemiSample],
    ns: usize,
    r: &AmbientHit,
    uv: &[DVec3; 2],
) -> [f64; 2] {
    let mut s = [0.0; 2];
    for ap in sa.iter() {
        let vd = ap.p - r.point;
        let gfact = ap.y / r.normal.dot(vd);
        s[0] -= uv[1].dot(vd) * gfact;
        s[1] += uv[0].dot(vd) * gfact;
    }
    let nn = (ns * ns) as f64;
    [s[0] / nn, s[1] / nn]
}

/// The tangent-plane Hessian and gradient against Radiance's full 3x3 formulation
/// (ambcomp.c comp_hessian/comp_gradient, kept here as the oracle).
#[cfg(test)]
mod hesscmp {
    use super::super::sampling::perpendicular;
    use super::*;
    /// Vectors and coefficients of one edge for the Hessian/gradient (Radiance FFTRI).
    struct OldFfTri {
        r_i: DVec3,
        r_i1: DVec3,
        e_i: DVec3,
        rcp: DVec3,
        ri2_ej2: DVec3,
        i1: f64,
        i2: f64,
    }

    fn old_comp_fftri(sa: &[HemiSample], org: DVec3, n0: usize, n1: usize) -> OldFfTri {
        let r_i = sa[n0].p - org;
        let r_i1 = sa[n1].p - org;
        let e_i = sa[n1].p - sa[n0].p;
        let rcp = r_i.cross(r_i1);
        let rdot_cp = 1.0 / rcp.dot(rcp);
        let dot_e = e_i.dot(e_i);
        let dot_er = e_i.dot(r_i);
        let rdot_r = 1.0 / r_i.dot(r_i);
        let rdot_r1 = 1.0 / r_i1.dot(r_i1);
        let i1 = (r_i.dot(r_i1) * (rdot_r * rdot_r1).sqrt())
            .clamp(-1.0, 1.0)
            .acos()
            * rdot_cp.sqrt();
        let i2 = (e_i.dot(r_i1) * rdot_r1 - dot_er * rdot_r + dot_e * i1) * 0.5 * rdot_cp;
        let j2 = (0.5 * (rdot_r - rdot_r1) - dot_er * i2) / dot_e;
        OldFfTri {
            r_i,
            r_i1,
            e_i,
            rcp,
            ri2_ej2: r_i * i2 + e_i * j2,
            i1,
            i2,
        }
    }

    type OldMat3 = [[f64; 3]; 3];

    fn old_compose_matrix(va: DVec3, vb: DVec3) -> OldMat3 {
        let mut m = [[0.0; 3]; 3];
        m[0][0] = 2.0 * va[0] * vb[0];
        m[1][1] = 2.0 * va[1] * vb[1];
        m[2][2] = 2.0 * va[2] * vb[2];
        m[0][1] = va[0] * vb[1] + va[1] * vb[0];
        m[1][0] = m[0][1];
        m[0][2] = va[0] * vb[2] + va[2] * vb[0];
        m[2][0] = m[0][2];
        m[1][2] = va[1] * vb[2] + va[2] * vb[1];
        m[2][1] = m[1][2];
        m
    }

    fn old_comp_hessian(f: &OldFfTri, nrm: DVec3) -> OldMat3 {
        let d1 = 1.0 / f.r_i.dot(f.r_i);
        let d2 = 1.0 / f.r_i1.dot(f.r_i1);
        let d3 = 1.0 / f.e_i.dot(f.e_i);
        let d4 = f.e_i.dot(f.r_i);
        let i3 = (f.e_i.dot(f.r_i1) * d2 * d2 - d4 * d1 * d1 + 3.0 / d3 * f.i2)
            / (4.0 * f.rcp.dot(f.rcp));
        let j3 = 0.25 * d3 * (d1 * d1 - d2 * d2) - d4 * d3 * i3;
        let k3 = d3 * (f.i2 - i3 / d1 - 2.0 * d4 * j3);
        let ncp = nrm.cross(f.e_i);
        let m1 = old_compose_matrix(ncp, f.ri2_ej2);
        let m2 = old_compose_matrix(f.r_i, f.r_i);
        let m3 = old_compose_matrix(f.e_i, f.e_i);
        let m4 = old_compose_matrix(f.r_i, f.e_i);
        let dn = nrm.dot(f.rcp);
        let dd2 = -dn * f.i2;
        let dd1 = 2.0 * dn;
        let mut h = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let mut v = m1[i][j] + dd1 * (i3 * m2[i][j] + k3 * m3[i][j] + 2.0 * j3 * m4[i][j]);
                if i == j {
                    v += dd2;
                }
                h[i][j] = v * (-1.0 / PI);
            }
        }
        h
    }

    fn old_neg_mat(h: &mut OldMat3) {
        for row in h.iter_mut() {
            for v in row.iter_mut() {
                *v = -*v;
            }
        }
    }

    fn old_add2hessian(hess: &mut OldMat3, a: &OldMat3, b: &OldMat3, c: &OldMat3, v: f64) {
        for i in 0..3 {
            for j in 0..3 {
                hess[i][j] += v * (a[i][j] + b[i][j] + c[i][j]);
            }
        }
    }

    fn old_comp_gradient(f: &OldFfTri, nrm: DVec3) -> DVec3 {
        let f1 = 2.0 * nrm.dot(f.rcp);
        let ncp = nrm.cross(f.e_i);
        (ncp * f.i1 + f.ri2_ej2 * f1) * (0.5 / PI)
    }

    /// Y of the farthest of three samples (Radiance old_back_ambval).
    fn old_back_ambval(sa: &[HemiSample], n1: usize, n2: usize, n3: usize) -> f64 {
        if sa[n1].d <= sa[n2].d {
            if sa[n1].d <= sa[n3].d {
                return sa[n1].y;
            }
            return sa[n3].y;
        }
        if sa[n2].d <= sa[n3].d {
            return sa[n2].y;
        }
        sa[n3].y
    }

    /// Radiance ambHessian: anisotropic radii and the translational gradient from the
    /// triangulated hemisphere samples (Schwarzhaupt, Jensen & Jarosz 2012).
    fn old_amb_hessian(
        sa: &[HemiSample],
        ns: usize,
        r: &AmbientHit,
        uv: &mut [DVec3; 2],
        want_ra: bool,
        want_pg: bool,
        maxarad: f64,
    ) -> ([f64; 2], Option<[f64; 2]>) {
        let org = r.point;
        let nrm = r.normal;
        let ai = |i: usize, j: usize| i * ns + j;
        let mut hessrow: Vec<OldMat3> = if want_ra {
            vec![[[0.0; 3]; 3]; ns - 1]
        } else {
            Vec::new()
        };
        let mut gradrow: Vec<DVec3> = if want_pg {
            vec![DVec3::ZERO; ns - 1]
        } else {
            Vec::new()
        };
        let mut hessian = [[0.0; 3]; 3];
        let mut gradient = DVec3::ZERO;
        for j in 0..ns - 1 {
            let f = old_comp_fftri(sa, org, ai(0, j), ai(0, j + 1));
            if want_ra {
                hessrow[j] = old_comp_hessian(&f, nrm);
            }
            if want_pg {
                gradrow[j] = old_comp_gradient(&f, nrm);
            }
        }
        for i in 0..ns - 1 {
            let f = old_comp_fftri(sa, org, ai(i, 0), ai(i + 1, 0));
            let mut hesscol = if want_ra {
                old_comp_hessian(&f, nrm)
            } else {
                [[0.0; 3]; 3]
            };
            let mut gradcol = if want_pg {
                old_comp_gradient(&f, nrm)
            } else {
                DVec3::ZERO
            };
            for j in 0..ns - 1 {
                let backg = old_back_ambval(sa, ai(i, j), ai(i, j + 1), ai(i + 1, j));
                let f = old_comp_fftri(sa, org, ai(i, j + 1), ai(i + 1, j));
                let mut hessdia = [[0.0; 3]; 3];
                let mut graddia = DVec3::ZERO;
                if want_ra {
                    hessdia = old_comp_hessian(&f, nrm);
                    old_neg_mat(&mut hesscol);
                    old_add2hessian(&mut hessian, &hessrow[j], &hessdia, &hesscol, backg);
                }
                if want_pg {
                    graddia = old_comp_gradient(&f, nrm);
                    gradcol = -gradcol;
                    gradient += (gradrow[j] + graddia + gradcol) * backg;
                }
                let f = old_comp_fftri(sa, org, ai(i + 1, j + 1), ai(i + 1, j));
                if want_ra {
                    hessrow[j] = old_comp_hessian(&f, nrm);
                }
                if want_pg {
                    gradrow[j] = old_comp_gradient(&f, nrm);
                }
                let backg = old_back_ambval(sa, ai(i + 1, j + 1), ai(i + 1, j), ai(i, j + 1));
                let f = old_comp_fftri(sa, org, ai(i, j + 1), ai(i + 1, j + 1));
                if want_ra {
                    hesscol = old_comp_hessian(&f, nrm);
                    old_neg_mat(&mut hessdia);
                    old_add2hessian(&mut hessian, &hessrow[j], &hessdia, &hesscol, backg);
                    if i < ns - 2 {
                        old_neg_mat(&mut hessrow[j]);
                    }
                }
                if want_pg {
                    gradcol = old_comp_gradient(&f, nrm);
                    graddia = -graddia;
                    gradient += (gradrow[j] + graddia + gradcol) * backg;
                    if i < ns - 2 {
                        gradrow[j] = -gradrow[j];
                    }
                }
            }
        }
        let mut ra = [0.0; 2];
        if want_ra {
            ra = old_eigenvectors(uv, &hessian, maxarad);
        }
        let pg = want_pg.then(|| [gradient.dot(uv[0]), gradient.dot(uv[1])]);
        (ra, pg)
    }

    /// The full 3x3 Hessian projected onto the tangent plane, then the same eigen step
    /// (the part under test is the Hessian assembly, not the eigen solution).
    fn old_eigenvectors(uv: &mut [DVec3; 2], hessian: &OldMat3, maxarad: f64) -> [f64; 2] {
        let row = |i: usize| DVec3::new(hessian[i][0], hessian[i][1], hessian[i][2]);
        let a = DVec3::new(row(0).dot(uv[0]), row(1).dot(uv[0]), row(2).dot(uv[0]));
        let b = DVec3::new(row(0).dot(uv[1]), row(1).dot(uv[1]), row(2).dot(uv[1]));
        eigenvectors(uv, [uv[0].dot(a), uv[0].dot(b), uv[1].dot(b)], maxarad)
    }

    /// Same radii and gradients up to rounding (1e-6 relative: the two differ only in
    /// the order of floating-point operations).
    #[test]
    fn tangent_plane_hessian_matches_full_matrix_form() {
        let mut rng = SampleRng::new(3);
        for trial in 0..200 {
            let ns = 7 + (trial % 20);
            let nrm = DVec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() + 0.2).normalize();
            let org = DVec3::new(rng.next(), rng.next(), rng.next());
            let ux = perpendicular(nrm, &mut rng).unwrap();
            let uy = nrm.cross(ux);
            let mut sa = vec![HemiSample::default(); ns * ns];
            for i in 0..ns {
                for j in 0..ns {
                    let (dx, dy) = square_to_disk(
                        (j as f64 + rng.next()) / ns as f64,
                        (i as f64 + rng.next()) / ns as f64,
                    );
                    let zd = (1.0 - dx * dx - dy * dy).max(0.0).sqrt();
                    let dir = (ux * dx + uy * dy + nrm * zd).normalize();
                    let dist = 0.5 + 3.0 * rng.next();
                    let s = &mut sa[i * ns + j];
                    s.p = org + dir * dist;
                    s.d = 1.0 / dist;
                    s.y = rng.next() * 10.0;
                    let rel = s.p - org;
                    s.l = DVec3::new(rel.dot(ux), rel.dot(uy), rel.dot(nrm));
                    s.rl2 = 1.0 / s.l.dot(s.l);
                    s.rl = s.rl2.sqrt();
                }
            }
            let hit = AmbientHit {
                point: org,
                normal: nrm,
                weight: 1.0,
                ambient_level: 0,
                seed: 0,
                modifier: None,
                order: u64::MAX,
            };
            let mut uv_old = [ux, uy];
            let (ra_o, pg_o) = old_amb_hessian(&sa, ns, &hit, &mut uv_old, true, true, 100.0);
            let mut uv_new = [ux, uy];
            let (mut hr, mut gr) = (Vec::new(), Vec::new());
            let (ra_n, pg_n) =
                amb_hessian(&sa, ns, &mut uv_new, true, true, 100.0, &mut hr, &mut gr);
            for k in 0..2 {
                assert!((ra_o[k] - ra_n[k]).abs() <= 1e-6 * ra_o[k].abs(), "ra");
                let (a, b) = (pg_o.unwrap()[k], pg_n.unwrap()[k]);
                assert!((a - b).abs() <= 1e-6 * (a.abs() + b.abs()) + 1e-12, "pg");
            }
        }
    }
}
