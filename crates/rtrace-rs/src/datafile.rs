//! Radiance data files and pictures as interpolated arrays (Radiance data.c): the `.dat`
//! format (dimension count, then per dimension `begin end n` or `0 0 n p0 .. pn` for
//! explicit coordinates, then the values with the last dimension varying fastest), and
//! RGBE pictures read through rad-picture as three two-dimensional arrays. Values are
//! stored in single precision and interpolated as `datavalue()` does, extrapolating one
//! division and then tapering harmonically to zero.

use std::sync::Arc;

/// Radiance's MAXDDIM.
pub const MAX_DIMENSIONS: usize = 5;

/// Largest number of values accepted from a data file (the product of its dimensions);
/// a larger claim is refused before anything is allocated.
pub const MAX_VALUES: usize = 1 << 26;

/// One dimension: its domain, number of points and (if irregular) the point locations.
#[derive(Debug, Clone)]
struct Dim {
    org: f32,
    siz: f32,
    ne: usize,
    points: Option<Vec<f32>>,
}

#[derive(Debug, Clone)]
enum Values {
    Floats(Vec<f32>),
    /// A picture's RGBE pixels (rows from the bottom) and the channel this array reads.
    Colrs(Arc<Vec<[u8; 4]>>, usize),
}

/// An interpolated data array (Radiance DATARRAY).
#[derive(Debug, Clone)]
pub struct DataArray {
    pub name: String,
    dims: Vec<Dim>,
    values: Values,
}

/// Radiance colrval(): one channel of an RGBE pixel.
#[inline]
fn colrval(c: [u8; 4], p: usize) -> f64 {
    if c[3] == 0 {
        0.0
    } else {
        (c[p] as f64 + 0.5) * 2f64.powi(c[3] as i32 - (128 + 8))
    }
}

/// White-space separated words with their line numbers, `#` comments elided (fgetval).
struct Words<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
}

impl<'a> Words<'a> {
    fn next(&mut self) -> Option<(&'a str, usize)> {
        let b = self.text.as_bytes();
        loop {
            while self.pos < b.len() && b[self.pos].is_ascii_whitespace() {
                if b[self.pos] == b'\n' {
                    self.line += 1;
                }
                self.pos += 1;
            }
            if self.pos < b.len() && b[self.pos] == b'#' {
                while self.pos < b.len() && b[self.pos] != b'\n' {
                    self.pos += 1;
                }
                continue;
            }
            break;
        }
        if self.pos >= b.len() {
            return None;
        }
        let start = self.pos;
        while self.pos < b.len() && !b[self.pos].is_ascii_whitespace() && b[self.pos] != b'#' {
            self.pos += 1;
        }
        Some((&self.text[start..self.pos], self.line))
    }
}

impl DataArray {
    /// Read data file `name`, searched along RAYPATH (Radiance getdata()). Errors name the
    /// file and line.
    pub fn load(name: &str) -> Result<DataArray, String> {
        let path =
            rad_expr::find_file(name).ok_or_else(|| format!("cannot find data file \"{name}\""))?;
        let shown = path.display().to_string();
        let bytes =
            std::fs::read(&path).map_err(|e| format!("cannot open data file \"{shown}\": {e}"))?;
        let text = String::from_utf8_lossy(&bytes);
        Self::parse(name, &text, &shown)
    }

    /// Parse the text of a data file; `shown` names it in errors.
    pub fn parse(name: &str, text: &str, shown: &str) -> Result<DataArray, String> {
        let mut w = Words {
            text,
            pos: 0,
            line: 1,
        };
        let last_line = text.lines().count().max(1);
        let mut word = |what: &str| -> Result<(&str, usize), String> {
            w.next().ok_or_else(|| {
                format!("{shown}:{last_line}: unexpected EOF in data file (expected {what})")
            })
        };
        let bad = |line: usize, what: &str, got: &str| {
            format!("{shown}:{line}: bad format in data file (expected {what}, found \"{got}\")")
        };
        // Radiance fgetval(): words of fewer than 64 characters, checked with isint/isflt
        // and read with atoi/atof (so "inf" or "0x10" are refused as C's tests refuse them)
        let int = |(s, line): (&str, usize), what: &str| -> Result<i64, String> {
            if s.len() < 64 && rad_cli::cnum::isint(s) {
                Ok(i64::from(rad_cli::cnum::atoi(s)))
            } else {
                Err(bad(line, what, s))
            }
        };
        let real = |(s, line): (&str, usize), what: &str| -> Result<f32, String> {
            match rad_cli::cnum::flt_value(s) {
                Some(v) if s.len() < 64 => Ok(v as f32),
                _ => Err(bad(line, what, s)),
            }
        };
        let nd_word = word("the number of dimensions")?;
        let nd = int(nd_word, "the number of dimensions")?;
        if nd <= 0 || nd > MAX_DIMENSIONS as i64 {
            return Err(format!(
                "{shown}:{}: bad number of dimensions ({nd}; 1 to {MAX_DIMENSIONS} allowed)",
                nd_word.1
            ));
        }
        let mut dims = Vec::with_capacity(nd as usize);
        let mut total: usize = 1;
        for d in 0..nd as usize {
            let org = real(word("a dimension's beginning")?, "a dimension's beginning")?;
            let end = real(word("a dimension's end")?, "a dimension's end")?;
            let nw = word("a dimension's number of points")?;
            let ne = int(nw, "a dimension's number of points")?;
            if ne < 2 {
                return Err(format!(
                    "{shown}:{}: bad format in data file (dimension {} has {ne} points, at least 2 needed)",
                    nw.1,
                    d + 1
                ));
            }
            let ne = ne as usize;
            total = total
                .checked_mul(ne)
                .filter(|&t| t <= MAX_VALUES)
                .ok_or_else(|| {
                    format!(
                        "{shown}:{}: data array too large (more than {MAX_VALUES} values)",
                        nw.1
                    )
                })?;
            let siz = end - org;
            if siz == 0.0 {
                let mut p = Vec::with_capacity(ne);
                let mut line = nw.1;
                for _ in 0..ne {
                    let pw = word("a point location")?;
                    line = pw.1;
                    p.push(real(pw, "a point location")?);
                }
                if (1..ne - 1).any(|j| (p[j - 1] < p[j]) != (p[j] < p[j + 1])) {
                    return Err(format!(
                        "{shown}:{}: bad format in data file (point locations of dimension {} not monotonic)",
                        line,
                        d + 1
                    ));
                }
                dims.push(Dim {
                    org: p[0],
                    siz: p[ne - 1] - p[0],
                    ne,
                    points: Some(p),
                });
            } else {
                dims.push(Dim {
                    org,
                    siz,
                    ne,
                    points: None,
                });
            }
        }
        let mut vals = Vec::with_capacity(total);
        for _ in 0..total {
            vals.push(real(word("a data value")?, "a data value")?);
        }
        Ok(DataArray {
            name: name.to_string(),
            dims,
            values: Values::Floats(vals),
        })
    }

    /// Read picture `name` (searched along RAYPATH) as red, green and blue arrays over
    /// (y, x) with Radiance getpict()'s coordinate ranges: the shorter side spans 0..1.
    pub fn load_picture(name: &str) -> Result<[DataArray; 3], String> {
        let path = rad_expr::find_file(name)
            .ok_or_else(|| format!("cannot find picture file \"{name}\""))?;
        let raw = rad_picture::RawPicture::read(&path)
            .map_err(|e| format!("bad picture file \"{}\": {e}", path.display()))?;
        let aspect = raw.header.pixaspect;
        if aspect <= 1e-7 {
            return Err(format!(
                "bad picture file \"{}\" (pixel aspect)",
                path.display()
            ));
        }
        let res = raw.resolution;
        let (xr, yr) = (res.xres, res.yres);
        if xr == 0 || yr == 0 {
            return Err(format!("bad picture file \"{}\" (empty)", path.display()));
        }
        let (ysiz, xsiz) = if xr as f64 <= yr as f64 * aspect {
            (aspect * yr as f64 / xr as f64, 1.0)
        } else {
            (1.0, xr as f64 / yr as f64 / aspect)
        };
        let mut arr = vec![[0u8; 4]; xr * yr];
        let sl = res.scanlen();
        for (k, &c) in raw.colrs.iter().enumerate() {
            let (lx, ly) = res.pix2loc(k % sl, k / sl);
            let i = (ly * yr as f64) as usize * xr + (lx * xr as f64) as usize;
            if let Some(a) = arr.get_mut(i) {
                *a = c;
            }
        }
        let arr = Arc::new(arr);
        let dims = vec![
            Dim {
                org: 0.0,
                siz: ysiz as f32,
                ne: yr,
                points: None,
            },
            Dim {
                org: 0.0,
                siz: xsiz as f32,
                ne: xr,
                points: None,
            },
        ];
        let one = |ch: usize| DataArray {
            name: name.to_string(),
            dims: dims.clone(),
            values: Values::Colrs(arr.clone(), ch),
        };
        Ok([one(0), one(1), one(2)])
    }

    /// The number of dimensions.
    pub fn dimensions(&self) -> usize {
        self.dims.len()
    }

    /// The interpolated value at `pt` (one coordinate per dimension; Radiance datavalue()).
    pub fn value(&self, pt: &[f64]) -> f64 {
        self.interpolate(0, 0, pt)
    }

    fn at(&self, i: usize) -> f64 {
        match &self.values {
            Values::Floats(v) => v.get(i).copied().unwrap_or(0.0) as f64,
            Values::Colrs(c, ch) => c.get(i).map(|&p| colrval(p, *ch)).unwrap_or(0.0),
        }
    }

    fn interpolate(&self, d: usize, base: usize, pt: &[f64]) -> f64 {
        let dim = &self.dims[d];
        let ne = dim.ne;
        let p0 = pt.get(d).copied().unwrap_or(0.0);
        if ne < 2 {
            // a one-pixel picture side: Radiance would read outside its array; the one
            // value is used along it
            return if d + 1 < self.dims.len() {
                self.interpolate(d + 1, base, pt)
            } else {
                self.at(base)
            };
        }
        let (i, x) = match &dim.points {
            None => {
                let x = (p0 - dim.org as f64) / dim.siz as f64 * (ne - 1) as f64;
                // C's (int) truncation, then clamped to a valid interval
                let i = if x.is_nan() {
                    0
                } else {
                    (x as i64).clamp(0, ne as i64 - 2)
                };
                (i as usize, x)
            }
            Some(p) => {
                let (mut lower, mut upper) = if dim.siz > 0.0 { (0, ne) } else { (ne, 0) };
                let mut i;
                loop {
                    i = (lower + upper) >> 1;
                    if p0 >= p[i] as f64 {
                        lower = i;
                    } else {
                        upper = i;
                    }
                    if i == (lower + upper) >> 1 {
                        break;
                    }
                }
                let i = i.min(ne - 2);
                let x = i as f64 + (p0 - p[i] as f64) / (p[i + 1] as f64 - p[i] as f64);
                (i, x)
            }
        };
        let (y0, y1) = if d + 1 < self.dims.len() {
            let stride: usize = self.dims[d + 1..].iter().map(|e| e.ne).product();
            (
                self.interpolate(d + 1, base + i * stride, pt),
                self.interpolate(d + 1, base + (i + 1) * stride, pt),
            )
        } else {
            (self.at(base + i), self.at(base + i + 1))
        };
        let fi = i as f64;
        if x > fi + 2.0 {
            return (2.0 * y1 - y0) / (x - (fi - 1.0));
        }
        if x < fi - 1.0 {
            return (2.0 * y0 - y1) / (fi - x);
        }
        y0 * ((fi + 1.0) - x) + y1 * (x - fi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_one_dimension_interpolates_and_extrapolates() {
        // values 0, 10, 20 at x = 0, 1, 2
        let d = DataArray::parse("t", "1\n0 2 3\n0 10 20\n", "t.dat").unwrap();
        // hand values: linear inside; beyond the end one division linear, then harmonic
        assert!((d.value(&[0.5]) - 5.0).abs() < 1e-12);
        assert!((d.value(&[2.5]) - 25.0).abs() < 1e-12);
        // x = 4: i = 1, x > i+2 -> (2*20-10)/(4-0) = 7.5
        assert!((d.value(&[4.0]) - 7.5).abs() < 1e-12);
    }

    #[test]
    fn irregular_two_dimensions_interpolate_bilinearly() {
        let d = DataArray::parse(
            "t",
            "2\n0 0 3 0 1 4 # explicit\n0 1 2\n1 2\n3 4\n5 6\n",
            "t.dat",
        )
        .unwrap();
        // first dim at 2.5 (between 1 and 4: x = 1.5), second at 0.5
        let v = d.value(&[2.5, 0.5]);
        // rows (3,4) and (5,6) at 0.5: 3.5 and 5.5; halfway: 4.5
        assert!((v - 4.5).abs() < 1e-12, "{v}");
    }

    #[test]
    fn one_pixel_picture_side_interpolates_without_panic() {
        let d = DataArray {
            name: "p".into(),
            dims: vec![
                Dim {
                    org: 0.0,
                    siz: 1.0,
                    ne: 1,
                    points: None,
                },
                Dim {
                    org: 0.0,
                    siz: 2.0,
                    ne: 2,
                    points: None,
                },
            ],
            values: Values::Floats(vec![1.0, 3.0]),
        };
        // along the second dimension: halfway between 1 and 3 (hand value)
        assert!((d.value(&[0.7, 1.0]) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn malformed_data_names_file_and_line() {
        let e = DataArray::parse("t", "1\n0 1 3\n1 x 3\n", "t.dat").unwrap_err();
        assert!(e.starts_with("t.dat:3:"), "{e}");
        let e = DataArray::parse("t", "1\n0 1 3\n1 2\n", "t.dat").unwrap_err();
        assert!(e.contains("unexpected EOF"), "{e}");
        let e = DataArray::parse("t", "9\n", "t.dat").unwrap_err();
        assert!(e.starts_with("t.dat:1:"), "{e}");
    }
}
