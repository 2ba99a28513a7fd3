//! Our `oconv`: reads the same arguments and scene files as Radiance's oconv and writes
//! the octree Radiance 6.0a writes (crate::oconv_tree builds it; header, cube, scene-file
//! list and, with -f, the scene in Radiance's binary form), so any Radiance tool reads it.

use crate::oconv_tree::{Cube, Limits, Octree, Shape, TreeObject, EMPTY};
use crate::scene_input::{self, Primitive};
use glam::DVec3;
use rad_parse::ObjType;
use std::collections::HashMap;
use std::io::Write;

/// Write primitives back as scene text (one primitive per line group).
pub fn write_primitives(w: &mut impl Write, prims: &[Primitive]) -> std::io::Result<()> {
    // identifiers and strings quoted so that they read back unchanged ("porsche #1")
    use rad_parse::quote::scene_word as q;
    for p in prims {
        if p.kind == "alias" {
            writeln!(
                w,
                "{} alias {} {}",
                q(&p.modifier),
                q(&p.name),
                q(&p.sargs[0])
            )?;
            continue;
        }
        write!(
            w,
            "{} {} {}\n{}",
            q(&p.modifier),
            p.kind,
            q(&p.name),
            p.sargs.len()
        )?;
        for s in &p.sargs {
            write!(w, " {}", q(s))?;
        }
        write!(w, "\n{}", p.iargs.len())?;
        for i in &p.iargs {
            write!(w, " {i}")?;
        }
        write!(w, "\n{}", p.rargs.len())?;
        for r in &p.rargs {
            // shortest representation that reads back to the same double
            write!(w, " {r:?}")?;
        }
        writeln!(w, "\n")?;
    }
    Ok(())
}

/// The object types in the order the reference oconv (Radiance 6.0a as shipped) lists them
/// in a frozen octree: otypes.h with WGMDfunc and the spectral types (copied from the type
/// list of `oconv -f`'s output). A frozen scene stores each object's index in this list.
const FROZEN_TYPES: [&str; 59] = [
    "polygon",
    "cone",
    "sphere",
    "texfunc",
    "ring",
    "cylinder",
    "instance",
    "cup",
    "bubble",
    "tube",
    "mesh",
    "alias",
    "plastic",
    "metal",
    "glass",
    "trans",
    "dielectric",
    "plastic2",
    "metal2",
    "trans2",
    "interface",
    "plasfunc",
    "metfunc",
    "brightfunc",
    "brightdata",
    "brighttext",
    "colorpict",
    "glow",
    "source",
    "light",
    "illum",
    "spotlight",
    "mist",
    "mirror",
    "transfunc",
    "BRTDfunc",
    "BSDF",
    "aBSDF",
    "WGMDfunc",
    "plasdata",
    "metdata",
    "transdata",
    "colorfunc",
    "antimatter",
    "colordata",
    "colortext",
    "texdata",
    "mixfunc",
    "mixdata",
    "mixtext",
    "mixpict",
    "prism1",
    "prism2",
    "ashik2",
    "spectrum",
    "specfile",
    "specfunc",
    "specdata",
    "specpict",
];

/// Radiance's OMARGIN and MAXOBJFIL.
const MAXOBJFIL: usize = 255;

/// Radiance portio putflt: a 31-bit mantissa (frexp() * 0x7fffffff, truncated) in 4
/// bytes and the binary exponent in 1.
fn put_flt(out: &mut Vec<u8>, f: f64) {
    let (mut m, mut e) = frexp(f);
    let mut mi = (m * 2147483647.0) as i64;
    if e > 127 {
        mi = if mi > 0 { 0x7fffffff } else { -0x7fffffff };
        e = 127;
    } else if e < -128 {
        mi = 0;
        e = 0;
        m = 0.0;
    }
    let _ = m;
    out.extend_from_slice(&(mi as i32).to_be_bytes());
    out.push(e as u8);
}

/// C frexp: f = m * 2^e with 0.5 <= |m| < 1 (0, infinities and NaN as they are, e = 0).
fn frexp(f: f64) -> (f64, i32) {
    if f == 0.0 || !f.is_finite() {
        return (f, 0);
    }
    let bits = f.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32;
    if exp == 0 {
        let (m, e) = frexp(f * 2f64.powi(54));
        return (m, e - 54);
    }
    let m = f64::from_bits((bits & !(0x7ffu64 << 52)) | (1022u64 << 52));
    (m, exp - 1022)
}

/// Radiance modobject.c eqreal.
fn eqreal(d1: f64, d2: f64) -> bool {
    let d = if d2 != 0.0 { d1 / d2 - 1.0 } else { d1 };
    (-1e-6..=1e-6).contains(&d)
}

fn is_modifier(kind: &str) -> bool {
    !matches!(
        ObjType::from_name(kind),
        Some(
            ObjType::Polygon
                | ObjType::Cone
                | ObjType::Sphere
                | ObjType::Ring
                | ObjType::Cylinder
                | ObjType::Instance
                | ObjType::Cup
                | ObjType::Bubble
                | ObjType::Tube
                | ObjType::Mesh
                | ObjType::Source
        )
    )
}

/// Each object's modifier as an object number (-1 for void) the way Radiance's readobj
/// resolves it: the latest definition of the name, where a redefinition equal to the one
/// before it keeps the earlier number (modobject.c insertobject/eqobjects); an alias
/// whose modifier is `inherit` or its target's gets its target's number (and no string
/// argument: the bool). Undefined modifiers are readobj's fatal errors.
fn resolve_modifiers(prims: &[Primitive]) -> Result<Vec<(i64, bool)>, String> {
    let mut modtab: HashMap<&str, usize> = HashMap::new();
    let mut omods: Vec<(i64, bool)> = Vec::with_capacity(prims.len());
    let eq = |a: usize, b: usize, omods: &[(i64, bool)]| -> bool {
        let (mut a, mut b) = (a as i64, b as i64);
        while a != b {
            if a < 0 || b < 0 {
                return false;
            }
            let (p, q) = (&prims[a as usize], &prims[b as usize]);
            if p.kind != q.kind
                || p.sargs != q.sargs
                || p.rargs.len() != q.rargs.len()
                || p.rargs.iter().zip(&q.rargs).any(|(&x, &y)| !eqreal(x, y))
            {
                return false;
            }
            a = omods[a as usize].0;
            b = omods[b as usize].0;
        }
        true
    };
    for (k, p) in prims.iter().enumerate() {
        let lookup = |name: &str, what: &str| -> Result<i64, String> {
            modtab.get(name).map(|&i| i as i64).ok_or_else(|| {
                let f = if p.loc.file.is_empty() {
                    "standard input"
                } else {
                    &p.loc.file
                };
                format!("({f}): {what} \"{name}\"")
            })
        };
        let omod = if p.kind == "alias" {
            let mut target = lookup(&p.sargs[0], "bad reference")?;
            // an alias of a pure alias refers to what that one refers to (measured: the
            // reference oconv -f stores `inherit alias b a` after `inherit alias a m` as m)
            while prims[target as usize].kind == "alias" && omods[target as usize].1 {
                target = omods[target as usize].0;
            }
            let own = match p.modifier.as_str() {
                "inherit" => None,
                "void" => Some(-1),
                m => Some(lookup(m, "undefined modifier")?),
            };
            match own {
                None => (target, true),
                Some(m) if m == omods[target as usize].0 => (target, true),
                Some(m) => (m, false),
            }
        } else if p.modifier == "void" {
            (-1, false)
        } else {
            (lookup(&p.modifier, "undefined modifier")?, false)
        };
        omods.push(omod);
        if is_modifier(&p.kind) {
            let keep = modtab
                .get(p.name.as_str())
                .is_some_and(|&old| eq(k, old, &omods));
            if !keep {
                modtab.insert(&p.name, k);
            }
        }
    }
    Ok(omods)
}

/// writescene/putobj: the type list, then each object (type index, modifier number, name,
/// string and real arguments), then the terminator.
fn frozen_objects(prims: &[Primitive], omods: &[(i64, bool)]) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    for t in FROZEN_TYPES {
        out.extend_from_slice(t.as_bytes());
        out.push(0);
    }
    out.push(0);
    for (p, &(omod, no_sargs)) in prims.iter().zip(omods) {
        let ti = FROZEN_TYPES
            .iter()
            .position(|t| *t == p.kind)
            .ok_or_else(|| format!("unknown type \"{}\"", p.kind))?;
        let sargs: &[String] = if no_sargs { &[] } else { &p.sargs };
        out.push(ti as u8);
        out.extend_from_slice(&(omod as i32).to_be_bytes());
        out.extend_from_slice(p.name.as_bytes());
        out.push(0);
        out.extend_from_slice(&(sargs.len() as u16).to_be_bytes());
        for s in sargs {
            out.extend_from_slice(s.as_bytes());
            out.push(0);
        }
        out.extend_from_slice(&(p.rargs.len() as u16).to_be_bytes());
        for &r in &p.rargs {
            put_flt(&mut out, r);
        }
    }
    out.push(0xff);
    Ok(out)
}

/// The shapes of the new objects for the cube tests, with o_sphere's and getcone's
/// changes to the objects themselves (a negative radius turns a sphere into a bubble, a
/// cone into a cup, equal radii a cone into a cylinder), which a frozen octree keeps;
/// o_sphere's warnings. Objects before `start` (from -i) are taken as they are.
fn tree_objects(
    prims: &mut [Primitive],
    start: usize,
    nowarn: bool,
) -> Result<Vec<TreeObject>, String> {
    let raypath = rad_parse::bbox::BoxContext::from_env(Box::new(|_| {})).raypath;
    let warn = |m: String| {
        if !nowarn {
            rad_cli::warning(m)
        }
    };
    let mut objs = Vec::with_capacity(prims.len());
    for (k, p) in prims.iter_mut().enumerate() {
        let Some(kind) = ObjType::from_name(&p.kind) else {
            objs.push(TreeObject {
                shape: Shape::Miss,
                volume: false,
                name: String::new(),
            });
            continue;
        };
        let volume = matches!(kind, ObjType::Instance | ObjType::Mesh);
        let surface = volume || !is_modifier(&p.kind);
        if !surface {
            objs.push(TreeObject {
                shape: Shape::Miss,
                volume,
                name: p.name.clone(),
            });
            continue;
        }
        let shape =
            crate::octree_file::with_ref(p, kind, |r| crate::oconv_tree::shape_of(r, &raypath))
                .map_err(|e| e.to_string())?;
        if k < start {
            // an old object (-i): its cube test is needed when its leaf is split
            objs.push(TreeObject {
                shape,
                volume,
                name: p.name.clone(),
            });
            continue;
        }
        let (ftype, fname) = (p.kind.clone(), p.name.clone());
        let msg = |m: &str| format!("{m} for {ftype} \"{fname}\"");
        match kind {
            ObjType::Sphere | ObjType::Bubble => {
                let rad = p.rargs[3];
                if rad < -1e-6 {
                    warn(msg("negative radius"));
                    p.kind = if kind == ObjType::Sphere {
                        "bubble"
                    } else {
                        "sphere"
                    }
                    .into();
                    p.rargs[3] = -rad;
                } else if rad <= 1e-6 {
                    warn(msg("zero radius"));
                }
            }
            ObjType::Cylinder | ObjType::Tube if p.rargs[6] < -1e-6 => {
                p.kind = if kind == ObjType::Cylinder {
                    "tube"
                } else {
                    "cylinder"
                }
                .into();
                p.rargs[6] = -p.rargs[6];
            }
            ObjType::Cone | ObjType::Cup | ObjType::Ring if matches!(shape, Shape::Cone(_)) => {
                let sgn = |r: f64| {
                    if r < -1e-6 {
                        -1.0
                    } else if r > 1e-6 {
                        1.0
                    } else {
                        0.0
                    }
                };
                let (s0, s1) = (sgn(p.rargs[6]), sgn(p.rargs[7]));
                if (s0 < 0.0 || s1 < 0.0) && kind != ObjType::Ring {
                    p.kind = if kind == ObjType::Cone { "cup" } else { "cone" }.into();
                }
                p.rargs[6] *= s0;
                p.rargs[7] *= s1;
                if (p.rargs[7] - p.rargs[6]).abs() <= 1e-6 && kind != ObjType::Ring {
                    p.kind = if p.kind == "cone" { "cylinder" } else { "tube" }.into();
                    p.rargs.truncate(7);
                }
            }
            _ => {}
        }
        objs.push(TreeObject {
            shape,
            volume,
            name: p.name.clone(),
        });
    }
    Ok(objs)
}

/// Run oconv with its command line (without the program name); the octree goes to `out`.
/// Options as Radiance's oconv reads them, before the first scene file: -f -w -n -r -b,
/// and `-i octree` to add to an octree (ours or Radiance's: they are the same format).
pub fn run(args: &[String], out: &mut impl Write) -> Result<(), String> {
    let mut prims = Vec::new();
    let mut given = None;
    let mut frozen = false;
    let mut frozen_input = false;
    let mut nowarn = false;
    let mut objlim: i64 = 6;
    let mut resolu: i64 = 16384;
    let mut infile: Option<String> = None;
    let mut i = 0;
    let num = |s: Option<&String>, what: &str| -> Result<f64, String> {
        s.map(rad_cli::cnum::atof)
            .ok_or_else(|| format!("missing value for {what}"))
    };
    while i < args.len() && args[i].starts_with('-') {
        let a = &args[i];
        // Radiance's oconv looks at the option's second letter only
        match a.as_bytes().get(1) {
            None => break,
            Some(b'i') => {
                infile = Some(args.get(i + 1).ok_or("missing octree after -i")?.clone());
                i += 1
            }
            Some(b'b') => {
                let o = DVec3::new(
                    num(args.get(i + 1), "-b")?,
                    num(args.get(i + 2), "-b")?,
                    num(args.get(i + 3), "-b")?,
                );
                let m = crate::octree_file::OMARGIN;
                given = Some((o - DVec3::splat(m), num(args.get(i + 4), "-b")? + 2.0 * m));
                i += 4
            }
            Some(b'n') => {
                objlim = rad_cli::cnum::atol(args.get(i + 1).ok_or("missing value for -n")?);
                i += 1
            }
            Some(b'r') => {
                resolu = rad_cli::cnum::atol(args.get(i + 1).ok_or("missing value for -r")?);
                i += 1
            }
            Some(b'f') => frozen = true,
            Some(b'w') => {
                nowarn = true;
                crate::rtrace::diagnostics::set_warnings(false)
            }
            _ => return Err(format!("unknown option: '{a}'")),
        }
        i += 1;
    }
    let mut header = Vec::new();
    let mut old_cube = None;
    let mut tree = Octree::default();
    let mut root = EMPTY;
    let mut names: Vec<String> = Vec::new();
    if let Some(f) = &infile {
        if given.is_some_and(|(_, s): (DVec3, f64)| s > 1e-6) {
            return Err("only one of '-b' or '-i'".into());
        }
        let data = std::fs::read(f).map_err(|_| format!("cannot open octree file \"{f}\""))?;
        let pre =
            crate::octree_file::read_prefix(&data).ok_or_else(|| format!("{f}: not an octree"))?;
        let (p, _) = scene_input::load_scene_arg(f).map_err(|e| e.to_string())?;
        if p.len() as u64 != pre.nobjects {
            return Err(format!("{f}: bad object count; octree stale?"));
        }
        prims = p;
        let mut pos = pre.body;
        root = tree
            .read(&data, &mut pos, pre.objsize, pre.nobjects, 0)
            .map_err(|e| format!("{f}: {e}"))?;
        // readoct copies the old header, its first line included
        header.extend_from_slice(b"#?RADIANCE\n");
        for l in &pre.header {
            header.extend_from_slice(l.as_bytes());
            header.push(b'\n');
        }
        if pre.files.is_empty() {
            frozen_input = true;
        }
        old_cube = Some((pre.cuorg, pre.cusize));
        names = pre.files;
    } else {
        header.extend_from_slice(b"#?RADIANCE\n");
    }
    let mut prog = vec!["oconv".to_string()];
    prog.extend(args.iter().cloned());
    // printargs: each word quoted as Radiance's fputword quotes it
    for (k, w) in prog.iter().enumerate() {
        header.extend_from_slice(rad_picture::headerio::quote_word(w).as_bytes());
        header.push(if k + 1 < prog.len() { b' ' } else { b'\n' });
    }
    header.extend_from_slice(b"FORMAT=Radiance_octree\n\n");
    let files: Vec<String> = args[i..].to_vec();
    let start = prims.len();
    let stdin_scene = files.is_empty() && infile.is_none();
    let to_load = if stdin_scene {
        vec!["-".to_string()]
    } else {
        files.clone()
    };
    if names.len() + to_load.iter().filter(|f| *f != "-").count() > MAXOBJFIL {
        return Err("too many scene files".into());
    }
    prims.extend(scene_input::load_inputs(&to_load, true).map_err(|e| e.to_string())?);
    if to_load.iter().any(|f| f == "-") {
        frozen = true;
    }
    names.extend(to_load.iter().filter(|f| *f != "-").cloned());
    let omods = resolve_modifiers(&prims)?;
    let (cuorg, cusize) = scene_cube_warn(&prims[start..], old_cube.or(given), nowarn)?;
    if frozen_input && !frozen {
        if !nowarn {
            rad_cli::warning("frozen octree");
        }
        frozen = true;
    }
    let mincusize = cusize / resolu as f64 - 1e-6;
    let limits = Limits {
        objlim: objlim.max(0) as usize,
        mincusize,
    };
    let objs = tree_objects(&mut prims, start, nowarn)?;
    let cube = Cube {
        org: cuorg,
        size: cusize,
    };
    for obj in start..prims.len() {
        root = tree.add(&cube, root, obj as u32, &objs, &limits)?;
    }
    root = tree.combine(root);
    if frozen {
        names.clear();
    }
    let mut text = header;
    text.extend_from_slice(&((rad_parse::bbox::OCTREE_MAGIC as u16) + 4).to_be_bytes());
    for v in [cuorg.x, cuorg.y, cuorg.z, cusize] {
        text.extend_from_slice(rad_cli::cfmt::fmt_g(v, 12).as_bytes());
        text.push(0);
    }
    for f in &names {
        text.extend_from_slice(f.as_bytes());
        text.push(0);
    }
    text.push(0);
    text.extend_from_slice(&(prims.len() as u32).to_be_bytes());
    tree.write(root, &mut text);
    if frozen {
        text.extend_from_slice(&frozen_objects(&prims, &omods)?);
    }
    out.write_all(&text)
        .map_err(|e| format!("write error: {e}"))?;
    Ok(())
}

/// [`crate::octree_file::scene_cube`] printing add2bbox's warnings (zero area, non-planar
/// vertex, illegal radii ...) unless -w.
fn scene_cube_warn(
    prims: &[Primitive],
    given: Option<(DVec3, f64)>,
    nowarn: bool,
) -> Result<(DVec3, f64), String> {
    crate::octree_file::scene_cube_with(
        prims,
        given,
        Box::new(move |m| {
            if !nowarn {
                rad_cli::warning(m)
            }
        }),
    )
}
