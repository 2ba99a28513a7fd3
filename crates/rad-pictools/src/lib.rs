//! Radiance's picture filters and summing tool as drop-ins: [`pcomb`] (combine pictures
//! through .cal expressions), [`pfilt`] (anti-alias, resize and expose), [`total`] (sum up columns), and the shared reading of input pictures ([`input`]) with
//! their header lines as Radiance's tools echo them.
//!
//! Each binary is a thin `main` over [`pcomb::run`] and its siblings, which take the
//! command line and write to the given output, and return a [`ToolError`] carrying
//! Radiance's message and exit status.

pub mod input;
pub mod lamps;
pub mod pcomb;
pub mod pfilt;
pub mod total;

use std::fmt;

/// A failure to report as Radiance's tool would: the whole message (Radiance's tools
/// print these without the `fatal -` tag), and the exit status.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ToolError {
    pub message: String,
    pub status: u8,
}

impl ToolError {
    /// A message printed as is (with a newline) and exit status 1.
    pub fn new(message: impl Into<String>) -> Self {
        ToolError {
            message: message.into(),
            status: 1,
        }
    }
}

impl fmt::Display for ToolError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ToolError {}

/// Run a tool body: print its error on stderr as is and exit with its status.
pub fn main_with(body: impl FnOnce() -> Result<(), ToolError>) -> std::process::ExitCode {
    match body() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            use std::io::Write;
            let mut err = std::io::stderr().lock();
            // an empty message: the tool has printed its warnings and only exits non-zero
            if !e.message.is_empty() {
                let _ = err.write_all(e.message.as_bytes());
                if !e.message.ends_with('\n') {
                    let _ = err.write_all(b"\n");
                }
            }
            std::process::ExitCode::from(e.status)
        }
    }
}
