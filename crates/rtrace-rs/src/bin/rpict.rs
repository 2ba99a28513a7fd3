//! rpict: render a Radiance picture (drop-in for Radiance's rpict).

use rtrace_rs::rpict::{parse_args, run, Command};

fn main() -> std::process::ExitCode {
    rtrace_rs::alloc_tuning::keep_freed_memory();
    rad_cli::run(|| {
        let argv: Vec<String> = std::env::args().skip(1).collect();
        match parse_args(&argv)? {
            Command::Version => {
                println!("{}", rtrace_rs::rtrace::software_id());
                Ok(())
            }
            Command::Defaults(text) => {
                print!("{text}");
                Ok(())
            }
            Command::Render(o) => run(*o),
        }
    })
}
