//! pcomb, pfilt and total against the reference Radiance 6.0a's outputs
//! (fixtures/golden/<tool>/, made by scripts/golden-<tool>.sh): stdout byte for byte,
//! stderr and exit status.

#[path = "common/golden.rs"]
mod golden;

use golden::{check_goldens, Stderr};

fn exe(tool: &str) -> &'static str {
    match tool {
        "pcomb" => env!("CARGO_BIN_EXE_pcomb"),
        "total" => env!("CARGO_BIN_EXE_total"),
        "pfilt" => env!("CARGO_BIN_EXE_pfilt"),
        _ => panic!("no binary for {tool}"),
    }
}

#[test]
fn pcomb_matches_reference_goldens() {
    // Syntax errors: we print `pcomb: origin:line:col: message` before Radiance's caret
    // lines (as our rcalc does); everything else is Radiance's text exactly.
    let n = check_goldens("pcomb", &exe, &|name| {
        if matches!(name, "bad-syntax" | "bad-divzero") {
            Stderr::Superset
        } else if matches!(name, "file-testimg" | "file-fisheye") {
            // calcomp's "xres: reset constant" and "xc: assigned non-constant value"
            // warnings are not printed by rad-expr yet (issue 17 item 3, rad-expr's owner)
            Stderr::Ignored
        } else {
            Stderr::Exact
        }
    });
    assert!(n >= 52, "only {n} pcomb goldens");
}

#[test]
fn total_matches_reference_goldens() {
    let n = check_goldens("total", &exe, &|_| Stderr::Exact);
    assert!(n >= 40, "only {n} total goldens");
}

#[test]
fn pfilt_matches_reference_goldens() {
    // Every case byte for byte, stderr and exit status exact: the filters follow 6.0a's
    // compiled order of floating point operations (src/pfilt/kernel.rs), so no tolerance.
    let n = check_goldens("pfilt", &exe, &|_| Stderr::Exact);
    assert!(n >= 70, "only {n} pfilt goldens");
}

#[test]
fn pfilt_lamp_colour_balance_matches_reference_goldens() {
    // -t and -f: lamp.tab's entries and our own tables (aliases, the matcher's rules,
    // out-of-gamut colours, lamps.c's messages), byte for byte with no tolerance: the
    // colours are computed in 6.0a's order and precision (float and double as its binary)
    let n = check_goldens("pfilt-lamps", &exe, &|_| Stderr::Exact);
    assert!(n >= 90, "only {n} pfilt lamp goldens");
}

#[test]
fn pfilt_hyperspectral_pictures_match_reference_goldens() {
    // FORMAT=Radiance_spectra with 4 to 24 samples (30 cut to 24 as 6.0a does), every
    // filter, stars, lamp balance, 6.0a's messages; byte for byte with no tolerance: the
    // samples are filtered one by one in 6.0a's order, the RGB bands of the samples
    // found as 6.0a's compiled setscolor steps them (src/pfilt/spectral.rs)
    let n = check_goldens("pfilt-spectral", &exe, &|_| Stderr::Exact);
    assert!(n >= 80, "only {n} pfilt spectral goldens");
}

#[test]
#[ignore = "6 s of CPU: run by scripts/bench-pictools.sh"]
fn pfilt_matches_reference_on_an_output_over_2_pow_28_pixels() {
    // 16400 x 16400 from a 5 x 3 picture, streamed row by row as 6.0a does
    let n = check_goldens("pfilt-big", &exe, &|_| Stderr::Exact);
    assert_eq!(n, 1);
}
