//! Radiance .rad scene syntax: primitives, modifiers, aliases, inline commands, typed
//! validation.
//!
//! Reads scene text exactly as Radiance's `readobj` does (see [`scan`] for the rules and
//! the few deliberate differences), expands `!command` lines through `sh -c`, and checks
//! each supported type's arguments into a [`Typed`] value with errors naming the file
//! and line.
//!
//! ```
//! let scene = "void plastic gray 0 0 5 .5 .5 .5 0 0\n\
//!              gray sphere ball 0 0 4  0 0 0 1\n";
//! let prims = rad_parse::parse_str(scene, "demo.rad").unwrap();
//! assert_eq!(prims[1].modifier, "gray");
//! assert_eq!(prims[1].loc.line, 2);
//! match prims[1].typed().unwrap() {
//!     rad_parse::Typed::Sphere { radius, .. } => assert_eq!(radius, 1.0),
//!     _ => unreachable!(),
//! }
//! ```
//!
//! For large scenes, [`for_each_primitive`] streams borrowed primitives without building
//! owned ones (what `getbbox` and `xform` use). [`link_modifiers`] resolves modifiers
//! and aliases as `readobj` does; [`bbox`] and [`xform`] are the libraries behind the
//! two binaries.
//!
//! Where this differs from the reference Radiance 6.0a, on purpose:
//! - a `!command` that exits non-zero is an error naming file and line, with its stderr
//!   (Radiance only warns "bad status" and goes on with whatever it printed);
//! - an unterminated quote is an error (Radiance takes the rest of the file as the word);
//! - words are not cut at 511 characters (Radiance `MAXSTR`);
//! - `!command` nesting stops at 32 levels, also across processes (Radiance recurses
//!   until it runs out of processes or stack); `-i` counts above 10^6 are refused.
//!
//! Error texts are `file:line[:column]: ...` rather than Radiance's `(file): ...`.

pub mod bbox;
pub mod error;
pub mod genbox;
pub mod load;
pub mod otype;
pub mod quote;
pub mod scan;
pub mod scene;
pub mod tmesh;
pub mod transform;
pub mod typed;
pub mod xform;

use std::sync::Arc;

pub use error::{Location, ParseError};
pub use load::{Commands, ReadOptions};
pub use otype::ObjType;
pub use scan::PrimitiveRef;
pub use scene::link_modifiers;
pub use transform::{FullTransform, Transform};
pub use typed::{FuncFile, TextFrame, TextSource, Typed};

/// The modifier name meaning "no modifier".
pub const VOID: &str = "void";
/// Radiance's `inherit` modifier of `inherit alias new old`.
pub const INHERIT: &str = "inherit";

/// One primitive or modifier as written in the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Primitive {
    pub modifier: String,
    /// The type name (`polygon`, `plastic` ...), always one of [`ObjType`]'s names.
    pub kind: String,
    pub name: String,
    /// String arguments; for `alias`, the one referenced modifier.
    pub sargs: Vec<String>,
    /// Integer arguments (always empty: Radiance reads none).
    pub iargs: Vec<i64>,
    pub rargs: Vec<f64>,
    pub loc: Location,
}

impl PrimitiveRef<'_> {
    /// An owned copy.
    pub fn to_owned_primitive(&self) -> Primitive {
        Primitive {
            modifier: self.modifier.to_string(),
            kind: self.kind.name().to_string(),
            name: self.name.to_string(),
            sargs: self.sargs.iter().map(|s| s.to_string()).collect(),
            iargs: self.iargs.to_vec(),
            rargs: self.rargs.to_vec(),
            loc: Location {
                file: self.file.clone(),
                line: self.line,
            },
        }
    }
}

/// Parse scene text (running its `!command` lines); `file` names it in locations.
pub fn parse_str(text: &str, file: &str) -> Result<Vec<Primitive>, ParseError> {
    let mut out = Vec::new();
    load::read_text(text, file, &ReadOptions::default(), &mut |p| {
        out.push(p.to_owned_primitive());
        Ok(())
    })?;
    Ok(out)
}

/// Read scene inputs in order as Radiance tools do: `-` is standard input, `!cmd` a
/// command's output, anything else a file; `!command` lines inside are run.
pub fn load_files(paths: &[String]) -> Result<Vec<Primitive>, ParseError> {
    let mut out = Vec::new();
    load::read_inputs(paths, &ReadOptions::default(), &mut |p| {
        out.push(p.to_owned_primitive());
        Ok(())
    })?;
    Ok(out)
}

/// Stream the primitives of text without building owned copies.
pub fn for_each_primitive(
    text: &str,
    file: &str,
    sink: &mut dyn FnMut(&PrimitiveRef<'_>) -> Result<(), ParseError>,
) -> Result<(), ParseError> {
    load::read_text(text, file, &ReadOptions::default(), sink)
}

/// The location type's file as a shared string (for building locations by hand).
pub fn file_name(name: &str) -> Arc<str> {
    Arc::from(name)
}
