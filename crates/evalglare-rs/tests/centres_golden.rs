//! Glare-source centres against evalglare 3.06 (fixtures/golden/evalglare-centres, made by
//! scripts/golden-evalglare-centres.sh): for every source of every golden, the printed pixel
//! count, centre (x-pos, y-pos), L_s, Omega_s, position index, Sigma, direction (xdir ydir
//! zdir), teta and glare zone must be the SAME TEXT as 3.06's. Zero tolerance at the printed
//! digits: 6 decimals of a pixel position (5e-7 pixel), of a direction component and of an
//! angle in degrees. A centre that lies on a pixel edge truncates to one pixel or the other
//! on the last bit of a double, so only the same arithmetic gives the same direction; the
//! remaining columns (sums over pixels: E_v, Edir, Eglare, Lveil_cie, r_contrast, r_dgp) and
//! the summary lines are compared as in the other goldens (0.1 % or 1e-4, see
//! tests/common).

mod common;
use common::compare_output;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The rows of the source table (the lines after "N No pixels ...").
fn source_rows(text: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    let mut in_table = false;
    for line in text.lines() {
        if line.contains(" No pixels ") {
            in_table = true;
            continue;
        }
        let w: Vec<String> = line.split_whitespace().map(str::to_string).collect();
        if in_table && w.len() >= 20 && w[0].parse::<u32>().is_ok() {
            rows.push(w);
        } else {
            in_table = false;
        }
    }
    rows
}

/// Columns compared as text: npix, x-pos, y-pos, L_s, Omega_s, Posindx, Sigma, xdir, ydir,
/// zdir, teta, glare_zone.
const CENTRE_COLUMNS: [usize; 12] = [1, 2, 3, 4, 5, 6, 12, 13, 14, 15, 18, 19];

#[test]
fn source_centres_directions_and_position_indices_match_3_06() {
    let dir = root().join("fixtures/golden/evalglare-centres");
    let scratch = tempfile::tempdir().unwrap();
    let mut cmds: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "cmd"))
        .collect();
    cmds.sort();
    let (mut sources, mut identical, mut cases) = (0, 0, 0);
    let mut failures = Vec::new();
    for cmd in &cmds {
        let name = cmd.file_stem().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(cmd).unwrap();
        let words: Vec<&str> = text.split_whitespace().skip(1).collect();
        if let Some(p) = words.last() {
            if !root().join(p).exists() {
                eprintln!("skipping {name}: {p} is not here");
                continue;
            }
        }
        let args: Vec<String> = words
            .iter()
            .map(|w| match *w {
                "CHECK" => scratch
                    .path()
                    .join(format!("{name}.hdr"))
                    .to_string_lossy()
                    .into_owned(),
                w => w.to_string(),
            })
            .collect();
        let out = Command::new(env!("CARGO_BIN_EXE_evalglare"))
            .args(&args)
            .current_dir(root())
            .output()
            .unwrap();
        let ours = String::from_utf8_lossy(&out.stdout).into_owned();
        let reference = std::fs::read_to_string(dir.join(format!("{name}.txt"))).unwrap();
        cases += 1;
        let (a, b) = (source_rows(&ours), source_rows(&reference));
        if a.len() != b.len() {
            failures.push(format!("{name}: {} sources, 3.06 {}", a.len(), b.len()));
        }
        for (i, rb) in b.iter().enumerate() {
            sources += 1;
            match a.get(i) {
                Some(ra) if CENTRE_COLUMNS.iter().all(|&k| ra[k] == rb[k]) => identical += 1,
                Some(ra) => failures.push(format!(
                    "{name} source {}:\n ours {}\n 3.06 {}",
                    i + 1,
                    ra.join(" "),
                    rb.join(" ")
                )),
                None => {}
            }
        }
        if let Err(e) = compare_output(&ours, &reference) {
            failures.push(format!("{name}: {e}"));
        }
    }
    eprintln!("{identical} of {sources} sources identical in {cases} goldens");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // 24 goldens with 119 sources when the measured photograph is present, 16 without it.
    assert!(
        cases >= 16 && sources >= 80,
        "{cases} goldens, {sources} sources"
    );
}
