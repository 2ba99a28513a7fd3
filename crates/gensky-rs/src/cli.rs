//! gensky's command line, read the way gensky 6.0a reads it (option letters checked by
//! their second character only, numbers through C `atof`/`atoi`, a time zone name
//! glued to the hour), and its whole run as a value: the text for standard output and
//! standard error and the exit status. The `gensky` binary and the tests share this.

use std::f64::consts::PI;

use crate::attenuation::AttenuatedSun;
use crate::sky::{Brightness, SkyParams, SkyType, SunPosition};
use crate::solar::Site;
use rad_cli::cfmt::write_f;
use rad_cli::cnum::{atof, atoi};

/// What a gensky run printed and how it ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outcome {
    pub stdout: Vec<u8>,
    pub stderr: Vec<u8>,
    pub status: i32,
}

/// The time zones gensky knows after the hour (name, standard meridian in degrees west),
/// in gensky's order: a name listed twice (AST, ADT, NDT) means its first meridian.
pub const TIME_ZONES: [(&str, f64); 30] = [
    ("YST", 135.0),
    ("YDT", 120.0),
    ("PST", 120.0),
    ("PDT", 105.0),
    ("MST", 105.0),
    ("MDT", 90.0),
    ("CST", 90.0),
    ("CDT", 75.0),
    ("EST", 75.0),
    ("EDT", 60.0),
    ("AST", 60.0),
    ("ADT", 45.0),
    ("NST", 52.5),
    ("NDT", 37.5),
    ("GMT", 0.0),
    ("BST", -15.0),
    ("CET", -15.0),
    ("CEST", -30.0),
    ("EET", -30.0),
    ("EEST", -45.0),
    ("AST", -45.0),
    ("ADT", -60.0),
    ("GST", -60.0),
    ("GDT", -75.0),
    ("IST", -82.5),
    ("IDT", -97.5),
    ("JST", -135.0),
    ("NDT", -150.0),
    ("NZST", -180.0),
    ("NZDT", -195.0),
];

/// The program name Radiance prints: `argv[0]` after its last `/`.
pub fn program_name(argv0: &[u8]) -> &[u8] {
    match argv0.iter().rposition(|&b| b == b'/') {
        Some(p) => &argv0[p + 1..],
        None => argv0,
    }
}

/// Radiance's printargs: the words separated by blanks, each quoted when it holds white
/// space or an inner quote, and a newline. The first word is printed as the program
/// name unless that is empty (`argv[0]` ending in `/`).
pub fn print_args(words: &[&[u8]], out: &mut Vec<u8>) {
    for (i, w) in words.iter().enumerate() {
        if i > 0 {
            out.push(b' ');
        }
        let w = if i == 0 && !program_name(w).is_empty() {
            program_name(w)
        } else {
            w
        };
        print_word(w, out);
    }
    out.push(b'\n');
}

/// Radiance's fputword: double quotes around a word with white space, or the quote
/// character the word does not use when it has a quote after its first character (and
/// before its last); the last such quote decides.
fn print_word(w: &[u8], out: &mut Vec<u8>) {
    let mut has_space = false;
    let mut quote = 0u8;
    for (i, &c) in w.iter().enumerate() {
        if matches!(c, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r') {
            has_space = true;
        } else if i > 0 && c == b'"' && i + 1 < w.len() {
            quote = b'\'';
        } else if i > 0 && c == b'\'' && i + 1 < w.len() {
            quote = b'"';
        }
    }
    if has_space || quote != 0 {
        let q = if quote == 0 { b'"' } else { quote };
        out.push(q);
        out.extend_from_slice(w);
        out.push(q);
    } else {
        out.extend_from_slice(w);
    }
}

/// gensky -defaults.
fn defaults_text() -> String {
    let p = SkyParams::default();
    let mut s = String::from("+s\t\t\t\t# Sunny sky with sun\n-g ");
    write_f(&mut s, p.ground_reflectance, 6);
    s.push_str("\t\t\t# Ground plane reflectance\n-t ");
    write_f(&mut s, p.turbidity, 6);
    s.push_str("\t\t\t# Atmospheric turbidity\n");
    let site = Site::default();
    for (opt, v, what) in [
        ("-a", site.latitude, "Site latitude"),
        ("-o", site.longitude, "Site longitude"),
        ("-m", site.meridian, "Standard meridian"),
    ] {
        s.push_str(opt);
        s.push(' ');
        write_f(&mut s, v * (180.0 / PI), 6);
        s.push_str("\t\t\t# ");
        s.push_str(what);
        s.push_str(" (degrees)\n");
    }
    s
}

/// A refusal: the message gensky prints and exit status 1.
struct Refusal(Vec<u8>);

fn use_error(prog: &[u8], msg: &[u8]) -> Refusal {
    let mut e = Vec::new();
    for part in [prog, b": Use error - ", msg, b"\n"] {
        e.extend_from_slice(part);
    }
    for (head, tail) in [
        (&b"Usage: "[..], &b" month day hour [options]\n"[..]),
        (b"   Or: ", b" -ang altitude azimuth [options]\n"),
        (b"   Or: ", b" -defaults\n"),
    ] {
        e.extend_from_slice(head);
        e.extend_from_slice(prog);
        e.extend_from_slice(tail);
    }
    Refusal(e)
}

/// The hour word: `[+]digits[:digits | .digits][ZONE]`. Returns (hour, solar time,
/// meridian from a time zone) or gensky's refusal.
fn read_hour(prog: &[u8], word: &[u8]) -> Result<(f64, bool, Option<f64>), Refusal> {
    let solar_time = word.first() == Some(&b'+');
    let mut i = usize::from(solar_time);
    let skip_digits = |mut i: usize| {
        while word.get(i).is_some_and(u8::is_ascii_digit) {
            i += 1;
        }
        i
    };
    i = skip_digits(i);
    let hour = if word.get(i) == Some(&b':') {
        i += 1;
        // Reference order: minutes times 1/60 (gensky's -ffast-math build).
        f64::from(atoi(word)) + f64::from(atoi(&word[i..])) * (1.0 / 60.0)
    } else {
        if word.get(i) == Some(&b'.') {
            i += 1;
        }
        atof(word)
    };
    i = skip_digits(i);
    if i >= word.len() {
        return Ok((hour, solar_time, None));
    }
    if solar_time || !word[i].is_ascii_alphabetic() {
        let mut e = Vec::new();
        for part in [prog, b": bad time format: ", word, b"\n"] {
            e.extend_from_slice(part);
        }
        return Err(Refusal(e));
    }
    let zone = &word[i..];
    // gensky upper-cases with `c & ~0x20`, which also maps a few non-letters.
    let matches = |name: &str| {
        zone.len() == name.len() && zone.iter().zip(name.bytes()).all(|(&c, n)| c & !0x20 == n)
    };
    if let Some(&(_, meridian)) = TIME_ZONES.iter().find(|(name, _)| matches(name)) {
        return Ok((hour, solar_time, Some(meridian * (PI / 180.0))));
    }
    let mut e = Vec::new();
    for part in [
        prog,
        b": unknown time zone: ",
        zone,
        b"\nKnown time zones:\n\t",
    ] {
        e.extend_from_slice(part);
    }
    let names: Vec<&str> = TIME_ZONES.iter().map(|(n, _)| *n).collect();
    e.extend_from_slice(names.join(" ").as_bytes());
    e.push(b'\n');
    Err(Refusal(e))
}

/// Read gensky's arguments (after the program name) into sky parameters, or gensky's
/// refusal. `Ok(None)` is `gensky -defaults`.
fn read_args(prog: &[u8], args: &[&[u8]]) -> Result<Option<SkyParams>, Refusal> {
    if args.len() == 1 && args[0] == b"-defaults" {
        return Ok(None);
    }
    if args.len() < 3 {
        return Err(use_error(prog, b"arg count"));
    }
    let mut p = SkyParams::default();
    let mut zone_meridian = None;
    if args[0] == b"-ang" {
        p.sun_position = SunPosition::Angles {
            altitude: atof(args[1]) * (PI / 180.0),
            azimuth: atof(args[2]) * (PI / 180.0),
        };
    } else {
        let month = atoi(args[0]);
        if !(1..=12).contains(&month) {
            return Err(use_error(prog, b"bad month"));
        }
        let day = atoi(args[1]);
        if !(1..=31).contains(&day) {
            return Err(use_error(prog, b"bad day"));
        }
        let (hour, solar_time, meridian) = read_hour(prog, args[2])?;
        zone_meridian = meridian;
        p.sun_position = SunPosition::Time {
            month,
            day,
            hour,
            solar_time,
        };
    }
    if let Some(m) = zone_meridian {
        p.site.meridian = m;
    }
    let mut attenuated = AttenuatedSun {
        turbidity: 3.0,
        elevation_m: 0.0,
    };
    let mut i = 3;
    while i < args.len() {
        let a = args[i];
        if !matches!(a.first(), Some(b'-' | b'+')) {
            return Err(use_error(prog, b"bad option"));
        }
        let plus = a[0] == b'+';
        // gensky crashes reading past the last argument; refuse instead.
        let value = |i: &mut usize| -> Result<&[u8], Refusal> {
            *i += 1;
            args.get(*i).copied().ok_or_else(|| {
                let mut msg = b"missing value after ".to_vec();
                msg.extend_from_slice(a);
                use_error(prog, &msg)
            })
        };
        match a.get(1) {
            Some(b's') => {
                p.sky_type = SkyType::Clear;
                p.sun = plus;
            }
            Some(b'i') => {
                p.sky_type = SkyType::Intermediate;
                p.sun = plus;
            }
            Some(b'c') => p.sky_type = SkyType::Overcast,
            Some(b'u') => p.sky_type = SkyType::Uniform,
            Some(b'y') => p.year = atoi(value(&mut i)?),
            Some(b'r') => p.solar = Brightness::Radiance(atof(value(&mut i)?)),
            Some(b'R') => p.solar = Brightness::Irradiance(atof(value(&mut i)?)),
            Some(b'b') => p.zenith = Brightness::Radiance(atof(value(&mut i)?)),
            Some(b'B') => p.zenith = Brightness::Irradiance(atof(value(&mut i)?)),
            Some(b't') => p.turbidity = atof(value(&mut i)?),
            Some(b'g') => p.ground_reflectance = atof(value(&mut i)?),
            // gensky-rs additions (gensky 6.0a refuses -T and -E as unknown options): the
            // attenuated sun's Linke turbidity and the site's elevation in metres.
            Some(b'T') => {
                let turbidity = atof(value(&mut i)?);
                if !(1.0..=20.0).contains(&turbidity) {
                    return Err(use_error(prog, b"-T turbidity must be in [1, 20]"));
                }
                attenuated.turbidity = turbidity;
                p.attenuated_sun = Some(attenuated);
            }
            Some(b'E') => {
                let elevation = atof(value(&mut i)?);
                if !(-500.0..=9000.0).contains(&elevation) {
                    return Err(use_error(prog, b"-E elevation must be in [-500, 9000] m"));
                }
                attenuated.elevation_m = elevation;
                if let Some(a) = p.attenuated_sun.as_mut() {
                    a.elevation_m = elevation;
                }
            }
            Some(b'a') => p.site.latitude = atof(value(&mut i)?) * (PI / 180.0),
            Some(b'o') => p.site.longitude = atof(value(&mut i)?) * (PI / 180.0),
            Some(b'm') => {
                if zone_meridian.is_some() {
                    // gensky -m after a time zone: the zone wins and the next word is
                    // skipped unread, even when there is none.
                    i += 1;
                } else {
                    p.site.meridian = atof(value(&mut i)?) * (PI / 180.0);
                }
            }
            _ => {
                let mut msg = b"unknown option: ".to_vec();
                msg.extend_from_slice(a);
                return Err(use_error(prog, &msg));
            }
        }
        i += 1;
    }
    Ok(Some(p))
}

/// The sky parameters gensky's arguments (after the program name) describe; `Ok(None)`
/// for `-defaults`; on bad input, the message gensky prints (progname `gensky`).
pub fn params_from_args(args: &[&[u8]]) -> Result<Option<SkyParams>, String> {
    read_args(b"gensky", args).map_err(|Refusal(text)| String::from_utf8_lossy(&text).into_owned())
}

/// Run gensky on `argv0` and `args`, as the binary would.
pub fn run(argv0: &[u8], args: &[&[u8]]) -> Outcome {
    let prog = program_name(argv0);
    let params = match read_args(prog, args) {
        Ok(Some(p)) => p,
        Ok(None) => {
            return Outcome {
                stdout: defaults_text().into_bytes(),
                stderr: Vec::new(),
                status: 0,
            }
        }
        Err(Refusal(stderr)) => {
            return Outcome {
                stdout: Vec::new(),
                stderr,
                status: 1,
            }
        }
    };
    match params.compute() {
        Ok(sky) => {
            let mut stderr = Vec::new();
            for w in &sky.warnings {
                stderr.extend_from_slice(prog);
                stderr.extend_from_slice(b": warning - ");
                stderr.extend_from_slice(w.as_bytes());
                stderr.push(b'\n');
            }
            let mut words = vec![argv0];
            words.extend_from_slice(args);
            let mut stdout = Vec::with_capacity(600);
            sky.write_rad(&words, &mut stdout);
            Outcome {
                stdout,
                stderr,
                status: 0,
            }
        }
        // read_args has already refused what compute refuses.
        Err(e) => Outcome {
            stdout: Vec::new(),
            stderr: use_error(prog, e.to_string().as_bytes()).0,
            status: 1,
        },
    }
}
