//! Test support shared by the golden and live cross-check tests of the workspace's crates.
//!
//! Every crate compares itself with the reference Radiance 6.0a in two ways: against golden
//! files the reference wrote (committed under `fixtures/golden/`, read as JSON lines), and
//! live, when `RADIANCE_REF_BIN` names the reference's binaries, on fresh random inputs from
//! a stream that a seed replays. These three pieces were copied into each crate's tests;
//! they live here once.

use std::path::{Path, PathBuf};

/// The reference Radiance's binary directory (`RADIANCE_REF_BIN`), or `None` after printing
/// a notice that the live cross-check named `what` is skipped. An empty value counts as unset.
pub fn reference_bin(what: &str) -> Option<PathBuf> {
    match std::env::var_os("RADIANCE_REF_BIN") {
        Some(b) if !b.is_empty() => Some(PathBuf::from(b)),
        _ => {
            eprintln!("RADIANCE_REF_BIN unset: skipping {what}");
            None
        }
    }
}

/// A golden directory: the value of the environment variable `env` when set (a wider set
/// made by the same script), else `fixtures/golden/<name>` of the repository.
pub fn golden_dir(env: &str, name: &str) -> PathBuf {
    match std::env::var_os(env) {
        Some(d) => PathBuf::from(d),
        None => repo_root().join("fixtures/golden").join(name),
    }
}

/// The repository's root (two levels above a crate's manifest directory).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every line of a JSON-lines file, parsed; a line that does not parse panics with the
/// file and line, so a damaged golden is named.
pub fn read_jsonl(path: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .enumerate()
        .map(|(n, l)| {
            serde_json::from_str(l).unwrap_or_else(|e| panic!("{}:{}: {e}", path.display(), n + 1))
        })
        .collect()
}

/// xorshift64* (Vigna 2016): a fixed, dependency-free stream of test inputs, so that a
/// failing live case is replayed from its seed. The seed must not be 0.
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in [0, 1), from the top 53 bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// An index below `n` (0 when `n` is 0), by the remainder: the small bias does not
    /// matter for picking test inputs.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    /// One of `items`, chosen by the top bits (as `uniform`), never past the end.
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        let i = (self.uniform() * items.len() as f64) as usize;
        &items[i.min(items.len() - 1)]
    }
}

/// Marsaglia's xorshift64 (shifts 13, 7, 17), the stream of the rad-cli and rad-parse
/// live cases and throughput inputs, kept so that their cases stay the ones they were.
/// The seed must not be 0.
#[derive(Clone, Debug)]
pub struct Xorshift64(pub u64);

impl Xorshift64 {
    /// The next 64 bits (the new state).
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// Uniform in [0, 1), from the top 53 bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// An index below `n` (0 when `n` is 0), by the remainder of the new state, as
    /// gensky-rs's robustness test drew its words.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
}

/// SplitMix64 (Steele, Lea and Flood 2014; Vigna's constants), the stream of falsecolor-rs's
/// live check (random pictures and option sets), kept so that its cases stay the ones they
/// were.
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), from the top 53 bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// One of `items`, chosen by the top bits (as `uniform`).
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        let i = (self.uniform() * items.len() as f64) as usize;
        &items[i.min(items.len() - 1)]
    }
}

/// The 64-bit linear congruential generator with Knuth's MMIX constants, the stream of
/// rtrace-rs's live checks (random rays), kept so that their rays stay the ones they were.
#[derive(Clone, Debug)]
pub struct Lcg(pub u64);

impl Lcg {
    /// The next value in [0, 1), from the top 53 bits of the new state.
    pub fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first outputs of xorshift64* from seed 1, worked by hand from the three shifts
    /// and the multiplier: x = 1 -> 1 ^ (1 << 25) = 0x2000001 -> ^ (>> 27 is 0) -> times M.
    #[test]
    fn stream_starts_as_worked_by_hand() {
        let mut r = Rng(1);
        assert_eq!(
            r.next_u64(),
            0x2000001u64.wrapping_mul(0x2545_f491_4f6c_dd1d)
        );
    }

    /// SplitMix64 from seed 0: the first output of Vigna's reference splitmix64.c
    /// (0xe220a8397b1dcdaf), as published with the generator.
    #[test]
    fn splitmix_starts_as_the_published_stream() {
        assert_eq!(SplitMix64(0).next_u64(), 0xe220_a839_7b1d_cdaf);
    }

    #[test]
    fn picks_and_ranges_stay_inside() {
        let mut r = Rng(0x9e37_79b9_7f4a_7c15);
        for _ in 0..10_000 {
            let u = r.uniform();
            assert!((0.0..1.0).contains(&u));
            assert!(r.below(7) < 7);
            assert_eq!(r.below(0), 0);
            let x = r.range(-2.0, 3.0);
            assert!((-2.0..3.0).contains(&x));
            assert!([1, 2, 3].contains(r.pick(&[1, 2, 3])));
        }
    }

    /// xorshift64 from seed 1, by hand: 1 ^ (1 << 13) = 0x2001; >> 7 is 0x40, so
    /// 0x2001 ^ 0x40 = 0x2041; then ^ (0x2041 << 17) = 0x4082_2041.
    #[test]
    fn xorshift64_starts_as_worked_by_hand() {
        assert_eq!(Xorshift64(1).next_u64(), 0x4082_2041);
    }

    /// The LCG from seed 0: its first state is the increment.
    #[test]
    fn lcg_starts_at_its_increment() {
        let mut r = Lcg(0);
        let u = r.unit();
        assert_eq!(r.0, 1442695040888963407);
        assert_eq!(
            u,
            (1442695040888963407u64 >> 11) as f64 / (1u64 << 53) as f64
        );
    }
}
