//! Hemispherical (-vth) pictures against evalglare 3.06 (fixtures/golden/evalglare-vth, made
//! by scripts/golden-evalglare-vth.sh): 3.06's binary sizes a -vth (and -vts) view with
//! glibc's vector sine and cosine (libmvec), so these need the same calls (src/mvec.rs).
//!  * the per-pixel caches (solid angle and direction of every pixel, read from the running
//!    3.06 with gdb) of -vth views of several sizes, offsets and aspect ratios, and of -vts,
//!    -vta, -vtv and -vtc views: bit for bit (one FNV-1a hash per picture column);
//!  * evalglare's output on -vth renders: stdout and stderr byte for byte.
//!
//! Both need libmvec.so.1 at build time (build.rs) and a CPU with SSE4.1 (where glibc's
//! vector sine is its own, not scalar sine per lane, as on the machine the goldens were made
//! on); otherwise they are skipped with a notice (the tolerance-based goldens still run).

use evalglare_rs::frame::Frame;
use evalglare_rs::io::read_input_bytes;
use std::path::{Path, PathBuf};
use std::process::Command;

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/golden/evalglare-vth")
}

fn files(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    v.sort();
    v
}

/// A blank flat picture with the given VIEW= line, as the golden script makes them.
fn blank_picture(nx: usize, ny: usize, view_line: &str) -> Vec<u8> {
    let mut b = format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n{view_line}\n\n-Y {ny} +X {nx}\n")
        .into_bytes();
    // 1.0 in each channel, flat scanlines (the caches ignore the pixel values).
    for _ in 0..nx * ny {
        b.extend_from_slice(&[128, 128, 128, 129]);
    }
    b
}

/// FNV-1a 64 over each pixel's (omega, dir) as little-endian doubles, one hash per column.
fn column_hashes(f: &Frame) -> Vec<u64> {
    (0..f.nx)
        .map(|x| {
            let mut h: u64 = 0xcbf29ce484222325;
            for y in 0..f.ny {
                let i = f.idx(x, y);
                let vals = [f.omega[i], f.dir[i][0], f.dir[i][1], f.dir[i][2]];
                for b in vals.iter().flat_map(|v| v.to_le_bytes()) {
                    h = (h ^ b as u64).wrapping_mul(0x100000001b3);
                }
            }
            h
        })
        .collect()
}

#[test]
fn pixel_directions_and_solid_angles_are_3_06s_bit_for_bit() {
    if !evalglare_rs::mvec::vector_results() {
        eprintln!(
            "notice: no libmvec SSE4.1 sine here (see src/mvec.rs): -vth caches not compared"
        );
        return;
    }
    let dir = golden_dir().join("caches");
    let mut failures = Vec::new();
    let views = files(&dir, "view");
    for path in &views {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let size: Vec<usize> = lines
            .next()
            .unwrap()
            .split_whitespace()
            .map(|w| w.parse().unwrap())
            .collect();
        let (nx, ny) = (size[0], size[1]);
        let input = read_input_bytes(blank_picture(nx, ny, lines.next().unwrap()), &name).unwrap();
        let f = Frame::new(nx, ny, input.view.expect("a view"), input.color);
        let expected: Vec<u64> = std::fs::read_to_string(dir.join(format!("{name}.fnv")))
            .unwrap()
            .lines()
            .map(|l| u64::from_str_radix(l, 16).unwrap())
            .collect();
        let ours = column_hashes(&f);
        let differing: Vec<usize> = (0..nx).filter(|&x| ours[x] != expected[x]).collect();
        if !differing.is_empty() {
            failures.push(format!(
                "{name}: {} of {nx} columns differ from 3.06 (first {:?})",
                differing.len(),
                &differing[..differing.len().min(5)]
            ));
        }
    }
    assert!(views.len() >= 14, "{} cache goldens", views.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn vth_outputs_are_3_06s_byte_for_byte() {
    if !evalglare_rs::mvec::vector_results() {
        eprintln!(
            "notice: no libmvec SSE4.1 sine here (see src/mvec.rs): -vth outputs not compared"
        );
        return;
    }
    let dir = golden_dir();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let cmds = files(&dir, "cmd");
    let mut failures = Vec::new();
    for cmd in &cmds {
        let name = cmd.file_stem().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(cmd).unwrap();
        let args: Vec<&str> = text.split_whitespace().skip(1).collect();
        let out = Command::new(env!("CARGO_BIN_EXE_evalglare"))
            .args(&args)
            .current_dir(&root)
            .output()
            .unwrap();
        let txt = std::fs::read(dir.join(format!("{name}.txt"))).unwrap();
        let err = std::fs::read(dir.join(format!("{name}.err"))).unwrap();
        if out.stdout != txt {
            failures.push(format!(
                "{name}: stdout differs\n ours:\n{}\n 3.06:\n{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&txt)
            ));
        }
        if out.stderr != err {
            failures.push(format!(
                "{name}: stderr differs\n ours: {}\n 3.06: {}",
                String::from_utf8_lossy(&out.stderr),
                String::from_utf8_lossy(&err)
            ));
        }
    }
    assert!(cmds.len() >= 14, "{} goldens", cmds.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
