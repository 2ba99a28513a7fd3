//! The Radiance octree prefix of our oconv's output: the header, format number, bounding
//! cube and scene-file list exactly as Radiance's writeoct() lays them out, so that
//! Radiance's own tools (`getinfo -d`, `rad`) read our octrees; our scene data follows
//! where Radiance's tree would be. Also reads the same prefix of the reference's octrees.

use crate::scene_input::Primitive;
use glam::DVec3;
use rad_parse::bbox::{BoundingBox, BoxContext, OCTREE_MAGIC};
use rad_parse::ObjType;
use std::borrow::Cow;
use std::sync::Arc;

/// Radiance's octree FORMAT line value (OCTFMT).
pub const OCTREE_FORMAT: &str = "Radiance_octree";
/// The margin oconv puts around the scene's bounding box (OMARGIN, 10*FTINY).
pub const OMARGIN: f64 = 1e-5;
/// Radiance stores object numbers in 4 bytes (sizeof(OBJECT)).
const OBJECT_SIZE: usize = 4;

/// What precedes the tree in an octree file.
#[derive(Debug, Clone, PartialEq)]
pub struct OctreePrefix {
    /// Header lines between the `#?RADIANCE` line and the blank line.
    pub header: Vec<String>,
    pub cuorg: DVec3,
    pub cusize: f64,
    /// The scene files (none for a frozen octree or one read from standard input).
    pub files: Vec<String>,
    pub nobjects: u64,
    /// Bytes per stored object number (1 to 8; Radiance's own are 4).
    pub objsize: usize,
    /// Offset of what follows (Radiance's tree, or our scene data).
    pub body: usize,
}

/// Radiance oconv's bounding cube of primitives: their add2bbox() box grown by OMARGIN,
/// as a cube centred on it; or the `given` cube (from -b or -i), which the box must fit.
pub fn scene_cube(
    prims: &[Primitive],
    given: Option<(DVec3, f64)>,
) -> Result<(DVec3, f64), String> {
    scene_cube_with(prims, given, Box::new(|_| {}))
}

/// [`scene_cube`] with add2bbox's warnings passed to `warn`.
pub fn scene_cube_with(
    prims: &[Primitive],
    given: Option<(DVec3, f64)>,
    warn: Box<dyn FnMut(&str)>,
) -> Result<(DVec3, f64), String> {
    let mut bb = BoundingBox::default();
    let mut ctx = BoxContext::from_env(warn);
    for p in prims {
        let Some(kind) = ObjType::from_name(&p.kind) else {
            continue;
        };
        with_ref(p, kind, |r| bb.add(r, &mut ctx)).map_err(|e| e.to_string())?;
    }
    let (mut lo, mut hi) = (bb.min, bb.max);
    if let Some((org, size)) = given {
        for i in 0..3 {
            if lo[i] < org[i] || hi[i] > org[i] + size {
                return Err("boundary does not encompass scene".into());
            }
        }
        return Ok((org, size));
    }
    if lo.x > hi.x {
        return Ok((DVec3::ZERO, 0.0)); // nothing with a size
    }
    lo -= DVec3::splat(OMARGIN);
    hi += DVec3::splat(OMARGIN);
    let mut size: f64 = 0.0;
    for i in 0..3 {
        if hi[i] - lo[i] > size {
            size = hi[i] - lo[i];
        }
    }
    let org = DVec3::new(
        (hi.x + lo.x - size) * 0.5,
        (hi.y + lo.y - size) * 0.5,
        (hi.z + lo.z - size) * 0.5,
    );
    Ok((org, size))
}

/// Call `f` with rad-parse's view of one of our primitives (of type `kind`).
pub fn with_ref<R>(
    p: &Primitive,
    kind: ObjType,
    f: impl FnOnce(&rad_parse::PrimitiveRef<'_>) -> R,
) -> R {
    let sargs: Vec<Cow<'_, str>> = p.sargs.iter().map(|s| Cow::Borrowed(s.as_str())).collect();
    let file: Arc<str> = Arc::clone(&p.loc.file);
    f(&rad_parse::PrimitiveRef {
        modifier: &p.modifier,
        kind,
        name: &p.name,
        sargs: &sargs,
        iargs: &p.iargs,
        rargs: &p.rargs,
        file: &file,
        line: p.loc.line,
    })
}

/// Write the prefix: header (`command` as oconv prints its arguments), format number,
/// cube as `%.12g` strings, scene files, object count.
pub fn write_prefix(
    out: &mut Vec<u8>,
    command: &str,
    cuorg: DVec3,
    cusize: f64,
    files: &[String],
    nobjects: usize,
) {
    out.extend_from_slice(b"#?RADIANCE\n");
    out.extend_from_slice(command.as_bytes());
    out.push(b'\n');
    out.extend_from_slice(format!("FORMAT={OCTREE_FORMAT}\n\n").as_bytes());
    out.extend_from_slice(&((OCTREE_MAGIC as u16) + OBJECT_SIZE as u16).to_be_bytes());
    for v in [cuorg.x, cuorg.y, cuorg.z, cusize] {
        out.extend_from_slice(rad_cli::cfmt::fmt_g(v, 12).as_bytes());
        out.push(0);
    }
    for f in files {
        out.extend_from_slice(f.as_bytes());
        out.push(0);
    }
    out.push(0);
    out.extend_from_slice(&(nobjects as u32).to_be_bytes());
}

/// Read the prefix of an octree (ours or Radiance's); None if `data` is not one.
pub fn read_prefix(data: &[u8]) -> Option<OctreePrefix> {
    let mut pos = 0;
    let mut header = Vec::new();
    let mut first = true;
    let mut format = None;
    loop {
        let nl = data.get(pos..)?.iter().position(|&c| c == b'\n')?;
        let line = String::from_utf8_lossy(&data[pos..pos + nl]).into_owned();
        pos += nl + 1;
        if first {
            if line != "#?RADIANCE" {
                return None;
            }
            first = false;
            continue;
        }
        if line.is_empty() {
            break;
        }
        if let Some(f) = line.strip_prefix("FORMAT=") {
            format = Some(f.trim().to_string());
        } else {
            header.push(line);
        }
    }
    if format.as_deref() != Some(OCTREE_FORMAT) {
        return None;
    }
    let fmt = data.get(pos..pos + 2)?;
    let objsize = i64::from(i16::from_be_bytes([fmt[0], fmt[1]])) - OCTREE_MAGIC;
    if !(1..=8).contains(&objsize) {
        return None;
    }
    pos += 2;
    let mut word = || -> Option<String> {
        let rest = data.get(pos..)?;
        let end = rest.iter().position(|&c| c == 0)?;
        pos += end + 1;
        Some(String::from_utf8_lossy(&rest[..end]).into_owned())
    };
    let mut cube = [0.0; 4];
    for v in &mut cube {
        *v = word()?.trim().parse().ok()?;
    }
    let mut files = Vec::new();
    loop {
        let w = word()?;
        if w.is_empty() {
            break;
        }
        files.push(w);
    }
    let n = data.get(pos..pos + objsize as usize)?;
    let nobjects = n.iter().fold(0u64, |a, &b| (a << 8) | u64::from(b));
    pos += objsize as usize;
    Some(OctreePrefix {
        header,
        cuorg: DVec3::new(cube[0], cube[1], cube[2]),
        cusize: cube[3],
        files,
        nobjects,
        objsize: objsize as usize,
        body: pos,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefix_round_trips() {
        let mut out = Vec::new();
        let files = vec!["a.rad".to_string(), "b.rad".to_string()];
        write_prefix(
            &mut out,
            "oconv a.rad b.rad",
            DVec3::new(-1e-5, -0.5, 2.0),
            5.00002,
            &files,
            10,
        );
        let p = read_prefix(&out).unwrap();
        assert_eq!(p.header, vec!["oconv a.rad b.rad".to_string()]);
        assert_eq!(p.files, files);
        assert_eq!(p.nobjects, 10);
        assert_eq!(p.cusize, 5.00002);
        assert_eq!(p.body, out.len());
    }

    #[test]
    fn reference_octree_prefix_is_read() {
        // the first bytes of `oconv room.rad` by Radiance 6.0a (dumped with xxd): the
        // room's cube and its one scene file, 10 objects
        let mut data = b"#?RADIANCE\noconv room.rad\nFORMAT=Radiance_octree\n\n\x01\x1f".to_vec();
        data.extend_from_slice(b"-9.99999999962e-06\0-0.50001\0-1.00001\x005.00002\0room.rad\0\0");
        data.extend_from_slice(&[0, 0, 0, 10, 2]);
        let p = read_prefix(&data).unwrap();
        assert_eq!(p.files, vec!["room.rad".to_string()]);
        assert_eq!(p.nobjects, 10);
        assert_eq!(p.cuorg, DVec3::new(-9.99999999962e-06, -0.50001, -1.00001));
        assert_eq!(p.body, data.len() - 1);
        // and writing the same values gives the same bytes
        let mut out = Vec::new();
        write_prefix(&mut out, "oconv room.rad", p.cuorg, p.cusize, &p.files, 10);
        assert_eq!(out, data[..data.len() - 1]);
    }
}
