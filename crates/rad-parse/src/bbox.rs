//! Bounding boxes of scene primitives as Radiance's `getbbox`/`oconv` compute them
//! (`src/ot/bbox.c` `add2bbox`, with the argument handling of `getface`, `getcone`,
//! `getinstance` and `getmeshinst`), warnings included.

use std::sync::Arc;

use glam::DVec3;

use crate::error::ParseError;
use crate::otype::ObjType;
use crate::scan::PrimitiveRef;
use crate::transform::FullTransform;

/// Radiance's FTINY (double-precision build).
pub const FTINY: f64 = 1e-6;
/// Radiance's FHUGE, the initial extent of an empty box.
pub const FHUGE: f64 = 1e10;
/// `face.c` VERTEPS (double-precision build): allowed non-planarity of a polygon.
const VERTEPS: f64 = 1e-5;

/// An axis-aligned box, empty as Radiance starts it (min = FHUGE, max = -FHUGE).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundingBox {
    pub min: DVec3,
    pub max: DVec3,
}

impl Default for BoundingBox {
    fn default() -> Self {
        BoundingBox {
            min: DVec3::splat(FHUGE),
            max: DVec3::splat(-FHUGE),
        }
    }
}

/// Radiance's `normalize`: returns the old length; uses its first-order shortcut near 1.
pub fn normalize(v: &mut DVec3) -> f64 {
    let d = v.dot(*v);
    if d == 0.0 {
        return 0.0;
    }
    let (len, inv) = if (1.0 - FTINY..=1.0 + FTINY).contains(&d) {
        let len = 0.5 + 0.5 * d;
        (len, 2.0 - len)
    } else {
        let len = d.sqrt();
        (len, 1.0 / len)
    };
    *v *= inv;
    len
}

/// The reference getbbox's minimum test, `!(v >= min)`: true for a smaller value and
/// whenever either is NaN (see [`BoundingBox::add_point`]).
fn lowers_min(v: f64, min: f64) -> bool {
    !matches!(
        v.partial_cmp(&min),
        Some(std::cmp::Ordering::Greater | std::cmp::Ordering::Equal)
    )
}

/// What the bounding box needs besides the scene: the search path for instance octrees.
pub struct BoxContext {
    /// Directories to look instance octrees and meshes up in (Radiance `RAYPATH`).
    pub raypath: Vec<String>,
    /// Called with each warning (Radiance `objerror(o, WARNING, ...)` text).
    pub warn: Box<dyn FnMut(&str)>,
}

impl BoxContext {
    /// `RAYPATH` from the environment, or Radiance's default `.:/usr/local/lib/ray`.
    pub fn from_env(warn: Box<dyn FnMut(&str)>) -> Self {
        let rp = std::env::var("RAYPATH").unwrap_or_else(|_| ".:/usr/local/lib/ray".into());
        BoxContext {
            raypath: rp.split(':').map(String::from).collect(),
            warn,
        }
    }
}

fn obj_msg(p: &PrimitiveRef<'_>, msg: &str) -> String {
    // Radiance objerror: "%s for %s \"%s\""
    format!("{msg} for {} \"{}\"", p.kind, p.name)
}

fn fatal(p: &PrimitiveRef<'_>, msg: &str) -> ParseError {
    ParseError::new(
        crate::Location {
            file: Arc::clone(p.file),
            line: p.line,
        },
        None,
        obj_msg(p, msg),
    )
}

impl BoundingBox {
    /// Radiance `point2bbox`. For numbers simply min and max (an equal value, e.g. +0
    /// after -0, leaves the bound alone); with NaN (from an infinite radius, `1e400` in a
    /// scene) it follows what the reference getbbox binary does, measured: the minimum
    /// test behaves as `!(p >= min)`, so a NaN coordinate replaces the minimum and any
    /// later value replaces a NaN minimum, while the maximum test `p > max` ignores NaN.
    pub fn add_point(&mut self, p: DVec3) {
        for i in 0..3 {
            if lowers_min(p[i], self.min[i]) {
                self.min[i] = p[i];
            }
            if p[i] > self.max[i] {
                self.max[i] = p[i];
            }
        }
    }

    /// Radiance `circle2bbox`: a circle of radius `rad` about `cent` in the plane normal
    /// to unit `norm` (NaN from a slightly-over-1 component leaves the box alone, as in C).
    fn add_circle(&mut self, cent: DVec3, norm: DVec3, rad: f64) {
        for i in 0..3 {
            let r = (1.0 - norm[i] * norm[i]).sqrt();
            let d = cent[i] + r * rad;
            if d > self.max[i] {
                self.max[i] = d;
            }
            let d = cent[i] - r * rad;
            if lowers_min(d, self.min[i]) {
                self.min[i] = d;
            }
        }
    }

    /// Radiance `add2bbox`: grow the box by one primitive (modifiers add nothing).
    pub fn add(&mut self, p: &PrimitiveRef<'_>, ctx: &mut BoxContext) -> Result<(), ParseError> {
        let a = p.rargs;
        match p.kind {
            ObjType::Sphere | ObjType::Bubble => {
                if a.len() != 4 {
                    return Err(fatal(p, "bad arguments"));
                }
                for i in 0..3 {
                    let mut v = DVec3::new(a[0], a[1], a[2]);
                    v[i] -= a[3];
                    self.add_point(v);
                    v[i] += 2.0 * a[3];
                    self.add_point(v);
                }
            }
            ObjType::Polygon => {
                let nv = face_vertex_count(p, ctx)?;
                for j in (0..nv).rev() {
                    self.add_point(DVec3::new(a[3 * j], a[3 * j + 1], a[3 * j + 2]));
                }
            }
            ObjType::Cone | ObjType::Cup | ObjType::Cylinder | ObjType::Tube | ObjType::Ring => {
                if let Some(c) = cone_shape(p, ctx)? {
                    if p.kind != ObjType::Ring {
                        self.add_circle(c.p0, c.axis, c.r0);
                    }
                    self.add_circle(c.p1, c.axis, c.r1);
                }
            }
            ObjType::Instance | ObjType::Mesh => {
                if p.sargs.is_empty() {
                    return Err(fatal(p, "bad # of arguments"));
                }
                let xf = FullTransform::from_args(&p.sargs[1..])
                    .map_err(|_| fatal(p, "bad transform"))?;
                let (org, size) = self.instance_cube(p, ctx)?;
                for j in 0..8 {
                    let mut v = org;
                    for i in 0..3 {
                        if j & (1 << i) != 0 {
                            v[i] += size;
                        }
                    }
                    self.add_point(xf.forward.point(v));
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// The bounding cube of an instance's octree or a mesh's file (Radiance `getinstance`
    /// and `getmeshinst` with IO_BOUNDS), looked up on the search path.
    pub fn instance_cube(
        &self,
        p: &PrimitiveRef<'_>,
        ctx: &BoxContext,
    ) -> Result<(DVec3, f64), ParseError> {
        let name: &str = &p.sargs[0];
        let what = if p.kind == ObjType::Mesh {
            "mesh"
        } else {
            "octree"
        };
        let path = find_on_path(name, &ctx.raypath)
            .ok_or_else(|| fatal(p, &format!("cannot find {what} file \"{name}\"")))?;
        let bytes = std::fs::read(&path)
            .map_err(|e| fatal(p, &format!("cannot open {what} file \"{path}\": {e}")))?;
        let magic = if p.kind == ObjType::Mesh {
            MESH_MAGIC
        } else {
            OCTREE_MAGIC
        };
        octree_cube(&bytes, magic)
            .ok_or_else(|| fatal(p, &format!("incompatible {what} format in \"{path}\"")))
    }
}

/// Radiance `getpath` with a search path: absolute and `.`-relative names as they are,
/// others tried in each directory in turn.
pub fn find_on_path(name: &str, path: &[String]) -> Option<String> {
    let ok = |p: &str| std::fs::metadata(p).is_ok();
    if name.starts_with('/') || name.starts_with('.') {
        return ok(name).then(|| name.to_string());
    }
    for dir in path {
        let full = if dir.is_empty() || dir.ends_with('/') {
            format!("{dir}{name}")
        } else {
            format!("{dir}/{name}")
        };
        if ok(&full) {
            return Some(full);
        }
    }
    None
}

/// Radiance octree.h OCTMAGIC (4*MAXOBJSIZ+251) and mesh.h MESHMAGIC (1*MAXOBJSIZ+311):
/// the 2-byte format number is the magic plus the size of a stored object number (1..8).
pub const OCTREE_MAGIC: i64 = 4 * 8 + 251;
pub const MESH_MAGIC: i64 = 8 + 311;

/// The bounding cube of an octree or mesh file: after the text header (ended by an empty
/// line) come a 2-byte big-endian format number and four NUL-terminated numbers: origin
/// x y z, size (Radiance `readoct`/`readmesh` with IO_BOUNDS).
pub fn octree_cube(bytes: &[u8], magic: i64) -> Option<(DVec3, f64)> {
    let mut pos = 0;
    // Header lines up to an empty one.
    loop {
        let nl = bytes[pos..].iter().position(|&c| c == b'\n')?;
        let line = &bytes[pos..pos + nl];
        pos += nl + 1;
        if line.is_empty() {
            break;
        }
    }
    let fmt = bytes.get(pos..pos + 2)?;
    let objsize = i64::from(i16::from_be_bytes([fmt[0], fmt[1]])) - magic;
    if !(1..=8).contains(&objsize) {
        return None;
    }
    pos += 2;
    let mut vals = [0.0; 4];
    for v in &mut vals {
        let rest = bytes.get(pos..)?;
        let end = rest.iter().position(|&c| c == 0)?;
        let s = std::str::from_utf8(&rest[..end]).ok()?;
        // readoct/readmesh read these with atof.
        *v = rad_cli::cnum::atof(s);
        pos += end + 1;
    }
    Some((DVec3::new(vals[0], vals[1], vals[2]), vals[3]))
}

/// Radiance `getface`: checks the count, drops a closing vertex equal to the first, and
/// warns about zero area and non-planar vertices. Returns the vertex count used.
fn face_vertex_count(p: &PrimitiveRef<'_>, ctx: &mut BoxContext) -> Result<usize, ParseError> {
    Ok(face_shape(p, ctx)?.nv)
}

/// What Radiance's `getface` derives from a polygon's vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceShape {
    /// Vertices used (a last vertex equal to the first is dropped).
    pub nv: usize,
    /// Unit normal (zero for a face of zero area).
    pub norm: DVec3,
    /// Mean of the vertices' distances along the normal.
    pub offset: f64,
    /// Area (0 when degenerate).
    pub area: f64,
    /// The axis of the normal's largest component (the 2D projection `inface` uses).
    pub ax: usize,
}

/// Radiance `getface` (face.c): vertex count, normal, area, offset and projection axis,
/// with its warnings ("zero area", "non-planar vertex").
pub fn face_shape(p: &PrimitiveRef<'_>, ctx: &mut BoxContext) -> Result<FaceShape, ParseError> {
    let a = p.rargs;
    if a.len() < 9 || !a.len().is_multiple_of(3) {
        return Err(fatal(p, "bad # arguments"));
    }
    let vert = |j: usize| DVec3::new(a[3 * j], a[3 * j + 1], a[3 * j + 2]);
    let mut nv = a.len() / 3;
    if nv > 3 && vert(0).distance_squared(vert(nv - 1)) <= FTINY * FTINY {
        nv -= 1;
    }
    let v0 = vert(0);
    let mut norm = DVec3::ZERO;
    let mut v1 = vert(1) - v0;
    for i in 2..nv {
        let v2 = vert(i) - v0;
        norm += fcross(v1, v2);
        v1 = v2;
    }
    let area = normalize(&mut norm);
    if area == 0.0 {
        (ctx.warn)(&obj_msg(p, "zero area"));
        return Ok(FaceShape {
            nv,
            norm,
            offset: 0.0,
            area: 0.0,
            ax: 0,
        });
    }
    let mut badvert = 0;
    let mut offset = norm.dot(v0);
    let smalloff = offset.abs() <= VERTEPS;
    for i in 1..nv {
        let d1 = norm.dot(vert(i));
        let bad = if smalloff {
            (d1 - offset / i as f64).abs() > VERTEPS
        } else {
            (1.0 - d1 * i as f64 / offset).abs() > VERTEPS
        };
        badvert += usize::from(bad);
        offset += d1;
    }
    offset /= nv as f64;
    if nv > 3 && badvert > 0 {
        (ctx.warn)(&obj_msg(p, "non-planar vertex"));
    }
    let mut ax = usize::from(norm.y.abs() > norm.x.abs());
    if norm.z.abs() > norm[ax].abs() {
        ax = 2;
    }
    Ok(FaceShape {
        nv,
        norm,
        offset,
        area: area * 0.5,
        ax,
    })
}

/// Radiance's `fcross`, component order as in fvect.c.
fn fcross(a: DVec3, b: DVec3) -> DVec3 {
    DVec3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// What Radiance's `getcone` derives from a cone, cup, cylinder, tube or ring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeShape {
    /// The end with the smaller radius (`CO_P0`) and the other end (`CO_P1`).
    pub p0: DVec3,
    pub p1: DVec3,
    pub r0: f64,
    pub r1: f64,
    /// Unit axis from p0 to p1 (a ring's normal).
    pub axis: DVec3,
}

/// Radiance `getcone`'s argument handling: radius signs (negative turns a cone into a
/// cup), ordering of the ends by radius, equal radii making a cylinder, and the axis.
/// `None` when Radiance warns and skips the object (illegal radii, unknown orientation).
pub fn cone_shape(
    p: &PrimitiveRef<'_>,
    ctx: &mut BoxContext,
) -> Result<Option<ConeShape>, ParseError> {
    let a = p.rargs;
    let ring = p.kind == ObjType::Ring;
    let pt = |i: usize| DVec3::new(a[i], a[i + 1], a[i + 2]);
    let illegal = |ctx: &mut BoxContext| {
        (ctx.warn)(&obj_msg(p, "illegal radii"));
        Ok(None)
    };
    let (i0, i1, r0, r1);
    if matches!(p.kind, ObjType::Cylinder | ObjType::Tube) {
        if a.len() != 7 {
            return Err(fatal(p, "bad # arguments"));
        }
        let mut r = a[6];
        if r < -FTINY {
            (ctx.warn)(&obj_msg(p, "negative radius"));
            r = -r;
        } else if r <= FTINY {
            return illegal(ctx);
        }
        (i0, i1, r0, r1) = (0, 3, r, r);
    } else {
        if a.len() != 8 {
            return Err(fatal(p, "bad # arguments"));
        }
        let sgn = |r: f64| {
            if r < -FTINY {
                -1.0
            } else if r > FTINY {
                1.0
            } else {
                0.0
            }
        };
        let (s0, s1) = (sgn(a[6]), sgn(a[7]));
        if s0 + s1 == 0.0 {
            return illegal(ctx);
        }
        if s0 < 0.0 || s1 < 0.0 {
            if ring {
                return illegal(ctx);
            }
            (ctx.warn)(&obj_msg(p, "negative radii"));
        }
        let (c6, c7) = (a[6] * s0, a[7] * s1);
        if c7 - c6 > FTINY {
            (i0, i1, r0, r1) = if ring { (0, 0, c6, c7) } else { (0, 3, c6, c7) };
        } else if c6 - c7 > FTINY {
            (i0, i1, r0, r1) = if ring { (0, 0, c7, c6) } else { (3, 0, c7, c6) };
        } else {
            if ring {
                return illegal(ctx);
            }
            (i0, i1, r0, r1) = (0, 3, c6, c6);
        }
    }
    let mut axis = if ring { pt(3) } else { pt(i1) - pt(i0) };
    if normalize(&mut axis) == 0.0 {
        (ctx.warn)(&obj_msg(p, "unknown orientation"));
        return Ok(None);
    }
    Ok(Some(ConeShape {
        p0: pt(i0),
        p1: pt(i1),
        r0,
        r1,
        axis,
    }))
}
