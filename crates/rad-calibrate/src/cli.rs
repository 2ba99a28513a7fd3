//! The three front ends as functions the binary calls: read the input, run the engine,
//! print the table, write the report (atomically) and the plot.

use std::path::{Path, PathBuf};

use crate::engine::{calibrate, Calibration, Dataset, Options};
use crate::measured::{read_midc_csv, read_solrad, read_srml};
use crate::sun::{beam_dataset, compare, model_check, SunSite};

/// The options every front end shares.
#[derive(Debug, Clone)]
pub struct CommonOptions {
    pub holdout: f64,
    pub seed: u64,
    pub report: PathBuf,
    pub plot: Option<PathBuf>,
}

/// The measured series formats of `sun --format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SunFormat {
    /// NREL MIDC CSV (local standard time).
    Midc,
    /// NOAA SOLRAD/SURFRAD daily file (UTC).
    Solrad,
    /// University of Oregon SRML (local standard time).
    Srml,
}

/// `--holdout`: a fraction strictly between 0 and 1.
pub fn parse_fraction(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|_| format!("expected a number in (0, 1), got \"{s}\""))?;
    if v > 0.0 && v < 1.0 {
        Ok(v)
    } else {
        Err(format!("the holdout fraction must be in (0, 1), got {v}"))
    }
}

fn file_name(p: &Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |f| f.to_string_lossy().into_owned(),
    )
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    annual_glare::checkpoint::write_atomic(path, bytes).map_err(|e| e.to_string())
}

fn run_engine(data: &Dataset, common: &CommonOptions, source: &str) -> Result<Calibration, String> {
    let opts = Options {
        holdout: common.holdout,
        seed: common.seed,
        ..Options::default()
    };
    calibrate(data, &opts).map_err(|e| format!("{source}: {e}"))
}

fn finish(
    data: &Dataset,
    cal: &Calibration,
    common: &CommonOptions,
    title: &str,
    extra: Option<(&str, serde_json::Value)>,
) -> Result<(), String> {
    print!("{}", cal.table());
    let mut json = serde_json::to_value(&cal.report).map_err(|e| e.to_string())?;
    if let (Some((key, value)), Some(map)) = (extra, json.as_object_mut()) {
        map.insert(key.to_string(), value);
    }
    let mut text = serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?;
    text.push('\n');
    write_atomic(&common.report, text.as_bytes())?;
    if let Some(plot) = &common.plot {
        crate::plot::write_plot(plot, data, cal, title)
            .map_err(|e| format!("{}: {e}", plot.display()))?;
    }
    Ok(())
}

/// `rad-calibrate table`.
pub fn table(
    data: &Path,
    observed: &str,
    predicted: &str,
    explain: &[String],
    common: &CommonOptions,
) -> Result<(), String> {
    let set =
        crate::table::read_table(data, observed, predicted, explain).map_err(|e| e.to_string())?;
    let cal = run_engine(&set, common, &data.display().to_string())?;
    let title = format!("{observed} against {predicted} ({})", file_name(data));
    finish(&set, &cal, common, &title, None)
}

/// `rad-calibrate image`.
pub fn image(
    measured: &Path,
    simulated: &Path,
    aux: &[PathBuf],
    mask: Option<&Path>,
    common: &CommonOptions,
) -> Result<(), String> {
    let set = crate::image::read_image_dataset(measured, simulated, aux, mask)
        .map_err(|e| e.to_string())?;
    let cal = run_engine(&set, common, &measured.display().to_string())?;
    let title = format!(
        "luminance of {} against {}",
        file_name(measured),
        file_name(simulated)
    );
    finish(&set, &cal, common, &title, None)
}

/// `rad-calibrate sun`.
pub fn sun(
    measured: &Path,
    site: &[f64],
    format: SunFormat,
    clear_only: bool,
    turbidity: Option<f64>,
    common: &CommonOptions,
) -> Result<(), String> {
    let site = SunSite::from_values(site).map_err(|e| e.to_string())?;
    if let Some(t) = turbidity {
        if !(1.0..=20.0).contains(&t) {
            return Err(format!("--turbidity: {t} is outside [1, 20]"));
        }
    }
    let samples = match format {
        SunFormat::Midc => read_midc_csv(measured),
        SunFormat::Solrad => read_solrad(measured),
        SunFormat::Srml => read_srml(measured),
    }
    .map_err(|e| e.to_string())?;
    let file = measured.display().to_string();
    let minutes = compare(
        &samples,
        &site,
        format == SunFormat::Solrad,
        clear_only,
        &file,
    )
    .map_err(|e| e.to_string())?;
    let set = beam_dataset(&minutes);
    let cal = run_engine(&set, common, &file)?;
    let model = model_check(&minutes, &site, turbidity);
    let a = &model.attenuated_sun;
    println!(
        "luminous efficacy: {}; precipitable water {}",
        model.luminous_efficacy_model, model.precipitable_water
    );
    println!(
        "gensky sun / measured beam: {:.3} at the highest sun{}",
        model.gensky_over_measured_at_highest_sun,
        model
            .gensky_over_measured_below_15_degrees
            .map_or(String::new(), |[lo, hi]| format!(
                ", {lo:.3} to {hi:.3} below 15 degrees"
            ))
    );
    let stats = |e: &crate::engine::ErrorStats| {
        format!(
            "rmse_log {} rmse_rel {:.4} mbe_rel {:.4}",
            e.rmse_log.map_or("-".to_string(), |v| format!("{v:.4}")),
            e.rmse_rel,
            e.mbe_rel
        )
    };
    println!("gensky sun:      {}", stats(&model.gensky_sun));
    println!(
        "attenuated sun (gensky-rs {}, {}): {}",
        a.options,
        if a.fitted {
            "turbidity fitted here"
        } else {
            "turbidity given"
        },
        stats(&a.error)
    );
    println!(
        "gensky sky (diffuse horizontal): {}",
        stats(&model.gensky_sky)
    );
    let value = serde_json::to_value(&model).map_err(|e| e.to_string())?;
    let title = format!("beam of {} against gensky's sun", file_name(measured));
    finish(&set, &cal, common, &title, Some(("sun_model", value)))
}
