//! Reading scene inputs as Radiance tools do: files, `-` for standard input, and
//! `!command` lines (or `!command` inputs) run through `sh -c` with their output read
//! in place of the line.
//!
//! Radiance's `readobj` ignores a command's exit status; here a command that fails is an
//! error naming the file and line of the `!` and quoting the command's stderr, because a
//! scene silently missing its sky is worse than a stopped run. A command's stderr is
//! otherwise passed through, as `popen` would.

use std::io::{Read, Write};
use std::process::{Command, Stdio};
use std::sync::Arc;

use crate::error::{Location, ParseError};
use crate::scan::{Item, PrimitiveRef, Reader};

/// How deep `!command` output may itself contain `!command` lines before we stop (a scene
/// that includes itself would otherwise run forever, as it does in Radiance).
pub const MAX_COMMAND_DEPTH: usize = 32;

/// Environment variable counting how many of our tools run inside each other through
/// `!command` lines (a scene whose command runs xform on the scene itself would otherwise
/// start processes without end).
pub const DEPTH_VAR: &str = "RAD_PARSE_COMMAND_DEPTH";

fn inherited_depth() -> usize {
    std::env::var(DEPTH_VAR)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0)
}

/// The name Radiance gives standard input in its messages.
pub const STDIN_NAME: &str = "standard input";

/// What to do with `!command` lines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Commands {
    /// Run them and read their output in place (what Radiance does).
    #[default]
    Run,
    /// Leave them out (to check a file's own syntax without its generators).
    Skip,
    /// Treat one as an error.
    Refuse,
}

/// Options of scene reading.
#[derive(Debug, Clone, Default)]
pub struct ReadOptions {
    pub commands: Commands,
    /// Read `alias` targets as Radiance's getbbox does: a plain white-space delimited word
    /// (quotes not interpreted), possibly missing at the end of the input.
    pub getbbox_alias_targets: bool,
}

/// Read one text (already in memory) and hand each primitive to `sink`, expanding
/// `!command` lines in place.
pub fn read_text(
    text: &str,
    file: &str,
    opts: &ReadOptions,
    sink: &mut dyn FnMut(&PrimitiveRef<'_>) -> Result<(), ParseError>,
) -> Result<(), ParseError> {
    read_text_depth(text, Arc::from(file), opts, 0, sink)
}

fn read_text_depth(
    text: &str,
    file: Arc<str>,
    opts: &ReadOptions,
    depth: usize,
    sink: &mut dyn FnMut(&PrimitiveRef<'_>) -> Result<(), ParseError>,
) -> Result<(), ParseError> {
    let mut reader = Reader::new(text, file).raw_alias_target(opts.getbbox_alias_targets);
    while let Some(item) = reader.next()? {
        match item {
            Item::Primitive => sink(&reader.current())?,
            Item::Comment(_) => {}
            Item::Command(cmd, line) => {
                let loc = Location {
                    file: reader.file().clone(),
                    line,
                };
                match opts.commands {
                    Commands::Run => {}
                    Commands::Skip => continue,
                    Commands::Refuse => {
                        return Err(ParseError::new(
                            loc,
                            None,
                            format!("command \"!{cmd}\" not run (commands disabled)"),
                        ))
                    }
                }
                if depth >= MAX_COMMAND_DEPTH {
                    return Err(ParseError::new(
                        loc,
                        None,
                        format!(
                            "command \"!{cmd}\" nested more than {MAX_COMMAND_DEPTH} deep (does a scene include itself?)"
                        ),
                    ));
                }
                let output = run_command(&cmd, Some(&loc))?;
                read_text_depth(&output, Arc::from(format!("!{cmd}")), opts, depth + 1, sink)?;
            }
        }
    }
    Ok(())
}

/// Run `cmd` with `sh -c` and return its standard output as text.
pub fn run_command(cmd: &str, from: Option<&Location>) -> Result<String, ParseError> {
    run_command_in(cmd, None, from)
}

/// Run `cmd` with `sh -c` in directory `dir` (the current one if None).
pub fn run_command_in(
    cmd: &str,
    dir: Option<&std::path::Path>,
    from: Option<&Location>,
) -> Result<String, ParseError> {
    let err = |message: String| match from {
        Some(loc) => ParseError::new(loc.clone(), None, message),
        None => ParseError::file(&format!("!{cmd}"), message),
    };
    let nested = inherited_depth();
    if nested >= MAX_COMMAND_DEPTH {
        return Err(err(format!(
            "command \"!{cmd}\" nested more than {MAX_COMMAND_DEPTH} deep (does a scene include itself?)"
        )));
    }
    let mut command = Command::new("sh");
    command
        .arg("-c")
        .arg(cmd)
        .env(DEPTH_VAR, (nested + 1).to_string());
    if let Some(d) = dir {
        command.current_dir(d);
    }
    let out = command
        .stdin(Stdio::inherit())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .output()
        .map_err(|e| err(format!("cannot execute \"!{cmd}\": {e}")))?;
    if !out.status.success() {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let status = match out.status.code() {
            Some(c) => format!("exit status {c}"),
            None => "a signal".to_string(),
        };
        let mut msg = format!("command \"!{cmd}\" failed with {status}");
        let stderr = stderr.trim_end();
        if !stderr.is_empty() {
            msg.push_str(": ");
            msg.push_str(stderr);
        }
        return Err(err(msg));
    }
    if !out.stderr.is_empty() {
        let _ = std::io::stderr().write_all(&out.stderr);
    }
    Ok(match String::from_utf8(out.stdout) {
        Ok(s) => s,
        Err(e) => String::from_utf8_lossy(e.as_bytes()).into_owned(),
    })
}

/// Run a scene argument's command `cmd` (the `!cmd` given to oconv, rtrace or rpict) with
/// `sh -c`, as Radiance's `popen`: its stderr goes straight to ours, and its exit status
/// is returned rather than judged (6.0a's readers only warn "bad status from").
/// Returns (standard output, whether the command succeeded).
pub fn run_scene_command(cmd: &str) -> Result<(Vec<u8>, bool), ParseError> {
    let err = |message: String| ParseError::file(&format!("!{cmd}"), message);
    let nested = inherited_depth();
    if nested >= MAX_COMMAND_DEPTH {
        return Err(err(format!(
            "command \"!{cmd}\" nested more than {MAX_COMMAND_DEPTH} deep (does a scene include itself?)"
        )));
    }
    let out = Command::new("sh")
        .arg("-c")
        .arg(cmd)
        .env(DEPTH_VAR, (nested + 1).to_string())
        .stdin(Stdio::inherit())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| err(format!("cannot execute \"!{cmd}\": {e}")))?;
    Ok((out.stdout, out.status.success()))
}

/// The whole content of one input as Radiance names it: `-` is standard input,
/// `!cmd` is a command's output, anything else a file. Returns (name, text).
pub fn input_text(spec: &str) -> Result<(String, String), ParseError> {
    if spec == "-" {
        let mut buf = Vec::new();
        std::io::stdin()
            .read_to_end(&mut buf)
            .map_err(|e| ParseError::file(STDIN_NAME, format!("cannot read: {e}")))?;
        return Ok((STDIN_NAME.to_string(), bytes_to_text(buf)));
    }
    if let Some(cmd) = spec.strip_prefix('!') {
        return Ok((spec.to_string(), run_command(cmd, None)?));
    }
    let buf = std::fs::read(spec)
        .map_err(|e| ParseError::file(spec, format!("cannot open scene file: {e}")))?;
    Ok((spec.to_string(), bytes_to_text(buf)))
}

/// Scene files are ASCII in practice; anything else is kept, invalid UTF-8 replaced.
fn bytes_to_text(buf: Vec<u8>) -> String {
    match String::from_utf8(buf) {
        Ok(s) => s,
        Err(e) => String::from_utf8_lossy(e.as_bytes()).into_owned(),
    }
}

/// Read several inputs in order (`-` = stdin, `!cmd` = command), streaming primitives.
pub fn read_inputs(
    specs: &[String],
    opts: &ReadOptions,
    sink: &mut dyn FnMut(&PrimitiveRef<'_>) -> Result<(), ParseError>,
) -> Result<(), ParseError> {
    for spec in specs {
        let (name, text) = input_text(spec)?;
        read_text(&text, &name, opts, sink)?;
    }
    Ok(())
}
