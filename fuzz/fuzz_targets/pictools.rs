//! Fuzz the picture tools' parsers: a pcomb expression (with the picture functions and
//! any offsets) over a small picture with a view, or -x/-y size expressions; total's
//! input records. Any input must give output or an error message, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

/// A 7 x 5 angular fisheye picture written once, for pcomb to read.
fn picture() -> &'static str {
    static PATH: OnceLock<String> = OnceLock::new();
    PATH.get_or_init(|| {
        let path = std::env::temp_dir().join(format!("pictools-fuzz-{}.hdr", std::process::id()));
        let mut bytes = b"#?RADIANCE\nVIEW= -vta -vh 180 -vv 180\nFORMAT=32-bit_rle_rgbe\n\n-Y 5 +X 7\n".to_vec();
        for i in 0..35u8 {
            bytes.extend_from_slice(&[i * 7, 200 - i, i, 128 + (i % 5)]);
        }
        std::fs::write(&path, bytes).unwrap();
        path.to_string_lossy().into_owned()
    })
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest).into_owned();
    let mut out = Vec::new();
    let argv: Vec<String> = match mode % 3 {
        0 => ["pcomb", "-w", "-e", &text, picture()].map(String::from).to_vec(),
        1 => {
            let (x, y) = text.split_once('\n').unwrap_or((&text, "ymax"));
            // sizes capped so that a run stays short, the expressions parsed as given
            let (x, y) = (format!("min(64,({x}))"), format!("min(64,({y}))"));
            ["pcomb", "-w", "-x", &x, "-y", &y, "-e", "ro=li(1,x-3,y-2);go=S(1);bo=Dz(1)", picture()]
                .map(String::from)
                .to_vec()
        }
        _ => {
            let _ = rad_pictools::total::run_on(&[String::from("total")], &mut text.as_bytes(), &mut out);
            return;
        }
    };
    let _ = rad_pictools::pcomb::run(&argv, &mut out);
});
