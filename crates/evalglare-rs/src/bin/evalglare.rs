//! evalglare: glare sources and glare indices of an HDR picture (evalglare 3.06's command line).

use evalglare_rs::io::{read_input, write_picture};
use evalglare_rs::options::{parse, Command, OptionError, RELEASENAME, USAGE};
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
        Ok(Command::AgeRefused) => {
            println!("age factor not supported any more ");
            return ExitCode::from(1);
        }
        Ok(Command::Evaluate(o)) => o,
        // 3.06's words: the usage text alone, "progname: ..." for view files.
        Err(OptionError::Usage(_)) => {
            eprintln!("{}", USAGE.replacen("evalglare", &progname(&argv), 1));
            return ExitCode::from(1);
        }
        Err(OptionError::ViewFile(m)) => {
            eprintln!("{}: {m}", progname(&argv));
            return ExitCode::from(1);
        }
        // An option without its value (3.06 crashes) or with a value that is no number
        // (3.06 takes atof's 0): refused, in Radiance's style.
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

    // 3.06 reads the mask while it reads the options (a failure is reported and it goes
    // on), then refuses masking with zones, then reads the picture.
    let mask_read = opts.mask.as_ref().map(|m| {
        let r = read_input(m);
        if let Err(e) = &r {
            let _ = message(e, true);
        }
        r
    });
    if opts.mask.is_some() && opts.zones > 0 {
        return message(evalglare_rs::EvalError::MaskAndZones.stderr_text(), false);
    }
    let picture = opts.picture.clone().unwrap_or_else(|| "-".to_string());
    let input = match read_input(&picture) {
        Ok(i) => i,
        Err(e) => return message(e, true),
    };
    let mask = match mask_read {
        Some(Ok(i)) => Some(i),
        Some(Err(_)) => {
            // 3.06 goes on with its 512 x 512 default picture as the mask, which then has
            // another size than the picture (unless it is 512 x 512)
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
        Err(e) => return message(e.stderr_text(), false),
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

/// evalglare's program name as 3.06 takes it from argv[0] (fixargv0: the file name
/// without its directory).
fn progname(argv: &[String]) -> String {
    let a0 = argv.first().map(String::as_str).unwrap_or("evalglare");
    a0.rsplit('/').next().unwrap_or(a0).to_string()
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
