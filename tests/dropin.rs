//! The drop-in promise, checked live: scripts/dropin-check.sh runs one shell script written
//! for Radiance (gensky, xform, getbbox, oconv, getinfo -d, rtrace | rcalc, rpict, pvalue |
//! total, evalglare, and Radiance's own `rad` calling our oconv and rpict) with our
//! binaries first on PATH and with the reference alone, and compares the results with the
//! tolerances stated in the script. Needs the reference (RADIANCE_REF_BIN) and the
//! workspace's binaries (`cargo test --workspace --release` builds them); skips otherwise.

use std::path::PathBuf;
use std::process::Command;

#[test]
fn radiance_script_runs_unchanged_with_our_binaries() {
    if std::env::var_os("RADIANCE_REF_BIN").is_none() {
        eprintln!("SKIP: RADIANCE_REF_BIN is not set (no reference Radiance)");
        return;
    }
    // the binaries sit beside this test's deps/ directory
    let exe = std::env::current_exe().unwrap();
    let bin = exe.parent().and_then(|d| d.parent()).unwrap().to_path_buf();
    let needed = [
        "gensky", "xform", "getbbox", "oconv", "getinfo", "rtrace", "rcalc",
    ];
    let more = ["rpict", "pvalue", "evalglare", "radcompare"];
    if let Some(m) = needed.iter().chain(&more).find(|b| !bin.join(b).exists()) {
        eprintln!(
            "SKIP: {m} is not built in {} (run the workspace's tests)",
            bin.display()
        );
        return;
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let work = tempfile::tempdir().unwrap();
    let out = Command::new("bash")
        .arg(root.join("scripts/dropin-check.sh"))
        .arg(work.path())
        .env("DROPIN_BIN", &bin)
        .current_dir(&root)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    eprintln!("{text}{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "the drop-in check found differences");
    // every comparison ran (a silently skipped step would not be a check)
    assert_eq!(
        text.lines()
            .filter(|l| !l.starts_with("work files"))
            .count(),
        21
    );
}
