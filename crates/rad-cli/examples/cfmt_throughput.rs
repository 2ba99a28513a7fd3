//! Throughput of `rad_cli::cfmt` against Rust's own (correctly rounded, but not C-shaped)
//! `{:.Ne}` on the same values, one run, best of five: `cargo run --release -p rad-cli
//! --example cfmt_throughput`. The ratio is what matters on a shared machine.

use rad_cli::cfmt::{self, Spec};
use std::fmt::Write;
use std::time::Duration;

mod support;
use support::best;

fn main() {
    const N: usize = 1_000_000;
    let mut next = support::xorshift();
    let vals: Vec<f64> = (0..N)
        .map(|_| {
            let x = next();
            let unit = (x >> 11) as f64 / (1u64 << 53) as f64;
            unit * 10f64.powi((x % 12) as i32 - 6)
        })
        .collect();
    let ns = |d: Duration| d.as_nanos() as f64 / N as f64;
    let mut s = String::with_capacity(64);
    let mut bytes = 0usize;
    for p in [6usize, 9, 12, 15] {
        let ours = best(|| {
            for &v in &vals {
                s.clear();
                cfmt::write_g(&mut s, v, p);
                bytes += s.len();
            }
        });
        let std = best(|| {
            for &v in &vals {
                s.clear();
                let _ = write!(s, "{:.*e}", p - 1, v);
                bytes += s.len();
            }
        });
        println!(
            "%.{p}g: cfmt {:.0} ns/value, Rust {{:.{}e}} {:.0} ns/value, ratio {:.2}",
            ns(ours),
            p - 1,
            ns(std),
            ns(ours) / ns(std)
        );
    }
    let mut line = Vec::with_capacity(16 * N);
    let ours = best(|| {
        line.clear();
        for &v in &vals {
            Spec::e(3).width(15).write(&mut line, v);
        }
    });
    let std = best(|| {
        line.clear();
        for &v in &vals {
            let _ = std::io::Write::write_fmt(&mut line, format_args!("{v:15.3e}"));
        }
    });
    println!(
        "%15.3e into Vec<u8> (pvalue): cfmt {:.0} ns/value, Rust {{:15.3e}} {:.0} ns/value, ratio {:.2} ({bytes} bytes)",
        ns(ours),
        ns(std),
        ns(ours) / ns(std)
    );
}
