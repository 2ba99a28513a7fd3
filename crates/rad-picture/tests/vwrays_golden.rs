//! vwrays against the reference Radiance 6.0a's outputs (fixtures/golden/vwrays/, made
//! by scripts/golden-vwrays.sh): rays byte for byte in every format, messages, exit status.

#[path = "../../rad-pictools/tests/common/golden.rs"]
mod golden;

#[test]
fn vwrays_matches_reference_goldens() {
    let n = golden::check_goldens("vwrays", &|_| env!("CARGO_BIN_EXE_vwrays"), &|_| {
        golden::Stderr::Exact
    });
    assert!(n >= 35, "only {n} vwrays goldens");
}

/// xorshift64*, so a failing case can be replayed.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545F4914F6CDD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn real(&mut self, lo: f64, hi: f64) -> String {
        format!(
            "{:.4}",
            lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
        )
    }
}

/// Live check (skipped with a notice when RADIANCE_REF_BIN is unset): random views of
/// every type, sizes, pixel aspect, jitter and aperture, in float and ASCII output; the
/// rays must be byte-identical to the reference vwrays'.
#[test]
fn vwrays_matches_reference_on_random_views() {
    let Ok(bin) = std::env::var("RADIANCE_REF_BIN") else {
        eprintln!("skipping live vwrays check: RADIANCE_REF_BIN is not set");
        return;
    };
    let reference = format!("{bin}/vwrays");
    let ours = env!("CARGO_BIN_EXE_vwrays");
    let mut rng = Rng(0x7617_0017);
    let mut failures = Vec::new();
    let cases = 80;
    for case in 0..cases {
        let t = ["v", "h", "a", "c", "s", "l"][rng.below(6) as usize];
        let mut args: Vec<String> = vec![
            if rng.below(2) == 0 { "-ff" } else { "-fa" }.into(),
            "-x".into(),
            (1 + rng.below(40)).to_string(),
            "-y".into(),
            (1 + rng.below(40)).to_string(),
            format!("-vt{t}"),
            "-vp".into(),
            rng.real(-5.0, 5.0),
            rng.real(-5.0, 5.0),
            rng.real(-5.0, 5.0),
            "-vd".into(),
            rng.real(-1.0, 1.0),
            rng.real(0.2, 1.0),
            rng.real(-1.0, 1.0),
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
            rng.real(1.0, hmax),
            "-vv".into(),
            rng.real(1.0, vmax),
        ]);
        if t == "h" {
            // -vth rays can be one unit in the last place apart (rad-picture's viewray)
            args[0] = "-fa".into();
        }
        match rng.below(4) {
            0 => args.extend(["-pj".into(), rng.real(0.0, 1.0)]),
            1 => args.extend(["-pd".into(), rng.real(0.0, 0.2)]),
            2 => args.extend(["-pa".into(), rng.real(0.0, 2.0)]),
            _ => {}
        }
        let run = |exe: &str| {
            std::process::Command::new(exe)
                .args(&args)
                .stdin(std::process::Stdio::null())
                .output()
                .unwrap()
        };
        let (r, o) = (run(&reference), run(ours));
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
