//! pcomb: combine Radiance pictures (a drop-in for Radiance's pcomb).
fn main() -> std::process::ExitCode {
    let argv: Vec<String> = std::env::args().collect();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::with_capacity(1 << 20, stdout.lock());
    rad_pictools::main_with(|| rad_pictools::pcomb::run(&argv, &mut out))
}
