//! Prebuilt mesh geometry stored in our oconv's scene file, so that rtrace and rpict load a
//! mesh's vertices and its BVH with one read instead of parsing the .rtm and building the
//! BVH on every run (as Radiance loads a compiled octree). The section follows the scene
//! text after a NUL byte; every count is checked against the bytes left before allocating,
//! every index against its array, and each mesh records the size and modification time of
//! its .rtm so a changed mesh file is rebuilt from the file instead of the stale cache.
//!
//! Loaded meshes are kept in a process-wide list by file name (like Radiance's getmesh()
//! list), which `Scene::build` consults before reading a mesh file.

use crate::instance::MeshGeom;
use crate::rtm::{MT_N, MT_UV};
use crate::scene_input::{self, Primitive};
use glam::{DVec3, Vec3, Vec3A};
use obvhs::aabb::Aabb;
use obvhs::cwbvh::node::CwBvhNode;
use obvhs::cwbvh::CwBvh;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Magic and version of the binary section.
const MAGIC: &[u8; 8] = b"RTRSMSH2";

static LOADED: Mutex<Option<HashMap<String, Arc<MeshGeom>>>> = Mutex::new(None);

/// Remember a loaded mesh under its file name (as written in the `mesh` primitive).
pub fn register(file: &str, geom: Arc<MeshGeom>) {
    let mut g = LOADED.lock().unwrap_or_else(|e| e.into_inner());
    g.get_or_insert_with(HashMap::new)
        .insert(file.to_string(), geom);
}

/// A mesh loaded earlier in this process.
pub fn lookup(file: &str) -> Option<Arc<MeshGeom>> {
    let g = LOADED.lock().unwrap_or_else(|e| e.into_inner());
    g.as_ref()?.get(file).cloned()
}

/// Size and modification time (ns since the epoch) of a file.
pub fn file_stamp(path: &str) -> Option<(u64, i64)> {
    let md = std::fs::metadata(path).ok()?;
    let t = md
        .modified()
        .ok()?
        .duration_since(std::time::UNIX_EPOCH)
        .ok()?;
    Some((md.len(), t.as_nanos() as i64))
}

fn put_u32(out: &mut Vec<u8>, x: u32) {
    out.extend_from_slice(&x.to_le_bytes());
}

/// Append the binary section for `meshes` (file name as written, resolved path, geometry).
pub fn write_section(out: &mut Vec<u8>, meshes: &[(String, String, Arc<MeshGeom>)]) {
    out.push(0);
    out.extend_from_slice(MAGIC);
    put_u32(out, meshes.len() as u32);
    for (name, path, g) in meshes {
        let (size, mtime) = file_stamp(path).unwrap_or((0, 0));
        put_u32(out, name.len() as u32);
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(&size.to_le_bytes());
        out.extend_from_slice(&mtime.to_le_bytes());
        let mut mats = Vec::new();
        let _ = crate::oconv::write_primitives(&mut mats, &g.materials);
        put_u32(out, g.verts.len() as u32);
        put_u32(out, g.tri_verts.len() as u32);
        put_u32(out, g.bvh.nodes.len() as u32);
        put_u32(out, mats.len() as u32);
        // normals and uv only when some vertex has them (most big meshes have neither)
        let has_n = g.vflags.iter().any(|f| f & MT_N != 0);
        let has_uv = g.vflags.iter().any(|f| f & MT_UV != 0);
        out.push(has_n as u8 | (has_uv as u8) << 1);
        let normals: &[DVec3] = if has_n { &g.normals } else { &[] };
        for v in g.verts.iter().chain(normals) {
            for c in v.to_array() {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
        if has_uv {
            for uv in &g.uvs {
                for c in uv {
                    out.extend_from_slice(&c.to_le_bytes());
                }
            }
        }
        out.extend_from_slice(&g.vflags);
        for t in &g.tri_verts {
            for i in t {
                out.extend_from_slice(&i.to_le_bytes());
            }
        }
        for m in &g.tri_mat {
            out.extend_from_slice(&m.to_le_bytes());
        }
        for c in [g.bvh.total_aabb.min, g.bvh.total_aabb.max] {
            for x in c.to_array() {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
        out.extend_from_slice(bytemuck::cast_slice(&g.bvh.nodes));
        out.extend_from_slice(&mats);
    }
}

struct Rd<'a> {
    d: &'a [u8],
    pos: usize,
    file: &'a str,
}

impl<'a> Rd<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.d.len() - self.pos < n {
            return Err(format!("{}: truncated mesh cache", self.file));
        }
        let s = &self.d[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().unwrap_or([0; 4]),
        ))
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().unwrap_or([0; 8]),
        ))
    }
    /// `n` items of `size` bytes, checked against what is left before any allocation.
    fn items(&mut self, n: u32, size: usize) -> Result<&'a [u8], String> {
        let bytes = (n as usize)
            .checked_mul(size)
            .ok_or_else(|| format!("{}: bad mesh cache size", self.file))?;
        self.take(bytes)
    }
}

fn f64s(b: &[u8]) -> impl Iterator<Item = f64> + '_ {
    b.chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
}

fn dvec3s(b: &[u8]) -> Vec<DVec3> {
    let v: Vec<f64> = f64s(b).collect();
    v.chunks_exact(3)
        .map(|c| DVec3::new(c[0], c[1], c[2]))
        .collect()
}

/// Check that a BVH only refers to nodes and triangles that exist.
fn validate_bvh(nodes: &[CwBvhNode], ntris: usize, file: &str) -> Result<(), String> {
    for (i, n) in nodes.iter().enumerate() {
        let internal = n.imask.count_ones() as usize;
        // children after their parent: no cycles, so a traversal ends
        if internal > 0
            && (n.child_base_idx as usize <= i
                || n.child_base_idx as usize + internal > nodes.len())
        {
            return Err(format!("{file}: damaged mesh cache (node index)"));
        }
        for (slot, &meta) in n.child_meta.iter().enumerate() {
            if meta == 0 || n.imask & (1 << slot) != 0 {
                continue;
            }
            let count = (meta >> 5).count_ones() as usize;
            let end = n.primitive_base_idx as usize + (meta & 0x1f) as usize + count;
            if end > ntris {
                return Err(format!("{file}: damaged mesh cache (primitive index)"));
            }
        }
    }
    Ok(())
}

/// Read the binary section (`data` starts after the NUL byte). Meshes whose .rtm changed
/// since (size or modification time) are left out, so they are read again from the file.
pub fn read_section(data: &[u8], file: &str) -> Result<Vec<(String, Arc<MeshGeom>)>, String> {
    let mut rd = Rd {
        d: data,
        pos: 0,
        file,
    };
    if rd.take(8)? != MAGIC {
        return Err(format!("{file}: unknown mesh cache version"));
    }
    let n = rd.u32()?;
    let mut out = Vec::new();
    for _ in 0..n {
        let nl = rd.u32()?;
        let name = String::from_utf8_lossy(rd.items(nl, 1)?).into_owned();
        let size = rd.u64()?;
        let mtime = rd.u64()? as i64;
        let nverts = rd.u32()?;
        let ntris = rd.u32()?;
        let nnodes = rd.u32()?;
        let nmat = rd.u32()?;
        let present = rd.take(1)?[0];
        let verts = dvec3s(rd.items(nverts, 24)?);
        let normals = if present & 1 != 0 {
            dvec3s(rd.items(nverts, 24)?)
        } else {
            vec![DVec3::ZERO; verts.len()]
        };
        let uvs: Vec<[f64; 2]> = if present & 2 != 0 {
            let v: Vec<f64> = f64s(rd.items(nverts, 16)?).collect();
            v.chunks_exact(2).map(|c| [c[0], c[1]]).collect()
        } else {
            vec![[0.0; 2]; verts.len()]
        };
        let vflags = rd.items(nverts, 1)?.to_vec();
        let tri_verts: Vec<[u32; 3]> = rd
            .items(ntris, 12)?
            .chunks_exact(12)
            .map(|c| {
                let g = |k: usize| u32::from_le_bytes([c[k], c[k + 1], c[k + 2], c[k + 3]]);
                [g(0), g(4), g(8)]
            })
            .collect();
        if tri_verts.iter().flatten().any(|&i| i >= nverts) {
            return Err(format!("{file}: damaged mesh cache (vertex index)"));
        }
        let tri_mat: Vec<i16> = rd
            .items(ntris, 2)?
            .chunks_exact(2)
            .map(|c| i16::from_le_bytes([c[0], c[1]]))
            .collect();
        let bb: Vec<f32> = rd
            .items(6, 4)?
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        let node_bytes = rd.items(nnodes, std::mem::size_of::<CwBvhNode>())?;
        let nodes: Vec<CwBvhNode> = bytemuck::pod_collect_to_vec(node_bytes);
        validate_bvh(&nodes, tri_verts.len(), file)?;
        let mat_text = String::from_utf8_lossy(rd.items(nmat, 1)?).into_owned();
        let materials: Vec<Primitive> =
            scene_input::parse_str(&mat_text, &name).map_err(|e| e.to_string())?;
        if tri_mat
            .iter()
            .any(|&m| m < -1 || m as i64 >= materials.len() as i64)
        {
            return Err(format!("{file}: damaged mesh cache (material index)"));
        }
        let fresh = crate::scene::find_scene_file(&name)
            .and_then(|p| file_stamp(&p))
            .is_some_and(|s| s == (size, mtime));
        if !fresh {
            continue;
        }
        let bvh = CwBvh {
            nodes,
            primitive_indices: Vec::new(),
            total_aabb: Aabb::new(
                Vec3A::from(Vec3::new(bb[0], bb[1], bb[2])),
                Vec3A::from(Vec3::new(bb[3], bb[4], bb[5])),
            ),
            exact_node_aabbs: None,
            uses_spatial_splits: false,
        };
        let mut g = MeshGeom {
            file: name.clone(),
            verts,
            normals,
            uvs,
            vflags,
            tri_verts,
            tri_mat,
            tris32: Vec::new(),
            bvh,
            lo: DVec3::ZERO,
            hi: DVec3::ZERO,
            materials,
        };
        g.finish();
        out.push((name, Arc::new(g)));
    }
    Ok(out)
}
