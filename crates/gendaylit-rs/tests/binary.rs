//! The gendaylit binary itself: standard output, standard error and exit status as the
//! reference gives them (the texts below were produced by the reference gendaylit 6.0a).

use std::process::Command;

fn gendaylit(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_gendaylit"))
        .args(args)
        .output()
        .expect("run gendaylit");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn man_page_clear_sky_prints_the_reference_sun_and_sky() {
    // `gendaylit -ang 60 0 -P 6.3 0.12` from the reference 6.0a.
    let (status, out, err) = gendaylit(&["-ang", "60", "0", "-P", "6.3", "0.12"]);
    assert_eq!(status, 0);
    assert_eq!(err, "");
    assert!(out.contains(
        "# epsilon, delta, atmospheric precipitable water content : 6.3000 0.1200 2.0000 \n"
    ));
    assert!(out.contains("\nsolar source sun\n0\n0\n4 -0.000000 -0.500000 0.866025 0.533000\n"));
}

#[test]
fn a_bad_month_is_a_use_error_with_status_one() {
    let (status, out, err) = gendaylit(&["13", "1", "12"]);
    assert_eq!(status, 1);
    assert_eq!(out, "");
    assert!(err.contains(": Use error - bad month\n"));
}

#[test]
fn a_missing_value_is_refused_not_a_crash() {
    // The reference crashes (SIGSEGV) reading past argv; this is the one deliberate change.
    let (status, _, err) = gendaylit(&["6", "21", "12", "-W", "500"]);
    assert_eq!(status, 1);
    assert!(err.contains("Use error - missing value after -W"));
}
