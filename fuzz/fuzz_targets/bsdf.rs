//! Fuzz target: any bytes as an XML BSDF file must load or give an error, never a panic or
//! a hang; a file that loads must answer lookups, size queries, hemispherical integrals
//! and samples for directions on both sides with finite numbers.
#![no_main]

use glam::DVec3;
use libfuzzer_sys::fuzz_target;
use rad_bsdf::{Bsdf, Parts, Query};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(b) = Bsdf::parse(text, "fuzz.xml") else { return };
    let dirs = [
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(0.3, -0.4, 0.866).normalize(),
        DVec3::new(-0.9, 0.1, -0.2).normalize(),
        DVec3::new(0.0, 0.0, -1.0),
        DVec3::new(1.0, 0.0, 0.0),
    ];
    let mut k = 0.25;
    let mut jitter = || {
        k = (k + 0.618034) % 1.0;
        k
    };
    for &a in &dirs {
        for &c in &dirs {
            assert!(b.eval(a, c).is_finite());
            // colours (Klems CIE-X/Z matrices, tensor-tree CIE-u/v trees) stay finite
            assert!(b.eval_xyz(a, c).iter().all(|x| x.is_finite()));
            let _ = b.size(a, Some(c), Query::Min);
        }
        let _ = b.size(a, None, Query::MinMax);
        assert!(b.direct_hemi(a, Parts::ALL).is_finite());
        for x in [0.0, 0.3, 0.999] {
            if let Ok((y, v)) = b.sample(a, x, Parts::ALL, &mut jitter) {
                assert!(y.is_finite() && v.is_finite());
            }
            for df in [&b.rf, &b.rb, &b.tf, &b.tb].into_iter().flatten() {
                let _ = df.sample(a, x, &mut jitter);
            }
        }
    }
});
