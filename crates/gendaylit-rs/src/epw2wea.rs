//! epw2wea as Radiance 6.0a's build runs it: an EnergyPlus weather file to the .wea
//! (DAYSIM) format gendaymtx reads, byte for byte the reference's output, including
//! its quirks: the `place` line joins the city with the 4th LOCATION field, the time
//! zone goes through `atoi` (a half-hour zone loses its half), the DATA PERIODS
//! "records per hour" is taken as the minutes of a step (1 means 60), times are the
//! hour less half a step, and a field that does not read leaves the previous record's
//! value. What the reference passes over silently is reported here as warnings on
//! standard error (missing 9999 irradiance, negative irradiance, unreadable records),
//! with file:line; the .wea is unchanged by them.

use rad_cli::cfmt::fmt_f;

use crate::scan::{Scanner, Step};

/// What a conversion wrote and what it noticed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Converted {
    pub wea: Vec<u8>,
    pub warnings: Vec<String>,
}

/// The refusal epw2wea prints (on standard error, exit status 1) for a file that does
/// not begin with LOCATION.
pub const NOT_EPW: &str = "epw2wea: FATAL ERROR - this does not seem to be an epw file \n";

fn not_comma(b: u8) -> bool {
    b != b','
}

/// `fscanf(f, ",%[^,]s", buf)`: a comma and a field, kept in `buf` only if not empty.
fn field(s: &mut Scanner, buf: &mut Vec<u8>) {
    if s.literal(b',') == Step::Done {
        if let Ok(v) = s.set(not_comma) {
            *buf = v.to_vec();
        }
    }
}

/// `fscanf(f, ",%f", &x)`.
fn float_field(s: &mut Scanner, x: &mut f32) -> bool {
    if s.literal(b',') == Step::Done {
        if let Ok(v) = s.float() {
            *x = v;
            return true;
        }
    }
    false
}

/// `fscanf(f, "%*[^\n]"); fscanf(f, "%*[\n\r]");`
fn skip_line(s: &mut Scanner) {
    let _ = s.set(|b| b != b'\n');
    let _ = s.set(|b| b == b'\n' || b == b'\r');
}

/// Convert an EPW file's bytes (`name` for messages). `aerosol` is epw2wea's -a: each
/// line also gets the aerosol optical depth and the total sky cover as a fraction.
pub fn convert(name: &str, epw: &[u8], aerosol: bool) -> Result<Converted, &'static str> {
    let mut s = Scanner::new(epw);
    let mut out = Vec::new();
    let mut warnings = Vec::new();
    let keyword = s.set(not_comma).map(<[u8]>::to_vec).unwrap_or_default();
    if keyword != b"LOCATION" {
        return Err(NOT_EPW);
    }
    let (mut city, mut country) = (Vec::new(), Vec::new());
    field(&mut s, &mut city);
    field(&mut s, &mut country);
    field(&mut s, &mut country);
    out.extend_from_slice(b"place ");
    out.extend_from_slice(&city);
    out.push(b'_');
    out.extend_from_slice(&country);
    out.push(b'\n');
    let mut latitude = Vec::new();
    field(&mut s, &mut country);
    field(&mut s, &mut country);
    field(&mut s, &mut latitude);
    out.extend_from_slice(b"latitude ");
    out.extend_from_slice(&latitude);
    out.push(b'\n');
    let mut longitude = Vec::new();
    field(&mut s, &mut longitude);
    let lon = rad_cli::cnum::atof(&longitude);
    out.extend_from_slice(format!("longitude {}\n", fmt_f(-lon, 6)).as_bytes());
    let mut zone = Vec::new();
    field(&mut s, &mut zone);
    let tz = f64::from(rad_cli::cnum::atoi(&zone)) * -15.0;
    out.extend_from_slice(format!("time_zone {}\n", fmt_f(tz, 0)).as_bytes());
    let mut elevation = Vec::new();
    if s.literal(b',') == Step::Done {
        if let Ok(w) = s.word() {
            elevation = w.to_vec();
        }
    }
    out.extend_from_slice(b"site_elevation ");
    out.extend_from_slice(&elevation);
    out.extend_from_slice(b"\nweather_data_file_units 1\n");
    for _ in 0..7 {
        skip_line(&mut s);
    }
    let mut periods = Vec::new();
    if let Ok(k) = s.set(not_comma) {
        periods = k.to_vec();
    }
    field(&mut s, &mut periods);
    let mut per_hour = Vec::new();
    field(&mut s, &mut per_hour);
    let minute = match rad_cli::cnum::atoi(&per_hour) {
        1 => 60,
        m => m,
    };
    skip_line(&mut s);
    let half_step = f64::from(minute) * (0.5 / 60.0);
    let (mut month, mut day, mut hour) = (0i32, 0i32, 0i32);
    let (mut dummy, mut direct, mut diffuse, mut aod) = (0f32, 0f32, 0f32, 0f32);
    let mut sky_cover = 0i32;
    let mut source = Vec::new();
    loop {
        let line = s.line();
        let start = s.pos();
        let warned = warnings.len();
        // fscanf(f, "%d,%d,%d,%d", &year, &month, &day, &hour) until it returns EOF
        let mut got = 0;
        let mut first = true;
        let mut eof = false;
        for target in 0..4 {
            if !first && s.literal(b',') != Step::Done {
                break;
            }
            first = false;
            match s.int() {
                Ok(v) => {
                    got += 1;
                    match target {
                        1 => month = v,
                        2 => day = v,
                        3 => hour = v,
                        _ => {}
                    }
                }
                Err(Step::End) => {
                    eof = got == 0;
                    break;
                }
                Err(_) => break,
            }
        }
        if eof {
            break;
        }
        if got < 4 {
            warnings.push(format!(
                "{name}:{line}: expected year,month,day,hour; the record repeats the last date"
            ));
        }
        out.extend_from_slice(
            format!("{month} {day} {} ", fmt_f(f64::from(hour) - half_step, 3)).as_bytes(),
        );
        float_field(&mut s, &mut dummy);
        field(&mut s, &mut source);
        for _ in 0..8 {
            float_field(&mut s, &mut dummy);
        }
        let mut read_both = false;
        if s.literal(b',') == Step::Done {
            if let Ok(v) = s.float() {
                direct = v;
                if s.literal(b',') == Step::Done {
                    if let Ok(w) = s.float() {
                        diffuse = w;
                        read_both = true;
                    }
                }
            }
        }
        if !read_both {
            warnings.push(format!(
                "{name}:{line}: direct normal and diffuse horizontal irradiance (fields 15 and 16) do not read; the previous record's values are written"
            ));
        } else if direct >= 9999.0 || diffuse >= 9999.0 {
            warnings.push(format!(
                "{name}:{line}: missing irradiance (9999) written as {} {}",
                fmt_f(f64::from(direct), 0),
                fmt_f(f64::from(diffuse), 0)
            ));
        } else if direct < 0.0 || diffuse < 0.0 {
            warnings.push(format!(
                "{name}:{line}: negative irradiance {} {}",
                direct, diffuse
            ));
        }
        out.extend_from_slice(
            format!(
                "{} {}",
                fmt_f(f64::from(direct), 0),
                fmt_f(f64::from(diffuse), 0)
            )
            .as_bytes(),
        );
        if aerosol {
            for _ in 0..6 {
                float_field(&mut s, &mut dummy);
            }
            if s.literal(b',') == Step::Done {
                if let Ok(v) = s.int() {
                    sky_cover = v;
                }
            }
            for _ in 0..6 {
                float_field(&mut s, &mut dummy);
            }
            float_field(&mut s, &mut aod);
            out.extend_from_slice(
                format!(
                    " {} {}",
                    fmt_f(f64::from(aod), 3),
                    fmt_f(f64::from(sky_cover) * 0.1, 1)
                )
                .as_bytes(),
            );
        }
        skip_line(&mut s);
        let fields = 1 + s
            .since(start)
            .iter()
            .take_while(|&&b| b != b'\n' && b != b'\r')
            .filter(|&&b| b == b',')
            .count();
        if warnings.len() == warned && fields != 35 {
            warnings.push(format!(
                "{name}:{line}: {fields} fields, expected the 35 of an EPW record (a truncated or damaged file?)"
            ));
        }
        out.push(b'\n');
    }
    Ok(Converted { wea: out, warnings })
}

/// What an epw2wea run printed and how it ended (the .wea goes to the named file, or to
/// standard output).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outcome {
    pub stdout: Vec<u8>,
    pub stderr: Vec<u8>,
    pub status: i32,
}

/// A whole epw2wea run over its arguments (after the program name).
pub fn run(args: &[String]) -> Outcome {
    let fail = |msg: String| Outcome {
        stdout: Vec::new(),
        stderr: msg.into_bytes(),
        status: 1,
    };
    let mut aerosol = false;
    let mut rest = args;
    // epw2wea takes leading options only while more than one argument follows.
    while rest.len() > 1 && rest[0].starts_with('-') {
        if rest[0].as_bytes().get(1) != Some(&b'a') {
            return fail(format!("epw2wea: unknown option: {}\n", rest[0]));
        }
        aerosol = !aerosol;
        rest = &rest[1..];
    }
    if rest.is_empty() || rest.len() > 2 {
        return fail(
            "epw2wea: FATAL ERROR - wrong number of arguments\nUsage: epw2wea [-a] file-name.epw [file-name.wea]\n"
                .into(),
        );
    }
    let epw = match std::fs::read(&rest[0]) {
        Ok(b) => b,
        Err(_) => return fail(format!("{}: cannot open for reading\n", rest[0])),
    };
    let mut stderr = Vec::new();
    // The reference creates (truncates) the output before it reads anything.
    let mut file = None;
    if let Some(out) = rest.get(1) {
        match std::fs::File::create(out) {
            Ok(f) => file = Some(f),
            Err(_) => return fail(format!("{out}: cannot open for writing\n")),
        }
    }
    let c = match convert(&rest[0], &epw, aerosol) {
        Ok(c) => c,
        Err(msg) => return fail(msg.into()),
    };
    for w in &c.warnings {
        stderr.extend_from_slice(format!("epw2wea: warning - {w}\n").as_bytes());
    }
    let mut stdout = Vec::new();
    match file {
        Some(mut f) => {
            use std::io::Write;
            if let Err(e) = f.write_all(&c.wea) {
                stderr.extend_from_slice(format!("epw2wea: fatal - {}: {e}\n", rest[1]).as_bytes());
                return Outcome {
                    stdout,
                    stderr,
                    status: 1,
                };
            }
        }
        None => stdout = c.wea,
    }
    Outcome {
        stdout,
        stderr,
        status: 0,
    }
}
