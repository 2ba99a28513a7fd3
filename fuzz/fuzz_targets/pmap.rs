//! Fuzz target: any bytes as a photon map file must load or give an error, never a panic,
//! a hang or an allocation beyond the file's size; a map that loads must answer
//! k-nearest lookups and density estimates (global, caustic-only, precomputed) anywhere.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rad_pmap::{Lookup, LookupParams};

fuzz_target!(|data: &[u8]| {
    let Ok(map) = rad_pmap::parse(data, "fuzz.gpm") else { return };
    let n = map.num_photons();
    assert!(n > 0 && n * rad_pmap::file::PHOTON_BYTES <= data.len());
    let mut k = 0.25;
    let mut rand = || {
        k = (k + 0.618034) % 1.0;
        k
    };
    for bandwidth in [1, 2, 7, 50] {
        let bandwidth = bandwidth.min(n.saturating_sub(1).max(1) as u32);
        for fix in [0.0, 0.3] {
            let mut l = Lookup::new(&map, LookupParams { bandwidth, max_dist_fix: fix });
            for (i, node) in map.nodes.iter().take(16).enumerate() {
                let p = node.pos.map(|x| x as f64 + 0.01 * i as f64);
                let nrm = node.norm.map(|c| c as f64 / 127.0);
                let _ = l.density(&map, p, Some(nrm), i % 2 == 0, &mut rand);
                assert!(l.found().len() <= bandwidth as usize + 1);
                let _ = l.precomputed(&map, p, None, &mut rand);
            }
            let _ = l.density(&map, [1e30, -1e30, 0.0], None, false, &mut rand);
        }
    }
});
