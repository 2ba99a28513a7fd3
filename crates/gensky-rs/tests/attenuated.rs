//! gensky-rs's addition -T/-E (the attenuated sun): the printed sun is the formula's,
//! and without the options gensky's output is unchanged.

use gensky_rs::cli::run;

fn stdout(args: &[&str]) -> (String, String, i32) {
    let words: Vec<&[u8]> = args.iter().map(|a| a.as_bytes()).collect();
    let o = run(b"gensky", &words);
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        o.status,
    )
}

#[test]
fn turbidity_option_prints_the_esra_sun_of_the_hand_derivation() {
    // -ang gives no date, so the mean Earth-Sun distance: at 30 deg, sea level, TL 3 the
    // beam is 78393 lx (hand derivation in attenuation.rs), 78393 / 179 / 5.98114e-5 sr
    // = 7.322e+06 W/sr/m2 in gensky's %.3e.
    let (out, err, status) = stdout(&["-ang", "30", "0", "+s", "-T", "3"]);
    assert_eq!((status, err.as_str()), (0, ""));
    assert!(
        out.contains("void light solar\n0\n0\n3 7.322e+06 7.322e+06 7.322e+06\n"),
        "{out}"
    );
}

#[test]
fn elevation_alone_changes_nothing_but_the_command_line() {
    let (plain, _, _) = stdout(&[
        "10", "18", "12", "-a", "39.742", "-o", "105.18", "-m", "105",
    ]);
    let (with_e, _, _) = stdout(&[
        "10", "18", "12", "-a", "39.742", "-o", "105.18", "-m", "105", "-E", "1829",
    ]);
    let body = |s: &str| s.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&plain), body(&with_e));
    // With -T the sun differs, and the higher site gets the brighter sun.
    let sun = |args: &[&str]| -> f64 {
        let (out, _, _) = stdout(args);
        let line = out
            .lines()
            .skip_while(|l| *l != "void light solar")
            .nth(3)
            .unwrap();
        line.split_whitespace().nth(1).unwrap().parse().unwrap()
    };
    let base = [
        "10", "18", "12", "-a", "39.742", "-o", "105.18", "-m", "105", "-T", "3",
    ];
    let low = sun(&base);
    let mut high_args = base.to_vec();
    high_args.extend(["-E", "1829"]);
    assert!(sun(&high_args) > low);
}

#[test]
fn turbidity_out_of_range_is_a_use_error() {
    let (_, err, status) = stdout(&["3", "21", "12", "-T", "0"]);
    assert_eq!(status, 1);
    assert!(
        err.starts_with("gensky: Use error - -T turbidity must be in [1, 20]\n"),
        "{err}"
    );
}
