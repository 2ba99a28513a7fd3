//! Weather readers (EPW, TMY3, .wea) and epw2wea's fscanf emulation on arbitrary bytes:
//! they may refuse, never panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    // Steer a share of the inputs into each format's reader.
    for prefix in ["", "LOCATION,a,b,c,d,e,45,8,1,250\n", "place x\n", "1,\"A\",NC,-5.0,36.1,-79.9,273\n"] {
        let _ = gendaylit_rs::weather::parse("fuzz", &format!("{prefix}{text}"));
    }
    let _ = gendaylit_rs::epw2wea::convert("fuzz", data, false);
    let mut epw = b"LOCATION,".to_vec();
    epw.extend_from_slice(data);
    let _ = gendaylit_rs::epw2wea::convert("fuzz", &epw, true);
});
