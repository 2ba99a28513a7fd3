//! Throughput of `rad_cli::cnum::atof` and `atoi` against Rust's own `str::parse` (which
//! reads whole words only) on the same words, best of five: `cargo run --release -p
//! rad-cli --example cnum_throughput`. The ratio is what matters on a shared machine.

use rad_cli::cnum;
use std::hint::black_box;
use std::time::Duration;

mod support;
use support::best;

/// Nanoseconds per word of `read` over all `words`, best of five.
fn per_word<T>(words: &[String], read: impl Fn(&str) -> T) -> f64 {
    let d: Duration = best(|| {
        for w in words {
            black_box(read(black_box(w)));
        }
    });
    d.as_nanos() as f64 / words.len().max(1) as f64
}

fn main() {
    const N: usize = 1_000_000;
    let mut next = support::xorshift();
    // Words as rcalc and the scene reader meet them: %g-style reals and plain integers.
    let reals: Vec<String> = (0..N)
        .map(|_| {
            let unit = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let v = (unit - 0.3) * 10f64.powi((next() % 12) as i32 - 6);
            match next() % 3 {
                0 => format!("{v:.6}"),
                1 => format!("{v:e}"),
                _ => format!("{v}"),
            }
        })
        .collect();
    let ints: Vec<String> = (0..N).map(|_| format!("{}", next() % 100_000)).collect();
    let std = per_word(&reals, |w| w.parse::<f64>().unwrap_or(0.0));
    for (name, ours) in [
        ("cnum::atof", per_word(&reals, cnum::atof)),
        (
            "cnum::flt_value (isflt + atof)",
            per_word(&reals, |w| cnum::flt_value(w).unwrap_or(0.0)),
        ),
    ] {
        println!(
            "reals: {name} {ours:.1} ns/word, str::parse::<f64> {std:.1} ns/word, ratio {:.2}",
            ours / std
        );
    }
    let std = per_word(&ints, |w| w.parse::<i32>().unwrap_or(0));
    let ours = per_word(&ints, cnum::atoi);
    println!(
        "integers: cnum::atoi {ours:.1} ns/word, str::parse::<i32> {std:.1} ns/word, ratio {:.2}",
        ours / std
    );
}
