//! Fuzz the lamp table reader (pfilt -t's lamp.tab, rad_pictools::lamps) and its pattern
//! matcher: the input up to the first 0xff byte is the table, the rest lamp names (one a
//! line) looked up in it and matched against every line taken as a pattern. Any input
//! must give a table or a lamps.c message, never a panic or a hang.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rad_pictools::lamps::{rexpr::Pattern, LampTable};

fuzz_target!(|data: &[u8]| {
    let split = data.iter().position(|&c| c == 0xff).unwrap_or(data.len());
    let (table, names) = data.split_at(split);
    let names: Vec<&[u8]> = names.get(1..).unwrap_or(&[]).split(|&c| c == b'\n').collect();
    match LampTable::parse(table, "fuzz.tab") {
        Ok(t) => {
            for n in &names {
                let _ = t.find(n);
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
    for line in table.split(|&c| c == b'\n').take(16) {
        for ignore_case in [false, true] {
            if let Ok(p) = Pattern::compile(line, ignore_case) {
                for n in names.iter().take(8) {
                    let mut subject = n.to_vec();
                    subject.push(0);
                    let _ = p.find_in(&subject, 0);
                }
            }
        }
    }
});
