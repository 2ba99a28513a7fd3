//! Throughput of `rad_cli::cnum::atof` and `atoi` against Rust's own `str::parse` (which
//! reads whole words only) on the same words, best of five: `cargo run --release -p
//! rad-cli --example cnum_throughput`. The ratio is what matters on a shared machine.

use rad_cli::cnum;
use std::hint::black_box;
use std::time::Duration;

mod support;
use support::best;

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
    let ns = |d: Duration| d.as_nanos() as f64 / N as f64;
    let ours = best(|| {
        for w in &reals {
            black_box(cnum::atof(black_box(w)));
        }
    });
    let std = best(|| {
        for w in &reals {
            black_box(black_box(w).parse::<f64>().unwrap_or(0.0));
        }
    });
    println!(
        "reals: cnum::atof {:.1} ns/word, str::parse::<f64> {:.1} ns/word, ratio {:.2}",
        ns(ours),
        ns(std),
        ns(ours) / ns(std)
    );
    let ours = best(|| {
        for w in &reals {
            black_box(cnum::flt_value(black_box(w)));
        }
    });
    println!(
        "reals: cnum::flt_value (isflt + atof) {:.1} ns/word, ratio to str::parse {:.2}",
        ns(ours),
        ns(ours) / ns(std)
    );
    let ours = best(|| {
        for w in &ints {
            black_box(cnum::atoi(black_box(w)));
        }
    });
    let std = best(|| {
        for w in &ints {
            black_box(black_box(w).parse::<i32>().unwrap_or(0));
        }
    });
    println!(
        "integers: cnum::atoi {:.1} ns/word, str::parse::<i32> {:.1} ns/word, ratio {:.2}",
        ns(ours),
        ns(std),
        ns(ours) / ns(std)
    );
}
