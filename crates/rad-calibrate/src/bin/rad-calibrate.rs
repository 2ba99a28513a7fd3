//! rad-calibrate: measured against simulated, the residual traced to an effect the model
//! lacks, the error before and after (see the crate's documentation).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use rad_calibrate::cli::{self, CommonOptions, SunFormat};

#[derive(Parser)]
#[command(
    name = "rad-calibrate",
    version,
    about = "Close the loop between measurement and simulation"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args)]
struct Common {
    /// Fraction of rows (pixels, minutes) held out of every fit, in (0, 1).
    #[arg(long, default_value_t = 0.25, value_parser = cli::parse_fraction)]
    holdout: f64,
    /// Seed of the holdout and cross-validation split.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The JSON report.
    #[arg(long)]
    report: PathBuf,
    /// A PNG plot of the residual against each effect's variable, before and after.
    #[arg(long)]
    plot: Option<PathBuf>,
}

impl Common {
    fn options(&self) -> CommonOptions {
        CommonOptions {
            holdout: self.holdout,
            seed: self.seed,
            report: self.report.clone(),
            plot: self.plot.clone(),
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Rows of a CSV file: observed and predicted columns and candidate columns. A
    /// column's name gives its kind and so its physical forms: angle, incidence, theta,
    /// zenith or deg (values in [0, 90]) an angle in degrees (Fresnel, lobe
    /// width); radius or radial a radius (fall-off); air_mass an air mass (extinction);
    /// time, minute, hour, clock, second or date a time axis (offset); altitude or
    /// elevation none; else a level (power law). Every column also gets a constant scale
    /// and a spline.
    Table {
        #[arg(long)]
        data: PathBuf,
        #[arg(long)]
        observed: String,
        #[arg(long)]
        predicted: String,
        /// Candidate columns, comma-separated (default: every other numeric column).
        #[arg(long, value_delimiter = ',')]
        explain: Vec<String>,
        #[command(flatten)]
        common: Common,
    },
    /// Per pixel, a measured against a simulated picture of the same size and view.
    Image {
        #[arg(long)]
        measured: PathBuf,
        #[arg(long)]
        simulated: PathBuf,
        /// Further candidate pictures (e.g. incidence angle or distance written by rtrace).
        #[arg(long, num_args = 1..)]
        aux: Vec<PathBuf>,
        /// Pixels whose mask value is zero are left out.
        #[arg(long)]
        mask: Option<PathBuf>,
        #[command(flatten)]
        common: Common,
    },
    /// A measured irradiance series against gensky's sun for the same times and site.
    Sun {
        #[arg(long)]
        measured: PathBuf,
        /// Latitude (degrees north), longitude and standard meridian (degrees west, as
        /// gensky's -o and -m), elevation (m).
        #[arg(long, num_args = 4, value_names = ["LAT", "LON", "MERIDIAN", "ELEVATION_M"], allow_negative_numbers = true)]
        site: Vec<f64>,
        #[arg(long, value_enum, default_value = "midc")]
        format: SunFormat,
        /// Only minutes of a clear sky (direct normal above 120 W/m2, the WMO sunshine
        /// threshold, and sky clearness above 4.5).
        #[arg(long)]
        clear_only: bool,
        /// Linke turbidity of the attenuated sun to check (default: fitted).
        #[arg(long)]
        turbidity: Option<f64>,
        #[command(flatten)]
        common: Common,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    rad_cli::run(|| match cli.command {
        Command::Table {
            data,
            observed,
            predicted,
            explain,
            common,
        } => cli::table(&data, &observed, &predicted, &explain, &common.options()),
        Command::Image {
            measured,
            simulated,
            aux,
            mask,
            common,
        } => cli::image(
            &measured,
            &simulated,
            &aux,
            mask.as_deref(),
            &common.options(),
        ),
        Command::Sun {
            measured,
            site,
            format,
            clear_only,
            turbidity,
            common,
        } => cli::sun(
            &measured,
            &site,
            format,
            clear_only,
            turbidity,
            &common.options(),
        ),
    })
}
