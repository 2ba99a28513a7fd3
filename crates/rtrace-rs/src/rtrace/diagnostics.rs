//! Where rtrace's and rpict's messages go: warnings on or off (-w), and the error file
//! (-e) that takes over the standard error, as Radiance's error() and freopen do.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

static WARNINGS: AtomicBool = AtomicBool::new(true);

/// Turn warning messages on or off (rtrace/rpict -w).
pub fn set_warnings(on: bool) {
    WARNINGS.store(on, Ordering::Relaxed);
}

/// Whether warnings print.
pub fn warnings() -> bool {
    WARNINGS.load(Ordering::Relaxed)
}

/// `progname: warning - message`, unless -w turned warnings off.
pub fn warning(message: impl std::fmt::Display) {
    if warnings() {
        rad_cli::warning(message);
    }
}

/// A command-line word as Radiance's fputword writes it: quoted when it holds white
/// space or an inner quote character (single quotes around an inner double quote,
/// double quotes otherwise).
fn word(w: &str) -> String {
    let b = w.as_bytes();
    let mut space = false;
    let mut quote = None;
    for (i, &c) in b.iter().enumerate() {
        let inner = i > 0 && i + 1 < b.len();
        if c.is_ascii_whitespace() {
            space = true;
        } else if inner && c == b'"' {
            quote = Some('\'');
        } else if inner && c == b'\'' {
            quote = Some('"');
        }
    }
    if space || quote.is_some() {
        let q = quote.unwrap_or('"');
        format!("{q}{w}{q}")
    } else {
        w.to_string()
    }
}

#[cfg(unix)]
extern "C" {
    fn dup2(oldfd: i32, newfd: i32) -> i32;
}

/// -e: append the standard error to `path` from now on (Radiance's
/// `freopen(errfile, "a", stderr)`), after the banner Radiance writes there first:
/// a line of stars, then `*** PID` and the command line, then an empty line.
pub fn redirect_stderr(path: &str, argv: &[String]) -> Result<(), String> {
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(|e| format!("cannot open error file \"{path}\": {e}"))?;
    let args: Vec<String> = argv.iter().map(|a| word(a)).collect();
    write!(
        f,
        "**************\n*** PID {:5}: {}\n\n",
        std::process::id(),
        args.join(" ")
    )
    .map_err(|e| format!("cannot write error file \"{path}\": {e}"))?;
    #[cfg(unix)]
    {
        use std::os::fd::AsRawFd;
        let _ = std::io::stderr().flush();
        // SAFETY: dup2 on two valid descriptors (the open file and the standard error);
        // the file's own descriptor closes when `f` drops, the duplicate stays.
        if unsafe { dup2(f.as_raw_fd(), 2) } < 0 {
            return Err(format!("cannot redirect errors to \"{path}\""));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn command_words_are_quoted_as_fputword_does() {
        assert_eq!(word("-ab"), "-ab");
        assert_eq!(word("a b"), "\"a b\"");
        assert_eq!(word("say \"x\" now"), "'say \"x\" now'");
        assert_eq!(word("it's"), "\"it's\"");
        assert_eq!(word("\"x\""), "\"x\"");
    }
}
