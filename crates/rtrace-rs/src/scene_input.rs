//! Reading scene descriptions: Radiance's .rad text (primitives, aliases, `!command` lines),
//! the scene file list in the header of a reference-oconv octree, and this project's own
//! frozen scene file written by our `oconv`.

use std::fmt;
use std::io::Read;
use std::path::Path;
use std::sync::Arc;

/// Where a primitive was defined, for error messages.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub file: Arc<str>,
    pub line: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.file, self.line)
    }
}

/// One scene primitive as written: `modifier type name  ns s..  ni i..  nr r..`
/// (an `alias` keeps its target as its single string argument).
#[derive(Debug, Clone, PartialEq)]
pub struct Primitive {
    pub modifier: String,
    pub kind: String,
    pub name: String,
    pub sargs: Vec<String>,
    pub iargs: Vec<i64>,
    pub rargs: Vec<f64>,
    pub loc: Location,
}

/// A scene input error, naming the file and line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError(pub String);

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

struct Tokens<'a> {
    text: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> Tokens<'a> {
    /// Skip white space and `#` comments; stop at a `!command` line start.
    fn skip(&mut self) {
        while self.pos < self.text.len() {
            let c = self.text[self.pos];
            if c == b'\n' {
                self.line += 1;
                self.pos += 1;
            } else if c.is_ascii_whitespace() {
                self.pos += 1;
            } else if c == b'#' {
                while self.pos < self.text.len() && self.text[self.pos] != b'\n' {
                    self.pos += 1;
                }
            } else {
                break;
            }
        }
    }

    fn word(&mut self) -> Option<&'a str> {
        self.skip();
        if self.pos >= self.text.len() {
            return None;
        }
        let start = self.pos;
        if self.text[self.pos] == b'"' {
            // Radiance's fgetword keeps quoted words whole (without the quotes)
            self.pos += 1;
            let s = self.pos;
            while self.pos < self.text.len() && self.text[self.pos] != b'"' {
                if self.text[self.pos] == b'\n' {
                    self.line += 1;
                }
                self.pos += 1;
            }
            let w = std::str::from_utf8(&self.text[s..self.pos]).ok();
            self.pos = (self.pos + 1).min(self.text.len());
            return w;
        }
        while self.pos < self.text.len() && !self.text[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        std::str::from_utf8(&self.text[start..self.pos]).ok()
    }

    /// The rest of a `!command` line, with backslash-newline continuations joined.
    fn command_line(&mut self) -> String {
        let mut s = String::new();
        self.pos += 1; // the '!'
        while self.pos < self.text.len() {
            let c = self.text[self.pos];
            if c == b'\\' && self.text.get(self.pos + 1) == Some(&b'\n') {
                self.pos += 2;
                self.line += 1;
                s.push(' ');
                continue;
            }
            if c == b'\n' {
                break;
            }
            s.push(c as char);
            self.pos += 1;
        }
        s
    }
}

/// Parse scene text; `file` names it in messages, `depth` limits nested `!commands`.
pub fn parse_str(text: &str, file: &str) -> Result<Vec<Primitive>, InputError> {
    let mut out = Vec::new();
    parse_into(text.as_bytes(), file, 0, &mut out)?;
    Ok(out)
}

fn parse_into(
    text: &[u8],
    file: &str,
    depth: usize,
    out: &mut Vec<Primitive>,
) -> Result<(), InputError> {
    let fname: Arc<str> = Arc::from(file);
    let mut tk = Tokens {
        text,
        pos: 0,
        line: 1,
    };
    loop {
        tk.skip();
        if tk.pos >= tk.text.len() {
            return Ok(());
        }
        if tk.text[tk.pos] == b'!' {
            let line = tk.line;
            let cmd = tk.command_line();
            if depth > 8 {
                return Err(InputError(format!(
                    "{file}:{line}: too many nested commands"
                )));
            }
            let output = std::process::Command::new("sh")
                .arg("-c")
                .arg(&cmd)
                .stderr(std::process::Stdio::inherit())
                .output()
                .map_err(|e| InputError(format!("{file}:{line}: cannot run \"{cmd}\": {e}")))?;
            if !output.status.success() {
                return Err(InputError(format!(
                    "{file}:{line}: error running \"{cmd}\""
                )));
            }
            parse_into(&output.stdout, &format!("!{cmd}"), depth + 1, out)?;
            continue;
        }
        let line = tk.line;
        let loc = Location {
            file: fname.clone(),
            line,
        };
        let err = |what: &str| InputError(format!("{file}:{line}: {what}"));
        let modifier = tk
            .word()
            .ok_or_else(|| err("missing modifier"))?
            .to_string();
        let kind = tk
            .word()
            .ok_or_else(|| err("missing object type"))?
            .to_string();
        let name = tk
            .word()
            .ok_or_else(|| err("missing object name"))?
            .to_string();
        if kind == "alias" {
            // `mod alias name target`
            let target = tk
                .word()
                .ok_or_else(|| err("missing alias reference"))?
                .to_string();
            out.push(Primitive {
                modifier,
                kind,
                name,
                sargs: vec![target],
                iargs: vec![],
                rargs: vec![],
                loc,
            });
            continue;
        }
        let count = |tk: &mut Tokens, what: &str| -> Result<usize, InputError> {
            let w = tk
                .word()
                .ok_or_else(|| err(&format!("missing {what} argument count")))?;
            let n: i64 = w
                .parse()
                .map_err(|_| err(&format!("bad {what} argument count \"{w}\"")))?;
            if !(0..=1_000_000_000).contains(&n) {
                return Err(err(&format!("bad {what} argument count \"{w}\"")));
            }
            Ok(n as usize)
        };
        let ns = count(&mut tk, "string")?;
        let mut sargs = Vec::with_capacity(ns.min(64));
        for _ in 0..ns {
            sargs.push(
                tk.word()
                    .ok_or_else(|| err("missing string argument"))?
                    .to_string(),
            );
        }
        let ni = count(&mut tk, "integer")?;
        let mut iargs = Vec::with_capacity(ni.min(64));
        for _ in 0..ni {
            let w = tk.word().ok_or_else(|| err("missing integer argument"))?;
            iargs.push(
                w.parse::<i64>()
                    .map_err(|_| err(&format!("bad integer argument \"{w}\"")))?,
            );
        }
        let nr = count(&mut tk, "real")?;
        let mut rargs = Vec::with_capacity(nr.min(1 << 16));
        for _ in 0..nr {
            let w = tk.word().ok_or_else(|| err("missing real argument"))?;
            let x = parse_real(w).ok_or_else(|| err(&format!("bad real argument \"{w}\"")))?;
            rargs.push(x);
        }
        out.push(Primitive {
            modifier,
            kind,
            name,
            sargs,
            iargs,
            rargs,
            loc,
        });
    }
}

/// A real argument as Radiance's `atof` after `isflt` accepts it (also `.5`, `5.`, `1e3`).
fn parse_real(w: &str) -> Option<f64> {
    let x = w.parse::<f64>().ok()?;
    // "nan"/"inf" parse in Rust but are not numbers to Radiance's isflt
    if w.bytes()
        .any(|c| c.is_ascii_alphabetic() && c != b'e' && c != b'E')
    {
        return None;
    }
    Some(x)
}

/// Load scene files in order; `-` is stdin.
pub fn load_files(paths: &[String]) -> Result<Vec<Primitive>, InputError> {
    let mut out = Vec::new();
    for p in paths {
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
        parse_into(&text, name, 0, &mut out)?;
    }
    Ok(out)
}

/// Magic first line of this project's frozen scene file (our `oconv` output).
pub const FROZEN_MAGIC: &str = "#?RTRACE-RS-SCENE";

/// Read a scene argument: our own frozen scene, a reference-oconv octree (we read the
/// scene file names from its header and load those), or plain .rad text.
pub fn load_scene_arg(path: &str) -> Result<(Vec<Primitive>, Vec<String>), InputError> {
    let data = std::fs::read(path)
        .map_err(|e| InputError(format!("cannot open octree file \"{path}\": {e}")))?;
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
    parse_into(data, path, 0, &mut out)?;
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
