//! tmesh.c's barycentric transform of a triangle (comp_baryc, eval_baryc): shared by the
//! Phong normals genbox writes and by rtrace's mesh and smoothed-triangle interpolation.

/// Radiance's FTINY.
const FTINY: f64 = 1e-6;

/// tmesh.c's BARYCCM: the major axis and the two rows of the barycentric transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Barycentric {
    /// The major axis of the triangle's normal (the projection drops it).
    pub ax: usize,
    pub tm: [[f64; 3]; 2],
}

impl Barycentric {
    /// comp_baryc: None for a triangle too thin to give the transform.
    pub fn new(v1: [f64; 3], v2: [f64; 3], v3: [f64; 3]) -> Option<Barycentric> {
        let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        let (vab, vcb) = (sub(v1, v2), sub(v3, v2));
        let va = [
            vab[1] * vcb[2] - vab[2] * vcb[1],
            vab[2] * vcb[0] - vab[0] * vcb[2],
            vab[0] * vcb[1] - vab[1] * vcb[0],
        ];
        let mut ax = usize::from(va[1] * va[1] > va[0] * va[0]);
        if va[2] * va[2] > va[ax] * va[ax] {
            ax = 2;
        }
        let (ax0, ax1) = ((ax + 1) % 3, (ax + 2) % 3);
        let mut tm = [[0.0; 3]; 2];
        let (mut v1, mut v2, mut v3) = (v1, v2, v3);
        for row in &mut tm {
            let vab = [v1[ax0] - v2[ax0], v1[ax1] - v2[ax1]];
            let vcb = [v3[ax0] - v2[ax0], v3[ax1] - v2[ax1]];
            let d = vcb[0] * vcb[0] + vcb[1] * vcb[1];
            if d <= FTINY * FTINY {
                return None;
            }
            let d = (vcb[0] * vab[0] + vcb[1] * vab[1]) / d;
            let mut va = [vab[0] - vcb[0] * d, vab[1] - vcb[1] * d];
            let d = va[0] * va[0] + va[1] * va[1];
            if d <= FTINY * FTINY {
                return None;
            }
            let d = 1.0 / d;
            va[0] *= d;
            va[1] *= d;
            *row = [va[0], va[1], -(v2[ax0] * va[0] + v2[ax1] * va[1])];
            (v1, v2, v3) = (v2, v3, v1);
        }
        Some(Barycentric { ax, tm })
    }

    /// eval_baryc: the weights of the three vertices at `p`.
    pub fn weights(&self, p: [f64; 3]) -> [f64; 3] {
        let (u, w) = (p[(self.ax + 1) % 3], p[(self.ax + 2) % 3]);
        let tm = &self.tm;
        let w0 = u * tm[0][0] + w * tm[0][1] + tm[0][2];
        let w1 = u * tm[1][0] + w * tm[1][1] + tm[1][2];
        [w0, w1, 1.0 - w1 - w0]
    }
}
