//! rad-calibrate's readers (CSV tables, MIDC, SOLRAD and SRML series) and the engine on
//! whatever they accept: errors, never panics. The first byte picks the reader.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rad_calibrate::engine::{calibrate, Options};
use rad_calibrate::measured::{parse_midc_csv, parse_solrad, parse_srml};
use rad_calibrate::sun::{beam_dataset, compare, SunSite};
use rad_calibrate::table::parse_table;

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    let opts = Options::default();
    match which % 4 {
        0 => {
            if let Ok(d) = parse_table(&text, "fuzz.csv", "o", "p", &[]) {
                let _ = calibrate(&d, &opts);
            }
        }
        k => {
            let samples = match k {
                1 => parse_midc_csv(&text, "fuzz.csv"),
                2 => parse_solrad(&text, "fuzz.dat"),
                _ => parse_srml(&text, "fuzz.txt"),
            };
            if let Ok(s) = samples {
                let site = SunSite::from_values(&[39.742, 105.18, 105.0, 1829.0]).unwrap();
                if let Ok(m) = compare(&s, &site, k == 2, false, "fuzz") {
                    let _ = calibrate(&beam_dataset(&m), &opts);
                }
            }
        }
    }
});
