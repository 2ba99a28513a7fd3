//! Weather files for the Perez sky: EnergyPlus EPW, NREL TMY3 CSV and Radiance's .wea
//! (what epw2wea writes and gendaymtx reads), read into one hourly series of direct
//! normal and diffuse horizontal irradiance with the site, every record carrying the line
//! it came from.
//!
//! Times: EPW and TMY3 values stand for the hour (step) ending at their time; like
//! epw2wea + gendaymtx, a record is placed at the middle of its step (hour 13 of an
//! hourly EPW is 12:30 standard time). A .wea's times are used as written. Missing
//! values (EPW 9999, TMY3 -9900, anything at or beyond +-9999) are kept as missing, not
//! zero; negative irradiance is read as 0 with a warning (a sensor's night offset, the
//! way gendaylit itself treats it); 29 February is kept and marked (a study on a 365-day
//! calendar leaves it out and says so). Anything else that does not read is an error
//! naming the file and line.

use std::fmt;

/// A weather file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Epw,
    Tmy3,
    Wea,
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Epw => "EPW",
            Format::Tmy3 => "TMY3",
            Format::Wea => ".wea",
        })
    }
}

/// Where the data was measured, in Radiance's conventions (degrees; longitude and
/// standard meridian positive west, as gendaylit's -o and -m).
#[derive(Debug, Clone, PartialEq)]
pub struct WeatherSite {
    pub name: String,
    pub latitude: f64,
    pub longitude: f64,
    pub meridian: f64,
    pub elevation: f64,
}

/// One record: the middle of its step in local standard time, and the irradiances
/// (W/m2), None where the file marks them missing.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub month: u32,
    pub day: u32,
    /// Hours after local standard midnight of `month`/`day` (the step's middle).
    pub hour: f64,
    pub direct_normal: Option<f64>,
    pub diffuse_horizontal: Option<f64>,
    /// Dew point (degrees C) when the file has one.
    pub dew_point: Option<f64>,
    /// Measured illuminances (lux) when the file has them (TMY3, EPW): global
    /// horizontal, direct normal, diffuse horizontal.
    pub illuminance: Option<[f64; 3]>,
    /// The file's line (1-based).
    pub line: usize,
}

/// A weather file read.
#[derive(Debug, Clone, PartialEq)]
pub struct Weather {
    pub file: String,
    pub format: Format,
    pub site: WeatherSite,
    /// Minutes per record (60 for hourly data).
    pub step_minutes: u32,
    /// For a .wea with `weather_data_file_units 2`: the direct value is horizontal.
    pub direct_is_horizontal: bool,
    pub records: Vec<Record>,
    /// What was read but deserves a word: each a whole message with file:line.
    pub warnings: Vec<String>,
}

/// A weather file that does not read: the file, the line and what was expected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct WeatherError {
    pub file: String,
    pub line: usize,
    pub message: String,
}

/// Values at or beyond this magnitude are a format's "missing" code (EPW 9999, TMY3
/// -9900 is caught by [`TMY3_MISSING`], SURFRAD -9999.9).
const MISSING: f64 = 9999.0;
const TMY3_MISSING: f64 = -9900.0;

/// Counts of one kind of oddity, reported once per file with its first line.
#[derive(Default)]
struct Tally {
    count: usize,
    first: usize,
}

impl Tally {
    fn note(&mut self, line: usize) {
        if self.count == 0 {
            self.first = line;
        }
        self.count += 1;
    }
    fn report(&self, file: &str, what: &str, out: &mut Vec<String>) {
        if self.count > 0 {
            out.push(format!(
                "{file}:{}: {what} ({} record{} in all, this the first)",
                self.first,
                self.count,
                if self.count == 1 { "" } else { "s" }
            ));
        }
    }
}

struct Reader<'a> {
    file: &'a str,
    missing: Tally,
    negative: Tally,
}

impl Reader<'_> {
    fn err(&self, line: usize, message: impl Into<String>) -> WeatherError {
        WeatherError {
            file: self.file.to_string(),
            line,
            message: message.into(),
        }
    }

    fn number(
        &self,
        line: usize,
        fields: &[&str],
        index: usize,
        what: &str,
    ) -> Result<f64, WeatherError> {
        let raw = fields
            .get(index)
            .ok_or_else(|| self.err(line, format!("no field {} ({what})", index + 1)))?;
        let t = raw.trim();
        t.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                self.err(
                    line,
                    format!(
                        "field {} ({what}): expected a number, found \"{t}\"",
                        index + 1
                    ),
                )
            })
    }

    /// An irradiance or illuminance: None if the file marks it missing, 0 (with a warning)
    /// if negative.
    fn irradiance(
        &mut self,
        line: usize,
        fields: &[&str],
        index: usize,
        what: &str,
    ) -> Result<Option<f64>, WeatherError> {
        let v = self.number(line, fields, index, what)?;
        if v.abs() >= MISSING || v == TMY3_MISSING {
            self.missing.note(line);
            return Ok(None);
        }
        if v < 0.0 {
            self.negative.note(line);
            return Ok(Some(0.0));
        }
        Ok(Some(v))
    }

    fn finish(&self, warnings: &mut Vec<String>) {
        self.missing.report(
            self.file,
            "missing irradiance (9999, -9900 or -9999.9): the steps that need it are left out and counted",
            warnings,
        );
        self.negative
            .report(self.file, "negative irradiance read as 0", warnings);
    }
}

fn date_ok(month: f64, day: f64) -> bool {
    const DAYS: [f64; 12] = [
        31.0, 29.0, 31.0, 30.0, 31.0, 30.0, 31.0, 31.0, 30.0, 31.0, 30.0, 31.0,
    ];
    month.fract() == 0.0
        && day.fract() == 0.0
        && (1.0..=12.0).contains(&month)
        && day >= 1.0
        && day <= DAYS[month as usize - 1]
}

/// Read a weather file, its format told by its first line (LOCATION for EPW, `place`
/// for .wea, else TMY3).
pub fn read(path: &str) -> Result<Weather, WeatherError> {
    let text = std::fs::read(path).map_err(|e| WeatherError {
        file: path.to_string(),
        line: 0,
        message: format!("cannot read: {e}"),
    })?;
    parse(path, &String::from_utf8_lossy(&text))
}

/// Parse weather file text; `file` names it in messages.
pub fn parse(file: &str, text: &str) -> Result<Weather, WeatherError> {
    let first = text.lines().next().unwrap_or("");
    let w = if first.starts_with("LOCATION,") {
        parse_epw(file, text)?
    } else if first.starts_with("place ") {
        parse_wea(file, text)?
    } else {
        parse_tmy3(file, text)?
    };
    if w.records.is_empty() {
        return Err(WeatherError {
            file: file.to_string(),
            line: text.lines().count(),
            message: format!("no {} data records", w.format),
        });
    }
    Ok(w)
}

/// Check the series' dates follow each other and count the year, with messages.
fn check_series(
    file: &str,
    records: &[Record],
    step_minutes: u32,
    warnings: &mut Vec<String>,
) -> Result<(), WeatherError> {
    let mut last: Option<(u32, u32, f64)> = None;
    for r in records {
        if let Some((m, d, h)) = last {
            if (r.month, r.day) < (m, d) || ((r.month, r.day) == (m, d) && r.hour <= h) {
                return Err(WeatherError {
                    file: file.to_string(),
                    line: r.line,
                    message: format!(
                        "record for {}/{} {:.2} h does not follow the one before ({m}/{d} {h:.2} h): expected one year in time order",
                        r.month, r.day, r.hour
                    ),
                });
            }
        }
        last = Some((r.month, r.day, r.hour));
    }
    let per_day = (24 * 60 / step_minutes.max(1)) as usize;
    let n = records.len();
    if n != 365 * per_day && n != 366 * per_day {
        warnings.push(format!(
            "{file}: {n} records, not a whole year ({} or {} at {step_minutes}-minute steps): steps outside the data are left out and counted",
            365 * per_day,
            366 * per_day
        ));
    }
    Ok(())
}

fn parse_epw(file: &str, text: &str) -> Result<Weather, WeatherError> {
    let mut rd = Reader {
        file,
        missing: Tally::default(),
        negative: Tally::default(),
    };
    let lines: Vec<&str> = text.lines().collect();
    let loc: Vec<&str> = lines.first().copied().unwrap_or("").split(',').collect();
    if loc.len() < 10 {
        return Err(rd.err(
            1,
            format!("LOCATION: expected 10 fields, found {}", loc.len()),
        ));
    }
    let lat = rd.number(1, &loc, 6, "latitude")?;
    let lon_east = rd.number(1, &loc, 7, "longitude")?;
    let tz = rd.number(1, &loc, 8, "time zone")?;
    let elevation = rd.number(1, &loc, 9, "elevation")?;
    if !(-90.0..=90.0).contains(&lat) || !(-180.0..=180.0).contains(&lon_east) || tz.abs() > 14.0 {
        return Err(rd.err(1, format!("LOCATION: latitude {lat}, longitude {lon_east}, time zone {tz}: expected -90..90, -180..180 and -14..14")));
    }
    let name = format!("{}, {}", loc[1].trim(), loc[3].trim());
    let header_end = lines
        .iter()
        .position(|l| l.starts_with("DATA PERIODS"))
        .ok_or_else(|| rd.err(lines.len(), "no DATA PERIODS line: expected 8 header lines"))?;
    let periods: Vec<&str> = lines[header_end].split(',').collect();
    let per_hour = rd.number(header_end + 1, &periods, 2, "records per hour")?;
    if !((1.0..=60.0).contains(&per_hour) && per_hour.fract() == 0.0 && 60.0 % per_hour == 0.0) {
        return Err(rd.err(
            header_end + 1,
            format!("DATA PERIODS: {per_hour} records per hour: expected a divisor of 60"),
        ));
    }
    let step_minutes = 60 / per_hour as u32;
    let mut records = Vec::new();
    for (i, l) in lines.iter().enumerate().skip(header_end + 1) {
        let line = i + 1;
        if l.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = l.split(',').collect();
        if f.len() < 22 || f.len() > 36 {
            return Err(rd.err(line, format!("expected 35 EPW fields, found {}", f.len())));
        }
        let month = rd.number(line, &f, 1, "month")?;
        let day = rd.number(line, &f, 2, "day")?;
        let hour = rd.number(line, &f, 3, "hour")?;
        let minute = rd.number(line, &f, 4, "minute").unwrap_or(0.0);
        if !(date_ok(month, day) && (1.0..=24.0).contains(&hour) && hour.fract() == 0.0) {
            return Err(rd.err(line, format!("date {month}/{day} hour {hour}: expected month 1-12, a day of that month, hour 1-24")));
        }
        // Sub-hourly EPW: the minute field ends the step within the hour (0 or 60: the hour's end).
        let end = if step_minutes < 60 && minute > 0.0 && minute < 60.0 {
            hour - 1.0 + minute / 60.0
        } else {
            hour
        };
        let dew = rd
            .number(line, &f, 7, "dew point")
            .ok()
            .filter(|v| v.abs() < 99.0);
        let direct = rd.irradiance(line, &f, 14, "direct normal irradiance")?;
        let diffuse = rd.irradiance(line, &f, 15, "diffuse horizontal irradiance")?;
        let illum = (|| {
            let g = rd.number(line, &f, 16, "").ok()?;
            let d = rd.number(line, &f, 17, "").ok()?;
            let h = rd.number(line, &f, 18, "").ok()?;
            let ok = |v: f64| (0.0..999_900.0).contains(&v);
            (ok(g) && ok(d) && ok(h)).then_some([g, d, h])
        })();
        records.push(Record {
            month: month as u32,
            day: day as u32,
            hour: end - f64::from(step_minutes) / 120.0,
            direct_normal: direct,
            diffuse_horizontal: diffuse,
            dew_point: dew,
            illuminance: illum,
            line,
        });
    }
    let mut warnings = Vec::new();
    rd.finish(&mut warnings);
    check_series(file, &records, step_minutes, &mut warnings)?;
    Ok(Weather {
        file: file.to_string(),
        format: Format::Epw,
        site: WeatherSite {
            name,
            latitude: lat,
            longitude: -lon_east,
            meridian: -15.0 * tz,
            elevation,
        },
        step_minutes,
        direct_is_horizontal: false,
        records,
        warnings,
    })
}

fn parse_tmy3(file: &str, text: &str) -> Result<Weather, WeatherError> {
    let mut rd = Reader {
        file,
        missing: Tally::default(),
        negative: Tally::default(),
    };
    let lines: Vec<&str> = text.lines().collect();
    let head: Vec<&str> = lines.first().copied().unwrap_or("").split(',').collect();
    if head.len() != 7 {
        return Err(rd.err(1, format!("expected a TMY3 site line (USAF,name,state,time zone,latitude,longitude,elevation) or an EPW LOCATION or a .wea place line; found {} fields", head.len())));
    }
    let tz = rd.number(1, &head, 3, "time zone")?;
    let lat = rd.number(1, &head, 4, "latitude")?;
    let lon_east = rd.number(1, &head, 5, "longitude")?;
    let elevation = rd.number(1, &head, 6, "elevation")?;
    if !(-90.0..=90.0).contains(&lat) || !(-180.0..=180.0).contains(&lon_east) || tz.abs() > 14.0 {
        return Err(rd.err(1, format!("latitude {lat}, longitude {lon_east}, time zone {tz}: expected -90..90, -180..180 and -14..14")));
    }
    let columns: Vec<&str> = lines
        .get(1)
        .map(|l| l.split(',').collect())
        .unwrap_or_default();
    let col = |name: &str| columns.iter().position(|c| c.trim() == name);
    let (Some(dni), Some(dhi)) = (col("DNI (W/m^2)"), col("DHI (W/m^2)")) else {
        return Err(rd.err(
            2,
            "expected the TMY3 column names (with \"DNI (W/m^2)\" and \"DHI (W/m^2)\")",
        ));
    };
    let dew = col("Dew-point (C)");
    let illum = (
        col("GH illum (lx)"),
        col("DN illum (lx)"),
        col("DH illum (lx)"),
    );
    let mut records = Vec::new();
    for (i, l) in lines.iter().enumerate().skip(2) {
        let line = i + 1;
        if l.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = l.split(',').collect();
        if f.len() != columns.len() {
            return Err(rd.err(
                line,
                format!("expected {} TMY3 fields, found {}", columns.len(), f.len()),
            ));
        }
        let date: Vec<&str> = f[0].split('/').collect();
        let time: Vec<&str> = f[1].split(':').collect();
        let bad = || {
            rd.err(
                line,
                format!(
                    "date \"{}\" time \"{}\": expected MM/DD/YYYY and HH:MM (01:00 to 24:00)",
                    f[0], f[1]
                ),
            )
        };
        if date.len() != 3 || time.len() != 2 {
            return Err(bad());
        }
        let (month, day) = match (date[0].parse::<f64>(), date[1].parse::<f64>()) {
            (Ok(m), Ok(d)) if date_ok(m, d) => (m as u32, d as u32),
            _ => return Err(bad()),
        };
        let (hh, mm) = match (time[0].parse::<u32>(), time[1].parse::<u32>()) {
            (Ok(h), Ok(m)) if (1..=24).contains(&h) && m < 60 && (h < 24 || m == 0) => (h, m),
            _ => return Err(bad()),
        };
        let end = f64::from(hh) + f64::from(mm) / 60.0;
        let direct = rd.irradiance(line, &f, dni, "DNI")?;
        let diffuse = rd.irradiance(line, &f, dhi, "DHI")?;
        let illuminance = match illum {
            (Some(g), Some(d), Some(h)) => {
                let v = [g, d, h].map(|c| {
                    f[c].trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|v| *v >= 0.0 && *v < MISSING * 100.0)
                });
                match v {
                    [Some(a), Some(b), Some(c)] => Some([a, b, c]),
                    _ => None,
                }
            }
            _ => None,
        };
        records.push(Record {
            month,
            day,
            hour: end - 0.5,
            direct_normal: direct,
            diffuse_horizontal: diffuse,
            dew_point: dew
                .and_then(|c| f[c].trim().parse::<f64>().ok())
                .filter(|v| v.abs() < 99.0),
            illuminance,
            line,
        });
    }
    let mut warnings = Vec::new();
    rd.finish(&mut warnings);
    check_series(file, &records, 60, &mut warnings)?;
    Ok(Weather {
        file: file.to_string(),
        format: Format::Tmy3,
        site: WeatherSite {
            name: format!("{}, {}", head[1].trim().trim_matches('"'), head[2].trim()),
            latitude: lat,
            longitude: -lon_east,
            meridian: -15.0 * tz,
            elevation,
        },
        step_minutes: 60,
        direct_is_horizontal: false,
        records,
        warnings,
    })
}

fn parse_wea(file: &str, text: &str) -> Result<Weather, WeatherError> {
    let mut rd = Reader {
        file,
        missing: Tally::default(),
        negative: Tally::default(),
    };
    let lines: Vec<&str> = text.lines().collect();
    let keys = [
        "place",
        "latitude",
        "longitude",
        "time_zone",
        "site_elevation",
        "weather_data_file_units",
    ];
    let mut values = Vec::new();
    for (i, key) in keys.iter().enumerate() {
        let l = lines.get(i).copied().unwrap_or("");
        let rest = l
            .strip_prefix(key)
            .and_then(|r| r.strip_prefix(' '))
            .ok_or_else(|| {
                rd.err(
                    i + 1,
                    format!("expected \"{key} ...\" (the .wea header gendaymtx reads)"),
                )
            })?;
        values.push(rest.trim());
    }
    let num = |i: usize| {
        values[i]
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                rd.err(
                    i + 1,
                    format!("{}: expected a number, found \"{}\"", keys[i], values[i]),
                )
            })
    };
    let (lat, lon, mer, elevation) = (num(1)?, num(2)?, num(3)?, num(4)?);
    let direct_is_horizontal = match values[5] {
        "1" => false,
        "2" => true,
        u => return Err(rd.err(6, format!("weather_data_file_units {u}: expected 1 (direct normal, W/m2) or 2 (direct horizontal); 3 (illuminance) is not read here"))),
    };
    let mut records = Vec::new();
    for (i, l) in lines.iter().enumerate().skip(6) {
        let line = i + 1;
        if l.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.len() < 5 {
            return Err(rd.err(
                line,
                format!(
                    "expected month day hour direct diffuse, found {} fields",
                    f.len()
                ),
            ));
        }
        let month = rd.number(line, &f, 0, "month")?;
        let day = rd.number(line, &f, 1, "day")?;
        let hour = rd.number(line, &f, 2, "hour")?;
        if !date_ok(month, day) || !(0.0..24.0).contains(&hour) {
            return Err(rd.err(line, format!("date {month} {day} hour {hour}: expected month 1-12, a day of that month, hour 0 to 24")));
        }
        let direct = rd.irradiance(line, &f, 3, "direct irradiance")?;
        let diffuse = rd.irradiance(line, &f, 4, "diffuse irradiance")?;
        records.push(Record {
            month: month as u32,
            day: day as u32,
            hour,
            direct_normal: direct,
            diffuse_horizontal: diffuse,
            dew_point: None,
            illuminance: None,
            line,
        });
    }
    let step_minutes = records
        .windows(2)
        .find(|w| (w[0].month, w[0].day) == (w[1].month, w[1].day))
        .map(|w| ((w[1].hour - w[0].hour) * 60.0).round().max(1.0) as u32)
        .unwrap_or(60);
    let mut warnings = Vec::new();
    rd.finish(&mut warnings);
    check_series(file, &records, step_minutes, &mut warnings)?;
    Ok(Weather {
        file: file.to_string(),
        format: Format::Wea,
        site: WeatherSite {
            name: values[0].to_string(),
            latitude: lat,
            longitude: lon,
            meridian: mer,
            elevation,
        },
        step_minutes,
        direct_is_horizontal,
        records,
        warnings,
    })
}
