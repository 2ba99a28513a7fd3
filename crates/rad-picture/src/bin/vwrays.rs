//! vwrays: compute the rays of a view or picture (a drop-in for Radiance's vwrays).
fn main() -> std::process::ExitCode {
    let argv: Vec<String> = std::env::args().collect();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let stdin = std::io::stdin();
    match rad_picture::vwrays::run(&argv, &mut stdin.lock(), &mut out) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            let _ = std::io::Write::flush(&mut out);
            eprintln!("{e}");
            std::process::ExitCode::from(1)
        }
    }
}
