//! Live cross-check of `rad_cli::cfmt` against GNU printf(1), which formats with glibc's
//! printf: thousands of values, passed as hexadecimal floats so that printf reads exactly
//! the binary value we format (it converts to `long double`, which holds every `f64`
//! exactly, and glibc prints the exact value's digits whatever its type).

use rad_cli::cfmt::Spec;
use std::process::Command;

const PRINTF: &str = "/usr/bin/printf";

/// `x` as C99 hexadecimal floating point (`-0x1.8p+3`), or C's words for the non-finite.
fn hex_float(x: f64) -> String {
    let sign = if x.is_sign_negative() { "-" } else { "" };
    if x.is_nan() {
        return format!("{sign}nan");
    }
    if x.is_infinite() {
        return format!("{sign}inf");
    }
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i64;
    let mant = bits & ((1u64 << 52) - 1);
    match exp {
        0 if mant == 0 => format!("{sign}0x0p+0"),
        0 => format!("{sign}0x0.{mant:013x}p-1022"),
        _ => format!("{sign}0x1.{mant:013x}p{:+}", exp - 1023),
    }
}

/// GNU printf is there and reads hexadecimal floats (else the check cannot run).
fn printf_usable() -> bool {
    Command::new(PRINTF)
        .args(["%g", "0x1.8p+1"])
        .output()
        .is_ok_and(|o| o.status.success() && o.stdout == b"3")
}

/// Test values: random bit patterns, ordinary decimals, exact binary ties of decimal
/// rounding (k/2^n), values next to ties, integers, extremes and the non-finite.
fn values() -> Vec<f64> {
    let mut v = vec![
        0.0,
        -0.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -f64::NAN,
        f64::MAX,
        f64::MIN_POSITIVE,
        5e-324,
        0.5,
        2.5,
        -0.125,
        999999.5,
        9.9999995,
        1e15,
        1e16,
        1e17,
        123456789012345680.0,
        0.1,
        1e-5,
        1e-4,
        9.9995e-5,
    ];
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    for i in 0..3000u64 {
        let r = next();
        let unit = (r >> 11) as f64 / (1u64 << 53) as f64;
        let val = match i % 6 {
            0 => f64::from_bits(r),
            1 => (unit * 20.0 - 10.0) * 10f64.powi((r % 31) as i32 - 15),
            2 => ((r % 100_000) as f64) / f64::from(1u32 << (r % 12)) - 500.0,
            3 => ((unit * 1e6).round() / 1e6 + 5e-10) * 10f64.powi((r % 9) as i32 - 4),
            4 => (r % 10_000_000_000) as f64 * if r & 1 == 1 { -1.0 } else { 1.0 },
            _ => unit * 1000.0,
        };
        // printf's output for %f of 1e300 is 300 digits long; keep a few of those only.
        if val.is_finite() && val.abs() > 1e40 && i % 60 != 0 {
            v.push(val.abs().log10());
        } else {
            v.push(val);
        }
    }
    v
}

#[test]
fn cfmt_matches_gnu_printf_on_thousands_of_values() {
    if !printf_usable() {
        eprintln!("SKIP: {PRINTF} (GNU, reading hexadecimal floats) not available");
        return;
    }
    let specs = [
        "%g", "%.9g", "%.12g", "%.15g", "%.17g", "%.1g", "%.0g", "%.3g", "%.20g", "%e", "%.3e",
        "%.0e", "%.15e", "%.17e", "%f", "%.2f", "%.0f", "%.10f", "%15.3e", "%-12.4g", "%+08.3f",
        "% .5g", "%#.3g", "%#g", "%#.0e", "%#.0f", "%G", "%E", "%F", "%018.12g", "%9g", "%12.6g",
        "%-+15.7e", "%010.4e", "%.5g",
    ];
    let vals = values();
    let args: Vec<String> = vals.iter().map(|&v| hex_float(v)).collect();
    let mut compared = 0usize;
    for s in specs {
        let spec = Spec::parse(s).unwrap_or_else(|| panic!("spec {s} does not parse"));
        let out = Command::new(PRINTF)
            .arg(format!("{s}\\n"))
            .args(&args)
            .output()
            .expect("printf ran a moment ago");
        assert!(out.status.success(), "printf {s} failed");
        let text = String::from_utf8(out.stdout).expect("printf prints ASCII numbers");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), vals.len(), "printf {s}: one line per value");
        for (k, (&v, want)) in vals.iter().zip(&lines).enumerate() {
            // Tolerance zero: the same bytes as glibc.
            assert_eq!(spec.format(v), *want, "{s} of {} (value {k})", args[k]);
            compared += 1;
        }
    }
    eprintln!(
        "cfmt agrees with {PRINTF} on {compared} conversions ({} values, {} specs)",
        vals.len(),
        specs.len()
    );
}
