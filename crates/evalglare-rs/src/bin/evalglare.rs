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
        Err(e) => return message(e, true),
    };
    let mask = match &opts.mask {
        Some(m) => match read_input(m) {
            Ok(i) => Some(i),
            Err(e) => {
                // 3.06 goes on with its 512 x 512 default picture as the mask, which
                // then has another size than the picture (unless it is 512 x 512)
                let _ = message(&e, true);
                let main = (input.nx, input.ny);
                if main != (512, 512) {
                    let size = evalglare_rs::EvalError::MaskSize {
                        main,
                        mask: (512, 512),
                    };
                    return mask_size_message(size);
                }
                return ExitCode::from(1);
            }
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
        // 3.06 ends "task position outside picture!! exit..." without a newline
        Err(e @ evalglare_rs::EvalError::MaskSize { .. }) => return mask_size_message(e),
        Err(e) => {
            let newline = !matches!(e, evalglare_rs::EvalError::TaskOutside);
            return message(e, newline);
        }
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

/// An error as evalglare 3.06 prints it: the message alone on stderr (no program name,
/// no "fatal"), exit status 1.
fn message(e: impl std::fmt::Display, newline: bool) -> ExitCode {
    let mut err = std::io::stderr().lock();
    let _ = write!(err, "{e}");
    if newline {
        let _ = writeln!(err);
    }
    ExitCode::from(1)
}

/// 3.06's mask size error: two lines on stderr, the two sizes on stdout.
fn mask_size_message(e: evalglare_rs::EvalError) -> ExitCode {
    if let evalglare_rs::EvalError::MaskSize { main, mask } = e {
        let _ = message(&e, true);
        let mut out = std::io::stdout().lock();
        let _ = write!(
            out,
            "resolution main image : {}x{}\nresolution masking image : {}x{}\n",
            main.0, main.1, mask.0, mask.1
        );
        let _ = out.flush();
    }
    ExitCode::from(1)
}
