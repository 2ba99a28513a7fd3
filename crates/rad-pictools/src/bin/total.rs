//! total: sum up columns (a drop-in for Radiance's total).
fn main() -> std::process::ExitCode {
    let argv: Vec<String> = std::env::args().collect();
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let status = rad_pictools::total::run_on(&argv, &mut stdin.lock(), &mut out);
    let _ = std::io::Write::flush(&mut out);
    std::process::ExitCode::from(status)
}
