//! Fuzz pfilt's option and picture handling: the first line of the input is the command
//! line (words after "pfilt"), the rest is the picture read as standard input; a second
//! mode puts a fixed, valid 9 x 7 picture after fuzzed header lines. Any input must give
//! a picture or an error message, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

/// A 9 x 7 picture's pixels (flat RGBE), with one bright pixel for the star patterns.
fn pixels() -> Vec<u8> {
    let mut v = b"-Y 7 +X 9\n".to_vec();
    for i in 0..63u8 {
        let e = if i == 30 { 140 } else { 126 + i % 4 };
        v.extend_from_slice(&[40 + i * 3, 200 - i * 2, 90 + i, e]);
    }
    v
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let nl = rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len());
    let words = String::from_utf8_lossy(&rest[..nl]).into_owned();
    let mut argv = vec!["pfilt".to_string()];
    argv.extend(words.split_ascii_whitespace().take(24).map(String::from));
    let body = rest.get(nl + 1..).unwrap_or(&[]);
    let picture = if mode % 2 == 0 {
        body.to_vec()
    } else {
        let mut p = b"#?RADIANCE\n".to_vec();
        p.extend_from_slice(body);
        p.extend_from_slice(b"\n\n");
        p.extend_from_slice(&pixels());
        p
    };
    // a file name on the fuzzed command line is opened and read (nothing is written)
    let mut out = Vec::new();
    let _ = rad_pictools::pfilt::run_on_bytes(&argv, &picture, &mut out, 1 << 16);
});
