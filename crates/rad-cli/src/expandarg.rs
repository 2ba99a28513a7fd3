//! Command-line argument expansion as Radiance 6.0a's `expandarg` (src/common/expandarg.c,
//! wordfile.c): an argument `@file` is replaced by the words of that file, `$VARIABLE` by
//! the words of that environment variable, at the positions where a tool calls it (rtrace
//! and rpict: each option position and the first argument after the options).
//!
//! Words are split at C white space (space, tab, newline, vertical tab, form feed, carriage
//! return) with no quoting and no comments, as `wordstring` splits them. A word that comes
//! out of a file and again begins with `@` or `$` is expanded in turn when the tool reaches
//! it. Where 6.0a would loop forever (a file that names itself, directly or through other
//! files), this stops with a message.
//!
//! ```
//! let mut argv = vec!["rtrace".to_string(), "$NO_SUCH_VARIABLE_HERE".to_string()];
//! let mut exp = rad_cli::expandarg::Expander::new(argv.len());
//! let e = exp.expand_at(&mut argv, 1).unwrap_err();
//! assert_eq!(e.to_string(), "cannot expand '$NO_SUCH_VARIABLE_HERE': No such file or directory");
//! ```

use std::fmt;
use std::path::PathBuf;

/// Why an argument could not be expanded; displays as 6.0a's rtrace/rpict message
/// (`cannot expand '@file': No such file or directory`, printed as a system error).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExpandError {
    /// The argument as given (`@render.opt`, `$OPTS`).
    pub word: String,
    /// The reason, as the C library words it or as this project words a loop.
    pub reason: String,
}

impl fmt::Display for ExpandError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot expand '{}': {}", self.word, self.reason)
    }
}

impl std::error::Error for ExpandError {}

/// Expands arguments of one command line in place, remembering for each word the option
/// files it came from (so that a file that names itself is caught).
#[derive(Debug, Clone, Default)]
pub struct Expander {
    /// For each argument, the option files (canonical paths) it was read from, outermost
    /// first; empty for the words typed on the command line.
    origins: Vec<Vec<PathBuf>>,
}

/// C's `isspace` in the C locale, which `wordstring` uses.
fn is_c_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

/// Split text into words at C white space (Radiance's `wordstring`).
pub fn split_words(text: &[u8]) -> Vec<String> {
    text.split(|&b| is_c_space(b))
        .filter(|w| !w.is_empty())
        .map(|w| String::from_utf8_lossy(w).into_owned())
        .collect()
}

/// The C library's wording of an I/O error, as `perror` prints it.
pub fn c_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "No such file or directory".to_string(),
        std::io::ErrorKind::PermissionDenied => "Permission denied".to_string(),
        _ => {
            let s = e.to_string();
            // Rust appends " (os error N)" to the C text.
            s.split(" (os error").next().unwrap_or(&s).to_string()
        }
    }
}

impl Expander {
    /// An expander for a command line of `argc` words (the program name included or not,
    /// as long as the indices given later match).
    pub fn new(argc: usize) -> Self {
        Expander {
            origins: vec![Vec::new(); argc],
        }
    }

    /// Expand `argv[i]` while it begins with `@` or `$` (6.0a's
    /// `while ((rval = expandarg(&argc, &argv, i)) > 0)`). Afterwards `argv[i]` is a plain
    /// word, or `i` is past the end (an expansion to nothing).
    pub fn expand_at(&mut self, argv: &mut Vec<String>, i: usize) -> Result<(), ExpandError> {
        if self.origins.len() < argv.len() {
            self.origins.resize(argv.len(), Vec::new());
        }
        while let Some(word) = argv.get(i) {
            let (words, chain) = if let Some(name) = word.strip_prefix('@') {
                let fail = |reason: String| ExpandError {
                    word: word.clone(),
                    reason,
                };
                if name.is_empty() {
                    return Err(fail("No such file or directory".into()));
                }
                let data = std::fs::read(name).map_err(|e| fail(c_reason(&e)))?;
                let key = std::fs::canonicalize(name).unwrap_or_else(|_| PathBuf::from(name));
                // 6.0a expands such a file forever; stop instead.
                if self.origins[i].contains(&key) {
                    return Err(fail(format!("option file \"{name}\" names itself")));
                }
                let mut chain = self.origins[i].clone();
                chain.push(key);
                (split_words(&data), chain)
            } else if let Some(var) = word.strip_prefix('$') {
                // 6.0a's message here is its leftover errno, which reads the same.
                let value = std::env::var_os(var).ok_or_else(|| ExpandError {
                    word: word.clone(),
                    reason: "No such file or directory".into(),
                })?;
                (
                    split_words(value.as_encoded_bytes()),
                    self.origins[i].clone(),
                )
            } else {
                return Ok(());
            };
            let n = words.len();
            argv.splice(i..i + 1, words);
            self.origins.splice(i..i + 1, std::iter::repeat_n(chain, n));
        }
        Ok(())
    }
}

/// Print `progname: system - message` and exit with status 2, as Radiance's
/// `error(SYSTEM, ...)` does (rtrace and rpict report a failed expansion so).
pub fn exit_system(message: impl fmt::Display) -> ! {
    eprintln!("{}: system - {}", crate::progname(), message);
    std::process::exit(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str, text: &str) -> String {
        let dir = std::env::temp_dir().join(format!("rad-cli-expandarg-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_string_lossy().into_owned()
    }

    fn argv(words: &[&str]) -> Vec<String> {
        words.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn option_file_words_split_at_white_space_without_quoting_or_comments() {
        let f = tmp("a.opt", "-u+\n-st .02\t\"-ss 32\" # not a comment\r\n");
        let mut v = argv(&["rpict", &format!("@{f}"), "x.oct"]);
        Expander::new(v.len()).expand_at(&mut v, 1).unwrap();
        assert_eq!(
            v,
            argv(&[
                "rpict", "-u+", "-st", ".02", "\"-ss", "32\"", "#", "not", "a", "comment", "x.oct"
            ])
        );
    }

    #[test]
    fn nested_file_is_expanded_and_empty_file_removes_the_word() {
        let inner = tmp("inner.opt", "-ab 2");
        let outer = tmp("outer.opt", &format!("@{inner} -aa .1"));
        let empty = tmp("empty.opt", " \n");
        let mut v = argv(&[
            "rtrace",
            &format!("@{outer}"),
            &format!("@{empty}"),
            "x.oct",
        ]);
        let mut e = Expander::new(v.len());
        e.expand_at(&mut v, 1).unwrap();
        assert_eq!(v[1..5], argv(&["-ab", "2", "-aa", ".1"]));
        e.expand_at(&mut v, 5).unwrap();
        assert_eq!(v[5..], argv(&["x.oct"]));
    }

    #[test]
    fn file_naming_itself_stops_with_a_message() {
        let dir = std::env::temp_dir().join(format!("rad-cli-expandarg-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("self.opt");
        std::fs::write(&p, format!("-ab 1 @{}", p.display())).unwrap();
        let mut v = argv(&["rtrace", &format!("@{}", p.display())]);
        let mut e = Expander::new(v.len());
        e.expand_at(&mut v, 1).unwrap();
        let err = e.expand_at(&mut v, 3).unwrap_err();
        assert!(err.to_string().contains("names itself"), "{err}");
        // directly: a file whose first word is itself
        let q = dir.join("selfdirect.opt");
        std::fs::write(&q, format!("@{}", q.display())).unwrap();
        let mut v = argv(&["rtrace", &format!("@{}", q.display())]);
        assert!(Expander::new(2).expand_at(&mut v, 1).is_err());
    }

    #[test]
    fn missing_file_and_variable_read_as_6_0a_words_them() {
        let mut v = argv(&["rtrace", "@/no/such/file.opt"]);
        let e = Expander::new(2).expand_at(&mut v, 1).unwrap_err();
        assert_eq!(
            e.to_string(),
            "cannot expand '@/no/such/file.opt': No such file or directory"
        );
    }

    #[test]
    fn plain_word_is_left_alone() {
        let mut v = argv(&["rtrace", "-ab", "x@y"]);
        Expander::new(3).expand_at(&mut v, 2).unwrap();
        assert_eq!(v, argv(&["rtrace", "-ab", "x@y"]));
    }
}
