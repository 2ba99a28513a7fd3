//! What every binary of the workspace shares: Radiance-style error reporting
//! (`progname: fatal - message`, exit status 1) and a cursor over Radiance-style
//! command lines (`-vp x y z`, `-ab 2`, `+s`, `-vta`), which clap cannot express; and
//! [`cfmt`], C printf's number conversions as glibc prints them, which every tool's
//! output repeats; and [`cnum`], C's number reading (`atof`, `strtod`, `atoi`, `strtol`)
//! as glibc reads them, with Radiance's `isflt`/`isint` word tests.
//!
//! ```
//! let mut args = rad_cli::Args::new(["-ab", "2", "scene.oct"].map(String::from).to_vec());
//! assert_eq!(args.next_flag().as_deref(), Some("-ab"));
//! assert_eq!(args.int("-ab").unwrap(), 2);
//! ```

use std::fmt;
use std::process::ExitCode;

pub mod cfmt;
pub mod cnum;
pub mod expandarg;
pub mod rand48;

/// The name the binary was invoked with, without its directory, as Radiance prints it.
pub fn progname() -> String {
    std::env::args()
        .next()
        .map(|a| {
            std::path::Path::new(&a)
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or(a)
        })
        .unwrap_or_else(|| "radiance".to_string())
}

/// Print `progname: fatal - message` on stderr and return the failure exit code,
/// the way Radiance's `error(USER, ...)` reports.
pub fn fatal(message: impl fmt::Display) -> ExitCode {
    eprintln!("{}: fatal - {}", progname(), message);
    ExitCode::from(1)
}

/// Print `progname: warning - message` on stderr, as Radiance's `error(WARNING, ...)`.
pub fn warning(message: impl fmt::Display) {
    eprintln!("{}: warning - {}", progname(), message);
}

/// Run a binary's body and turn an error into Radiance's fatal message and exit code.
pub fn run<E: fmt::Display>(body: impl FnOnce() -> Result<(), E>) -> ExitCode {
    match body() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fatal(e),
    }
}

/// A command-line error, worded the way Radiance's tools word them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ArgError {
    /// An option needs a value that is not there.
    Missing { option: String, what: &'static str },
    /// An option's value does not parse.
    Bad {
        option: String,
        value: String,
        what: &'static str,
    },
    /// An option the tool does not know.
    Unknown(String),
}

impl fmt::Display for ArgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ArgError::Missing { option, what } => write!(f, "missing {what} after {option}"),
            ArgError::Bad {
                option,
                value,
                what,
            } => {
                write!(f, "bad {what} \"{value}\" for {option}")
            }
            ArgError::Unknown(o) => write!(f, "bad option \"{o}\""),
        }
    }
}

impl std::error::Error for ArgError {}

/// A cursor over the arguments of a Radiance-style command line.
#[derive(Debug, Clone)]
pub struct Args {
    items: Vec<String>,
    pos: usize,
}

impl Args {
    pub fn new(items: Vec<String>) -> Self {
        Args { items, pos: 0 }
    }

    /// The process's arguments, without the program name.
    pub fn from_env() -> Self {
        Args::new(std::env::args().skip(1).collect())
    }

    /// The next argument if it looks like an option (`-x` or `+x`, but not a negative
    /// number and not a lone `-`, which Radiance tools read as stdin); consumes it.
    pub fn next_flag(&mut self) -> Option<String> {
        let a = self.items.get(self.pos)?;
        if is_flag(a) {
            self.pos += 1;
            Some(a.clone())
        } else {
            None
        }
    }

    /// Look at the next argument without consuming it.
    pub fn peek(&self) -> Option<&str> {
        self.items.get(self.pos).map(String::as_str)
    }

    /// Consume the next argument, whatever it is.
    pub fn value(&mut self, option: &str, what: &'static str) -> Result<String, ArgError> {
        match self.items.get(self.pos) {
            Some(v) => {
                self.pos += 1;
                Ok(v.clone())
            }
            None => Err(ArgError::Missing {
                option: option.to_string(),
                what,
            }),
        }
    }

    /// Consume the next argument as a real number (Radiance's `atof` accepts more, but a
    /// value that is not a number is refused here rather than silently read as 0).
    pub fn real(&mut self, option: &str) -> Result<f64, ArgError> {
        let v = self.value(option, "real value")?;
        v.parse::<f64>().map_err(|_| ArgError::Bad {
            option: option.to_string(),
            value: v,
            what: "real value",
        })
    }

    /// Consume the next argument as an integer.
    pub fn int(&mut self, option: &str) -> Result<i64, ArgError> {
        let v = self.value(option, "integer value")?;
        v.parse::<i64>().map_err(|_| ArgError::Bad {
            option: option.to_string(),
            value: v,
            what: "integer value",
        })
    }

    /// Consume three reals (a point or a direction).
    pub fn vec3(&mut self, option: &str) -> Result<[f64; 3], ArgError> {
        Ok([self.real(option)?, self.real(option)?, self.real(option)?])
    }

    /// Everything not consumed yet.
    pub fn rest(&mut self) -> Vec<String> {
        let r = self.items[self.pos..].to_vec();
        self.pos = self.items.len();
        r
    }

    /// Step back one argument (to let another parser, e.g. the view options, read it).
    pub fn unread(&mut self) {
        self.pos = self.pos.saturating_sub(1);
    }

    pub fn is_empty(&self) -> bool {
        self.pos >= self.items.len()
    }
}

/// Whether an argument is an option: starts with `-` or `+` followed by a letter.
pub fn is_flag(a: &str) -> bool {
    let mut c = a.chars();
    matches!(c.next(), Some('-') | Some('+')) && c.next().is_some_and(|ch| ch.is_ascii_alphabetic())
}

/// Apply a Radiance boolean switch such as `-I`, `-I+`, `-I-`, `-Iy`, `-I0` to `current`:
/// the bare option toggles, a suffix sets (the `check_bool` rule of rtrace/rpict).
/// `option_len` is the length of the option name (`-I` is 2, `-dv` is 3). `None` if the
/// suffix is not one Radiance accepts.
pub fn bool_switch(arg: &str, option_len: usize, current: bool) -> Option<bool> {
    match arg.as_bytes().get(option_len) {
        None => Some(!current),
        Some(b'y' | b'Y' | b't' | b'T' | b'+' | b'1') if arg.len() == option_len + 1 => Some(true),
        Some(b'n' | b'N' | b'f' | b'F' | b'-' | b'0') if arg.len() == option_len + 1 => Some(false),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_numbers_are_values_not_flags() {
        assert!(!is_flag("-1.5"));
        assert!(!is_flag("-"));
        assert!(is_flag("-vta"));
        assert!(is_flag("+s"));
    }

    #[test]
    fn missing_value_names_the_option() {
        let mut a = Args::new(vec!["-ab".into()]);
        a.next_flag();
        let e = a.int("-ab").unwrap_err();
        assert_eq!(e.to_string(), "missing integer value after -ab");
    }

    #[test]
    fn bool_switch_toggles_bare_and_sets_with_suffix() {
        assert_eq!(bool_switch("-I", 2, false), Some(true));
        assert_eq!(bool_switch("-I", 2, true), Some(false));
        assert_eq!(bool_switch("-I+", 2, false), Some(true));
        assert_eq!(bool_switch("-dv-", 3, true), Some(false));
        assert_eq!(bool_switch("-Ix", 2, true), None);
    }
}
