//! Fuzz evalglare's option parsing and picture input, and the evaluation behind them: the
//! first line of the input is the command line (words after "evalglare"; words naming
//! files are dropped, so nothing outside is read), the rest is the picture; a second mode
//! puts a fixed, valid 12 x 10 fisheye after fuzzed header lines. Any input must give a
//! report or an error message, never a panic.
#![no_main]

use evalglare_rs::io::read_input_bytes;
use evalglare_rs::{evaluate, parse, Command};
use libfuzzer_sys::fuzz_target;

/// A 12 x 10 picture's pixels (flat RGBE), bright towards one corner, one very bright pixel.
fn pixels() -> Vec<u8> {
    let mut v = b"-Y 10 +X 12\n".to_vec();
    for i in 0..120u8 {
        let e = if i == 57 { 150 } else { 128 + (i % 12) / 3 };
        v.extend_from_slice(&[90 + i, 120 + i / 2, 60 + i, e]);
    }
    v
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let nl = rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len());
    let words = String::from_utf8_lossy(&rest[..nl]).into_owned();
    let args: Vec<String> = words
        .split_ascii_whitespace()
        .take(32)
        .filter(|w| !w.contains('/') && !w.contains('.') || w.parse::<f64>().is_ok())
        .map(String::from)
        .collect();
    let body = rest.get(nl + 1..).unwrap_or(&[]);
    let picture = if mode % 2 == 0 {
        body.to_vec()
    } else {
        let mut p = b"#?RADIANCE\nVIEW= -vta -vh 180 -vv 180\n".to_vec();
        p.extend_from_slice(body);
        p.extend_from_slice(b"\n\n");
        p.extend_from_slice(&pixels());
        p
    };
    let opts = match parse(&args) {
        Ok(Command::Evaluate(o)) => o,
        _ => return,
    };
    let Ok(input) = read_input_bytes(picture, "fuzz") else {
        return;
    };
    // Keep each run short: the evaluation is quadratic in the search radius.
    if input.nx * input.ny > 4096 {
        return;
    }
    let _ = evaluate(input, None, &opts, "evalglare\n");
});
