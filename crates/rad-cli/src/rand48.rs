//! The C library's 48-bit linear congruential generator (`drand48`, `lrand48`,
//! `srand48`) as glibc computes it, for tools whose random numbers must equal
//! Radiance's: on Linux Radiance's `frandom()` is `drand48()` and `random()` is
//! `lrand48()`, unseeded unless the tool seeds them.
//!
//! ```
//! // glibc without srand48: drand48() 3.907985046680551e-14, 0.00098539467465030839,
//! // then lrand48() 89401895
//! let mut r = rad_cli::rand48::Rand48::default();
//! assert_eq!(r.drand48(), 3.907985046680551e-14);
//! assert_eq!(r.drand48(), 0.00098539467465030839);
//! assert_eq!(r.lrand48(), 89401895);
//! assert_eq!(rad_cli::rand48::Rand48::seeded(7).drand48(), 0.2664441967654092);
//! ```

/// The generator's state: x(n+1) = (0x5DEECE66D x(n) + 0xB) mod 2^48.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rand48 {
    x: u64,
}

impl Default for Rand48 {
    /// The state before any srand48 call: glibc's is zero (not the 0x1234ABCD330E of
    /// the System V manual), so the first drand48() is 11 / 2^48.
    fn default() -> Self {
        Rand48 { x: 0 }
    }
}

impl Rand48 {
    /// `srand48(seed)`: the high 32 bits of the state from the seed's low 32, then 0x330E.
    pub fn seeded(seed: i64) -> Self {
        Rand48 {
            x: (((seed as u64) & 0xffff_ffff) << 16) | 0x330E,
        }
    }

    #[inline]
    fn step(&mut self) -> u64 {
        self.x = (self.x.wrapping_mul(0x5_DEEC_E66D).wrapping_add(0xB)) & ((1 << 48) - 1);
        self.x
    }

    /// `drand48()`: the new state over 2^48, in [0, 1).
    #[inline]
    pub fn drand48(&mut self) -> f64 {
        self.step() as f64 * (1.0 / (1u64 << 48) as f64)
    }

    /// `lrand48()`: the top 31 bits of the new state.
    #[inline]
    pub fn lrand48(&mut self) -> i64 {
        (self.step() >> 17) as i64
    }
}
