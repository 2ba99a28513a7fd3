//! vwrays against the reference Radiance 6.0a's outputs (fixtures/golden/vwrays/, made
//! by scripts/golden-vwrays.sh): rays byte for byte in every format, messages, exit status.

#[path = "../../rad-pictools/tests/common/golden.rs"]
mod golden;

use rad_testkit::{reference_bin, Rng};

#[test]
fn vwrays_matches_reference_goldens() {
    let n = golden::check_goldens("vwrays", &|_| env!("CARGO_BIN_EXE_vwrays"), &|_| {
        golden::Stderr::Exact
    });
    assert!(n >= 35, "only {n} vwrays goldens");
}

/// A real in [lo, hi) printed with 4 decimals.
fn real(rng: &mut Rng, lo: f64, hi: f64) -> String {
    format!("{:.4}", rng.range(lo, hi))
}

/// Live check (skipped with a notice when RADIANCE_REF_BIN is unset): random views of
/// every type, sizes, pixel aspect, jitter and aperture, in float and ASCII output; the
/// rays must be byte-identical to the reference vwrays'.
#[test]
fn vwrays_matches_reference_on_random_views() {
    let Some(bin) = reference_bin("the live vwrays check") else {
        return;
    };
    let reference = bin.join("vwrays");
    let ours = env!("CARGO_BIN_EXE_vwrays");
    let mut rng = Rng(0x7617_0017);
    let mut failures = Vec::new();
    let cases = 120;
    for case in 0..cases {
        let t = ["v", "h", "a", "c", "s", "l"][rng.below(6)];
        let mut args: Vec<String> = vec![
            if rng.below(2) == 0 { "-ff" } else { "-fa" }.into(),
            "-x".into(),
            (1 + rng.below(40)).to_string(),
            "-y".into(),
            (1 + rng.below(40)).to_string(),
            format!("-vt{t}"),
            "-vp".into(),
            real(&mut rng, -5.0, 5.0),
            real(&mut rng, -5.0, 5.0),
            real(&mut rng, -5.0, 5.0),
            "-vd".into(),
            real(&mut rng, -1.0, 1.0),
            real(&mut rng, 0.2, 1.0),
            real(&mut rng, -1.0, 1.0),
        ];
        let (hmax, vmax) = match t {
            "v" => (170.0, 170.0),
            "h" => (180.0, 180.0),
            "a" | "s" => (360.0, 360.0),
            "c" => (360.0, 170.0),
            _ => (10.0, 10.0),
        };
        args.extend([
            "-vh".into(),
            real(&mut rng, 1.0, hmax),
            "-vv".into(),
            real(&mut rng, 1.0, vmax),
        ]);
        if t == "h" {
            // -vth: the reference scales by libmvec's vector sin (README), which -fa's
            // digits do not show
            args[0] = "-fa".into();
        }
        match rng.below(6) {
            0 => args.extend(["-pj".into(), real(&mut rng, 0.0, 1.0)]),
            1 => args.extend(["-pd".into(), real(&mut rng, 0.0, 0.2)]),
            2 => args.extend(["-pa".into(), real(&mut rng, 0.0, 2.0)]),
            // 6.0a's stratified jitter of repeated rays
            3 => args.extend([
                "-c".into(),
                (2 + rng.below(6)).to_string(),
                "-pj".into(),
                real(&mut rng, 0.0, 1.0),
            ]),
            // the aperture with fore (and aft) clipping
            4 => args.extend([
                "-pd".into(),
                real(&mut rng, 0.0, 0.2),
                "-vo".into(),
                real(&mut rng, 0.0, 2.0),
                "-va".into(),
                real(&mut rng, 0.0, 6.0),
            ]),
            _ => {}
        }
        let run = |exe: &std::path::Path| {
            std::process::Command::new(exe)
                .args(&args)
                .stdin(std::process::Stdio::null())
                .output()
                .unwrap()
        };
        let (r, o) = (run(&reference), run(std::path::Path::new(ours)));
        if r.stdout != o.stdout || r.status.success() != o.status.success() {
            failures.push(format!("case {case}: vwrays {}", args.join(" ")));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {cases} differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Live check of double output (-fd), skipped with a notice when RADIANCE_REF_BIN is
/// unset: random perspective, cylindrical, angular and parallel views with jitter, view
/// shifts, fore and aft planes and aperture; every double must equal the reference's
/// (the order of 6.0a's compiled viewray, src/view.rs). Hemispherical and planispheric
/// views are left out: the reference's setview takes their scale from libmvec's vector
/// sin and cos (README).
#[test]
fn vwrays_double_rays_match_reference_on_random_views() {
    let Some(bin) = reference_bin("the live vwrays -fd check") else {
        return;
    };
    let reference = bin.join("vwrays");
    let ours = env!("CARGO_BIN_EXE_vwrays");
    let mut rng = Rng(0x7617_00fd);
    let mut failures = Vec::new();
    let cases = 80;
    for case in 0..cases {
        let t = ["v", "c", "a", "l"][rng.below(4)];
        let (hmax, vmax) = match t {
            "v" => (170.0, 170.0),
            "a" => (360.0, 360.0),
            "c" => (360.0, 170.0),
            _ => (10.0, 10.0),
        };
        let mut args: Vec<String> = vec![
            "-fd".into(),
            "-x".into(),
            (1 + rng.below(30)).to_string(),
            "-y".into(),
            (1 + rng.below(30)).to_string(),
            format!("-vt{t}"),
            "-vp".into(),
            real(&mut rng, -5.0, 5.0),
            real(&mut rng, -5.0, 5.0),
            real(&mut rng, -5.0, 5.0),
            "-vd".into(),
            real(&mut rng, -1.0, 1.0),
            real(&mut rng, 0.2, 1.0),
            real(&mut rng, -1.0, 1.0),
            "-vh".into(),
            real(&mut rng, 1.0, hmax),
            "-vv".into(),
            real(&mut rng, 1.0, vmax),
        ];
        if rng.below(2) == 0 {
            args.extend(["-vs".into(), real(&mut rng, -0.5, 0.5)]);
            args.extend(["-vl".into(), real(&mut rng, -0.5, 0.5)]);
        }
        match rng.below(4) {
            0 => args.extend(["-pj".into(), real(&mut rng, 0.0, 1.0)]),
            1 => args.extend(["-pd".into(), real(&mut rng, 0.0, 0.2)]),
            2 => args.extend([
                "-vo".into(),
                real(&mut rng, 0.0, 2.0),
                "-va".into(),
                real(&mut rng, 0.0, 6.0),
            ]),
            _ => {}
        }
        let run = |exe: &std::path::Path| {
            std::process::Command::new(exe)
                .args(&args)
                .stdin(std::process::Stdio::null())
                .output()
                .unwrap()
        };
        let (r, o) = (run(&reference), run(std::path::Path::new(ours)));
        if r.stdout != o.stdout || r.status.success() != o.status.success() {
            failures.push(format!("case {case}: vwrays {}", args.join(" ")));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {cases} differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
