//! pfilt: filter a Radiance picture (a drop-in for Radiance's pfilt).
fn main() -> std::process::ExitCode {
    let argv: Vec<String> = std::env::args().collect();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::with_capacity(1 << 20, stdout.lock());
    rad_pictools::main_with(|| rad_pictools::pfilt::run(&argv, &mut out))
}
