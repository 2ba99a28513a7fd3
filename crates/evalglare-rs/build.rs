//! Links glibc's vector math library (libmvec.so.1), whose two-lane sine and cosine evalglare
//! 3.06's binary calls in `setview` (see src/mvec.rs). Where the linker cannot find it (not
//! an x86_64 glibc target, or no libmvec.so.1 on the linker's path), the crate builds with
//! scalar sin/cos instead and says so in a build warning; -vth and -vts view sizes then differ
//! from 3.06's in the last bits.

use std::process::Command;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(libmvec)");
    println!("cargo::rerun-if-changed=build.rs");
    let var = |k: &str| std::env::var(k).unwrap_or_default();
    let glibc_x86_64 = var("CARGO_CFG_TARGET_ARCH") == "x86_64"
        && var("CARGO_CFG_TARGET_OS") == "linux"
        && var("CARGO_CFG_TARGET_ENV") == "gnu";
    if !glibc_x86_64 {
        println!("cargo::warning=evalglare-rs: no libmvec on this target; scalar sin/cos in setview (-vth/-vts views differ from evalglare 3.06 in the last bits)");
        return;
    }
    // The C compiler is rustc's linker on this target: ask it where it finds the library.
    let found = Command::new("cc")
        .arg("-print-file-name=libmvec.so.1")
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|p| p.starts_with('/') && std::path::Path::new(p).exists());
    match found {
        Some(_) => {
            // The versioned name: libmvec.so (the development link) may not be installed.
            println!("cargo::rustc-link-lib=dylib:+verbatim=libmvec.so.1");
            println!("cargo::rustc-cfg=libmvec");
        }
        None => println!("cargo::warning=evalglare-rs: libmvec.so.1 not found by cc; scalar sin/cos in setview (-vth/-vts views differ from evalglare 3.06 in the last bits)"),
    }
}
