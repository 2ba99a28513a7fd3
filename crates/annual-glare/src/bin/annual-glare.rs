//! annual-glare: the seed paper's annual reflected-glare study from the command line (the
//! options and the study file: annual_glare::app).

use std::process::ExitCode;

fn main() -> ExitCode {
    rad_cli::run(|| annual_glare::app::run(std::env::args().skip(1).collect()))
}
