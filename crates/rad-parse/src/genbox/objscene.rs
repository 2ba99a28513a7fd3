//! The .OBJ scene genbox builds rounded and .OBJ boxes in (Radiance's src/common/objutil.c
//! and writewfobj.c as genbox uses them): vertices and normals appended, faces pushed at
//! the head of the face list with each vertex's list of faces (addFace), degenerate
//! faces flagged, vertices joined when they print the same to 6 digits (coalesceVertices
//! and its replace_vertex, normals consolidated within the tolerance), unreferenced
//! vertices and normals dropped (deleteUnreferenced), and the Wavefront text (toOBJ);
//! or Radiance text (convertobj.c's toRadiance): faces whose normals bend are split into
//! triangles (objtriangulate.c, triangulate.c's ear clipping) and written with a
//! `Phong texfunc` of barycentric normals (tmesh.c), the flat ones as polygons.

use std::collections::HashMap;
use std::fmt::Write as _;

use crate::tmesh::Barycentric;
use rad_cli::cfmt::{fmt_e, fmt_f, fmt_g};

/// Radiance's FTINY.
const FTINY: f64 = 1e-6;

/// One corner of a face: its vertex, its normal (-1 for none) and the next face in the
/// vertex's list of faces (objutil's VertEnt).
#[derive(Debug, Clone, Copy)]
struct VertEnt {
    vid: usize,
    nid: i32,
    fnext: Option<usize>,
}

/// The Phong texfunc arguments of a triangle's barycentric transform (tmesh.c's
/// put_baryc as convertobj writes it).
trait WriteBarycentric {
    fn write(&self, out: &mut String, com: &[[f64; 3]; 3]);
}

impl WriteBarycentric for Barycentric {
    /// fput_baryc of three rows of values at the vertices (`%14.8f`).
    fn write(&self, out: &mut String, com: &[[f64; 3]; 3]) {
        let _ = writeln!(out, "10\t{}", self.ax);
        let tm = &self.tm;
        for c in com {
            let (a, b) = (c[0] - c[2], c[1] - c[2]);
            let vals = [
                tm[0][0] * a + tm[1][0] * b,
                tm[0][1] * a + tm[1][1] * b,
                tm[0][2] * a + tm[1][2] * b + c[2],
            ];
            let _ = writeln!(
                out,
                "{:>14} {:>14} {:>14}",
                fmt_f(vals[0], 8),
                fmt_f(vals[1], 8),
                fmt_f(vals[2], 8)
            );
        }
    }
}

/// triangulate.c's polyArea: positive for a counter-clockwise contour.
fn poly_area(p: &[(f64, f64)]) -> f64 {
    let mut a = 0.0;
    let mut q0 = p.len() - 1;
    for q in 0..p.len() {
        a += p[q0].0 * p[q].1 - p[q].0 * p[q0].1;
        q0 = q;
    }
    a * 0.5
}

/// triangulate.c's insideTriangle.
#[allow(clippy::too_many_arguments)]
fn inside_triangle(ax: f64, ay: f64, bx: f64, by: f64, cx: f64, cy: f64, px: f64, py: f64) -> bool {
    let (ex, ey) = (cx - bx, cy - by);
    let (fx, fy) = (ax - cx, ay - cy);
    let (gx, gy) = (bx - ax, by - ay);
    let (apx, apy) = (px - ax, py - ay);
    let (bpx, bpy) = (px - bx, py - by);
    let (cpx, cpy) = (px - cx, py - cy);
    let a_bp = ex * bpy - ey * bpx;
    let c_ap = gx * apy - gy * apx;
    let b_cp = fx * cpy - fy * cpx;
    a_bp >= 0.0 && b_cp >= 0.0 && c_ap >= 0.0
}

/// triangulate.c's polySnip: 1 for an ear, 0 for none, -1 for three points in a line.
fn snip(p: &[(f64, f64)], u: usize, v: usize, w: usize, n: usize, idx: &[usize]) -> i32 {
    const EPSILON: f64 = 0.0000000001;
    let (ax, ay) = p[idx[u]];
    let (bx, by) = p[idx[v]];
    let (cx, cy) = p[idx[w]];
    let cross = ((bx - ax) * (cy - ay)) - ((by - ay) * (cx - ax));
    if cross < EPSILON {
        return if cross > -EPSILON { -1 } else { 0 };
    }
    for (q, &k) in idx.iter().enumerate().take(n) {
        if q == u || q == v || q == w {
            continue;
        }
        let (px, py) = p[k];
        if (px == ax && py == ay) || (px == bx && py == by) || (px == cx && py == cy) {
            continue;
        }
        if inside_triangle(ax, ay, bx, by, cx, cy, px, py) {
            return 0;
        }
    }
    1
}

/// triangulate.c's polyTriangulate: ears clipped from the counter-clockwise contour,
/// each passed to `tri` as three indices of `p`; false for a contour it cannot finish.
fn ear_clip(p: &[(f64, f64)], tri: &mut dyn FnMut(usize, usize, usize)) -> bool {
    if p.len() < 3 {
        return false;
    }
    let mut idx: Vec<usize> = if poly_area(p) > 0.0 {
        (0..p.len()).collect()
    } else {
        (0..p.len()).rev().collect()
    };
    let mut nv = p.len();
    let mut count = 2 * nv as i64;
    let mut v = nv - 1;
    while nv > 2 {
        if count <= 0 {
            return false;
        }
        count -= 1;
        let u = if nv > v { v } else { 0 };
        v = if nv > u + 1 { u + 1 } else { 0 };
        let w = if nv > v + 1 { v + 1 } else { 0 };
        let result = snip(p, u, v, w, nv, &idx);
        if result > 0 {
            tri(idx[u], idx[v], idx[w]);
        }
        if result != 0 {
            idx.remove(v);
            nv -= 1;
            count = 2 * nv as i64;
        }
    }
    true
}

#[derive(Debug, Clone)]
struct Face {
    v: Vec<VertEnt>,
    degenerate: bool,
}

#[derive(Debug, Clone, Copy)]
struct Vertex {
    p: [f64; 3],
    /// The first face in this vertex's list of faces.
    vflist: Option<usize>,
}

/// A scene of one group and one material (genbox's name and material).
#[derive(Debug, Clone, Default)]
pub struct ObjScene {
    verts: Vec<Vertex>,
    norms: Vec<[f32; 3]>,
    /// In the order added; the face list runs from the last to the first.
    faces: Vec<Face>,
}

/// The -ffast-math genbox's normalize (fvect.c): the squared length summed x^2 + (z^2 +
/// y^2), the first-order approximation (d + 1) / 2 near unit length.
pub fn normalize(v: &mut [f64; 3]) -> f64 {
    let d = v[0] * v[0] + (v[2] * v[2] + v[1] * v[1]);
    if d == 0.0 {
        return 0.0;
    }
    let (len, scale) = if (1.0 - 1e-6..=1.0 + 1e-6).contains(&d) {
        let len = (d + 1.0) * 0.5;
        (len, 2.0 - len)
    } else {
        let len = d.sqrt();
        (len, 1.0 / len)
    };
    for x in v.iter_mut() {
        *x *= scale;
    }
    len
}

impl ObjScene {
    /// addVertex.
    pub fn vertex(&mut self, p: [f64; 3]) -> usize {
        self.verts.push(Vertex { p, vflist: None });
        self.verts.len() - 1
    }

    /// The position of vertex `id`.
    pub fn position(&self, id: usize) -> [f64; 3] {
        self.verts[id].p
    }

    /// addNormal: normalised and stored as float; -1 for a zero vector.
    pub fn normal(&mut self, n: [f64; 3]) -> i32 {
        let mut n = n;
        if normalize(&mut n) == 0.0 {
            return -1;
        }
        self.norms.push(n.map(|x| x as f32));
        self.norms.len() as i32 - 1
    }

    /// addFace: corners of (vertex, normal); a triangle naming a vertex twice, or a face
    /// of area at most FTINY^2, is flagged degenerate.
    pub fn face(&mut self, corners: &[(usize, i32)]) {
        let fi = self.faces.len();
        let mut f = Face {
            v: Vec::with_capacity(corners.len()),
            degenerate: false,
        };
        for (i, &(vid, nid)) in corners.iter().enumerate() {
            let mut e = VertEnt {
                vid,
                nid,
                fnext: None,
            };
            if !corners[..i].iter().any(|&(v, _)| v == vid) {
                e.fnext = self.verts[vid].vflist;
                self.verts[vid].vflist = Some(fi);
            } else if corners.len() == 3 {
                f.degenerate = true;
            }
            f.v.push(e);
        }
        self.faces.push(f);
        if !self.faces[fi].degenerate && self.area(fi) <= FTINY * FTINY {
            self.faces[fi].degenerate = true;
        }
    }

    /// faceArea: half the length of the sum of the fan's cross products (0 if flagged).
    fn area(&self, fi: usize) -> f64 {
        let f = &self.faces[fi];
        if f.degenerate {
            return 0.0;
        }
        self.fan_normal(&f.v).1
    }

    /// faceArea's sum of the fan's cross products from the first corner, normalised, and
    /// the area (half its length).
    fn fan_normal(&self, v: &[VertEnt]) -> ([f64; 3], f64) {
        let p0 = self.verts[v[0].vid].p;
        let sub = |a: [f64; 3]| [a[0] - p0[0], a[1] - p0[1], a[2] - p0[2]];
        let mut v1 = sub(self.verts[v[1].vid].p);
        let mut n = [0.0; 3];
        for e in &v[2..] {
            let v2 = sub(self.verts[e.vid].p);
            let c = [
                v1[1] * v2[2] - v1[2] * v2[1],
                v1[2] * v2[0] - v1[0] * v2[2],
                v1[0] * v2[1] - v1[1] * v2[0],
            ];
            for k in 0..3 {
                n[k] += c[k];
            }
            v1 = v2;
        }
        let area = 0.5 * normalize(&mut n);
        (n, area)
    }

    /// toRadiance: the smoothed faces as `Phong` texfunc triangles first, then the flat
    /// faces as polygons, `material polygon group.N` with N counting every face written;
    /// `number` writes a coordinate (`%18.12g`).
    pub fn write_radiance(
        &mut self,
        out: &mut String,
        material: &str,
        group: &str,
        number: &dyn Fn(&mut String, f64),
    ) {
        let mut count = 0;
        let vertex_line = |out: &mut String, p: [f64; 3]| {
            out.push('\t');
            number(out, p[0]);
            out.push(' ');
            number(out, p[1]);
            out.push(' ');
            number(out, p[2]);
            out.push('\n');
        };
        // checksmooth over the face list (last added first), degenerate faces left out
        let mut smooth = vec![false; self.faces.len()];
        for fi in (0..self.faces.len()).rev() {
            if !self.faces[fi].degenerate {
                smooth[fi] = self.check_smooth(fi);
            }
        }
        if smooth.iter().any(|&b| b) {
            // dupScene reverses the list (the first added first), triangulateScene puts
            // each new triangle at the head and drops the faces it split
            let mut tris: Vec<Vec<VertEnt>> = Vec::new();
            let mut kept: Vec<Vec<VertEnt>> = Vec::new();
            for fi in (0..self.faces.len()).filter(|&i| smooth[i]) {
                let f = &self.faces[fi];
                if f.v.len() <= 3 {
                    kept.push(f.v.clone());
                    continue;
                }
                match self.triangulate(&f.v) {
                    Some(t) if !t.is_empty() => tris.extend(t),
                    // no triangle (or no area): the face stays and is not written
                    _ => kept.push(f.v.clone()),
                }
            }
            for v in tris.iter().rev().chain(kept.iter()) {
                if v.len() != 3 {
                    continue;
                }
                let p = [0, 1, 2].map(|k| self.verts[v[k].vid].p);
                let Some(bcm) = Barycentric::new(p[0], p[1], p[2]) else {
                    continue;
                };
                let mut com = [[0.0f64; 3]; 3];
                for (i, e) in v.iter().enumerate() {
                    let n = self.norms[e.nid as usize];
                    for c in 0..3 {
                        com[c][i] = n[c] as f64;
                    }
                }
                let _ = write!(out, "\n{material} texfunc Phong\n4 dx dy dz tmesh.cal\n0\n");
                bcm.write(out, &com);
                count += 1;
                let _ = write!(out, "\nPhong polygon {group}.{count}\n0\n0\n9\n");
                for q in p {
                    vertex_line(out, q);
                }
            }
        }
        for (fi, f) in self.faces.iter().enumerate().rev() {
            if f.degenerate || smooth[fi] {
                continue;
            }
            count += 1;
            let _ = write!(
                out,
                "\n{material} polygon {group}.{count}\n0\n0\n{}\n",
                3 * f.v.len()
            );
            for e in &f.v {
                vertex_line(out, self.verts[e.vid].p);
            }
        }
    }

    /// faceArea's normal as float (objutil's Normal), or None for no area.
    fn face_normal(&self, v: &[VertEnt]) -> Option<[f32; 3]> {
        let (n, area) = self.fan_normal(v);
        (area != 0.0).then(|| n.map(|x| x as f32))
    }

    /// convertobj's checksmooth: a face to smooth has a normal at every corner and one
    /// that bends away from the face's; a face whose normals all point against it is
    /// turned around instead.
    fn check_smooth(&mut self, fi: usize) -> bool {
        let f = &self.faces[fi];
        if f.v.iter().any(|e| e.nid < 0) {
            return false;
        }
        let Some(fnrm) = self.face_normal(&f.v) else {
            return false;
        };
        const COSTOL: f64 = 0.999995;
        let mut reversed = 0;
        let mut bends = false;
        for e in f.v.iter().rev() {
            let t = self.norms[e.nid as usize];
            let dprod = (t[0] * fnrm[0] + t[1] * fnrm[1] + t[2] * fnrm[2]) as f64;
            if dprod >= COSTOL {
                continue;
            }
            if dprod > -COSTOL {
                bends = true;
                break;
            }
            reversed += 1;
        }
        if !bends && reversed == 0 {
            return false;
        }
        if reversed == f.v.len() {
            self.faces[fi].v.reverse();
            return false;
        }
        true
    }

    /// objtriangulate's mktriangles: the face projected on the plane of its normal's
    /// two lesser axes, ear-clipped (triangulate.c), each triangle turned to the face's
    /// winding. None when the face has no area.
    fn triangulate(&self, v: &[VertEnt]) -> Option<Vec<Vec<VertEnt>>> {
        let nrm = self.face_normal(v)?;
        let mut i = usize::from(nrm[1] * nrm[1] > nrm[0] * nrm[0]);
        if nrm[2] * nrm[2] > nrm[i] * nrm[i] {
            i = 2;
        }
        let (ax, ay) = ((i + 1) % 3, (i + 2) % 3);
        let pts: Vec<(f64, f64)> = v
            .iter()
            .map(|e| (self.verts[e.vid].p[ax], self.verts[e.vid].p[ay]))
            .collect();
        let rev = poly_area(&pts) < 0.0;
        let mut out = Vec::new();
        if !ear_clip(&pts, &mut |a, b, c| {
            let (a, c) = if rev { (c, a) } else { (a, c) };
            out.push(vec![v[a], v[b], v[c]]);
        }) {
            return Some(Vec::new());
        }
        Some(out)
    }

    /// removeNormals.
    pub fn remove_normals(&mut self) {
        for f in &mut self.faces {
            for e in &mut f.v {
                e.nid = -1;
            }
        }
    }

    /// The last corner of face `fi` on vertex `vid`.
    fn corner_of(&self, fi: usize, vid: usize) -> Option<usize> {
        self.faces[fi].v.iter().rposition(|e| e.vid == vid)
    }

    /// coalesceVertices: a vertex that prints as an earlier one with `%.Ne` (N digits
    /// for the tolerance) is replaced by it.
    pub fn coalesce(&mut self, eps: f64) -> usize {
        if eps >= 1.0 || self.verts.len() <= 3 {
            return 0;
        }
        let digits = if eps <= 5e-15 {
            15
        } else {
            let (mut d, mut n) = (eps, 0);
            while d < 0.5 {
                d *= 10.0;
                n += 1;
            }
            n
        };
        let mut seen: HashMap<String, usize> = HashMap::with_capacity(self.verts.len());
        let mut joined = 0;
        for i in 0..self.verts.len() {
            let p = self.verts[i].p;
            let key = format!(
                "{} {} {}",
                fmt_e(p[0], digits),
                fmt_e(p[1], digits),
                fmt_e(p[2], digits)
            );
            if let Some(&r) = seen.get(&key) {
                joined += self.replace_vertex(i, r, eps);
                continue;
            }
            seen.insert(key, i);
        }
        joined
    }

    /// norm_diff: a component differs by more than `eps`.
    fn normals_differ(&self, a: i32, b: i32, eps: f64) -> bool {
        let (n1, n2) = (self.norms[a as usize], self.norms[b as usize]);
        (0..3).any(|k| (n1[k] as f64 - n2[k] as f64).abs() > eps)
    }

    /// The normal of a corner consolidated with the first of `known` it matches.
    fn consolidate(&mut self, fi: usize, j: usize, known: &[i32], eps: f64) -> bool {
        let nid = self.faces[fi].v[j].nid;
        for &k in known {
            if k == nid {
                return true;
            }
            if !self.normals_differ(k, nid, eps) {
                self.faces[fi].v[j].nid = k;
                return true;
            }
        }
        false
    }

    /// replace_vertex: vertex `prev` replaced by `repl` in its faces (not when a face of
    /// `repl` also has `prev`), normals consolidated with those around `repl` (at most 9),
    /// `prev`'s faces put at the head of `repl`'s list.
    fn replace_vertex(&mut self, prev: usize, repl: usize, eps: f64) -> usize {
        if self.verts[prev].vflist.is_none() {
            return 0;
        }
        let mut f = self.verts[repl].vflist;
        while let Some(fi) = f {
            if self.faces[fi].v.iter().any(|e| e.vid == prev) {
                return 0;
            }
            let Some(j) = self.corner_of(fi, repl) else {
                return 0;
            };
            f = self.faces[fi].v[j].fnext;
        }
        let mut known: Vec<i32> = Vec::new();
        let mut f = self.verts[repl].vflist;
        while let Some(fi) = f {
            let Some(j) = self.corner_of(fi, repl) else {
                return 0;
            };
            f = self.faces[fi].v[j].fnext;
            if self.faces[fi].v[j].nid < 0 {
                continue;
            }
            let k = known.clone();
            if self.consolidate(fi, j, &k, eps) {
                continue;
            }
            known.push(self.faces[fi].v[j].nid);
            if known.len() >= 9 {
                break;
            }
        }
        let mut f = self.verts[prev].vflist;
        let mut last = None;
        while let Some(fi) = f {
            let Some(j) = self.corner_of(fi, prev) else {
                return 0;
            };
            self.faces[fi].v[j].vid = repl;
            if self.area(fi) <= FTINY * FTINY {
                self.faces[fi].degenerate = true;
            }
            if self.faces[fi].v[j].nid >= 0 {
                self.consolidate(fi, j, &known, eps);
            }
            last = Some((fi, j));
            f = self.faces[fi].v[j].fnext;
        }
        if let Some((fi, j)) = last {
            self.faces[fi].v[j].fnext = self.verts[repl].vflist;
        }
        self.verts[repl].vflist = self.verts[prev].vflist;
        self.verts[prev].vflist = None;
        1
    }

    /// toOBJ after deleteUnreferenced: the header counts, the vertices, the normals,
    /// then the faces of the default group (none) and of `group` under `material`.
    pub fn write_obj(&mut self, out: &mut String, group: &str, material: &str) {
        self.delete_unreferenced();
        let _ = write!(
            out,
            "#\n# {} final faces\n#\t{} vertices, 0 texture coordinates, {} surface normals\n#\n\n",
            self.faces.len(),
            self.verts.len(),
            self.norms.len()
        );
        out.push_str("# Vertex positions\n");
        for v in &self.verts {
            let _ = writeln!(
                out,
                "v {} {} {}",
                fmt_g(v.p[0], 12),
                fmt_g(v.p[1], 12),
                fmt_g(v.p[2], 12)
            );
        }
        out.push_str("\n# Vertex texture coordinates\n\n# Vertex normals\n");
        for n in &self.norms {
            let _ = writeln!(
                out,
                "vn {} {} {}",
                fmt_f(n[0] as f64, 6),
                fmt_f(n[1] as f64, 6),
                fmt_f(n[2] as f64, 6)
            );
        }
        out.push('\n');
        // newScene's default group comes first (genbox's faces are in its own, unless
        // it is named DEFAULT_GROUP)
        let (nverts, nnorms) = (self.verts.len() as i64, self.norms.len() as i64);
        let faces = |out: &mut String| {
            let _ = writeln!(out, "usemtl {material}");
            for f in self.faces.iter().rev() {
                out.push('f');
                for e in &f.v {
                    let _ = write!(out, " {}//", e.vid as i64 - nverts);
                    if e.nid >= 0 {
                        let _ = write!(out, "{}", e.nid as i64 - nnorms);
                    }
                }
                out.push('\n');
            }
        };
        let _ = write!(out, "# Face group\ng DEFAULT_GROUP\n");
        if group == "DEFAULT_GROUP" {
            faces(out);
        }
        out.push_str("# End of face group DEFAULT_GROUP\n\n");
        if group != "DEFAULT_GROUP" {
            let _ = writeln!(out, "# Face group\ng {group}");
            faces(out);
            let _ = write!(out, "# End of face group {group}\n\n");
        }
    }

    /// deleteUnreferenced: vertices in no face's list, and normals no corner names,
    /// dropped; the rest renumbered in order.
    fn delete_unreferenced(&mut self) {
        let mut map = vec![usize::MAX; self.verts.len()];
        let mut kept = Vec::with_capacity(self.verts.len());
        for (i, v) in self.verts.iter().enumerate() {
            if v.vflist.is_some() {
                map[i] = kept.len();
                kept.push(*v);
            }
        }
        self.verts = kept;
        let mut used = vec![false; self.norms.len()];
        for f in &mut self.faces {
            for e in &mut f.v {
                e.vid = map[e.vid];
                if e.nid >= 0 {
                    used[e.nid as usize] = true;
                }
            }
        }
        let mut nmap = vec![-1i32; self.norms.len()];
        let mut norms = Vec::with_capacity(self.norms.len());
        for (i, n) in self.norms.iter().enumerate() {
            if used[i] {
                nmap[i] = norms.len() as i32;
                norms.push(*n);
            }
        }
        self.norms = norms;
        for f in &mut self.faces {
            for e in &mut f.v {
                if e.nid >= 0 {
                    e.nid = nmap[e.nid as usize];
                }
            }
        }
    }
}
