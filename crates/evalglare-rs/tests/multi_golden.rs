//! evalglare's multi-image mode (-Q) against evalglare 3.06 (fixtures/golden/evalglare-multi,
//! made by scripts/golden-evalglare-multi.sh): stdout byte for byte (every source's
//! luminance, solid angle, position index, direction and direct illuminance as printed),
//! stderr word for word, exit status.

#[path = "../../rad-pictools/tests/common/golden.rs"]
mod golden;

#[test]
fn multi_image_mode_matches_3_06() {
    let n = golden::check_goldens(
        "evalglare-multi",
        &|_| env!("CARGO_BIN_EXE_evalglare"),
        &|_| golden::Stderr::Exact,
    );
    assert!(n >= 13, "only {n} -Q goldens");
}

#[test]
fn multi_image_pictures_outside_the_main_picture_are_refused() {
    // 3.06 crashes on these (negative positions, pictures beyond the edge); ours refuses
    // them in Radiance's style with a non-zero status.
    let root = golden::repo_root();
    for (x, y) in [("-5", "3"), ("3", "-1"), ("170", "10"), ("10", "190")] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_evalglare"))
            .args([
                "-b",
                "1000",
                "-Q",
                "1",
                "0",
                "fixtures/glare/multi/room-sun.hdr",
                x,
                y,
                "fixtures/glare/room-vta.hdr",
            ])
            .current_dir(&root)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{x} {y}: {err}");
        assert!(err.starts_with("evalglare: fatal - -Q: "), "{err}");
        assert!(out.stdout.is_empty());
    }
}
