//! Reading scene descriptions: Radiance's .rad text (primitives, aliases, `!command` lines),
//! the scene file list in the header of a reference-oconv octree, and this project's own
//! frozen scene file written by our `oconv`.

use std::fmt;
use std::io::Read;
use std::path::Path;

/// Where a primitive was defined, and the primitive as written (`modifier type name  ns
/// s..  ni i..  nr r..`; an `alias` keeps its target as its one string argument): the
/// scene reader is rad-parse's, the one getbbox and xform use.
pub use rad_parse::{Location, Primitive};

/// A scene input error, naming the file and line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError(pub String);

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

impl From<rad_parse::ParseError> for InputError {
    fn from(e: rad_parse::ParseError) -> Self {
        InputError(e.to_string())
    }
}

/// Parse scene text (running its `!command` lines as Radiance does); `file` names it in
/// messages.
pub fn parse_str(text: &str, file: &str) -> Result<Vec<Primitive>, InputError> {
    let mut out = Vec::new();
    let opts = rad_parse::ReadOptions::default();
    rad_parse::load::read_text(text, file, &opts, &mut |p| {
        out.push(p.to_owned_primitive());
        Ok(())
    })?;
    Ok(out)
}

fn parse_into(text: &[u8], file: &str, out: &mut Vec<Primitive>) -> Result<(), InputError> {
    out.extend(parse_str(&String::from_utf8_lossy(text), file)?);
    Ok(())
}

/// Load scene files in order; `-` is stdin, `!cmd` a command's output.
pub fn load_files(paths: &[String]) -> Result<Vec<Primitive>, InputError> {
    load_inputs(paths, false)
}

/// Load scene inputs as Radiance's `readobj` does for oconv: `-` is stdin, `!cmd` is run
/// through the shell and its output read as scene text (a command that fails only warns
/// "bad status from "!cmd"", as 6.0a's oconv); with `warn_empty`, an input that holds no
/// primitive warns "(name): empty file" (oconv's readobj).
pub fn load_inputs(paths: &[String], warn_empty: bool) -> Result<Vec<Primitive>, InputError> {
    let mut out = Vec::new();
    for p in paths {
        let before = out.len();
        if let Some(cmd) = p.strip_prefix('!') {
            let (text, ok) = rad_parse::load::run_scene_command(cmd)?;
            if !ok {
                crate::rtrace::diagnostics::warning(format!("bad status from \"{p}\""));
            }
            parse_into(&text, p, &mut out)?;
            if warn_empty && out.len() == before {
                crate::rtrace::diagnostics::warning(format!("({p}): empty file"));
            }
            continue;
        }
        let text = if p == "-" {
            let mut s = Vec::new();
            std::io::stdin()
                .read_to_end(&mut s)
                .map_err(|e| InputError(format!("cannot read standard input: {e}")))?;
            s
        } else {
            std::fs::read(p)
                .map_err(|e| InputError(format!("cannot open scene file \"{p}\": {e}")))?
        };
        let name = if p == "-" {
            "standard input"
        } else {
            p.as_str()
        };
        parse_into(&text, name, &mut out)?;
        if warn_empty && out.len() == before {
            crate::rtrace::diagnostics::warning(format!("({name}): empty file"));
        }
    }
    Ok(out)
}

/// Magic first line of this project's frozen scene file (our `oconv` output).
pub const FROZEN_MAGIC: &str = "#?RTRACE-RS-SCENE";

/// Read a scene argument: our own frozen scene, a reference-oconv octree (we read the
/// scene file names from its header and load those), or plain .rad text.
pub fn load_scene_arg(path: &str) -> Result<(Vec<Primitive>, Vec<String>), InputError> {
    let data = if let Some(cmd) = path.strip_prefix('!') {
        // Radiance's readoct: `!cmd` is run through the shell and must print an octree
        let (data, _) = rad_parse::load::run_scene_command(cmd)?;
        if !data.starts_with(b"#?") {
            return Err(InputError(format!("({path}): not an octree")));
        }
        data
    } else {
        std::fs::read(path).map_err(|e| {
            InputError(format!(
                "cannot open octree file \"{path}\": {}",
                rad_cli::expandarg::c_reason(&e)
            ))
        })?
    };
    // our oconv's octree: Radiance's prefix, then our frozen scene
    let data: &[u8] = match crate::octree_file::read_prefix(&data) {
        Some(pre) if data[pre.body..].starts_with(FROZEN_MAGIC.as_bytes()) => &data[pre.body..],
        _ => &data,
    };
    if data.starts_with(FROZEN_MAGIC.as_bytes()) {
        // header lines until the blank line, then scene text, then (after a NUL byte) the
        // prebuilt meshes of crate::bvh_cache
        let nul = data.iter().position(|&c| c == 0).unwrap_or(data.len());
        let text = String::from_utf8_lossy(&data[..nul]);
        let mut header = Vec::new();
        let mut body_start = text.len();
        let mut off = 0;
        for (i, l) in text.split_inclusive('\n').enumerate() {
            off += l.len();
            let l = l.trim_end_matches('\n');
            if i == 0 {
                continue;
            }
            if l.is_empty() {
                body_start = off;
                break;
            }
            header.push(l.to_string());
        }
        let prims = parse_str(&text[body_start.min(text.len())..], path)?;
        if nul < data.len() {
            for (name, geom) in
                crate::bvh_cache::read_section(&data[nul + 1..], path).map_err(InputError)?
            {
                crate::bvh_cache::register(&name, geom);
            }
        }
        return Ok((prims, header));
    }
    if data.starts_with(b"#?RADIANCE") {
        // Radiance octree: header text then a blank line then binary data. The scene files
        // are the non-option words of its `oconv` command line (non-frozen octree).
        let mut header = Vec::new();
        let mut pos = 0;
        let mut first = true;
        while pos < data.len() {
            let end = data[pos..]
                .iter()
                .position(|&c| c == b'\n')
                .map(|e| pos + e)
                .unwrap_or(data.len());
            let l = String::from_utf8_lossy(&data[pos..end]).into_owned();
            pos = end + 1;
            if first {
                first = false;
                continue;
            }
            if l.is_empty() {
                break;
            }
            // rtrace repeats an octree's header without its FORMAT line
            if !l.starts_with("FORMAT=") {
                header.push(l);
            }
        }
        // the scene files follow the octree's bounds in its binary part (Radiance
        // readoct); a frozen octree (oconv -f) holds the objects themselves
        let files = match crate::rtm::parse_octree(data, path).map_err(InputError)? {
            crate::rtm::OctreeScene::Files(f) => f,
            crate::rtm::OctreeScene::Frozen(prims) => return Ok((prims, header)),
        };
        let dir = Path::new(path).parent().map(Path::to_path_buf);
        let resolved: Vec<String> = files
            .into_iter()
            .map(|f| {
                if Path::new(&f).exists() || Path::new(&f).is_absolute() {
                    f
                } else if let Some(d) = &dir {
                    let p = d.join(&f);
                    if p.exists() {
                        p.to_string_lossy().into_owned()
                    } else {
                        f
                    }
                } else {
                    f
                }
            })
            .collect();
        let prims = load_files(&resolved)?;
        return Ok((prims, header));
    }
    let prims = parse_into_vec(data, path)?;
    Ok((prims, Vec::new()))
}

fn parse_into_vec(data: &[u8], path: &str) -> Result<Vec<Primitive>, InputError> {
    let mut out = Vec::new();
    parse_into(data, path, &mut out)?;
    Ok(out)
}

/// The scene file arguments of the `oconv` command line in an octree header, in order
/// (skipping its options and their values); `None` if there is no oconv line.
pub fn octree_scene_files(header: &[String]) -> Option<Vec<String>> {
    let line = header.iter().find(|l| {
        let w = l.split_whitespace().next().unwrap_or("");
        w == "oconv" || w.ends_with("/oconv")
    })?;
    let words: Vec<&str> = line.split_whitespace().skip(1).collect();
    let mut files = Vec::new();
    let mut i = 0;
    while i < words.len() {
        let w = words[i];
        match w {
            "-n" | "-r" | "-i" => i += 2,
            "-b" => i += 5,
            "-f" | "-w" | "-" => i += 1,
            _ if w.starts_with('-') && w.len() > 1 => i += 1,
            _ => {
                files.push(w.to_string());
                i += 1;
            }
        }
    }
    Some(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_primitives_with_comments_and_alias() {
        let p = parse_str(
            "# c\nvoid plastic red 0 0 5 .7 .2 .2 .05 .1\nred alias r2 red\nr2 sphere b 0 0 4 0 0 1 2\n",
            "t.rad",
        )
        .unwrap();
        assert_eq!(p.len(), 3);
        assert_eq!(p[0].rargs, vec![0.7, 0.2, 0.2, 0.05, 0.1]);
        assert_eq!(p[1].kind, "alias");
        assert_eq!(p[2].loc.line, 4);
    }

    #[test]
    fn missing_argument_names_file_and_line() {
        let e = parse_str("void plastic red 0 0 5 .7 .2", "t.rad").unwrap_err();
        assert!(e.0.starts_with("t.rad:1:"), "{}", e.0);
        let e = parse_str("\nvoid plastic red 0 0 2 .7 nan", "t.rad").unwrap_err();
        assert!(e.0.contains("bad real argument"), "{}", e.0);
    }

    #[test]
    fn octree_header_files() {
        let h = vec!["oconv -f -r 1024 a.rad b.rad".to_string()];
        assert_eq!(octree_scene_files(&h).unwrap(), vec!["a.rad", "b.rad"]);
    }
}
