//! epw2wea against the reference epw2wea's runs (scripts/golden-epw2wea.sh): the same
//! .wea byte for byte, standard output and exit status, on the PVGIS year and on damaged
//! pieces of it. Standard error must be the reference's once our added warning lines
//! (`epw2wea: warning - file:line: ...`) are taken out; the damaged inputs must have them.

use std::path::PathBuf;
use std::process::Command;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

fn fnv64(b: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &x in b {
        h = (h ^ u64::from(x)).wrapping_mul(0x100_0000_01b3);
    }
    format!("{h:016x}")
}

#[test]
fn epw2wea_matches_reference_on_every_golden_case() {
    let text =
        std::fs::read_to_string(fixtures().join("golden/epw2wea/cases.jsonl")).expect("goldens");
    let pvgis = std::fs::read(fixtures().join("weather/pvgis-tmy-45n-8e-2005-2023.epw"))
        .expect("pvgis epw");
    let mut n = 0;
    let mut warned = Vec::new();
    for line in text.lines() {
        let c: serde_json::Value = serde_json::from_str(line).expect("json");
        let name = c["name"].as_str().expect("name");
        let dir = tempfile::tempdir().expect("temp dir");
        match c["epw"].as_str() {
            Some("@pvgis") => std::fs::write(dir.path().join("in.epw"), &pvgis).expect("write"),
            Some(t) => std::fs::write(dir.path().join("in.epw"), t.as_bytes()).expect("write"),
            None => {}
        }
        let args: Vec<String> = c["args"]
            .as_array()
            .expect("args")
            .iter()
            .map(|a| match a.as_str().expect("arg") {
                "IN" => "in.epw".to_string(),
                "OUT" => "out.wea".to_string(),
                o => o.to_string(),
            })
            .collect();
        let o = Command::new(env!("CARGO_BIN_EXE_epw2wea"))
            .args(&args)
            .current_dir(dir.path())
            .output()
            .expect("run epw2wea");
        assert_eq!(
            o.status.code(),
            c["status"].as_i64().map(|s| s as i32),
            "{name}: status"
        );
        assert_eq!(
            String::from_utf8_lossy(&o.stdout),
            c["stdout"].as_str().expect("stdout"),
            "{name}: stdout"
        );
        let stderr = String::from_utf8_lossy(&o.stderr);
        let ours: String = stderr
            .lines()
            .filter(|l| !l.starts_with("epw2wea: warning - "))
            .map(|l| format!("{l}\n"))
            .collect();
        assert_eq!(
            ours,
            c["stderr"].as_str().expect("stderr"),
            "{name}: stderr"
        );
        if stderr.contains("warning - in.epw:") {
            warned.push(name.to_string());
        }
        let wea = std::fs::read(dir.path().join("out.wea")).ok();
        if let Some(h) = c["wea_fnv64"].as_str() {
            let w = wea.expect("a .wea");
            assert_eq!(
                w.len() as u64,
                c["wea_len"].as_u64().expect("len"),
                "{name}: .wea length"
            );
            assert_eq!(fnv64(&w), h, "{name}: .wea hash");
        } else {
            assert_eq!(
                wea.map(|w| String::from_utf8_lossy(&w).into_owned())
                    .as_deref(),
                c["wea"].as_str(),
                "{name}: .wea"
            );
        }
        n += 1;
    }
    assert_eq!(n, 34, "golden case count");
    for damaged in [
        "truncated_mid_line",
        "missing_9999",
        "missing_minus_9999_9",
        "negative_irradiance",
        "short_line",
        "garbage_line",
        "text_in_dni",
    ] {
        assert!(
            warned.iter().any(|w| w == damaged),
            "{damaged}: no file:line warning (warned: {warned:?})"
        );
    }
    assert!(
        !warned.iter().any(|w| w == "piece" || w == "pvgis_year"),
        "warnings on intact files: {warned:?}"
    );
}
