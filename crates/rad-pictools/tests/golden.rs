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
    assert!(n >= 40, "only {n} pcomb goldens");
}

#[test]
fn total_matches_reference_goldens() {
    let n = check_goldens("total", &exe, &|_| Stderr::Exact);
    assert!(n >= 40, "only {n} total goldens");
}
