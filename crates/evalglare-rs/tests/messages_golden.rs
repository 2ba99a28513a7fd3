//! evalglare's messages against evalglare 3.06's (fixtures/golden/evalglare-messages/,
//! made by scripts/golden-evalglare-messages.sh): stderr word for word, stdout, exit status.

#[path = "../../rad-pictools/tests/common/golden.rs"]
mod golden;

#[test]
fn evalglare_messages_match_3_06() {
    let n = golden::check_goldens(
        "evalglare-messages",
        &|_| env!("CARGO_BIN_EXE_evalglare"),
        &|_| golden::Stderr::Exact,
    );
    assert!(n >= 47, "only {n} evalglare message goldens");
}
