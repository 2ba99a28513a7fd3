//! Radiance's .cal expression language (calcomp): parse, compile and evaluate.
//!
//! A [`Program`] holds compiled definitions (`x = e;`, constants `x : e;`, functions
//! `f(a, b) = e;`, rcalc's output statements `$1 = e;`) with every name resolved to a symbol
//! index at compile time. It is `Send + Sync`; each thread evaluates through its own
//! [`Evaluator`], which keeps the external values, the input channels and a per-evaluation
//! cache of variable values.
//!
//! ```
//! use rad_expr::{Evaluator, Program};
//! let mut prog = Program::new();
//! prog.load_str("sq(x) = x*x; r = sqrt(sq(Px) + sq(Py));", "example").unwrap();
//! let px = prog.define_external("Px");
//! let py = prog.define_external("Py");
//! let r = prog.var_slot("r").unwrap();
//! let mut ev = Evaluator::new(&prog);
//! ev.set(px, 3.0);
//! ev.set(py, 4.0);
//! assert_eq!(ev.var(r).unwrap(), 5.0);
//! ```
//!
//! Semantics follow Radiance's calexpr.c, caldefn.c and calfunc.c, and where the reference
//! Radiance 6 binaries differ from that source, what they observably do (checked by
//! goldens and by live random cross-checks against the reference rcalc, bit for bit with
//! `-od`): `^` is right associative and binds looser than unary minus (`-2^2` is 4);
//! `if(c, a, b)` takes `a` when `c > 0`; function arguments are evaluated lazily; white
//! space ends a name or a number. A division by zero warns "Division by zero" and gives the
//! divisor; select() out of range warns and gives 0; such an error also makes the enclosing
//! library calls give 0 (calcomp's errno); other domain errors give NaN or infinity silently.
//! The reference is built with `-ffast-math`, and that is reproduced too: NaN compares equal
//! to 0, `max`/`min` resolve ties and NaNs to the later argument, `floor`/`ceil` never give
//! -0, sums start from 0. With constant folding (rcalc, the renderer; [`Program::set_fold_constants`])
//! constant subexpressions are computed while parsing, `x*0` is 0, and chains of sums and
//! products are flattened with their constants combined in the reference's order.
//! Undefined variables and functions are errors at evaluation time naming the symbol;
//! syntax errors name `origin:line:column` and what was expected; endless recursion is an
//! error ([`ErrorKind::Recursion`], naming the recursing definition's `file:line:column`),
//! not a stack overflow.
//!
//! # Ray-context variables
//!
//! The renderer defines these as externals ([`Program::define_external`]) before loading
//! function files, with rtrace's meanings (rayinit.cal, func.c): `Dx Dy Dz` ray direction,
//! `Nx Ny Nz` surface normal, `Px Py Pz` intersection point, `T` distance, `Ts` distance to
//! the first intersection, `Rdot` cosine between ray and normal, `S` scale of the object
//! transform, `Tx Ty Tz` origin of the transform, `Ix Iy Iz`, `Jx Jy Jz`, `Kx Ky Kz` the
//! transform's unit vectors, `Lu Lv` local (u,v) coordinates, and through
//! [`Program::add_ray_library`] the function `arg(n)` (the modifier's real arguments,
//! `arg(0)` their number; values from [`Evaluator::set_real_args`]) plus `erf`, `erfc` and
//! the noise functions `noise3`, `noise3x`, `noise3y`, `noise3z`, `fnoise3`.
//! The derived names of rayinit.cal (`NxP`, `RdotP`, `CrP` ...) come from loading
//! rayinit.cal itself. [`RAY_CONTEXT_VARIABLES`] lists the externals.
//!
//! # File search
//!
//! [`Program::load_file`] looks for relative names on `RAYPATH` (Radiance's default
//! `.:/usr/local/lib/ray` when unset), then in `$RADIANCE_RS_LIB`, then in the workspace's
//! `lib/` folder next to the build (`<exe_dir>/../../lib`), `<exe_dir>/../lib` for an
//! installed tree, and last the source tree's `lib/` as it was at build time; see
//! [`search_path`].

mod builtins;
mod compile;
mod error;
mod eval;
mod noise;
mod parse;
mod program;
pub mod rcalc;
pub use builtins::{rand, Builtin};
pub use error::{ErrorKind, ExprError};
pub use eval::{DomainError, Evaluator, HostFunctions, Warnings};
pub use program::{find_file, search_path, ExprId, FuncId, Program, Slot, VarId, CONTEXT_MARK};
/// C's `atof` as rcalc reads its fields (the workspace's one reader, [`rad_cli::cnum`]).
pub use rad_cli::cnum::atof;

/// The per-ray externals rtrace defines for function files (func.c initfunc), in its
/// channel order `$1..$27`.
pub const RAY_CONTEXT_VARIABLES: &[&str] = &[
    "Dx", "Dy", "Dz", "Nx", "Ny", "Nz", "Px", "Py", "Pz", "T", "Rdot", "S", "Tx", "Ty", "Tz", "Ix",
    "Iy", "Iz", "Jx", "Jy", "Jz", "Kx", "Ky", "Kz", "Ts", "Lu", "Lv",
];

#[cfg(test)]
mod tests;
