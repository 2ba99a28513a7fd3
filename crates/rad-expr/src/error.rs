//! Errors of parsing and evaluating .cal expressions, worded for the person at the terminal.

use std::fmt;

/// An error from loading or evaluating calcomp expressions.
///
/// Boxed so that `Result<f64, ExprError>` stays two words wide in the evaluator's hot path.
#[derive(Debug, Clone, PartialEq)]
pub struct ExprError(Box<ErrorKind>);

/// What went wrong.
#[derive(Debug, Clone, PartialEq)]
pub enum ErrorKind {
    /// A syntax error at `origin:line:column` (1-based), with the offending source line.
    Syntax {
        origin: String,
        line: usize,
        column: usize,
        message: String,
        source_line: String,
    },
    /// A file that cannot be found on the search path or cannot be read.
    File { name: String, message: String },
    /// A variable evaluated without a definition (Radiance: `x: undefined variable`).
    UndefinedVariable(String),
    /// A function called without a definition (Radiance: `f(): undefined function`).
    UndefinedFunction(String),
    /// A function asked for an argument its caller did not give (`f(): too few arguments`).
    TooFewArguments(String),
    /// A host function called with more arguments than a host function takes.
    TooManyArguments(String),
    /// A function parameter used as a function was given a value, not a function name.
    NotAFunction(String),
    /// Evaluation nested deeper than the evaluator's limit (endless recursion); `at` is
    /// where the recursing definition was read ("file:line:column", empty if unknown).
    Recursion {
        name: String,
        depth: u32,
        at: String,
    },
    /// `$n` was evaluated where there is no input record (rcalc -n; Radiance: `no column input`).
    NoColumnInput,
    /// `$0` or a negative channel read as input (Radiance: `illegal channel number`).
    IllegalChannel(i64),
    /// select() asked for an argument index beyond C's int (calcomp: "Bad call to argument!").
    BadArgumentCall,
    /// An external (a ray variable) read while folding a constant expression.
    ExternalInConstant(String),
    /// `arg(n)` beyond the modifier's real arguments (rtrace: `missing real argument n`).
    MissingRealArgument(i64),
}

impl ExprError {
    pub fn new(kind: ErrorKind) -> Self {
        ExprError(Box::new(kind))
    }
    pub fn kind(&self) -> &ErrorKind {
        &self.0
    }
    pub(crate) fn file(name: &str, message: impl fmt::Display) -> Self {
        ExprError::new(ErrorKind::File {
            name: name.to_string(),
            message: message.to_string(),
        })
    }
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &*self.0 {
            ErrorKind::Syntax {
                origin,
                line,
                column,
                message,
                source_line,
            } => {
                write!(f, "{origin}:{line}:{column}: {message}")?;
                if !source_line.is_empty() {
                    // The source line and a caret under the column, as calcomp's syntax() shows it.
                    let pad: String = source_line
                        .chars()
                        .take(column.saturating_sub(1))
                        .map(|c| if c == '\t' { '\t' } else { ' ' })
                        .collect();
                    write!(f, "\n{source_line}\n{pad}^ {message}")?;
                }
                Ok(())
            }
            ErrorKind::File { name, message } => write!(f, "{name}: {message}"),
            ErrorKind::UndefinedVariable(n) => write!(f, "{n}: undefined variable"),
            ErrorKind::UndefinedFunction(n) => write!(f, "{n}(): undefined function"),
            ErrorKind::TooFewArguments(n) => write!(f, "{n}(): too few arguments"),
            ErrorKind::TooManyArguments(n) => write!(f, "{n}(): too many arguments"),
            ErrorKind::NotAFunction(n) => write!(f, "{n}(): argument not a function"),
            ErrorKind::Recursion { name, depth, at } => {
                if !at.is_empty() {
                    write!(f, "{at}: ")?;
                }
                write!(
                    f,
                    "{name}: recursion deeper than {depth} levels (endless recursion?)"
                )
            }
            ErrorKind::NoColumnInput => write!(f, "no column input"),
            ErrorKind::IllegalChannel(n) => write!(f, "illegal channel number {n}"),
            ErrorKind::BadArgumentCall => write!(f, "Bad call to argument!"),
            ErrorKind::ExternalInConstant(n) => {
                write!(f, "{n}: ray parameter used in constant expression")
            }
            ErrorKind::MissingRealArgument(n) => write!(f, "missing real argument {n}"),
        }
    }
}

impl std::error::Error for ExprError {}
