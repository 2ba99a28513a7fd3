//! Radiance-format ambient files (-af): the header and magic number, the portable
//! 67-byte value layout, direction codes, and reading, appending and truncating a file.

use super::*;

/// Magic number of Radiance 5.x ambient files (colour after the directions).
pub(super) const AMBMAGIC_OLD: i64 = 559;
/// Magic number of the reference Radiance 6.0a's files (colour last, as an NCOMP=3
/// spectral colour, same bytes as RGBE), which this project writes.
pub(super) const AMBMAGIC: i64 = 561;
pub(super) const AMBFMT: &str = "Radiance_ambval";

pub(super) struct AmbientFile {
    pub(super) name: String,
    pub(super) out: std::io::BufWriter<std::fs::File>,
}

impl Ambient {
    pub(super) fn open_file(
        &mut self,
        name: &str,
        header_command: &str,
    ) -> Result<(), AmbientError> {
        let ferr = |m: &str| AmbientError::File {
            file: name.to_string(),
            message: m.to_string(),
        };
        if std::path::Path::new(name).exists() {
            let data = std::fs::read(name).map_err(|_| ferr("cannot open ambient file"))?;
            let (vals, good_len) = parse_ambient_file(&data).map_err(|m| ferr(&m))?;
            for v in vals {
                self.tree.insert(&self.geo, v, 0);
                self.logsum.add(&v.val);
            }
            let f = std::fs::OpenOptions::new().append(true).open(name);
            match f {
                Ok(f) => {
                    if good_len != data.len() {
                        crate::rtrace::diagnostics::warning(format!(
                            "ignoring last {} values in ambient file (corrupted)",
                            (data.len() - good_len) / AMBVALSIZ
                        ));
                        f.set_len(good_len as u64)
                            .map_err(|_| ferr("cannot truncate ambient file"))?;
                    }
                    *self.file_slot() = Some(AmbientFile {
                        name: name.to_string(),
                        out: std::io::BufWriter::new(f),
                    });
                }
                Err(_) => crate::rtrace::diagnostics::warning(format!(
                    "loaded {} values from read-only ambient file",
                    self.tree.vals.len()
                )),
            }
        } else {
            let f = std::fs::File::create(name).map_err(|_| ferr("cannot open ambient file"))?;
            let mut out = std::io::BufWriter::new(f);
            let p = &self.params;
            let head = format!(
                "#?RADIANCE\n{} -av {} {} {} -aw {} -ab {} -aa {} -ad {} -as {} -ar {} {}\nSOFTWARE= {}\n{}WAVELENGTH_SPLITS= 780 588 480 380\nNCOMP=3\nFORMAT={}\n\n",
                rad_cli::progname(),
                fmt_g(p.value[0]),
                fmt_g(p.value[1]),
                fmt_g(p.value[2]),
                p.value_weight,
                p.bounces,
                fmt_g(p.accuracy),
                p.divisions,
                p.super_samples,
                p.resolution,
                header_command,
                crate::rtrace::software_id(),
                rad_picture::header::capdate_lines(),
                AMBFMT
            );
            out.write_all(head.as_bytes())
                .and_then(|_| out.write_all(&[(AMBMAGIC >> 8) as u8, (AMBMAGIC & 0xff) as u8]))
                .map_err(|_| ferr("error writing to ambient file"))?;
            *self.file_slot() = Some(AmbientFile {
                name: name.to_string(),
                out,
            });
        }
        Ok(())
    }

    pub(super) fn file_slot(&self) -> std::sync::MutexGuard<'_, Option<AmbientFile>> {
        match self.file.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        }
    }
}

pub(super) const DCSCALE: f64 = 11584.5;
pub(super) const F1X: i32 = 0o10;
pub(super) const F2Z: i32 = 0o20;
pub(super) const F1SFT: i32 = 5;
pub(super) const F2SFT: i32 = 18;
pub(super) const FMASK: i32 = 0x1fff;

/// Radiance's 4-byte direction code (dircode.c encodedir).
pub fn encodedir(dv: DVec3) -> i32 {
    let mut dc: i32 = 0;
    let mut cd = [0i32; 3];
    for i in 0..3 {
        if dv[i] < 0.0 {
            cd[i] = (dv[i] * -DCSCALE + 0.5) as i32;
            dc |= 1 << i;
        } else {
            cd[i] = (dv[i] * DCSCALE + 0.5) as i32;
        }
    }
    if cd[0] | cd[1] | cd[2] == 0 {
        return 0;
    }
    let cm = if cd[0] <= cd[1] {
        dc |= F1X | (cd[0] << F1SFT);
        cd[1]
    } else {
        dc |= cd[1] << F1SFT;
        cd[0]
    };
    if cd[2] <= cm {
        dc |= F2Z | (cd[2] << F2SFT);
    } else {
        dc |= cm << F2SFT;
    }
    if dc == 0 {
        dc = F1X;
    }
    dc
}

/// Inverse of [`encodedir`].
pub fn decodedir(dc: i32) -> DVec3 {
    pub(super) const ITAB: [[usize; 3]; 4] = [[1, 0, 2], [0, 1, 2], [1, 2, 0], [0, 2, 1]];
    if dc == 0 {
        return DVec3::ZERO;
    }
    let ndx = (((dc & F2Z) != 0) as usize) << 1 | ((dc & F1X) != 0) as usize;
    let d1 = ((dc >> F1SFT) & FMASK) as f64 * (1.0 / DCSCALE);
    let d2 = ((dc >> F2SFT) & FMASK) as f64 * (1.0 / DCSCALE);
    let der = (1.0 - d1 * d1 - d2 * d2).max(0.0).sqrt();
    let mut dv = DVec3::ZERO;
    dv[ITAB[ndx][0]] = d1;
    dv[ITAB[ndx][1]] = d2;
    dv[ITAB[ndx][2]] = der;
    for i in 0..3 {
        if dc & (1 << i) != 0 {
            dv[i] = -dv[i];
        }
    }
    dv
}

/// `%g` formatting as C printf prints it (6 significant digits).
pub fn fmt_g(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let exp = v.abs().log10().floor() as i32;
    let s = if !(-5..6).contains(&exp) {
        let m = format!("{:.5e}", v);
        // Rust prints 1.50000e3; C prints 1.5e+03.
        let (mant, e) = m.split_once('e').unwrap_or((&m, "0"));
        let mant = trim_zeros(mant);
        let e: i32 = e.parse().unwrap_or(0);
        format!("{mant}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
    } else {
        let decimals = (5 - exp).max(0) as usize;
        trim_zeros(&format!("{:.*}", decimals, v)).to_string()
    };
    // Rounding can carry into a new digit (e.g. 999999.5): recheck with the exponent form.
    s
}

pub(super) fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

pub(super) fn put_int(buf: &mut Vec<u8>, v: i64, siz: usize) {
    for k in (0..siz).rev() {
        buf.push(((v >> (8 * k)) & 0xff) as u8);
    }
}

pub(super) fn put_flt(buf: &mut Vec<u8>, f: f64) {
    // Radiance putflt: 4-byte mantissa of frexp scaled by 2^31-1, 1-byte exponent.
    let (mut m, mut e) = if f == 0.0 || !f.is_finite() {
        (0i64, 0i32)
    } else {
        let e = f.abs().log2().floor() as i32 + 1;
        let fr = f / 2f64.powi(e);
        ((fr * 2147483647.0) as i64, e)
    };
    if e > 127 {
        m = if m > 0 { 0x7fffffff } else { -0x7fffffff };
        e = 127;
    } else if e < -128 {
        m = 0;
        e = 0;
    }
    put_int(buf, m, 4);
    put_int(buf, e as i64, 1);
}

pub(super) fn setcolr(c: &Rgb) -> [u8; 4] {
    let d = c[0].max(c[1]).max(c[2]);
    if d <= 1e-32 {
        return [0; 4];
    }
    let e = d.log2().floor() as i32 + 1;
    let f = 2f64.powi(-e) * 255.9999;
    [
        (c[0].max(0.0) * f) as u8,
        (c[1].max(0.0) * f) as u8,
        (c[2].max(0.0) * f) as u8,
        (e + 128) as u8,
    ]
}

pub(super) fn colr_color(c: [u8; 4]) -> Rgb {
    if c[3] == 0 {
        return [0.0; 3];
    }
    let f = 2f64.powi(c[3] as i32 - (128 + 8));
    [
        (c[0] as f64 + 0.5) * f,
        (c[1] as f64 + 0.5) * f,
        (c[2] as f64 + 0.5) * f,
    ]
}

/// Serialise one value in Radiance's portable 67-byte layout (ambio.c writambval).
/// Serialise one value in the reference 6.0a's 67-byte layout: as ambio.c writambval,
/// but with the colour moved to the end (magic 561).
pub fn write_ambient_value(av: &AmbientValue, out: &mut [u8; AMBVALSIZ]) {
    let mut b = Vec::with_capacity(AMBVALSIZ);
    put_int(&mut b, av.lvl as i64, 1);
    put_flt(&mut b, av.weight);
    for i in 0..3 {
        put_flt(&mut b, av.pos[i] as f32 as f64);
    }
    put_int(&mut b, av.ndir as i64, 4);
    put_int(&mut b, av.udir as i64, 4);
    for v in av.rad.iter().chain(av.gpos.iter()).chain(av.gdir.iter()) {
        put_flt(&mut b, *v as f32 as f64);
    }
    put_int(&mut b, av.corral as i64, 4);
    b.extend_from_slice(&setcolr(&av.val));
    out.copy_from_slice(&b[..AMBVALSIZ]);
}

pub(super) fn get_int(b: &[u8], siz: usize) -> i64 {
    let mut r: i64 = if b[0] & 0x80 != 0 {
        -256 | b[0] as i64
    } else {
        b[0] as i64
    };
    for &c in &b[1..siz] {
        r = (r << 8) | c as i64;
    }
    r
}

pub(super) fn get_flt(b: &[u8]) -> f64 {
    let l = get_int(b, 4);
    if l == 0 {
        return 0.0;
    }
    let d = (l as f64 + 0.5 - if l < 0 { 1.0 } else { 0.0 }) * (1.0 / 2147483647.0);
    d * 2f64.powi(get_int(&b[4..5], 1) as i32)
}

/// Parse one 67-byte value (ambio.c readambval); None if it fails Radiance's checks.
pub fn read_ambient_value(b: &[u8]) -> Option<AmbientValue> {
    read_ambient_value_as(b, true)
}

/// Parse one value, in the 6.0a layout (`colour_last`) or the 5.x one.
pub(super) fn read_ambient_value_as(b: &[u8], colour_last: bool) -> Option<AmbientValue> {
    if b.len() < AMBVALSIZ {
        return None;
    }
    let (co, fo) = if colour_last { (63, 29) } else { (29, 33) };
    let lvl = (get_int(&b[0..1], 1) & 0xff) as i32;
    let weight = get_flt(&b[1..6]);
    let pos = DVec3::new(get_flt(&b[6..11]), get_flt(&b[11..16]), get_flt(&b[16..21]));
    let ndir = get_int(&b[21..25], 4) as i32;
    let udir = get_int(&b[25..29], 4) as i32;
    let val = colr_color([b[co], b[co + 1], b[co + 2], b[co + 3]]);
    let f = |o: usize| get_flt(&b[fo + o..fo + o + 5]);
    let rad = [f(0), f(5)];
    let gpos = [f(10), f(15)];
    let gdir = [f(20), f(25)];
    let corral = get_int(&b[fo + 30..fo + 34], 4) as u32;
    let av = AmbientValue {
        pos,
        ndir,
        udir,
        lvl,
        weight,
        rad,
        val,
        gpos,
        gdir,
        corral,
    };
    let bad = |x: f64| !(-FHUGE..=FHUGE).contains(&x);
    let ok = !(bad(pos.x) || bad(pos.y) || bad(pos.z))
        && ndir != 0
        && udir != 0
        && weight > 0.0
        && weight <= 1.0
        && rad[0] > 0.0
        && rad[0] < FHUGE
        && rad[1] > 0.0
        && rad[1] < FHUGE
        && rad[0] <= rad[1] + FTINY
        && val.iter().all(|&c| (0.0..FHUGE).contains(&c))
        && !(bad(gpos[0]) || bad(gpos[1]) || bad(gdir[0]) || bad(gdir[1]));
    ok.then_some(av)
}

/// Parse a whole ambient file: its values, and the byte length up to the last good one.
pub fn parse_ambient_file(data: &[u8]) -> Result<(Vec<AmbientValue>, usize), String> {
    let mut r = std::io::Cursor::new(data);
    let mut line = String::new();
    let mut format_ok = false;
    let mut first = true;
    loop {
        line.clear();
        let n = r
            .read_line(&mut line)
            .map_err(|_| "bad ambient file".to_string())?;
        if n == 0 {
            return Err("bad ambient file".into());
        }
        if first && !line.starts_with("#?") {
            return Err("bad ambient file".into());
        }
        first = false;
        if line == "\n" {
            break;
        }
        if let Some(f) = line.strip_prefix("FORMAT=") {
            format_ok = f.trim_end() == AMBFMT;
        }
    }
    let mut magic = [0u8; 2];
    if !format_ok || r.read_exact(&mut magic).is_err() {
        return Err("bad ambient file".into());
    }
    let colour_last = match get_int(&magic, 2) {
        AMBMAGIC => true,
        AMBMAGIC_OLD => false,
        _ => return Err("bad ambient file".into()),
    };
    let start = r.position() as usize;
    let mut vals = Vec::new();
    let mut off = start;
    while off + AMBVALSIZ <= data.len() {
        match read_ambient_value_as(&data[off..off + AMBVALSIZ], colour_last) {
            Some(v) => vals.push(v),
            None => break,
        }
        off += AMBVALSIZ;
    }
    Ok((vals, off))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn direction_code_round_trips_within_radiance_accuracy() {
        // dircode.c states a maximum error of 0.0058 degrees.
        let mut rng = SampleRng::new(9);
        for _ in 0..1000 {
            let v = DVec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5).normalize();
            let w = decodedir(encodedir(v));
            let ang = v.dot(w).clamp(-1.0, 1.0).acos().to_degrees();
            assert!(ang < 0.0058, "{v} -> {w}: {ang}");
        }
    }

    #[test]
    fn ambient_value_round_trips_through_portable_format() {
        let av = AmbientValue {
            pos: DVec3::new(1.25, -3.5, 100.0),
            ndir: encodedir(DVec3::Z),
            udir: encodedir(DVec3::X),
            lvl: 1,
            weight: 0.5,
            rad: [0.25, 0.5],
            val: [0.5, 0.25, 0.125],
            gpos: [0.1, -0.2],
            gdir: [0.0, 0.3],
            corral: 0x8000_0001,
        };
        let mut b = [0u8; AMBVALSIZ];
        write_ambient_value(&av, &mut b);
        let back = read_ambient_value(&b).unwrap();
        // putflt keeps 31 bits of mantissa; f32 positions keep 24: 1e-6 relative.
        assert!((back.pos - av.pos).length() < 1e-4);
        assert_eq!(back.ndir, av.ndir);
        assert_eq!(back.corral, av.corral);
        assert!((back.rad[1] - 0.5).abs() < 1e-6);
        assert!((back.gpos[1] + 0.2).abs() < 1e-6);
        // RGBE keeps 8 bits: 1/256 relative at the largest component.
        assert!((back.val[0] - 0.5).abs() < 0.5 / 128.0);
    }

    #[test]
    fn printf_g_format() {
        assert_eq!(fmt_g(0.1), "0.1");
        assert_eq!(fmt_g(512.0), "512");
        assert_eq!(fmt_g(1e-7), "1e-07");
        assert_eq!(fmt_g(0.05), "0.05");
        assert_eq!(fmt_g(1234567.0), "1.23457e+06");
    }
}
