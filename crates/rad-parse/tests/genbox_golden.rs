//! genbox against the reference Radiance 6.0a's outputs (fixtures/golden/genbox/, made
//! by scripts/golden-genbox.sh): scene text byte for byte, usage messages and exit status.

#[path = "../../rad-pictools/tests/common/golden.rs"]
mod golden;

#[test]
fn genbox_matches_reference_goldens() {
    let n = golden::check_goldens("genbox", &|_| env!("CARGO_BIN_EXE_genbox"), &|_| {
        golden::Stderr::Exact
    });
    assert!(n >= 45, "only {n} genbox goldens");
}
