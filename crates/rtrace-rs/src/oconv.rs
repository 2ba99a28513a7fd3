//! Our `oconv`: reads the same arguments and scene files as Radiance's oconv and writes a
//! frozen scene file (header + the scene text as parsed) that our rtrace/rpict read, with
//! each mesh's vertices and BVH prebuilt after it (crate::bvh_cache), so a renderer loads
//! them as Radiance loads its octree instead of rebuilding.

use crate::scene_input::{self, Primitive, FROZEN_MAGIC};
use glam::DVec3;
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

/// Run oconv with its command line (without the program name); the octree goes to `out`:
/// Radiance's octree prefix (header, bounding cube, scene files; see [`crate::octree_file`])
/// followed by our frozen scene. Options as Radiance's oconv reads them, before the first
/// scene file: -f -w -n -r -b, and `-i octree` to add to one of our octrees.
pub fn run(args: &[String], out: &mut impl Write) -> Result<(), String> {
    let mut prims = Vec::new();
    let mut given = None;
    let mut old_cube = None;
    let mut frozen = false;
    let mut old_files: Vec<String> = Vec::new();
    let mut i = 0;
    let num = |s: Option<&String>, what: &str| -> Result<f64, String> {
        s.and_then(|v| v.parse::<f64>().ok())
            .ok_or_else(|| format!("bad value for {what}"))
    };
    while i < args.len() && args[i].starts_with('-') {
        let a = &args[i];
        match a.as_str() {
            "-" => break,
            "-f" => frozen = true,
            "-w" => crate::rtrace::diagnostics::set_warnings(false),
            "-n" | "-r" => {
                args.get(i + 1)
                    .ok_or_else(|| format!("missing value after {a}"))?;
                i += 1
            }
            "-b" => {
                let o = DVec3::new(
                    num(args.get(i + 1), "-b")?,
                    num(args.get(i + 2), "-b")?,
                    num(args.get(i + 3), "-b")?,
                );
                // oconv widens the given cube by its margin
                let m = crate::octree_file::OMARGIN;
                given = Some((o - DVec3::splat(m), num(args.get(i + 4), "-b")? + 2.0 * m));
                i += 4
            }
            "-i" => {
                let f = args.get(i + 1).ok_or("missing octree after -i")?;
                let data =
                    std::fs::read(f).map_err(|e| format!("cannot open octree \"{f}\": {e}"))?;
                if let Some(pre) = crate::octree_file::read_prefix(&data) {
                    old_cube = Some((pre.cuorg, pre.cusize));
                    if pre.files.is_empty() {
                        frozen = true;
                    }
                    old_files = pre.files;
                }
                let (p, _) = scene_input::load_scene_arg(f).map_err(|e| e.to_string())?;
                prims.extend(p);
                i += 1
            }
            _ => return Err(format!("unknown option: '{a}'")),
        }
        i += 1;
    }
    if given.is_some() && old_cube.is_some() {
        return Err("only one of '-b' or '-i'".into());
    }
    let mut files: Vec<String> = args[i..].to_vec();
    if files.is_empty() && prims.is_empty() {
        files.push("-".to_string());
    }
    let start = prims.len();
    prims.extend(scene_input::load_inputs(&files, true).map_err(|e| e.to_string())?);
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
    // Radiance records the scene files unless frozen or read from standard input
    if files.iter().any(|f| f == "-") {
        frozen = true;
    }
    let mut names = old_files;
    names.extend(files.iter().filter(|f| *f != "-").cloned());
    if frozen {
        names.clear();
    }
    let (cuorg, cusize) = crate::octree_file::scene_cube(&prims[start..], old_cube.or(given))?;
    // printargs: each word quoted as Radiance's fputword quotes it
    let command = std::iter::once("oconv".to_string())
        .chain(args.iter().map(|a| rad_picture::headerio::quote_word(a)))
        .collect::<Vec<_>>()
        .join(" ");
    let mut text = Vec::new();
    crate::octree_file::write_prefix(&mut text, &command, cuorg, cusize, &names, prims.len());
    writeln!(text, "{FROZEN_MAGIC}").map_err(|e| e.to_string())?;
    writeln!(text, "{command}").map_err(|e| e.to_string())?;
    writeln!(text).map_err(|e| e.to_string())?;
    write_primitives(&mut text, &prims).map_err(|e| e.to_string())?;
    if !meshes.is_empty() {
        crate::bvh_cache::write_section(&mut text, &meshes);
    }
    out.write_all(&text)
        .map_err(|e| format!("write error: {e}"))?;
    Ok(())
}
