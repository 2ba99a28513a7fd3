//! Fuzz Radiance's .fnt vector font reader (rad-font, used by rtrace-rs's text patterns
//! and falsecolor-rs's legends): any text must load or fail with an error that names the
//! file and a line of it, and the three text spacings of whatever loads must not panic
//! (any inter-character spacing, as a text pattern's spacing argument can give) and must
//! return two more spacings than characters.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rad_font::{Font, FontError};

fuzz_target!(|data: &[u8]| {
    // 5 bytes of spacing parameters, then the font text; a NUL ends it and starts the
    // line of text to space
    if data.len() < 5 {
        return;
    }
    let cis = i32::from_le_bytes([data[0], data[1], data[2], data[3]]);
    let nsi = usize::from(data[4] % 8);
    let rest = &data[5..];
    let (font_text, line) = match rest.iter().position(|&c| c == 0) {
        Some(i) => (&rest[..i], &rest[i + 1..]),
        None => (rest, &b"Fuzz 12.5  cd/m2\t|~"[..]),
    };
    let text = String::from_utf8_lossy(font_text);
    match Font::parse(&text, "fuzz.fnt") {
        Ok(font) => {
            let n = line.len() + 2;
            assert_eq!(font.uniform_spacing(line).0.len(), n);
            assert_eq!(font.squeezed_spacing(line, cis).0.len(), n);
            assert_eq!(font.proportional_spacing(line, cis, nsi).0.len(), n);
            // the spacings rtrace-rs's text patterns ask for (text.c: -i and i, 3)
            assert_eq!(font.squeezed_spacing(line, cis.wrapping_neg()).0.len(), n);
            assert_eq!(font.proportional_spacing(line, cis, 3).0.len(), n);
            for c in 0..=255u8 {
                if let Some(g) = font.glyph(c) {
                    assert!(g.vertices.len() <= 32000);
                }
            }
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.contains("\"fuzz.fnt\""), "{msg}");
            match e {
                FontError::Syntax { line, .. } => {
                    let lines = text.lines().count().max(1);
                    assert!((1..=lines).contains(&line), "line {line} of {lines}: {msg}");
                }
                FontError::Open { .. } => panic!("parse cannot fail to open: {msg}"),
            }
        }
    }
});
