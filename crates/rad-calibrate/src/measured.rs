//! Readers for measured solar irradiance series: NREL MIDC CSV exports, NOAA SOLRAD /
//! SURFRAD daily files and University of Oregon SRML files. Each gives one record a minute with direct normal, diffuse
//! horizontal and global horizontal irradiance in W/m2; missing values become NaN.

use std::path::Path;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum MeasuredError {
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        source: std::io::Error,
    },
    #[error("{file}:{line}: {what}")]
    Format {
        file: String,
        line: usize,
        what: String,
    },
}

/// One measured record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrradianceSample {
    /// Calendar year (0 where the file does not say).
    pub year: i32,
    /// Day of the year, 1-based, as the station records it.
    pub day_of_year: u32,
    /// Minutes after midnight of the station's time base (MIDC: local standard time;
    /// SOLRAD: UTC).
    pub minute: u32,
    /// Solar zenith angle in degrees where the file gives it (SOLRAD), else NaN.
    pub zenith: f64,
    pub direct_normal: f64,
    pub diffuse_horizontal: f64,
    pub global_horizontal: f64,
    /// Air temperature (deg C) and relative humidity (%) where the file gives them, else
    /// NaN.
    pub air_temperature: f64,
    pub relative_humidity: f64,
}

fn missing_to_nan(v: f64) -> f64 {
    // MIDC marks missing data with -7999, SOLRAD with -9999.9.
    if v <= -7999.0 {
        f64::NAN
    } else {
        v
    }
}

/// Read an NREL MIDC CSV export (columns by header name: DOY, MST, Direct Normal, Diffuse
/// Horiz, Global Horiz (tracker or platform)).
pub fn read_midc_csv(path: &Path) -> Result<Vec<IrradianceSample>, MeasuredError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| MeasuredError::Io {
        file: file.clone(),
        source,
    })?;
    parse_midc_csv(&text, &file)
}

/// [`read_midc_csv`] on text (the file's name for messages).
pub fn parse_midc_csv(text: &str, file: &str) -> Result<Vec<IrradianceSample>, MeasuredError> {
    let file = file.to_string();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|e| MeasuredError::Format {
            file: file.clone(),
            line: 1,
            what: e.to_string(),
        })?
        .clone();
    let column = |prefix: &str| -> Result<usize, MeasuredError> {
        header
            .iter()
            .position(|h| h.starts_with(prefix))
            .ok_or_else(|| MeasuredError::Format {
                file: file.clone(),
                line: 1,
                what: format!("expected a column \"{prefix}...\""),
            })
    };
    let (doy, mst) = (column("DOY")?, column("MST")?);
    let optional = |prefix: &str| header.iter().position(|h| h.starts_with(prefix));
    let (year, temperature, humidity) = (
        optional("Year"),
        optional("Air Temperature"),
        optional("Rel Humidity"),
    );
    let (dni, dhi, ghi) = (
        column("Direct Normal")?,
        column("Diffuse Horiz")?,
        column("Global Horiz")?,
    );
    let mut samples = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let line = i + 2;
        let record = record.map_err(|e| MeasuredError::Format {
            file: file.clone(),
            line,
            what: e.to_string(),
        })?;
        let num = |c: usize, what: &str| -> Result<f64, MeasuredError> {
            record
                .get(c)
                .and_then(|s| s.trim().parse::<f64>().ok())
                .ok_or_else(|| MeasuredError::Format {
                    file: file.clone(),
                    line,
                    what: format!("expected a number for {what}"),
                })
        };
        let hhmm = num(mst, "MST")? as u32;
        let maybe = |c: Option<usize>, what: &str| -> Result<f64, MeasuredError> {
            c.map_or(Ok(f64::NAN), |c| num(c, what).map(missing_to_nan))
        };
        samples.push(IrradianceSample {
            year: maybe(year, "Year")? as i32,
            air_temperature: maybe(temperature, "Air Temperature")?,
            relative_humidity: maybe(humidity, "Rel Humidity")?,
            day_of_year: num(doy, "DOY")? as u32,
            minute: (hhmm / 100) * 60 + hhmm % 100,
            zenith: f64::NAN,
            direct_normal: missing_to_nan(num(dni, "Direct Normal")?),
            diffuse_horizontal: missing_to_nan(num(dhi, "Diffuse Horiz")?),
            global_horizontal: missing_to_nan(num(ghi, "Global Horiz")?),
        });
    }
    Ok(samples)
}

/// Read a NOAA SOLRAD/SURFRAD daily file: two header lines (station name; latitude,
/// longitude, elevation), then per minute: year, day of year, month, day, hour, minute,
/// decimal hour, zenith, then value/flag pairs of which the first four are global (dw_solar),
/// upwelling, direct normal and diffuse. A value whose flag is non-zero is taken as missing.
pub fn read_solrad(path: &Path) -> Result<Vec<IrradianceSample>, MeasuredError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| MeasuredError::Io {
        file: file.clone(),
        source,
    })?;
    parse_solrad(&text, &file)
}

/// [`read_solrad`] on text (the file's name for messages).
pub fn parse_solrad(text: &str, file: &str) -> Result<Vec<IrradianceSample>, MeasuredError> {
    let file = file.to_string();
    let mut samples = Vec::new();
    for (i, row) in text.lines().enumerate().skip(2) {
        let line = i + 1;
        let fields: Vec<&str> = row.split_whitespace().collect();
        if fields.is_empty() {
            continue;
        }
        if fields.len() < 16 {
            return Err(MeasuredError::Format {
                file,
                line,
                what: format!("expected at least 16 fields, got {}", fields.len()),
            });
        }
        let num = |k: usize| -> Result<f64, MeasuredError> {
            fields[k].parse::<f64>().map_err(|_| MeasuredError::Format {
                file: file.clone(),
                line,
                what: format!(
                    "expected a number in field {}, got \"{}\"",
                    k + 1,
                    fields[k]
                ),
            })
        };
        let value = |k: usize| -> Result<f64, MeasuredError> {
            let v = num(k)?;
            Ok(if num(k + 1)? != 0.0 {
                f64::NAN
            } else {
                missing_to_nan(v)
            })
        };
        // A whole hour and minute of the day (the fuzzer's hour of 1e10 overflowed).
        let (hour, min) = (num(4)?, num(5)?);
        if !(0.0..24.0).contains(&hour)
            || !(0.0..60.0).contains(&min)
            || hour.fract() != 0.0
            || min.fract() != 0.0
        {
            return Err(MeasuredError::Format {
                file,
                line,
                what: format!(
                    "expected an hour 0 to 23 and a minute 0 to 59, got \"{}\" \"{}\"",
                    fields[4], fields[5]
                ),
            });
        }
        samples.push(IrradianceSample {
            year: num(0)? as i32,
            air_temperature: f64::NAN,
            relative_humidity: f64::NAN,
            day_of_year: num(1)? as u32,
            minute: hour as u32 * 60 + min as u32,
            zenith: num(7)?,
            global_horizontal: value(8)?,
            direct_normal: value(12)?,
            diffuse_horizontal: value(14)?,
        });
    }
    Ok(samples)
}

/// Read a University of Oregon SRML file: a first line of station number, year, and one
/// element code per data column, each followed by a 0 (the flag column's place); then per
/// record day of year, time (HHMM, local standard time) and value/flag pairs. Element codes
/// are 4 digits, the first three the quantity (100 global horizontal, 200 and 201 direct
/// normal, 300 diffuse horizontal, 930 air temperature, 933 relative humidity) and the last
/// the instrument; the first column of each quantity is read. A value of -9999 or flag 99
/// is missing; a quantity the file lacks is NaN.
pub fn read_srml(path: &Path) -> Result<Vec<IrradianceSample>, MeasuredError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| MeasuredError::Io {
        file: file.clone(),
        source,
    })?;
    parse_srml(&text, &file)
}

/// [`read_srml`] on text (the file's name for messages).
pub fn parse_srml(text: &str, file: &str) -> Result<Vec<IrradianceSample>, MeasuredError> {
    let err = |line: usize, what: String| MeasuredError::Format {
        file: file.to_string(),
        line,
        what,
    };
    let mut lines = text.lines().enumerate();
    let (_, head) = lines.next().ok_or_else(|| {
        err(
            1,
            "expected a header line (station, year, element codes)".into(),
        )
    })?;
    let head: Vec<&str> = head.split_whitespace().collect();
    let ints: Vec<i64> = head
        .iter()
        .map(|w| w.parse::<i64>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            err(
                1,
                "expected whole numbers: station, year, element codes".into(),
            )
        })?;
    if ints.len() < 4 || !ints.len().is_multiple_of(2) {
        return Err(err(
            1,
            format!(
                "expected station, year and element/0 pairs, got {} fields",
                ints.len()
            ),
        ));
    }
    let year = ints[1] as i32;
    let codes: Vec<i64> = ints[2..].iter().step_by(2).copied().collect();
    let find = |quantities: &[i64]| codes.iter().position(|c| quantities.contains(&(c / 10)));
    let (ghi, dni, dhi, temp, rh) = (
        find(&[100]),
        find(&[200, 201]),
        find(&[300]),
        find(&[930]),
        find(&[933]),
    );
    let mut samples = Vec::new();
    for (i, row) in lines {
        let line = i + 1;
        let fields: Vec<&str> = row.split_whitespace().collect();
        if fields.is_empty() {
            continue;
        }
        if fields.len() != ints.len() {
            return Err(err(
                line,
                format!(
                    "expected {} fields as the header says, got {}",
                    ints.len(),
                    fields.len()
                ),
            ));
        }
        let num = |k: usize| -> Result<f64, MeasuredError> {
            fields[k].parse::<f64>().map_err(|_| {
                err(
                    line,
                    format!(
                        "expected a number in field {}, got \"{}\"",
                        k + 1,
                        fields[k]
                    ),
                )
            })
        };
        let value = |column: Option<usize>| -> Result<f64, MeasuredError> {
            let Some(c) = column else {
                return Ok(f64::NAN);
            };
            let (v, flag) = (num(2 + 2 * c)?, num(3 + 2 * c)?);
            Ok(if flag == 99.0 || v <= -9999.0 {
                f64::NAN
            } else {
                v
            })
        };
        let hhmm = num(1)?;
        if !(0.0..=2400.0).contains(&hhmm) || hhmm % 100.0 >= 60.0 {
            return Err(err(
                line,
                format!("expected a time HHMM, got \"{}\"", fields[1]),
            ));
        }
        let hhmm = hhmm as u32;
        samples.push(IrradianceSample {
            year,
            day_of_year: num(0)? as u32,
            minute: (hhmm / 100) * 60 + hhmm % 100,
            zenith: f64::NAN,
            direct_normal: value(dni)?,
            diffuse_horizontal: value(dhi)?,
            global_horizontal: value(ghi)?,
            air_temperature: value(temp)?,
            relative_humidity: value(rh)?,
        });
    }
    Ok(samples)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn data(name: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/measured")
            .join(name)
    }

    #[test]
    fn midc_golden_day_has_a_full_day_of_minutes() {
        let s = read_midc_csv(&data("midc-srrl-golden-2018-10-18.csv")).unwrap();
        assert_eq!(s.len(), 1440);
        assert_eq!(s[0].day_of_year, 291);
        assert_eq!(s[1439].minute, 23 * 60 + 59);
        // A clear October day at 39.7 N: the noon direct normal of a clear sky is 800-1000
        // W/m2 (a sanity bound, not a fitted value; it catches swapped columns).
        let noon = s.iter().find(|x| x.minute == 12 * 60).unwrap();
        assert!(
            noon.direct_normal > 800.0 && noon.direct_normal < 1100.0,
            "{noon:?}"
        );
        assert!(noon.diffuse_horizontal < noon.global_horizontal);
    }

    #[test]
    fn solrad_components_close_within_instrument_uncertainty() {
        // Closure GHI = DNI cos(zenith) + DHI holds for good measurements to within the
        // instruments' few-percent uncertainty; 8 % + 10 W/m2 allows for pyranometer cosine
        // error at these low January sun elevations (zenith < 75 deg only).
        let s = read_solrad(&data("solrad-alamosa-2016-01-01.dat")).unwrap();
        assert_eq!(s.len(), 1440);
        let mut checked = 0;
        for x in s.iter().filter(|x| x.zenith < 75.0) {
            if !(x.global_horizontal.is_finite()
                && x.direct_normal.is_finite()
                && x.diffuse_horizontal.is_finite())
            {
                continue;
            }
            let closure = x.direct_normal * x.zenith.to_radians().cos() + x.diffuse_horizontal;
            assert!(
                (closure - x.global_horizontal).abs() < 0.08 * x.global_horizontal + 10.0,
                "{x:?} closure {closure}"
            );
            checked += 1;
        }
        assert!(checked > 200, "only {checked} daylight minutes checked");
    }

    #[test]
    fn srml_eugene_reads_a_day_of_minutes_with_its_columns() {
        let s = read_srml(
            &PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("../../fixtures/measured/srml-eugene-2018-01.txt"),
        )
        .unwrap();
        // 1440 records of day 1 (the file's lines after the header), year 2018 from it.
        assert_eq!(s.len(), 1440);
        assert_eq!((s[0].year, s[0].day_of_year), (2018, 1));
        // The 11:40 record: global 92 W/m2, direct normal 1 W/m2 (an overcast noon), no
        // diffuse column in this file (elements 1000, 2010, 2011, 7008).
        let r = s.iter().find(|x| x.minute == 11 * 60 + 40).unwrap();
        assert_eq!((r.global_horizontal, r.direct_normal), (92.0, 1.0));
        assert!(r.diffuse_horizontal.is_nan());
        let e = parse_srml("94255 2018 1000 0\n1 1200 5\n", "s.txt").unwrap_err();
        assert_eq!(
            e.to_string(),
            "s.txt:2: expected 4 fields as the header says, got 3"
        );
    }

    #[test]
    fn garbled_record_names_file_and_line() {
        let dir = std::env::temp_dir().join("rad-calibrate-test");
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("bad.dat");
        std::fs::write(&p, "Station\n 1 2 3\n 2016 1 1 1 0 0\n").unwrap();
        let e = read_solrad(&p).unwrap_err().to_string();
        assert!(e.ends_with(":3: expected at least 16 fields, got 6"), "{e}");
    }

    /// The fuzzer's crash (calibrate_inputs): a SOLRAD record whose hour is 1e10 overflowed
    /// the minute of the day; now it is refused with the file and line.
    #[test]
    fn solrad_hour_out_of_range_is_refused() {
        let head = " Alamosa\n   37.70  105.92 2317 m version 1\n";
        let rec = |h: &str, m: &str| {
            format!(
                "{head} 2016   1  1  1 {h} {m}  0.000  91.65 -1.8 0 -0.8 0 1.8 0 2.3 0 186.3 0 -5.7 0\n"
            )
        };
        assert_eq!(parse_solrad(&rec("0", "0"), "a.dat").unwrap()[0].minute, 0);
        assert_eq!(
            parse_solrad(&rec("23", "59"), "a.dat").unwrap()[0].minute,
            1439
        );
        for (h, m) in [
            ("1e10", "0"),
            ("24", "0"),
            ("-1", "0"),
            ("1", "60"),
            ("1.5", "0"),
            ("nan", "0"),
        ] {
            let e = parse_solrad(&rec(h, m), "a.dat").unwrap_err().to_string();
            assert!(
                e.contains("a.dat:3") && e.contains("expected an hour"),
                "{h} {m}: {e}"
            );
        }
    }
}
