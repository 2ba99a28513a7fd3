//! Our `oconv`: reads the same arguments and scene files as Radiance's oconv and writes a
//! frozen scene file (header + the scene text as parsed) that our rtrace/rpict read, with
//! each mesh's vertices and BVH prebuilt after it (crate::bvh_cache), so a renderer loads
//! them as Radiance loads its octree instead of rebuilding.

use crate::scene_input::{self, Primitive, FROZEN_MAGIC};
use std::io::Write;

/// Write primitives back as scene text (one primitive per line group).
pub fn write_primitives(w: &mut impl Write, prims: &[Primitive]) -> std::io::Result<()> {
    for p in prims {
        if p.kind == "alias" {
            writeln!(w, "{} alias {} {}", p.modifier, p.name, p.sargs[0])?;
            continue;
        }
        write!(w, "{} {} {}\n{}", p.modifier, p.kind, p.name, p.sargs.len())?;
        for s in &p.sargs {
            if s.is_empty() || s.contains(char::is_whitespace) {
                write!(w, " \"{s}\"")?;
            } else {
                write!(w, " {s}")?;
            }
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

/// Run oconv with its command line (without the program name); the frozen scene goes to
/// `out`. Options -f -w -n -r -b -i are accepted; `-i octree` adds our frozen scene first.
pub fn run(args: &[String], out: &mut impl Write) -> Result<(), String> {
    let mut files = Vec::new();
    let mut prims = Vec::new();
    let mut i = 0;
    while i < args.len() {
        let a = &args[i];
        match a.as_str() {
            "-f" | "-w" => i += 1,
            "-n" | "-r" => {
                args.get(i + 1)
                    .ok_or_else(|| format!("missing value after {a}"))?;
                i += 2
            }
            "-b" => {
                if args.len() < i + 5 {
                    return Err("missing bounding cube after -b".into());
                }
                i += 5
            }
            "-i" => {
                let f = args.get(i + 1).ok_or("missing octree after -i")?;
                let (p, _) = scene_input::load_scene_arg(f).map_err(|e| e.to_string())?;
                prims.extend(p);
                i += 2
            }
            s if s.starts_with('-') && s.len() > 1 => {
                return Err(format!("command line error at '{s}'"))
            }
            _ => {
                files.push(a.clone());
                i += 1
            }
        }
    }
    if files.is_empty() && prims.is_empty() {
        files.push("-".to_string());
    }
    prims.extend(scene_input::load_files(&files).map_err(|e| e.to_string())?);
    // check the scene builds (undefined modifiers etc.) before writing it; meshes get a
    // better (slower) BVH build than a renderer's on-the-fly one, since it is done once
    let loader = |file: &str| -> Result<std::sync::Arc<crate::instance::MeshGeom>, String> {
        let path = crate::scene::find_scene_file(file)
            .ok_or_else(|| format!("cannot find mesh file \"{file}\""))?;
        let m = crate::rtm::read_rtm(&path)?;
        Ok(std::sync::Arc::new(
            crate::instance::MeshGeom::from_rtm_with(
                file,
                m,
                obvhs::BvhBuildParams::medium_build(),
            ),
        ))
    };
    let scene = crate::scene::Scene::build_with(&prims, &loader).map_err(|e| e.to_string())?;
    let meshes: Vec<_> = scene
        .meshes
        .iter()
        .map(|me| {
            let f = me.geom.file.clone();
            let path = crate::scene::find_scene_file(&f).unwrap_or_else(|| f.clone());
            (f, path, me.geom.clone())
        })
        .collect();
    let mut text = Vec::new();
    writeln!(text, "{FROZEN_MAGIC}").map_err(|e| e.to_string())?;
    writeln!(text, "oconv {}", args.join(" ")).map_err(|e| e.to_string())?;
    writeln!(text).map_err(|e| e.to_string())?;
    write_primitives(&mut text, &prims).map_err(|e| e.to_string())?;
    if !meshes.is_empty() {
        crate::bvh_cache::write_section(&mut text, &meshes);
    }
    out.write_all(&text)
        .map_err(|e| format!("write error: {e}"))?;
    Ok(())
}
