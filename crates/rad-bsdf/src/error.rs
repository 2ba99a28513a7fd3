//! The BSDF library's errors: a class (bsdf.c's SDError, whose English names 6.0a prints)
//! and a detail naming the file and what was wrong, printed as 6.0a prints them.

/// The class of a BSDF error (bsdf.h's SDError).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    Memory,
    File,
    Format,
    Argument,
    Data,
    Support,
    Internal,
}

impl ErrorKind {
    /// The English name 6.0a prints before the detail (bsdf.c's SDerrorEnglish).
    pub fn english(self) -> &'static str {
        match self {
            ErrorKind::Memory => "Memory error",
            ErrorKind::File => "File input/output error",
            ErrorKind::Format => "File format error",
            ErrorKind::Argument => "Illegal argument",
            ErrorKind::Data => "Invalid data",
            ErrorKind::Support => "Unsupported feature",
            ErrorKind::Internal => "Internal program error",
        }
    }
}

/// A BSDF file that could not be read or used: `Display` gives 6.0a's message
/// ("File format error: BSDF "name": missing IncidentDataStructure").
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}{}{}", kind.english(), if detail.is_empty() { "" } else { ": " }, detail)]
pub struct BsdfError {
    pub kind: ErrorKind,
    pub detail: String,
}

impl BsdfError {
    pub fn new(kind: ErrorKind, detail: impl Into<String>) -> BsdfError {
        BsdfError {
            kind,
            detail: detail.into(),
        }
    }
    pub fn format(detail: impl Into<String>) -> BsdfError {
        BsdfError::new(ErrorKind::Format, detail)
    }
}
