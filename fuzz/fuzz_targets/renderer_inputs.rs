//! Fuzz target: the binary and data files the renderer reads besides scenes, from any
//! bytes: Radiance meshes (.rtm from obj2mesh), octrees (incl. frozen ones, and the tree
//! as oconv -i reads it) and Radiance data files (.dat of brightdata/colordata/plasdata...).
//! Each must load or give an error, never panic, hang or allocate from an unchecked count.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rtrace_rs::datafile::DataArray;
use rtrace_rs::rtm;

fuzz_target!(|data: &[u8]| {
    let _ = rtm::parse_rtm(data, "fuzz.rtm");
    let _ = rtm::parse_octree(data, "fuzz.oct");
    // the tree itself, as oconv -i reads it
    if let Some(pre) = rtrace_rs::octree_file::read_prefix(data) {
        let mut t = rtrace_rs::oconv_tree::Octree::default();
        let mut pos = pre.body;
        let _ = t.read(data, &mut pos, pre.objsize, pre.nobjects, 0);
    }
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
