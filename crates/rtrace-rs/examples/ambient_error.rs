//! The error part of scripts/rpict-ambient-error.sh (issue 17, item 4): the luminance
//! error of our and the reference's rpict pictures, already reduced to 128 px by pfilt,
//! against a converged picture reduced the same way, and PNGs to look at.
//!
//! `ambient_error error NAME CONVERGED OURS REF` prints `NAME ours% ref% ratio`: the rms
//! over the reduced pixels of (L - L_conv) / L_conv (L: luminance, cd/m2), skipping pixels
//! the converged picture has black or over 30,000 cd/m2 (the sun and its mirror images,
//! which glare studies judge by solid angle: the measure of tests/rpict_bench.rs).
//!
//! `ambient_error png IN OUT [DIFF_AGAINST]` writes IN as an sRGB PNG at an exposure that
//! puts the median luminance at 18 % grey (a picture under 384
//! pixels wide blown up by whole pixels); with DIFF_AGAINST, instead a picture of the
//! relative difference (red: IN brighter, blue: IN darker, full colour at 10 %).

use rad_picture::{luminance, Picture};
use std::path::Path;
use std::process::ExitCode;

fn read(p: &str) -> Result<Picture, String> {
    Picture::read(Path::new(p)).map_err(|e| format!("{p}: {e}"))
}

/// RMS relative luminance difference of `test` against `conv` (same size).
fn rms_error(conv: &Picture, test: &Picture) -> Result<f64, String> {
    if (conv.width, conv.height) != (test.width, test.height) {
        return Err(format!(
            "pictures of different sizes: {}x{} and {}x{}",
            conv.width, conv.height, test.width, test.height
        ));
    }
    let (mut s2, mut n) = (0.0, 0usize);
    for (a, b) in conv.pixels.iter().zip(&test.pixels) {
        let la = luminance(*a) * conv.header.exposure.recip();
        let lb = luminance(*b) * test.header.exposure.recip();
        if la <= 0.0 || la > 30000.0 {
            continue;
        }
        let d = (lb - la) / la;
        s2 += d * d;
        n += 1;
    }
    if n == 0 {
        return Err("no pixel between 0 and 30,000 cd/m2 in the converged picture".into());
    }
    Ok((s2 / n as f64).sqrt())
}

fn png(input: &str, out: &str, against: Option<&str>) -> Result<(), String> {
    let mut p = read(input)?;
    let exposure = match against {
        Some(c) => {
            let c = read(c)?;
            if (c.width, c.height) != (p.width, p.height) {
                return Err(format!(
                    "{input} and the picture it is compared with differ in size"
                ));
            }
            for (q, r) in p.pixels.iter_mut().zip(&c.pixels) {
                let (lq, lr) = (luminance(*q), luminance(*r));
                let d = if lr > 0.0 {
                    ((lq - lr) / lr / 0.1) as f32
                } else {
                    0.0
                };
                *q = [d.max(0.0), 0.0, (-d).max(0.0)];
            }
            1.0
        }
        None => {
            let mut l: Vec<f64> = p
                .pixels
                .iter()
                .map(|c| luminance(*c))
                .filter(|v| *v > 0.0)
                .collect();
            l.sort_by(f64::total_cmp);
            let med = l.get(l.len() / 2).copied().unwrap_or(1.0) / 179.0;
            0.18 / med.max(1e-9)
        }
    };
    p.header.exposure = 1.0;
    // Reduced pictures are blown up (each pixel a square) to be looked at.
    let zoom = (384 / p.width.max(1)).max(1);
    if zoom > 1 {
        let mut big = Picture::new(p.width * zoom, p.height * zoom);
        for y in 0..big.height {
            for x in 0..big.width {
                big.pixels[y * big.width + x] = p.pixels[(y / zoom) * p.width + x / zoom];
            }
        }
        p.pixels = big.pixels;
        (p.width, p.height) = (big.width, big.height);
    }
    rad_picture::export::write_png(&p, Path::new(out), exposure).map_err(|e| e.to_string())
}

fn run(args: &[String]) -> Result<(), String> {
    match args {
        [cmd, name, conv, ours, reference] if cmd == "error" => {
            let c = read(conv)?;
            let eo = rms_error(&c, &read(ours)?)?;
            let er = rms_error(&c, &read(reference)?)?;
            println!("{name} {:.2} {:.2} {:.2}", 100.0 * eo, 100.0 * er, eo / er);
            Ok(())
        }
        [cmd, input, out] if cmd == "png" => png(input, out, None),
        [cmd, input, out, against] if cmd == "png" => png(input, out, Some(against)),
        _ => {
            Err("usage: ambient_error error NAME CONVERGED OURS REF | png IN OUT [AGAINST]".into())
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("ambient_error: fatal - {e}");
            ExitCode::FAILURE
        }
    }
}
