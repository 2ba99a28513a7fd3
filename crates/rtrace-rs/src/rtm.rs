//! Reader of Radiance's compiled triangle meshes (.rtm files written by `obj2mesh`):
//! the header, the mesh cube, the uv limits, the binary material list and the patches of
//! quantized vertices, encoded normals and uv coordinates. Vertices, normals and uv come
//! out exactly as Radiance's getmeshvert() decodes them; the mesh's own octree is skipped
//! (we build a BVH instead). Every count is checked against the bytes left before anything
//! is allocated from it. The same binary conventions (portio.c, sceneio.c) read the
//! reference oconv's octree files: their scene file list, or a frozen octree's objects.

use crate::scene_input::{Location, Primitive};
use glam::DVec3;
use std::sync::Arc;

/// Radiance's MESHFMT and MESHMAGIC (mesh.h): the format number is MESHMAGIC + sizeof(OBJECT).
const MESHFMT: &str = "Radiance_tmesh";
const MESHMAGIC: i64 = 8 + 311;
/// Radiance's MAXOBJSIZ (octree.h) and MAXSET (object.h).
const MAXOBJSIZ: i64 = 8;
const MAXSET: i64 = 511;

/// Vertex flags (mesh.h MT_V, MT_N, MT_UV).
pub const MT_V: u8 = 1;
pub const MT_N: u8 = 2;
pub const MT_UV: u8 = 4;

/// A mesh as read from a .rtm file: vertices (in mesh coordinates), triangles in the
/// order Radiance's nextmeshtri() visits them, and the mesh's materials.
#[derive(Debug, Clone, Default)]
pub struct RtmMesh {
    pub cube_org: DVec3,
    pub cube_size: f64,
    /// uv limits: `uvlim[0]` minima, `uvlim[1]` maxima (mesh.h `uvlim`).
    pub uvlim: [[f64; 2]; 2],
    /// Vertex positions.
    pub verts: Vec<DVec3>,
    /// Vertex normals (zero where the vertex has none).
    pub normals: Vec<DVec3>,
    /// Vertex local coordinates (zero where the vertex has none).
    pub uvs: Vec<[f64; 2]>,
    /// Vertex flags (MT_V | MT_N | MT_UV as getmeshvert() reports them).
    pub vflags: Vec<u8>,
    /// Triangles: three vertex indices each.
    pub tris: Vec<[u32; 3]>,
    /// Material of each triangle: an index into `materials`, or -1 (OVOID).
    pub tri_mat: Vec<i16>,
    /// The mesh's modifiers (obj2mesh -a/-l files), their modifiers named as written.
    pub materials: Vec<Primitive>,
}

/// Radiance decodedir() (dircode.c): the unit vector of a 4-byte direction code.
pub fn decode_dir(dc: i32) -> DVec3 {
    const DCSCALE: f64 = 11584.5;
    const F1X: i32 = 0o10;
    const F2Z: i32 = 0o20;
    const FMASK: i32 = 0x1fff;
    if dc == 0 {
        return DVec3::ZERO;
    }
    let d1 = ((dc >> 5) & FMASK) as f64 * (1.0 / DCSCALE);
    let d2 = ((dc >> 18) & FMASK) as f64 * (1.0 / DCSCALE);
    let der = (1.0 - d1 * d1 - d2 * d2).sqrt();
    const ITAB: [[usize; 3]; 4] = [[1, 0, 2], [0, 1, 2], [1, 2, 0], [0, 2, 1]];
    let ndx = (((dc & F2Z) != 0) as usize) << 1 | ((dc & F1X) != 0) as usize;
    let mut v = [0.0; 3];
    v[ITAB[ndx][0]] = d1;
    v[ITAB[ndx][1]] = d2;
    v[ITAB[ndx][2]] = der;
    for (i, x) in v.iter_mut().enumerate() {
        if dc & (1 << i) != 0 {
            *x = -*x;
        }
    }
    DVec3::from_array(v)
}

pub(crate) struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
    file: &'a str,
}

impl<'a> Reader<'a> {
    fn err(&self, what: &str) -> String {
        format!("{}: {what}", self.file)
    }
    fn left(&self) -> usize {
        self.data.len() - self.pos
    }
    fn byte(&mut self) -> Result<u8, String> {
        let b = *self
            .data
            .get(self.pos)
            .ok_or_else(|| self.err("truncated mesh file"))?;
        self.pos += 1;
        Ok(b)
    }
    /// Radiance getint(): big-endian, sign-extended from the first byte.
    fn int(&mut self, siz: usize) -> Result<i64, String> {
        if self.left() < siz {
            return Err(self.err("truncated mesh file"));
        }
        let b = &self.data[self.pos..self.pos + siz];
        self.pos += siz;
        let mut r = b[0] as i64;
        if r & 0x80 != 0 {
            r |= -256;
        }
        for &c in &b[1..] {
            r = (r << 8) | c as i64;
        }
        Ok(r)
    }
    /// Radiance getflt(): 4-byte mantissa and 1-byte exponent.
    fn flt(&mut self) -> Result<f64, String> {
        let l = self.int(4)?;
        if l == 0 {
            self.byte()?;
            return Ok(0.0);
        }
        let d = (l as f64 + 0.5 - (l < 0) as i64 as f64) * (1.0 / 0x7fffffff as f64);
        // ldexp: the power of two from its bits (e is -128..127, a normal double), the
        // same value as 2^e by multiplication
        let e = self.int(1)?;
        Ok(d * f64::from_bits(((e + 1023) as u64) << 52))
    }
    /// Radiance getstr(): a NUL-terminated string.
    fn str(&mut self) -> Result<&'a str, String> {
        let rest = &self.data[self.pos..];
        let n = rest
            .iter()
            .position(|&c| c == 0)
            .ok_or_else(|| self.err("truncated mesh file"))?;
        self.pos += n + 1;
        std::str::from_utf8(&rest[..n]).map_err(|_| self.err("bad string in mesh file"))
    }
}

/// Check the header (lines to a blank line) for `FORMAT=<fmt>`; returns the offset after it.
pub(crate) fn check_header(data: &[u8], fmt: &str, file: &str) -> Result<usize, String> {
    if !data.starts_with(b"#?") {
        return Err(format!("{file}: not a Radiance {fmt} file (bad magic)"));
    }
    let mut pos = 0;
    let mut found = false;
    loop {
        let Some(e) = data[pos..].iter().position(|&c| c == b'\n') else {
            return Err(format!("{file}: truncated header"));
        };
        let line = &data[pos..pos + e];
        pos += e + 1;
        if line.is_empty() {
            break;
        }
        if let Some(f) = line.strip_prefix(b"FORMAT=") {
            if f != fmt.as_bytes() {
                return Err(format!(
                    "{file}: wrong format \"{}\" (expected {fmt})",
                    String::from_utf8_lossy(f)
                ));
            }
            found = true;
        }
    }
    if !found {
        return Err(format!("{file}: missing FORMAT={fmt} in header"));
    }
    Ok(pos)
}

/// Skip an octree in pre-order form (readmesh.c skiptree), without recursion so a damaged
/// file cannot exhaust the stack.
fn skip_tree(rd: &mut Reader, objsize: usize) -> Result<(), String> {
    let mut pending: u64 = 1;
    while pending > 0 {
        pending -= 1;
        match rd.byte().map_err(|_| rd.err("truncated mesh octree"))? {
            0 => {}
            1 => {
                let n = rd.int(objsize)?;
                if !(0..=MAXSET).contains(&n) {
                    return Err(rd.err("bad set in mesh octree"));
                }
                let skip = n as usize * objsize;
                if rd.left() < skip {
                    return Err(rd.err("truncated mesh octree"));
                }
                rd.pos += skip;
            }
            2 => pending += 8,
            _ => return Err(rd.err("damaged mesh octree")),
        }
        if pending as usize > rd.left() {
            return Err(rd.err("truncated mesh octree"));
        }
    }
    Ok(())
}

/// Radiance readscene() (sceneio.c): a type list then objects to a -1 terminator. Object
/// modifiers are indices into this list; they become names (or "void").
pub(crate) fn read_binary_scene(
    rd: &mut Reader,
    objsize: usize,
    out: &mut Vec<Primitive>,
) -> Result<(), String> {
    let base = out.len();
    let mut types: Vec<&str> = Vec::new();
    loop {
        let s = rd.str()?;
        if s.is_empty() {
            break;
        }
        if types.len() > 1000 {
            return Err(rd.err("bad object type list"));
        }
        types.push(s);
    }
    let file: Arc<str> = Arc::from(rd.file);
    loop {
        let t = rd.int(1)?;
        if t == -1 {
            break;
        }
        let kind = *types
            .get(t as usize)
            .ok_or_else(|| rd.err("reference to unknown type"))?;
        let m = rd.int(objsize)?;
        let modifier = if m == -1 {
            "void".to_string()
        } else {
            let k = usize::try_from(m)
                .ok()
                .filter(|&k| base + k < out.len())
                .ok_or_else(|| rd.err("bad modifier index"))?;
            out[base + k].name.clone()
        };
        let name = rd.str()?.to_string();
        let ns = rd.int(2)?;
        if ns < 0 {
            return Err(rd.err("bad string argument count"));
        }
        if ns as usize > rd.left() {
            return Err(rd.err("truncated mesh file"));
        }
        let mut sargs = Vec::with_capacity(ns as usize);
        for _ in 0..ns {
            sargs.push(rd.str()?.to_string());
        }
        let nf = rd.int(2)?;
        if nf < 0 {
            return Err(rd.err("bad real argument count"));
        }
        if nf as usize * 5 > rd.left() {
            return Err(rd.err("truncated mesh file"));
        }
        let mut rargs = Vec::with_capacity(nf as usize);
        for _ in 0..nf {
            rargs.push(rd.flt()?);
        }
        // readobj stores `inherit alias a b` (and an alias whose modifier is its target's)
        // as the alias with b's object number for modifier and no string argument
        let (modifier, sargs) = if kind == "alias" && sargs.is_empty() {
            ("inherit".to_string(), vec![modifier])
        } else {
            (modifier, sargs)
        };
        if kind == "alias" && sargs.len() != 1 {
            return Err(rd.err("bad alias"));
        }
        out.push(Primitive {
            modifier,
            kind: kind.to_string(),
            name,
            sargs,
            iargs: Vec::new(),
            rargs,
            loc: Location {
                file: file.clone(),
                line: 0,
            },
        });
    }
    Ok(())
}

struct Patch {
    vbase: u32,
    nverts: u32,
}

/// Read a .rtm file (Radiance readmesh() with IO_BOUNDS|IO_SCENE, checkmesh()).
pub fn read_rtm(path: &str) -> Result<RtmMesh, String> {
    let data = std::fs::read(path).map_err(|e| format!("cannot open mesh file \"{path}\": {e}"))?;
    parse_rtm(&data, path)
}

/// Parse the bytes of a .rtm file; `file` names it in messages.
pub fn parse_rtm(data: &[u8], file: &str) -> Result<RtmMesh, String> {
    let start = check_header(data, MESHFMT, file)?;
    let mut rd = Reader {
        data,
        pos: start,
        file,
    };
    let objsize = rd.int(2)? - MESHMAGIC;
    if objsize <= 0 || objsize > MAXOBJSIZ {
        return Err(rd.err("incompatible mesh format"));
    }
    let objsize = objsize as usize;
    let mut m = RtmMesh::default();
    let mut org = [0.0; 3];
    for o in &mut org {
        *o = rad_expr::atof(rd.str()?.as_bytes());
    }
    m.cube_org = DVec3::from_array(org);
    m.cube_size = rad_expr::atof(rd.str()?.as_bytes());
    for i in 0..2 {
        m.uvlim[0][i] = rd.flt()?;
        m.uvlim[1][i] = rd.flt()?;
    }
    skip_tree(&mut rd, objsize)?;
    read_binary_scene(&mut rd, objsize, &mut m.materials)?;
    let nmats = m.materials.len() as i64;
    let npatches = rd.int(4)?;
    // a patch takes at least 24 bytes
    if npatches < 0 || npatches as usize > rd.left() / 24 {
        return Err(rd.err("bad number of mesh patches"));
    }
    if m.cube_size <= 1e-6 || !m.cube_size.is_finite() || !m.cube_org.is_finite() {
        return Err(rd.err("illegal octree bounds in mesh"));
    }
    let nouvbounds = m.uvlim[1][0] - m.uvlim[0][0] <= 1e-6 || m.uvlim[1][1] - m.uvlim[0][1] <= 1e-6;
    let vres = (1.0 / 4294967296.0) * m.cube_size;
    let mut patches: Vec<Patch> = Vec::with_capacity(npatches as usize);
    // joiner triangles reference vertices of later patches: resolve them after reading
    let mut joins: Vec<(usize, [i64; 3], i16)> = Vec::new();
    let bad_mat = |mo: i64| nmats > 0 && (mo < 0 || mo >= nmats);
    for _ in 0..npatches {
        let flags = rd.int(1)?;
        if flags & MT_V as i64 == 0 || flags & !7 != 0 {
            return Err(rd.err("bad patch flags"));
        }
        let nverts = rd.int(2)?;
        if !(1..=256).contains(&nverts) {
            return Err(rd.err("bad number of patch vertices"));
        }
        let nv = nverts as usize;
        let vbase = m.verts.len() as u32;
        if rd.left() < nv * 12 {
            return Err(rd.err("truncated mesh file"));
        }
        for _ in 0..nv {
            let mut p = [0.0; 3];
            for (j, c) in p.iter_mut().enumerate() {
                let q = rd.int(4)? as u32;
                *c = org[j] + (q as f64 + 0.5) * vres;
            }
            m.verts.push(DVec3::from_array(p));
            m.normals.push(DVec3::ZERO);
            m.uvs.push([0.0; 2]);
            m.vflags.push(MT_V);
        }
        if flags & MT_N as i64 != 0 {
            for k in 0..nv {
                let code = rd.int(4)? as i32;
                if code != 0 {
                    m.normals[vbase as usize + k] = decode_dir(code);
                    m.vflags[vbase as usize + k] |= MT_N;
                }
            }
        }
        if flags & MT_UV as i64 != 0 {
            if nouvbounds {
                return Err(rd.err("unreferenced uv coordinates"));
            }
            for k in 0..nv {
                let u = rd.int(4)? as u32;
                let v = rd.int(4)? as u32;
                if u != 0 {
                    let q = [u, v];
                    let mut uv = [0.0; 2];
                    for i in 0..2 {
                        uv[i] = m.uvlim[0][i]
                            + (m.uvlim[1][i] - m.uvlim[0][i])
                                * (q[i] as f64 + 0.5)
                                * (1.0 / 4294967296.0);
                    }
                    m.uvs[vbase as usize + k] = uv;
                    m.vflags[vbase as usize + k] |= MT_UV;
                }
            }
        }
        let ntris = rd.int(2)?;
        if !(0..=512).contains(&ntris) {
            return Err(rd.err("bad number of local triangles"));
        }
        let first_tri = m.tris.len();
        for _ in 0..ntris {
            let mut t = [0u32; 3];
            for x in &mut t {
                let k = rd.int(1)? as u8 as u32;
                if k >= nverts as u32 {
                    return Err(rd.err("bad local triangle index"));
                }
                *x = vbase + k;
            }
            m.tris.push(t);
        }
        let nm = rd.int(2)?;
        if nm > 1 {
            for _ in 0..ntris {
                let mo = rd.int(2)?;
                if bad_mat(mo) {
                    return Err(rd.err("bad local triangle material"));
                }
                m.tri_mat.push(if nmats > 0 { mo as i16 } else { -1 });
            }
        } else {
            let mo = rd.int(2)?;
            if ntris > 0 && bad_mat(mo) {
                return Err(rd.err("bad local triangle material"));
            }
            let mo = if nmats > 0 { mo as i16 } else { -1 };
            m.tri_mat.resize(first_tri + ntris as usize, mo);
        }
        let nj1 = rd.int(2)?;
        if !(0..=256).contains(&nj1) {
            return Err(rd.err("bad number of joiner triangles"));
        }
        for _ in 0..nj1 {
            let v1j = rd.int(4)?;
            let v2 = rd.int(1)? as u8 as i64;
            let v3 = rd.int(1)? as u8 as i64;
            let mo = rd.int(2)?;
            if bad_mat(mo) {
                return Err(rd.err("bad j1 triangle material"));
            }
            if v2 >= nverts || v3 >= nverts {
                return Err(rd.err("bad j1 triangle local index"));
            }
            let p = (patches.len() as i64) << 8;
            joins.push((m.tris.len(), [v1j, p | v2, p | v3], mo as i16));
            m.tris.push([0; 3]);
            m.tri_mat.push(if nmats > 0 { mo as i16 } else { -1 });
        }
        let nj2 = rd.int(2)?;
        if !(0..=256).contains(&nj2) {
            return Err(rd.err("bad number of double joiner triangles"));
        }
        for _ in 0..nj2 {
            let v1j = rd.int(4)?;
            let v2j = rd.int(4)?;
            let v3 = rd.int(1)? as u8 as i64;
            let mo = rd.int(2)?;
            if bad_mat(mo) {
                return Err(rd.err("bad j2 triangle material"));
            }
            if v3 >= nverts {
                return Err(rd.err("bad j2 triangle local index"));
            }
            let p = (patches.len() as i64) << 8;
            joins.push((m.tris.len(), [v1j, v2j, p | v3], mo as i16));
            m.tris.push([0; 3]);
            m.tri_mat.push(if nmats > 0 { mo as i16 } else { -1 });
        }
        patches.push(Patch {
            vbase,
            nverts: nverts as u32,
        });
    }
    for (ti, vids, _) in joins {
        for (k, &vid) in vids.iter().enumerate() {
            let pn = vid >> 8;
            let local = (vid & 0xff) as u32;
            let p = usize::try_from(pn)
                .ok()
                .and_then(|pn| patches.get(pn))
                .filter(|p| local < p.nverts)
                .ok_or_else(|| rd.err("bad joiner triangle vertex"))?;
            m.tris[ti][k] = p.vbase + local;
        }
    }
    Ok(m)
}

/// What a reference-oconv octree holds for us: the scene files it was made from, or (for a
/// frozen octree, oconv -f) the objects themselves.
pub enum OctreeScene {
    Files(Vec<String>),
    Frozen(Vec<Primitive>),
}

/// Read a reference octree (Radiance readoct() with IO_FILES|IO_SCENE; the octree itself
/// is skipped).
pub fn parse_octree(data: &[u8], file: &str) -> Result<OctreeScene, String> {
    let Some(pre) = crate::octree_file::read_prefix(data) else {
        // say what is wrong: the magic, the format, or what follows the header
        check_header(data, crate::octree_file::OCTREE_FORMAT, file)?;
        return Err(format!("{file}: truncated or incompatible octree"));
    };
    if !pre.files.is_empty() {
        return Ok(OctreeScene::Files(pre.files));
    }
    let trunc = |e: String| e.replace("truncated mesh file", "truncated octree");
    let objsize = pre.objsize;
    let mut rd = Reader {
        data,
        pos: pre.body,
        file,
    };
    skip_tree(&mut rd, objsize).map_err(|e| e.replace("mesh ", ""))?;
    // room for an object per 64 bytes (the porsche's 20,000 take 126 each): growing the
    // vector would copy it, and capacity never written costs no memory
    let mut prims = Vec::with_capacity((data.len() - rd.pos) / 64);
    read_binary_scene(&mut rd, objsize, &mut prims).map_err(trunc)?;
    Ok(OctreeScene::Frozen(prims))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_axis_directions() {
        // encodedir((0,0,1)) by hand: cd = (0,0,11585); cd0 <= cd1 so F1X, cm = cd1 = 0;
        // cd2 > cm so dc |= cm << F2SFT = 0: dc = F1X = 8 -> (d1, d2, der) = (0, 0, 1)
        // placed by itab[1] = {0,1,2}: (0, 0, 1)
        let v = decode_dir(0o10);
        assert!((v - DVec3::Z).length() < 1e-12, "{v}");
        // with FZNEG (4) the same code is -z
        let v = decode_dir(0o14);
        assert!((v + DVec3::Z).length() < 1e-12, "{v}");
    }

    #[test]
    fn wrong_magic_and_truncation_are_errors() {
        let e = parse_rtm(b"hello", "x.rtm").unwrap_err();
        assert!(e.contains("x.rtm") && e.contains("magic"), "{e}");
        let e = parse_rtm(b"#?RADIANCE\nFORMAT=Radiance_octree\n\n", "x.rtm").unwrap_err();
        assert!(e.contains("wrong format"), "{e}");
        let e = parse_rtm(b"#?RADIANCE\nFORMAT=Radiance_tmesh\n\n\x01", "x.rtm").unwrap_err();
        assert!(e.contains("truncated"), "{e}");
    }
}
