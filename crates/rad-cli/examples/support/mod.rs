//! What the throughput examples share: best-of-five timing and a reproducible xorshift
//! stream of test inputs.

use std::time::{Duration, Instant};

/// The shortest of five runs (the least disturbed on a shared machine).
pub fn best(mut run: impl FnMut()) -> Duration {
    (0..5)
        .map(|_| {
            let t = Instant::now();
            run();
            t.elapsed()
        })
        .min()
        .unwrap_or_default()
}

/// Marsaglia's xorshift64, seeded alike in every run.
pub fn xorshift() -> impl FnMut() -> u64 {
    let mut rng = rad_testkit::Xorshift64(0x2545_F491_4F6C_DD1D);
    move || rng.next_u64()
}
