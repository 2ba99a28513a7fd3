//! The library functions of calcomp (calfunc.c), of rcalc (`in`) and of the renderer's
//! function files (rtrace's func.c: `arg`, `erf`, `erfc`).
//!
//! Arguments are evaluated lazily, as calcomp does: `if(c, a, b)` evaluates only one branch,
//! which is what lets recursive .cal functions terminate.

/// A library function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Builtin {
    Acos,
    Asin,
    Atan,
    Atan2,
    Ceil,
    Cos,
    Exp,
    Floor,
    If,
    Log,
    Log10,
    Max,
    Min,
    Rand,
    Select,
    Sin,
    Sqrt,
    Tan,
    /// rcalc's `in(n)`: input column n; `in(0)` is the number of columns.
    In,
    /// The renderer's `arg(n)`: the modifier's n-th real argument; `arg(0)` is their count.
    Arg,
    Erf,
    Erfc,
    /// The renderer's noise functions (noise3.c).
    Noise3,
    Noise3x,
    Noise3y,
    Noise3z,
    Fnoise3,
    /// A function the host program supplies (pcomb's `ri(n, dx, dy)` ...): its index in
    /// [`crate::Program::define_host_function`]'s order, evaluated through
    /// [`crate::HostFunctions`].
    Host(u16),
}

extern "C" {
    // The C library's error functions (glibc libm, already linked by std on Unix), so the
    // values are those rtrace computes.
    #[link_name = "erf"]
    fn c_erf(x: f64) -> f64;
    #[link_name = "erfc"]
    fn c_erfc(x: f64) -> f64;
}

pub(crate) fn erf(x: f64) -> f64 {
    // SAFETY: erf is a pure function of one double in the C math library.
    unsafe { c_erf(x) }
}

pub(crate) fn erfc(x: f64) -> f64 {
    // SAFETY: as above.
    unsafe { c_erfc(x) }
}

impl Builtin {
    /// calcomp's own library (calfunc.c), present in every program.
    pub const STANDARD: &'static [Builtin] = &[
        Builtin::Acos,
        Builtin::Asin,
        Builtin::Atan,
        Builtin::Atan2,
        Builtin::Ceil,
        Builtin::Cos,
        Builtin::Exp,
        Builtin::Floor,
        Builtin::If,
        Builtin::Log,
        Builtin::Log10,
        Builtin::Max,
        Builtin::Min,
        Builtin::Rand,
        Builtin::Select,
        Builtin::Sin,
        Builtin::Sqrt,
        Builtin::Tan,
    ];

    /// What rtrace's initfunc adds for function files.
    pub const RAY: &'static [Builtin] = &[
        Builtin::Arg,
        Builtin::Erf,
        Builtin::Erfc,
        Builtin::Noise3,
        Builtin::Noise3x,
        Builtin::Noise3y,
        Builtin::Noise3z,
        Builtin::Fnoise3,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Builtin::Acos => "acos",
            Builtin::Asin => "asin",
            Builtin::Atan => "atan",
            Builtin::Atan2 => "atan2",
            Builtin::Ceil => "ceil",
            Builtin::Cos => "cos",
            Builtin::Exp => "exp",
            Builtin::Floor => "floor",
            Builtin::If => "if",
            Builtin::Log => "log",
            Builtin::Log10 => "log10",
            Builtin::Max => "max",
            Builtin::Min => "min",
            Builtin::Rand => "rand",
            Builtin::Select => "select",
            Builtin::Sin => "sin",
            Builtin::Sqrt => "sqrt",
            Builtin::Tan => "tan",
            Builtin::In => "in",
            Builtin::Arg => "arg",
            Builtin::Erf => "erf",
            Builtin::Erfc => "erfc",
            Builtin::Noise3 => "noise3",
            Builtin::Noise3x => "noise3x",
            Builtin::Noise3y => "noise3y",
            Builtin::Noise3z => "noise3z",
            Builtin::Fnoise3 => "fnoise3",
            Builtin::Host(_) => "host function",
        }
    }

    /// Whether calcomp marks it constant (':'), so calls with constant arguments are folded:
    /// all but rcalc's `in`, the renderer's `arg` and host functions (whose values the
    /// host gives only while evaluating).
    pub fn is_constant(self) -> bool {
        !matches!(self, Builtin::In | Builtin::Arg | Builtin::Host(_))
    }

    /// A function of one value, if this is one.
    pub(crate) fn unary(self) -> Option<fn(f64) -> f64> {
        Some(match self {
            Builtin::Acos => acos,
            Builtin::Asin => asin,
            Builtin::Atan => f64::atan,
            Builtin::Ceil => ceil,
            Builtin::Cos => f64::cos,
            Builtin::Exp => f64::exp,
            Builtin::Floor => floor,
            Builtin::Log => f64::ln,
            Builtin::Log10 => log10,
            Builtin::Rand => rand,
            Builtin::Sin => f64::sin,
            Builtin::Sqrt => f64::sqrt,
            Builtin::Tan => f64::tan,
            Builtin::Erf => erf,
            Builtin::Erfc => erfc,
            _ => return None,
        })
    }
}

// Radiance 6's binaries are built with -ffast-math, so rcalc calls glibc's __acos_finite,
// __asin_finite and __log10_finite: outside their domain these give the x86 default NaN,
// which has the sign bit set (printed "-nan"), where the ordinary wrappers give "nan".
fn acos(x: f64) -> f64 {
    if x.abs() > 1.0 {
        -f64::NAN
    } else {
        x.acos()
    }
}

fn asin(x: f64) -> f64 {
    if x.abs() > 1.0 {
        -f64::NAN
    } else {
        x.asin()
    }
}

// The -ffast-math build also inlines floor and ceil through an integer conversion, which
// drops the sign of a zero result: rcalc's ceil(-0.3) is 0, not -0.
fn floor(x: f64) -> f64 {
    let f = x.floor();
    if f == 0.0 {
        0.0
    } else {
        f
    }
}

fn ceil(x: f64) -> f64 {
    let c = x.ceil();
    if c == 0.0 {
        0.0
    } else {
        c
    }
}

fn log10(x: f64) -> f64 {
    if x < 0.0 {
        -f64::NAN
    } else {
        x.log10()
    }
}

/// calcomp's `rand(x)`: a hash of x into [0, 1), the same for the same x.
// calfunc.c l_rand uses truncated values of e and pi/4; the exact constants would change
// the hash.
#[allow(clippy::approx_constant)]
pub fn rand(x: f64) -> f64 {
    let mut x = x;
    x *= 1.0 / (1.0 + x * x) + 2.71828182845904;
    x += 0.785398163397447 - x.floor();
    x = 1e5 / x;
    x - x.floor()
}
