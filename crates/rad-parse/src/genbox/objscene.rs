//! The .OBJ scene genbox builds rounded and .OBJ boxes in (Radiance's src/common/objutil.c
//! and writewfobj.c as genbox uses them): vertices and normals appended, faces pushed at
//! the head of the face list with each vertex's list of faces (addFace), degenerate
//! faces flagged, vertices joined when they print the same to 6 digits (coalesceVertices
//! and its replace_vertex, normals consolidated within the tolerance), unreferenced
//! vertices and normals dropped (deleteUnreferenced), and the Wavefront text (toOBJ).

use std::collections::HashMap;
use std::fmt::Write as _;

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
        let p0 = self.verts[f.v[0].vid].p;
        let sub = |a: [f64; 3]| [a[0] - p0[0], a[1] - p0[1], a[2] - p0[2]];
        let mut v1 = sub(self.verts[f.v[1].vid].p);
        let mut n = [0.0; 3];
        for e in &f.v[2..] {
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
        0.5 * normalize(&mut n)
    }

    /// The faces as Radiance polygons' vertices, in the face list's order (last added
    /// first), without the degenerate ones (toRadiance of faces without normals).
    pub fn polygons(&self) -> impl Iterator<Item = Vec<[f64; 3]>> + '_ {
        self.faces
            .iter()
            .rev()
            .filter(|f| !f.degenerate)
            .map(|f| f.v.iter().map(|e| self.verts[e.vid].p).collect())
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
