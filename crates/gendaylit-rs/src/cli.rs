//! gendaylit's command line, read the way gendaylit 6.0a reads it (options told apart by
//! their second character, numbers through C `atof`/`atoi`, later options overriding
//! earlier ones), and a whole run as a value: standard output, standard error, exit
//! status. The binary and the golden tests share [`run`].

use std::f64::consts::PI;

use rad_cli::cfmt::fmt_f;
use rad_cli::cnum::{atof, atoi};

use crate::daylit::{DaylitParams, End, InputForm, When, LOCUS_CIE};
use crate::perez;

/// What a gendaylit run printed and how it ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outcome {
    pub stdout: String,
    pub stderr: String,
    pub status: i32,
}

fn usage(progname: &str, msg: &str) -> Outcome {
    let mut e = String::new();
    if !msg.is_empty() {
        e.push_str(&format!("{progname}: Use error - {msg}\n\n"));
    }
    e.push_str(&format!(
        "Usage: {progname}      month day hour [-y year]\t[...]\n"
    ));
    e.push_str(&format!(
        "   or: {progname} -ang altitude azimuth\t\t[...]\n"
    ));
    e.push_str("\t\tfollowed by:\t  -P          epsilon delta [options]\n");
    e.push_str("\t\t\t or:\t  [-W|-L|-G]  direct_value diffuse_value [options]\n");
    e.push_str("\t\t\t or:\t  -E          global_irradiance [options]\n\n");
    e.push_str("    Description:\n");
    e.push_str("\t-P epsilon delta  (these are the Perez parameters) \n");
    e.push_str("\t-W direct-normal-irradiance diffuse-horizontal-irradiance (W/m^2)\n");
    e.push_str("\t-L direct-normal-illuminance diffuse-horizontal-illuminance (lux)\n");
    e.push_str("\t-G direct-horizontal-irradiance diffuse-horizontal-irradiance (W/m^2)\n");
    e.push_str("\t-E global-horizontal-irradiance (W/m^2)\n\n");
    e.push_str("\tOutput specification with option:\n");
    e.push_str("\t-O [0|1|2]  (0=output in W/m^2/sr visible, 1=output in W/m^2/sr solar, 2=output in candela/m^2), default is 0 \n");
    e.push_str("\tgendaylit version 2.5 (2018/04/18)  \n\n");
    Outcome {
        stdout: String::new(),
        stderr: e,
        status: 1,
    }
}

/// C's `(int)` of a double as x86-64 computes it: out of range or NaN gives INT_MIN.
fn c_int(x: f64) -> i32 {
    if x.is_nan() || x >= 2147483648.0 || x <= -2147483649.0 {
        i32::MIN
    } else {
        x as i32
    }
}

/// gendaylit's `-defaults` listing.
fn defaults() -> String {
    let p = DaylitParams::default();
    format!(
        "-g {}\t\t\t# Ground plane reflectance\n-t {}\t\t\t# Atmospheric betaturbidity\n-a {}\t\t\t# Site latitude (degrees)\n-o {}\t\t\t# Site longitude (degrees)\n-m {}\t\t\t# Standard meridian (degrees)\n",
        fmt_f(p.ground_reflectance, 6),
        fmt_f(0.1, 6),
        fmt_f(p.site.latitude * (180.0 / PI), 6),
        fmt_f(p.site.longitude * (180.0 / PI), 6),
        fmt_f(p.site.meridian * (180.0 / PI), 6)
    )
}

/// Read gendaylit's arguments (after the program name) into its parameters, or the
/// usage refusal gendaylit prints.
pub fn parse(progname: &str, args: &[String]) -> Result<DaylitParams, Outcome> {
    if args.len() < 3 {
        return Err(usage(progname, "arg count"));
    }
    let mut p = DaylitParams::default();
    if args[0] == "-ang" {
        p.when = When::Angles {
            altitude: atof(&args[1]) * (PI / 180.0),
            azimuth: atof(&args[2]) * (PI / 180.0),
        };
    } else {
        let month = atoi(&args[0]);
        if !(1..=12).contains(&month) {
            return Err(usage(progname, "bad month"));
        }
        let day = atoi(&args[1]);
        if !(1..=31).contains(&day) {
            return Err(usage(progname, "bad day"));
        }
        let hour = atof(&args[2]);
        if !(0.0..24.0).contains(&hour) {
            return Err(usage(progname, "bad hour"));
        }
        p.when = When::Date {
            month,
            day,
            hour,
            solar_time: args[2].starts_with('+'),
            year: 0,
        };
    }
    let mut year = 0;
    let mut i = 3;
    // gendaylit reads a missing value through a null pointer and crashes; this refuses.
    let value = |i: &mut usize, opt: &str| -> Result<String, Outcome> {
        *i += 1;
        args.get(*i)
            .cloned()
            .ok_or_else(|| usage(progname, &format!("missing value after {opt}")))
    };
    let real = |i: &mut usize, opt: &str| value(i, opt).map(|v| atof(&v));
    while i < args.len() {
        let a = args[i].clone();
        let b = a.as_bytes();
        if !(b.first() == Some(&b'-') || b.first() == Some(&b'+')) {
            return Err(usage(progname, "bad option"));
        }
        match b.get(1).copied() {
            Some(b'd') => {
                let td = real(&mut i, &a)?;
                p.dew_point = if (-40.0..=40.0).contains(&td) {
                    td
                } else {
                    perez::DEFAULT_DEW_POINT
                };
            }
            Some(b's') => {
                p.cloudy = 0;
                p.sun = b[0] == b'+';
            }
            Some(b'y') => year = atoi(&value(&mut i, &a)?),
            Some(b'R') => {
                real(&mut i, &a)?; // gendaylit reads -R and never uses it
            }
            Some(b'c') => {
                p.cloudy = if b[0] == b'+' { 2 } else { 1 };
                p.sun = false;
            }
            Some(b'C') => {
                if b.get(2) == Some(&b'I') && b.get(3) == Some(&b'E') {
                    p.locus = LOCUS_CIE;
                } else {
                    p.color = true;
                }
            }
            Some(b'l') => {
                let mut l = [0.0f64; 7];
                for v in l.iter_mut() {
                    *v = real(&mut i, &a)?;
                }
                let f = l.map(|x| x as f32);
                p.locus = [
                    f[0], f[1], f[2], f[3], f[0], f[1], f[2], f[3], f[4], f[5], f[6],
                ];
            }
            Some(b't') | Some(b'b') => {
                real(&mut i, &a)?; // turbidity and zenith brightness: read, unused
            }
            Some(b'w') => p.quiet = true,
            Some(b'g') => p.ground_reflectance = real(&mut i, &a)?,
            Some(b'a') => p.site.latitude = real(&mut i, &a)? * (PI / 180.0),
            Some(b'o') => p.site.longitude = real(&mut i, &a)? * (PI / 180.0),
            Some(b'm') => p.site.meridian = real(&mut i, &a)? * (PI / 180.0),
            Some(b'O') => p.output = c_int(real(&mut i, &a)?),
            Some(b'P') => {
                p.input = InputForm::Perez;
                p.epsilon = real(&mut i, &a)?;
                p.delta = real(&mut i, &a)?;
            }
            Some(b'W') => {
                p.input = InputForm::NormalIrradiance;
                p.direct_irradiance = real(&mut i, &a)?;
                p.diffuse_irradiance = real(&mut i, &a)?;
            }
            Some(b'L') => {
                p.input = InputForm::NormalIlluminance;
                p.direct_illuminance = real(&mut i, &a)?;
                p.diffuse_illuminance = real(&mut i, &a)?;
            }
            Some(b'G') => {
                p.input = InputForm::HorizontalIrradiance;
                p.direct_irradiance = real(&mut i, &a)?;
                p.diffuse_irradiance = real(&mut i, &a)?;
            }
            Some(b'E') => {
                p.input = InputForm::Global;
                p.global_irradiance = real(&mut i, &a)?;
            }
            Some(b'i') => p.time_interval = real(&mut i, &a)? as f32,
            _ => {
                // gendaylit formats this into a 128-byte buffer; longer options overflow it.
                return Err(usage(progname, &format!("unknown option: {a}")));
            }
        }
        i += 1;
    }
    if let When::Date { year: y, .. } = &mut p.when {
        *y = year;
    }
    Ok(p)
}

/// A whole gendaylit run: `argv0` as invoked (gendaylit prints it unchanged in its header
/// and warnings) and the arguments after it.
pub fn run(argv0: &str, args: &[String]) -> Outcome {
    if args.len() == 1 && args[0] == "-defaults" {
        return Outcome {
            stdout: defaults(),
            stderr: String::new(),
            status: 0,
        };
    }
    let p = match parse(argv0, args) {
        Ok(p) => p,
        Err(o) => return o,
    };
    let mut stdout = String::from("#");
    for w in std::iter::once(argv0).chain(args.iter().map(String::as_str)) {
        stdout.push(' ');
        stdout.push_str(w);
    }
    stdout.push('\n');
    let r = p.compute(argv0);
    stdout.push_str(&r.notes);
    let mut stderr = r.warnings;
    let status = match r.end {
        End::Sky(sky) => {
            stdout.push_str(&sky.to_rad_text());
            0
        }
        End::Fatal {
            stdout: o,
            stderr: e,
        } => {
            stdout.push_str(&o);
            stderr.push_str(&e);
            1
        }
    };
    Outcome {
        stdout,
        stderr,
        status,
    }
}
