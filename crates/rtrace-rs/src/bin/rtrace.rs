//! rtrace: trace rays from the standard input (Radiance drop-in).
fn main() -> std::process::ExitCode {
    rtrace_rs::alloc_tuning::keep_freed_memory();
    let args: Vec<String> = std::env::args().collect();
    rad_cli::run(|| rtrace_rs::rtrace::main(&args))
}
