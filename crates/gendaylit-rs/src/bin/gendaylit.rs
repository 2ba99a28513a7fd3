//! gendaylit: a Radiance sky (sun and Perez all-weather sky) from measured radiation.

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let argv0 = argv.first().map(String::as_str).unwrap_or("gendaylit");
    let o = gendaylit_rs::cli::run(argv0, &argv[1.min(argv.len())..]);
    let _ = std::io::stderr().write_all(o.stderr.as_bytes());
    let _ = std::io::stdout().write_all(o.stdout.as_bytes());
    let _ = std::io::stdout().flush();
    ExitCode::from(u8::try_from(o.status).unwrap_or(1))
}
