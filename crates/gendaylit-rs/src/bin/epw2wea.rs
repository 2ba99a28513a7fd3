//! epw2wea: an EnergyPlus weather file (.epw) to Radiance's .wea format.

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let o = gendaylit_rs::epw2wea::run(&args);
    let _ = std::io::stderr().write_all(&o.stderr);
    let _ = std::io::stdout().write_all(&o.stdout);
    let _ = std::io::stdout().flush();
    ExitCode::from(u8::try_from(o.status).unwrap_or(1))
}
