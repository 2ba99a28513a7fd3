//! evalglare: glare sources and glare indices of an HDR picture (evalglare 3.06's command line).

use evalglare_rs::io::{read_input, write_picture};
use evalglare_rs::options::{parse, Command, RELEASENAME};
use evalglare_rs::{evaluate, reflected};
use rad_cli::cfmt::fmt_f;
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().collect();
    let args = &argv[1..];
    let opts = match parse(args) {
        Ok(Command::Version) => {
            println!("{RELEASENAME} ");
            return ExitCode::from(1);
        }
        Ok(Command::Evaluate(o)) => o,
        Err(e) => return rad_cli::fatal(e),
    };
    // The command line as evalglare records it in the pictures it writes.
    let mut cline = String::new();
    for a in &argv {
        cline.push_str(a);
        cline.push(' ');
    }
    cline.push('\n');
    cline.push_str(RELEASENAME);
    cline.push('\n');

    let picture = opts.picture.clone().unwrap_or_else(|| "-".to_string());
    let input = match read_input(&picture) {
        Ok(i) => i,
        Err(e) => return rad_cli::fatal(e),
    };
    let mask = match &opts.mask {
        Some(m) => match read_input(m) {
            Ok(i) => Some(i),
            Err(e) => return rad_cli::fatal(e),
        },
        None => None,
    };
    let reflected_input = if opts.reflected {
        Some(input.clone())
    } else {
        None
    };
    let report = match evaluate(input, mask.as_ref(), &opts, &cline) {
        Ok(r) => r,
        Err(e) => return rad_cli::fatal(e),
    };
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(report.stdout.as_bytes());
    if let Some(inp) = reflected_input {
        match reflected_line(&inp, &opts) {
            Ok(line) => {
                let _ = out.write_all(line.as_bytes());
            }
            Err(e) => return rad_cli::fatal(e),
        }
    }
    let _ = out.flush();
    for (file, pic) in &report.files {
        if let Err(e) = write_picture(file, pic) {
            return rad_cli::fatal(e);
        }
    }
    ExitCode::from(report.status)
}

/// The -RG output line (this project's addition).
fn reflected_line(
    inp: &evalglare_rs::Input,
    opts: &evalglare_rs::Options,
) -> Result<String, Box<dyn std::error::Error>> {
    let view = match &opts.user_view {
        Some(uv) => {
            let mut v = uv.view.clone();
            v.setup()
                .map_err(|m| format!("error: invalid view specified: {m}"))?;
            v
        }
        None => inp
            .view
            .clone()
            .ok_or_else(|| evalglare_rs::EvalError::NoView.to_string())?,
    };
    let (nx, ny) = (inp.nx, inp.ny);
    // Back to rad-picture's row order (row 0 = top) for the library function.
    let to_rows = |c: &[[f32; 3]]| -> Vec<[f32; 3]> {
        let mut v = vec![[0f32; 3]; nx * ny];
        for x in 0..nx {
            for y in 0..ny {
                v[(ny - 1 - y) * nx + x] = c[x * ny + y];
            }
        }
        v
    };
    let pixels = to_rows(&inp.color);
    let mask = match &opts.reflected_mask {
        Some(m) => {
            let mi = read_input(m)?;
            if mi.nx != nx || mi.ny != ny {
                return Err(format!(
                    "error: reflected-glare mask {m} is {}x{}, the picture {}x{}",
                    mi.nx, mi.ny, nx, ny
                )
                .into());
            }
            Some(to_rows(&mi.color))
        }
        None => None,
    };
    let geom = reflected::ReflectedGeometry::new(&view, nx, ny);
    let r = reflected::reflected_glare(
        &geom,
        &pixels,
        1.0,
        mask.as_deref(),
        opts.reflected_threshold,
    );
    Ok(format!(
        "reflected_glare:threshold,pixels,omega,E_c,E_c_view,omega_subtended,d_r,E_r,hazard: {} {} {} {} {} {} {} {} {}\n",
        r.threshold,
        r.pixels,
        fmt_f(r.solid_angle, 10),
        fmt_f(r.corneal_irradiance, 6),
        fmt_f(r.corneal_irradiance_view, 6),
        fmt_f(r.subtended_angle, 6),
        fmt_f(r.retinal_diameter, 8),
        fmt_f(r.retinal_irradiance, 6),
        r.hazard.to_string().replace(' ', "_")
    ))
}
