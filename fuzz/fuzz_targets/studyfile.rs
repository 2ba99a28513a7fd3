//! annual-glare's study file (TOML, with its view lists) and viewpoint file readers on arbitrary bytes: they may
//! refuse, never panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let dir = std::path::Path::new("/nonexistent");
    let _ = annual_glare::studyfile::parse(&text, "fuzz.toml", dir);
    // a valid prefix steers inputs past the first table
    let _ = annual_glare::studyfile::parse(&format!("name = \"x\"\n[site]\n{text}"), "fuzz.toml", dir);
    // and into the viewpoint lists (points with directions, rings around an eye point)
    let _ = annual_glare::studyfile::parse(&format!("[[view_points]]\nname = \"a\"\n{text}"), "fuzz.toml", dir);
    let _ = annual_glare::studyfile::parse(
        &format!("[[view_rings]]\nname = \"r\"\npoint = [0, 0, 1]\n{text}"),
        "fuzz.toml",
        dir,
    );
    let _ = annual_glare::studyfile::glob_match(&text, "A1.panel001");
});
