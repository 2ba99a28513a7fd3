//! Objects placed with a transform (Radiance `mesh` and `instance`): the transform pair a
//! ray goes through (ray into object space, hit back to world space, as o_mesh.c and
//! o_instance.c do), and a mesh's geometry in its own coordinates with its own BVH: a
//! compact f32 triangle for the traversal's hit test, confirmed in double precision with
//! Radiance's signed-volume test (o_mesh.c mesh_hit) so results match the reference.

use crate::geometry::FTINY;
use crate::rtm::{RtmMesh, MT_N, MT_UV};
use crate::scene_input::Primitive;
use glam::{DVec3, UVec2, Vec3A};
use obvhs::aabb::Aabb;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::Ray as BRay;
use rad_parse::transform::{FullTransform, Transform};

/// Forward (object to world) and backward transforms of an instance (Radiance FULLXF with
/// getmeshinst()'s positive scale).
#[derive(Debug, Clone)]
pub struct InstanceXf {
    pub fwd: Transform,
    pub bwd: Transform,
    pub identity: bool,
    /// The transform arguments as written.
    pub args: Vec<String>,
}

impl InstanceXf {
    /// Radiance fullxf() on the string arguments after the file name.
    pub fn from_args(args: &[String]) -> Result<InstanceXf, String> {
        let mut fx = FullTransform::from_args(args).map_err(|_| "bad transform".to_string())?;
        if fx.forward.scale < 0.0 {
            fx.forward.scale = -fx.forward.scale;
            fx.backward.scale = -fx.backward.scale;
        }
        let identity = fx.forward.is_identity();
        Ok(InstanceXf {
            fwd: fx.forward,
            bwd: fx.backward,
            identity,
            args: fx.args,
        })
    }

    /// The ray in object space (o_mesh/o_instance: origin and direction through the
    /// backward matrix, direction divided by its scale).
    #[inline]
    pub fn to_local(&self, org: DVec3, dir: DVec3) -> (DVec3, DVec3) {
        if self.identity {
            return (org, dir);
        }
        (self.bwd.point(org), self.bwd.vector(dir) / self.bwd.scale)
    }

    /// Object to world (always through the matrix, as Radiance multp3() does, so even
    /// the signs of zero components come out the same).
    #[inline]
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.fwd.point(p)
    }

    /// Object to world direction (Radiance multv3()).
    #[inline]
    pub fn vector(&self, v: DVec3) -> DVec3 {
        self.fwd.vector(v)
    }

    /// World-space bounds of an object-space box.
    pub fn bounds(&self, lo: DVec3, hi: DVec3) -> (DVec3, DVec3) {
        let mut a = DVec3::splat(f64::INFINITY);
        let mut b = DVec3::splat(f64::NEG_INFINITY);
        for k in 0..8 {
            let c = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let p = self.point(c);
            a = a.min(p);
            b = b.max(p);
        }
        (a, b)
    }
}

/// The instance transform of a hit (Radiance's r->rox, a FULLXF): the transform of the
/// one void-modifier instance it was placed by, or the composition of nested ones.
// (a value on the stack for one evaluation: boxing the nested case would allocate)
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum RoxXf<'a> {
    Placed(&'a InstanceXf),
    Nested { fwd: Transform, bwd: Transform },
}

impl RoxXf<'_> {
    /// Object to world (r->rox->f).
    #[inline]
    pub fn fwd(&self) -> &Transform {
        match self {
            RoxXf::Placed(x) => &x.fwd,
            RoxXf::Nested { fwd, .. } => fwd,
        }
    }

    /// World to object (r->rox->b).
    #[inline]
    pub fn bwd(&self) -> &Transform {
        match self {
            RoxXf::Placed(x) => &x.bwd,
            RoxXf::Nested { bwd, .. } => bwd,
        }
    }
}

/// Radiance normalize() (fvect.c), including its first-order shortcut near unit length;
/// returns the vector and its old length.
#[inline]
pub fn rad_normalize(v: DVec3) -> (DVec3, f64) {
    let d = v.dot(v);
    if d == 0.0 {
        return (v, 0.0);
    }
    let (len, f) = if (1.0 - FTINY..=1.0 + FTINY).contains(&d) {
        let len = 0.5 + 0.5 * d;
        (len, 2.0 - len)
    } else {
        let len = d.sqrt();
        (len, 1.0 / len)
    };
    (v * f, len)
}

/// The largest coordinate of a BVH box (see [`padded_aabb`]).
pub const BOX_LIMIT: f32 = 1e15;

/// A BVH box for a double-precision box, widened so the f32 box surely contains it.
/// Boxes are clamped to [`BOX_LIMIT`] (a scene may give a vertex at 1e76): obvhs's
/// builder takes the surface areas of boxes in f32, which overflow (and its build
/// panics) for extents beyond ~1e19. The clamped box still holds every point of the
/// surface within 1e15 of the origin, far beyond Radiance's FHUGE (1e10), the distance
/// at which rays count as unbounded.
pub fn padded_aabb(a: DVec3, b: DVec3) -> Aabb {
    let pad = (b - a).max_element() * 1e-6 + a.abs().max(b.abs()).max_element() * 2e-7 + 1e-7;
    let fa = (a - DVec3::splat(pad)).as_vec3a();
    let fb = (b + DVec3::splat(pad)).as_vec3a();
    let (lo, hi) = (Vec3A::splat(-BOX_LIMIT), Vec3A::splat(BOX_LIMIT));
    Aabb::new(
        (fa - Vec3A::splat(f32::EPSILON) * fa.abs()).clamp(lo, hi),
        (fb + Vec3A::splat(f32::EPSILON) * fb.abs()).clamp(lo, hi),
    )
}

/// A triangle for the f32 prefilter: first vertex and two edges (SIMD-aligned vectors).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TriF {
    pub v0: Vec3A,
    pub e1: Vec3A,
    pub e2: Vec3A,
}

/// Relative slack of the f32 prefilter's barycentric test: candidates within it go to the
/// exact double-precision test, so the prefilter never decides a hit on its own.
const PREFILTER_EPS: f32 = 1e-4;

impl TriF {
    /// Möller-Trumbore in f32 with slack and without the division (each test scaled by
    /// the determinant): may the ray hit within `tmax`?
    #[inline(always)]
    pub fn may_hit(&self, org: Vec3A, dir: Vec3A, tmax: f32) -> bool {
        let p = dir.cross(self.e2);
        let det = self.e1.dot(p);
        let d = det.abs();
        if d == 0.0 || !d.is_finite() {
            return false;
        }
        let sg = if det < 0.0 { -1.0 } else { 1.0 };
        let s = org - self.v0;
        let u = s.dot(p) * sg;
        if u < -PREFILTER_EPS * d || u > (1.0 + PREFILTER_EPS) * d {
            return false;
        }
        let q = s.cross(self.e1);
        let v = dir.dot(q) * sg;
        if v < -PREFILTER_EPS * d || u + v > (1.0 + 2.0 * PREFILTER_EPS) * d {
            return false;
        }
        self.e2.dot(q) * sg <= tmax * d
    }
}

/// Radiance comp_baryc() + eval_baryc() (tmesh.c): barycentric weights of `p` in the
/// triangle, projected on the plane of its two minor axes; None for a degenerate one.
pub fn baryc_weights(p: DVec3, v: [DVec3; 3]) -> Option<[f64; 3]> {
    rad_parse::tmesh::Barycentric::new(v[0].to_array(), v[1].to_array(), v[2].to_array())
        .map(|b| b.weights(p.to_array()))
}

/// One mesh file in its own coordinates, triangles in BVH leaf order.
#[derive(Debug, Clone, Default)]
pub struct MeshGeom {
    pub file: String,
    pub verts: Vec<DVec3>,
    pub normals: Vec<DVec3>,
    pub uvs: Vec<[f64; 2]>,
    pub vflags: Vec<u8>,
    /// Vertex indices of each triangle, in BVH leaf order.
    pub tri_verts: Vec<[u32; 3]>,
    /// Triangle materials (index into `materials`, -1 none), in BVH leaf order.
    pub tri_mat: Vec<i16>,
    /// f32 prefilter triangles, in BVH leaf order.
    pub tris32: Vec<TriF>,
    pub bvh: CwBvh,
    pub lo: DVec3,
    pub hi: DVec3,
    /// The mesh's own modifiers (from the .rtm).
    pub materials: Vec<Primitive>,
}

/// A mesh hit in object space: triangle (BVH order) and distance.
#[derive(Debug, Clone, Copy)]
pub struct MeshHit {
    pub tri: u32,
    pub t: f64,
}

impl MeshGeom {
    /// Build the BVH over a read .rtm mesh (obvhs CWBVH; rayon-parallel for big meshes).
    pub fn from_rtm(file: &str, m: RtmMesh) -> MeshGeom {
        Self::from_rtm_with(file, m, obvhs::BvhBuildParams::fast_build())
    }

    /// [`MeshGeom::from_rtm`] with chosen build parameters (our oconv builds once, better).
    pub fn from_rtm_with(file: &str, m: RtmMesh, params: obvhs::BvhBuildParams) -> MeshGeom {
        let aabbs: Vec<Aabb> = m
            .tris
            .iter()
            .map(|t| {
                let (a, b, c) = (
                    m.verts[t[0] as usize],
                    m.verts[t[1] as usize],
                    m.verts[t[2] as usize],
                );
                padded_aabb(a.min(b).min(c), a.max(b).max(c))
            })
            .collect();
        let bvh = if aabbs.is_empty() {
            CwBvh::default()
        } else {
            obvhs::cwbvh::builder::build_cwbvh(&aabbs, params, &mut std::time::Duration::default())
        };
        Self::from_parts(file, m, bvh)
    }

    /// Assemble from a mesh and a BVH built over its triangles' boxes (in `m.tris` order).
    pub fn from_parts(file: &str, m: RtmMesh, mut bvh: CwBvh) -> MeshGeom {
        let order: Vec<u32> = std::mem::take(&mut bvh.primitive_indices);
        let tri_verts: Vec<[u32; 3]> = order.iter().map(|&i| m.tris[i as usize]).collect();
        let tri_mat: Vec<i16> = order.iter().map(|&i| m.tri_mat[i as usize]).collect();
        let mut g = MeshGeom {
            file: file.to_string(),
            verts: m.verts,
            normals: m.normals,
            uvs: m.uvs,
            vflags: m.vflags,
            tri_verts,
            tri_mat,
            tris32: Vec::new(),
            bvh,
            lo: DVec3::ZERO,
            hi: DVec3::ZERO,
            materials: m.materials,
        };
        g.finish();
        g
    }

    /// Derived data: the f32 triangles and the bounds.
    pub fn finish(&mut self) {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        self.tris32 = self
            .tri_verts
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.verts[i as usize]);
                lo = lo.min(a).min(b).min(c);
                hi = hi.max(a).max(b).max(c);
                TriF {
                    v0: a.as_vec3a(),
                    e1: (b - a).as_vec3a(),
                    e2: (c - a).as_vec3a(),
                }
            })
            .collect();
        if self.tri_verts.is_empty() {
            lo = DVec3::ZERO;
            hi = DVec3::ZERO;
        }
        self.lo = lo;
        self.hi = hi;
    }

    /// Radiance volume_sign(): the side of the ray an edge passes, vertices taken lowest
    /// index first so both triangles sharing an edge agree (watertight).
    #[inline]
    fn volume_sign(&self, org: DVec3, dir: DVec3, a: u32, b: u32) -> i32 {
        let (v1, v2, rev) = if a > b { (b, a, true) } else { (a, b, false) };
        let p1 = self.verts[v1 as usize];
        let v2d = self.verts[v2 as usize] - org;
        let vol = (p1.x - org.x) * (v2d.y * dir.z - v2d.z * dir.y)
            + (p1.y - org.y) * (v2d.z * dir.x - v2d.x * dir.z)
            + (p1.z - org.z) * (v2d.x * dir.y - v2d.y * dir.x);
        let s = if vol > 0.0 { 1 } else { -1 };
        if rev {
            -s
        } else {
            s
        }
    }

    /// Radiance mesh_hit() for one triangle: the distance if the ray hits it beyond FTINY
    /// and before `best`.
    #[inline]
    pub fn exact_hit(&self, tri: usize, org: DVec3, dir: DVec3, best: f64) -> Option<f64> {
        let [a, b, c] = self.tri_verts[tri];
        let s1 = self.volume_sign(org, dir, a, b);
        let s2 = self.volume_sign(org, dir, b, c);
        if s1 != s2 {
            return None;
        }
        if s2 != self.volume_sign(org, dir, c, a) {
            return None;
        }
        let (v0, v1, v2) = (
            self.verts[a as usize],
            self.verts[b as usize],
            self.verts[c as usize],
        );
        let nrm = (v0 - v2).cross(v1 - v0);
        let d = dir.dot(nrm);
        if d == 0.0 {
            return None;
        }
        let t = (v0 - org).dot(nrm) / d;
        if t <= FTINY || t >= best {
            return None;
        }
        Some(t)
    }

    /// The closest triangle hit in object space before `best`.
    pub fn intersect(&self, org: DVec3, dir: DVec3, best: f64) -> Option<MeshHit> {
        if self.tri_verts.is_empty() {
            return None;
        }
        let mut best = best;
        let o32 = org.as_vec3a();
        // -0 components would give obvhs an octant that disagrees with 1/dir = -inf
        let d32 = dir.as_vec3a() + Vec3A::ZERO;
        let slack = |t: f64| {
            if t < 1e9 {
                (t * (1.0 + 1e-5) + 1e-4) as f32
            } else {
                f32::INFINITY
            }
        };
        let bray = BRay::new(o32, d32, 0.0, slack(best));
        let mut traverse_ray = bray;
        let mut state = self.bvh.new_traversal(bray.direction);
        let mut node;
        let mut hit: Option<MeshHit> = None;
        obvhs::traverse!(
            self.bvh,
            node,
            state,
            node.intersect_ray(&traverse_ray, state.oct_inv4),
            {
                let i = state.primitive_id as usize;
                if self.tris32[i].may_hit(o32, d32, traverse_ray.tmax) {
                    if let Some(t) = self.exact_hit(i, org, dir, best) {
                        best = t;
                        hit = Some(MeshHit { tri: i as u32, t });
                        traverse_ray.tmax = slack(t);
                    }
                }
            }
        );
        hit
    }

    /// Shading facts of a hit at object-space point `p` (o_mesh after the hit): the
    /// geometric normal (not normalized), and, where all three vertices have them, the
    /// interpolated vertex normal and uv (None for missing, as Radiance zeroes pert/uv).
    pub fn hit_attributes(&self, tri: usize, p: DVec3) -> (DVec3, Option<DVec3>, Option<[f64; 2]>) {
        let [a, b, c] = self.tri_verts[tri];
        let v = [a, b, c].map(|i| self.verts[i as usize]);
        let nrm = (v[0] - v[2]).cross(v[1] - v[0]);
        let fl = self.vflags[a as usize] & self.vflags[b as usize] & self.vflags[c as usize];
        if fl & (MT_N | MT_UV) == 0 {
            return (nrm, None, None);
        }
        let Some(wt) = baryc_weights(p, v) else {
            return (nrm, None, None);
        };
        let n = (fl & MT_N != 0).then(|| {
            wt[0] * self.normals[a as usize]
                + wt[1] * self.normals[b as usize]
                + wt[2] * self.normals[c as usize]
        });
        let uv = (fl & MT_UV != 0).then(|| {
            let (ua, ub, uc) = (
                self.uvs[a as usize],
                self.uvs[b as usize],
                self.uvs[c as usize],
            );
            [
                wt[0] * ua[0] + wt[1] * ub[0] + wt[2] * uc[0],
                wt[0] * ua[1] + wt[1] * ub[1] + wt[2] * uc[1],
            ]
        });
        (nrm, n, uv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_beyond_the_f32_range_stay_finite() {
        // found by fuzz/fuzz_targets/render.rs: a polygon vertex at -2e76 made an
        // infinite f32 box (and one at -f32::MAX an infinite surface area), which
        // obvhs's CWBVH build cannot take
        let b = padded_aabb(
            DVec3::new(-2.07e76, -20.0, 0.0),
            DVec3::new(20.0, 20.0, 0.0),
        );
        assert!(b.min.is_finite() && b.max.is_finite(), "{b:?}");
        assert_eq!(b.min.x, -BOX_LIMIT);
        // the part a ray can reach is still inside, padded as before
        assert!(b.max.x > 20.0 && b.min.y < -20.0 && b.max.y > 20.0);
        assert!(b.min.z < 0.0 && b.max.z > 0.0);
    }

    #[test]
    fn barycentric_weights_by_hand() {
        // unit right triangle in the xy plane: p = (0.25, 0.5) has weights
        // 1 - 0.25 - 0.5 = 0.25 on v0, 0.25 on v1 = (1,0), 0.5 on v2 = (0,1)
        let v = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let w = baryc_weights(DVec3::new(0.25, 0.5, 0.0), v).unwrap();
        for (a, b) in w.iter().zip([0.25, 0.25, 0.5]) {
            assert!((a - b).abs() < 1e-12, "{w:?}");
        }
    }

    #[test]
    fn transform_round_trip() {
        let args: Vec<String> = "-rz 30 -s 2 -t 1 2 3"
            .split(' ')
            .map(String::from)
            .collect();
        let xf = InstanceXf::from_args(&args).unwrap();
        let p = DVec3::new(0.3, -0.7, 1.1);
        let (lp, _) = xf.to_local(xf.point(p), DVec3::X);
        assert!((lp - p).length() < 1e-12, "{lp}");
        assert!((xf.fwd.scale - 2.0).abs() < 1e-15);
    }
}
