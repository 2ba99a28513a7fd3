//! The octree Radiance 6.0a's oconv builds: surfaces inserted into cubes in the same
//! order and by the same cube tests (src/ot: addobject/add2full, o_sphere, o_face, o_cone,
//! o_instance/o_mesh), then combine(), written and read in writeoct/readoct's pre-order
//! encoding, so that an octree of ours is the reference's byte for byte.

use glam::DVec3;
use rad_parse::bbox::{self, BoxContext, ConeShape, FaceShape, FTINY};
use rad_parse::transform::FullTransform;
use rad_parse::ObjType;
use std::collections::HashMap;

/// An empty node (octree.h EMPTY); full nodes are `-(set)-2`, trees are node indices.
pub const EMPTY: i32 = -1;
/// Largest object set in a leaf (object.h MAXSET).
const MAXSET: usize = 511;
/// sphere.c / o_cone.c ROOT3 as written there (not sqrt(3) to the last digit).
const ROOT3: f64 = 1.732050808;
/// Pre-order node markers (octree.h OT_EMPTY, OT_FULL, OT_TREE).
const OT_EMPTY: u8 = 0;
const OT_FULL: u8 = 1;
const OT_TREE: u8 = 2;
/// Deepest tree read back (a damaged file of tree markers must not exhaust the stack;
/// oconv's own trees are at most log2(resolu * 256) deep).
const MAX_DEPTH: usize = 200;

/// Surface function results (octree.h O_MISS, O_HIT, O_IN).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Inc {
    Miss,
    Hit,
    In,
}

/// A cube: origin and size (octree.h CUBE without its tree).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cube {
    pub org: DVec3,
    pub size: f64,
}

impl Cube {
    fn kid(&self, i: usize) -> Cube {
        let size = self.size * 0.5;
        let mut org = self.org;
        for j in 0..3 {
            if (1 << j) & i != 0 {
                org[j] += size;
            }
        }
        Cube { org, size }
    }
}

/// What an object's cube test needs, derived once per object as getface/getcone/
/// getinstance cache it.
#[derive(Debug, Clone)]
pub enum Shape {
    /// Modifiers, and surfaces that can intersect nothing (zero area, illegal radii).
    Miss,
    Sphere {
        cent: DVec3,
        rad: f64,
    },
    Face {
        verts: Vec<DVec3>,
        face: FaceShape,
    },
    Cone(ConeShape),
    /// An instance or mesh: the bounding cube of its octree or mesh file and its transform.
    Volume {
        cube: Cube,
        xf: Box<FullTransform>,
    },
}

/// Radiance plocate.c: bit flags locating `p` against the box, FTINY slack.
fn plocate(p: DVec3, min: DVec3, max: DVec3) -> u32 {
    let mut loc = 0;
    for i in 0..3 {
        if p[i] < min[i] - FTINY {
            loc |= (3 << (2 * i)) & 0o25;
        } else if p[i] > max[i] + FTINY {
            loc |= (3 << (2 * i)) & 0o52;
        }
    }
    loc
}
const BELOW: u32 = 0o25;
const ABOVE: u32 = 0o52;

/// Radiance clip.c (Cohen-Sutherland): is any part of the segment inside the box?
fn clip(mut e1: DVec3, mut e2: DVec3, min: DVec3, max: DVec3) -> bool {
    let mut itlim = 6;
    let mut loc1 = plocate(e1, min, max);
    let mut loc2 = plocate(e2, min, max);
    loop {
        let accept = (loc1 | loc2) == 0;
        if accept {
            return true;
        }
        if loc1 & loc2 != 0 {
            return false;
        }
        if itlim <= 0 {
            return false;
        }
        itlim -= 1;
        if loc1 == 0 {
            std::mem::swap(&mut e1, &mut e2);
            std::mem::swap(&mut loc1, &mut loc2);
        }
        for i in 0..3 {
            let pos = 3 << (2 * i);
            let d;
            if loc1 & pos & BELOW != 0 {
                d = (min[i] - e1[i]) / (e2[i] - e1[i]);
                e1[i] = min[i];
            } else if loc1 & pos & ABOVE != 0 {
                d = (max[i] - e1[i]) / (e2[i] - e1[i]);
                e1[i] = max[i];
            } else {
                continue;
            }
            for j in 0..3 {
                if j != i {
                    e1[j] += (e2[j] - e1[j]) * d;
                }
            }
            break;
        }
        loc1 = plocate(e1, min, max);
    }
}

fn dot(a: DVec3, b: DVec3) -> f64 {
    a.x * b.x + a.y * b.y + a.z * b.z
}

fn dist2(a: DVec3, b: DVec3) -> f64 {
    let d = b - a;
    dot(d, d)
}

/// Radiance fvect.c dist2lseg: squared distance from p to a segment.
fn dist2lseg(p: DVec3, e1: DVec3, e2: DVec3) -> f64 {
    let d = dist2(e1, e2);
    let d1 = dist2(e1, p);
    let d2 = dist2(e2, p);
    if d2 > d1 {
        if d2 - d1 > d {
            return d1;
        }
    } else if d1 - d2 > d {
        return d2;
    }
    let d2 = d + d1 - d2;
    d1 - 0.25 * d2 * d2 / d
}

fn frel_eq(a: f64, b: f64) -> bool {
    (a - b).abs() <= FTINY * 0.5 * (a.abs() + b.abs())
}

/// Radiance face.c inface: is p (in the face's plane) inside the polygon?
fn inface(p: DVec3, verts: &[DVec3], ax: usize) -> bool {
    let xi = (ax + 1) % 3;
    let yi = (xi + 1) % 3;
    let (x, y) = (p[xi], p[yi]);
    let n = verts.len();
    let mut ncross = 0u32;
    let mut p0 = verts[n - 1];
    for &p1 in verts {
        if (p0[yi] > y) ^ (p1[yi] > y) {
            let tst = u32::from(p0[xi] > x) + u32::from(p1[xi] > x);
            if tst == 2 {
                ncross += 1;
            } else if tst != 0 {
                let prod_a = (p0[yi] - y) * (p1[xi] - x);
                let prod_b = (p0[xi] - x) * (p1[yi] - y);
                if frel_eq(prod_a, prod_b) {
                    return true;
                }
                ncross += u32::from((p1[yi] > p0[yi]) ^ (prod_a > prod_b));
            } else if frel_eq(p0[xi], x) && frel_eq(p1[xi], x) {
                return true;
            }
        } else if frel_eq(p0[yi], y) && frel_eq(p1[yi], y) && ((p0[xi] > x) ^ (p1[xi] > x)) {
            return true;
        }
        p0 = p1;
    }
    ncross & 1 == 1
}

fn o_sphere(cent: DVec3, rad: f64, cu: &Cube) -> Inc {
    let d1 = ROOT3 / 2.0 * cu.size;
    let h = cu.size * 0.5;
    let v1 = DVec3::new(
        cu.org.x + h - cent.x,
        cu.org.y + h - cent.y,
        cu.org.z + h - cent.z,
    );
    let d2 = dot(v1, v1);
    if d2 > (rad + d1 + FTINY) * (rad + d1 + FTINY) {
        return Inc::Miss;
    }
    if d1 < rad {
        if d2 < (rad - d1 - FTINY) * (rad - d1 - FTINY) {
            return Inc::Miss;
        }
        if d2 < (rad + FTINY) * (rad + FTINY) {
            return Inc::Hit;
        }
    }
    let mut v = DVec3::ZERO;
    for i in 0..3 {
        v[i] = if cent[i] < cu.org[i] {
            cu.org[i] - cent[i]
        } else if cent[i] > cu.org[i] + cu.size {
            cent[i] - (cu.org[i] + cu.size)
        } else {
            0.0
        };
    }
    if dot(v, v) <= (rad + FTINY) * (rad + FTINY) {
        Inc::Hit
    } else {
        Inc::Miss
    }
}

fn o_face(verts: &[DVec3], f: &FaceShape, cu: &Cube) -> Inc {
    if f.area == 0.0 {
        return Inc::Miss;
    }
    let mut cumin = DVec3::ZERO;
    let mut cumax = DVec3::ZERO;
    for j in 0..3 {
        cumin[j] = cu.org[j] - FTINY;
        cumax[j] = cumin[j] + cu.size + 2.0 * FTINY;
    }
    let mut vloc = ABOVE | BELOW;
    for &v in verts {
        let j = plocate(v, cumin, cumax);
        if j == 0 {
            return Inc::Hit;
        }
        vloc &= j;
    }
    if vloc != 0 {
        return Inc::Miss;
    }
    for i in 0..verts.len() {
        let j = if i + 1 >= verts.len() { 0 } else { i + 1 };
        if clip(verts[i], verts[j], cumin, cumax) {
            return Inc::Hit;
        }
    }
    let mut v1 = DVec3::ZERO;
    let mut v2 = DVec3::ZERO;
    for j in 0..3 {
        if f.norm[j] > 0.0 {
            v1[j] = cumin[j];
            v2[j] = cumax[j];
        } else {
            v1[j] = cumax[j];
            v2[j] = cumin[j];
        }
    }
    let d1 = dot(v1, f.norm) - f.offset;
    if d1 > FTINY {
        return Inc::Miss;
    }
    let d2 = dot(v2, f.norm) - f.offset;
    if d2 < -FTINY {
        return Inc::Miss;
    }
    let mut p = DVec3::ZERO;
    for j in 0..3 {
        p[j] = (v1[j] * d2 - v2[j] * d1) / (d2 - d1);
    }
    if inface(p, verts, f.ax) {
        Inc::Hit
    } else {
        Inc::Miss
    }
}

/// o_cone.c findcseg: the segment of the cone's surface nearest p (None on the axis).
fn findcseg(co: &ConeShape, p: DVec3) -> Option<(DVec3, DVec3)> {
    let mut v = p - co.p0;
    let d = dot(v, co.axis);
    for i in 0..3 {
        v[i] -= d * co.axis[i];
    }
    if bbox::normalize(&mut v) == 0.0 {
        return None;
    }
    let mut e0 = DVec3::ZERO;
    let mut e1 = DVec3::ZERO;
    for i in 0..3 {
        e0[i] = co.r0 * v[i] + co.p0[i];
        e1[i] = co.r1 * v[i] + co.p1[i];
    }
    Some((e0, e1))
}

/// o_cone.c with STRICT: bounding-sphere test, clip test, then the sub-cubes down to
/// mincusize.
fn o_cone(co: &ConeShape, cu: &Cube, mincusize: f64) -> Inc {
    let h = cu.size * 0.5;
    let p = DVec3::new(cu.org.x + h, cu.org.y + h, cu.org.z + h);
    let r = h * ROOT3;
    if let Some((e0, e1)) = findcseg(co, p) {
        if dist2lseg(p, e0, e1) > (r + FTINY) * (r + FTINY) {
            return Inc::Miss;
        }
        let cumin = cu.org;
        let cumax = DVec3::new(cu.org.x + cu.size, cu.org.y + cu.size, cu.org.z + cu.size);
        if clip(e0, e1, cumin, cumax) {
            return Inc::Hit;
        }
    }
    if cu.size * 0.5 < mincusize {
        return Inc::Hit;
    }
    for j in 0..8 {
        if o_cone(co, &cu.kid(j), mincusize) != Inc::Miss {
            return Inc::Hit;
        }
    }
    Inc::Miss
}

/// o_instance.c o_cube: the instance's cube `cu1` (in its own space) against `cu`.
fn o_cube(cu1: &Cube, xf: &FullTransform, cu: &Cube) -> Inc {
    const VSTART: [usize; 4] = [0, 3, 5, 6];
    let corner = |c: &Cube, i: usize| {
        let mut v = c.org;
        for j in 0..3 {
            if i & (1 << j) != 0 {
                v[j] += c.size;
            }
        }
        v
    };
    let max_of = |c: &Cube| DVec3::new(c.org.x + c.size, c.org.y + c.size, c.org.z + c.size);
    let (cumin, cumax) = (cu1.org, max_of(cu1));
    let mut vloc = ABOVE | BELOW;
    let mut vout = 0;
    for i in 0..8 {
        let v2 = xf.backward.point(corner(cu, i));
        let j = plocate(v2, cumin, cumax);
        if j != 0 {
            vout += 1;
        }
        vloc &= j;
    }
    if vout == 0 {
        return Inc::In;
    }
    if vout < 8 {
        return Inc::Hit;
    }
    if vloc != 0 {
        return Inc::Miss;
    }
    let (cumin, cumax) = (cu.org, max_of(cu));
    let mut vert = [DVec3::ZERO; 8];
    vloc = ABOVE | BELOW;
    for (i, v) in vert.iter_mut().enumerate() {
        *v = xf.forward.point(corner(cu1, i));
        let j = plocate(*v, cumin, cumax);
        if j == 0 {
            return Inc::Hit;
        }
        vloc &= j;
    }
    if vloc != 0 {
        return Inc::Miss;
    }
    for &s in &VSTART {
        for j in 0..3 {
            if clip(vert[s], vert[s ^ (1 << j)], cumin, cumax) {
                return Inc::Hit;
            }
        }
    }
    Inc::Miss
}

/// One object as the octree sees it.
#[derive(Debug, Clone)]
pub struct TreeObject {
    pub shape: Shape,
    pub volume: bool,
    pub name: String,
}

impl TreeObject {
    fn test(&self, cu: &Cube, mincusize: f64) -> Inc {
        match &self.shape {
            Shape::Miss => Inc::Miss,
            Shape::Sphere { cent, rad } => o_sphere(*cent, *rad, cu),
            Shape::Face { verts, face } => o_face(verts, face, cu),
            Shape::Cone(co) => o_cone(co, cu, mincusize),
            Shape::Volume { cube, xf } => o_cube(cube, xf, cu),
        }
    }
}

/// The shape of a primitive for the cube tests, computed without warnings (the bounding
/// box pass printed them). Spheres are returned with their radius made positive (o_sphere
/// turns a sphere of negative radius into a bubble and the reverse, which the caller does
/// to its copy of the object); `Shape::Miss` for a non-surface.
pub fn shape_of(
    p: &rad_parse::PrimitiveRef<'_>,
    raypath: &[String],
) -> Result<Shape, rad_parse::ParseError> {
    let mut quiet = BoxContext {
        raypath: raypath.to_vec(),
        warn: Box::new(|_| {}),
    };
    let a = p.rargs;
    Ok(match p.kind {
        ObjType::Sphere | ObjType::Bubble => {
            // o_sphere checks the count too; add2bbox refused others already
            let rad = a[3];
            if rad < -FTINY {
                Shape::Sphere {
                    cent: DVec3::new(a[0], a[1], a[2]),
                    rad: -rad,
                }
            } else if rad <= FTINY {
                Shape::Miss
            } else {
                Shape::Sphere {
                    cent: DVec3::new(a[0], a[1], a[2]),
                    rad,
                }
            }
        }
        ObjType::Polygon => {
            let face = bbox::face_shape(p, &mut quiet)?;
            let verts = (0..face.nv)
                .map(|j| DVec3::new(a[3 * j], a[3 * j + 1], a[3 * j + 2]))
                .collect();
            Shape::Face { verts, face }
        }
        ObjType::Cone | ObjType::Cup | ObjType::Cylinder | ObjType::Tube | ObjType::Ring => {
            match bbox::cone_shape(p, &mut quiet)? {
                Some(c) => Shape::Cone(c),
                None => Shape::Miss,
            }
        }
        ObjType::Instance | ObjType::Mesh => {
            let xf = FullTransform::from_args(&p.sargs[1..]).map_err(|_| {
                rad_parse::ParseError::new(
                    rad_parse::Location {
                        file: std::sync::Arc::clone(p.file),
                        line: p.line,
                    },
                    None,
                    format!("bad transform for {} \"{}\"", p.kind.name(), p.name),
                )
            })?;
            let (org, size) = bbox::BoundingBox::default().instance_cube(p, &quiet)?;
            Shape::Volume {
                cube: Cube { org, size },
                xf: Box::new(xf),
            }
        }
        _ => Shape::Miss,
    })
}

/// An octree in oconv's representation: tree nodes of eight children, and interned object
/// sets (objset.c fullnode gives equal sets one node, which combine() relies on).
#[derive(Debug, Default)]
pub struct Octree {
    nodes: Vec<[i32; 8]>,
    sets: Vec<Vec<u32>>,
    set_ids: HashMap<Vec<u32>, i32>,
}

fn set_node(i: usize) -> i32 {
    -(i as i32) - 2
}

impl Octree {
    fn fullnode(&mut self, set: &[u32]) -> i32 {
        if let Some(&n) = self.set_ids.get(set) {
            return n;
        }
        let n = set_node(self.sets.len());
        self.sets.push(set.to_vec());
        self.set_ids.insert(set.to_vec(), n);
        n
    }

    fn set(&self, node: i32) -> &[u32] {
        &self.sets[(-node - 2) as usize]
    }

    /// oconv.c addobject: insert `obj` into the tree `node` of cube `cu`.
    pub fn add(
        &mut self,
        cu: &Cube,
        node: i32,
        obj: u32,
        objs: &[TreeObject],
        b: &Limits,
    ) -> Result<i32, String> {
        let inc = objs[obj as usize].test(cu, b.mincusize);
        if inc == Inc::Miss {
            return Ok(node);
        }
        if node > EMPTY {
            for i in 0..8 {
                let kid = self.nodes[node as usize][i];
                let k = self.add(&cu.kid(i), kid, obj, objs, b)?;
                self.nodes[node as usize][i] = k;
            }
            return Ok(node);
        }
        if node == EMPTY {
            return Ok(self.fullnode(&[obj]));
        }
        self.add2full(cu, node, obj, inc, objs, b)
    }

    fn add2full(
        &mut self,
        cu: &Cube,
        node: i32,
        obj: u32,
        inc: Inc,
        objs: &[TreeObject],
        b: &Limits,
    ) -> Result<i32, String> {
        let oset = self.set(node).to_vec();
        let kidsize = cu.size * 0.5;
        let n = oset.len();
        let limit = if n < MAXSET {
            b.mincusize
        } else {
            b.mincusize / 256.0
        };
        if inc == Inc::In || n < b.objlim || kidsize < limit {
            if n >= MAXSET {
                return Err(format!(
                    "set overflow in addobject ({})",
                    objs[obj as usize].name
                ));
            }
            // objset.c insertelem: kept sorted
            let mut s = oset;
            let at = s.partition_point(|&o| o <= obj);
            s.insert(at, obj);
            return Ok(self.fullnode(&s));
        }
        let t = self.nodes.len();
        self.nodes.push([EMPTY; 8]);
        let vol: Vec<bool> = oset.iter().map(|&o| objs[o as usize].volume).collect();
        let inside: Vec<bool> = oset
            .iter()
            .zip(&vol)
            .map(|(&o, &v)| v && objs[o as usize].test(cu, b.mincusize) == Inc::In)
            .collect();
        for i in 0..8 {
            let kc = cu.kid(i);
            let mut k = EMPTY;
            // surfaces first, then the new object, then partial volumes, full ones last
            for (j, &o) in oset.iter().enumerate() {
                if !vol[j] {
                    k = self.add(&kc, k, o, objs, b)?;
                }
            }
            k = self.add(&kc, k, obj, objs, b)?;
            for (j, &o) in oset.iter().enumerate() {
                if vol[j] && !inside[j] {
                    k = self.add(&kc, k, o, objs, b)?;
                }
            }
            for (j, &o) in oset.iter().enumerate() {
                if inside[j] {
                    k = self.add(&kc, k, o, objs, b)?;
                }
            }
            self.nodes[t][i] = k;
        }
        Ok(t as i32)
    }

    /// octree.c combine: a tree whose eight children are the same leaf becomes that leaf.
    pub fn combine(&mut self, node: i32) -> i32 {
        if node <= EMPTY {
            return node;
        }
        let t = node as usize;
        let first = self.combine(self.nodes[t][0]);
        self.nodes[t][0] = first;
        let mut res = first;
        for i in 1..8 {
            let k = self.combine(self.nodes[t][i]);
            self.nodes[t][i] = k;
            if k != res {
                res = node;
            }
        }
        res
    }

    /// writeoct.c puttree: pre-order, object numbers in `objsize` bytes.
    pub fn write(&self, node: i32, out: &mut Vec<u8>) {
        if node > EMPTY {
            out.push(OT_TREE);
            for i in 0..8 {
                self.write(self.nodes[node as usize][i], out);
            }
        } else if node < EMPTY {
            out.push(OT_FULL);
            let s = self.set(node);
            out.extend_from_slice(&(s.len() as u32).to_be_bytes());
            for &o in s {
                out.extend_from_slice(&o.to_be_bytes());
            }
        } else {
            out.push(OT_EMPTY);
        }
    }

    /// readoct.c gettree: read a tree written by [`Octree::write`] (or by Radiance, with
    /// any object size); `pos` advances past it. Object numbers must be below `nobjects`.
    pub fn read(
        &mut self,
        data: &[u8],
        pos: &mut usize,
        objsize: usize,
        nobjects: u64,
        depth: usize,
    ) -> Result<i32, String> {
        let c = *data.get(*pos).ok_or("truncated octree")?;
        *pos += 1;
        match c {
            OT_EMPTY => Ok(EMPTY),
            OT_FULL => {
                let mut int = || -> Result<u64, String> {
                    let b = data.get(*pos..*pos + objsize).ok_or("truncated octree")?;
                    *pos += objsize;
                    Ok(b.iter().fold(0u64, |a, &x| (a << 8) | u64::from(x)))
                };
                let n = int()?;
                if n as usize > MAXSET {
                    return Err("bad set in getfullnode".into());
                }
                let mut set = Vec::with_capacity(n as usize);
                for _ in 0..n {
                    let o = int()?;
                    if o >= nobjects {
                        return Err("damaged octree".into());
                    }
                    set.push(o as u32);
                }
                Ok(self.fullnode(&set))
            }
            OT_TREE => {
                if depth >= MAX_DEPTH {
                    return Err("damaged octree".into());
                }
                let t = self.nodes.len();
                self.nodes.push([EMPTY; 8]);
                for i in 0..8 {
                    let k = self.read(data, pos, objsize, nobjects, depth + 1)?;
                    self.nodes[t][i] = k;
                }
                Ok(t as i32)
            }
            _ => Err("damaged octree".into()),
        }
    }
}

/// oconv's limits: -n (objects before a split) and the smallest cube from -r.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub objlim: usize,
    pub mincusize: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_accepts_crossing_and_rejects_outside() {
        let (lo, hi) = (DVec3::ZERO, DVec3::ONE);
        // through the box from outside to outside
        assert!(clip(
            DVec3::new(-1.0, 0.5, 0.5),
            DVec3::new(2.0, 0.5, 0.5),
            lo,
            hi
        ));
        // beside the box
        assert!(!clip(
            DVec3::new(-1.0, 2.0, 0.5),
            DVec3::new(2.0, 2.0, 0.5),
            lo,
            hi
        ));
        // past a corner, diagonal: x+y = 2.5 never reaches the box
        assert!(!clip(
            DVec3::new(2.5, 0.0, 0.5),
            DVec3::new(0.0, 2.5, 0.5),
            lo,
            hi
        ));
    }

    #[test]
    fn unit_sphere_hits_cubes_it_crosses_only() {
        let c = Cube {
            org: DVec3::splat(-0.25),
            size: 0.5,
        };
        // the cube is inside the sphere: no surface in it
        assert_eq!(o_sphere(DVec3::ZERO, 1.0, &c), Inc::Miss);
        let c = Cube {
            org: DVec3::new(0.9, -0.1, -0.1),
            size: 0.2,
        };
        assert_eq!(o_sphere(DVec3::ZERO, 1.0, &c), Inc::Hit);
        let c = Cube {
            org: DVec3::splat(2.0),
            size: 0.2,
        };
        assert_eq!(o_sphere(DVec3::ZERO, 1.0, &c), Inc::Miss);
    }

    #[test]
    fn combine_collapses_equal_leaves_and_write_read_round_trips() {
        let mut t = Octree::default();
        let a = t.fullnode(&[3, 5]);
        t.nodes.push([a; 8]);
        assert_eq!(t.combine(0), a);
        t.nodes
            .push([EMPTY, a, EMPTY, EMPTY, EMPTY, EMPTY, EMPTY, EMPTY]);
        let root = t.combine(1);
        assert_eq!(root, 1);
        let mut out = Vec::new();
        t.write(root, &mut out);
        let mut u = Octree::default();
        let mut pos = 0;
        let r = u.read(&out, &mut pos, 4, 6, 0).unwrap();
        assert_eq!(pos, out.len());
        let mut again = Vec::new();
        u.write(r, &mut again);
        assert_eq!(again, out);
        // an object number past the count, or a bad marker, is refused
        let mut pos = 0;
        assert!(u.read(&out, &mut pos, 4, 5, 0).is_err());
        let mut pos = 0;
        assert!(u.read(&[7], &mut pos, 4, 5, 0).is_err());
    }
}
