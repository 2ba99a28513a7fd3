//! Fuzz target: the binary and data files the renderer reads besides scenes, from any
//! bytes: Radiance meshes (.rtm from obj2mesh), reference-oconv octrees (incl. frozen ones)
//! and Radiance data files (.dat of brightdata/colordata/plasdata...). Each must load or
//! give an error, never panic, hang or allocate from an unchecked count.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rtrace_rs::datafile::DataArray;
use rtrace_rs::rtm;

fuzz_target!(|data: &[u8]| {
    let _ = rtm::parse_rtm(data, "fuzz.rtm");
    let _ = rtm::parse_octree(data, "fuzz.oct");
    let text = String::from_utf8_lossy(data);
    if let Ok(d) = DataArray::parse("fuzz.dat", &text, "fuzz.dat") {
        // evaluate at a few points inside and outside the grid
        let n = d.dimensions();
        for k in 0..4 {
            let pt: Vec<f64> = (0..n).map(|i| (k * 7 + i) as f64 * 0.37 - 1.0).collect();
            let _ = d.value(&pt);
        }
    }
});
