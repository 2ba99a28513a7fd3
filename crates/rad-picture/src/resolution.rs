//! The resolution line of a Radiance picture (`-Y 480 +X 640`): scanline order in all
//! eight orientations, and the mapping of file order to the standard top-row-first layout.

use rad_cli::cnum::atoi;

/// x decreases along the file's order (Radiance's XDECR).
pub const XDECR: u8 = 1;
/// y decreases along the file's order (YDECR).
pub const YDECR: u8 = 2;
/// Scanlines run along x (YMAJOR).
pub const YMAJOR: u8 = 4;
/// The standard order `-Y n +X m`: rows top to bottom, left to right (PIXSTANDARD).
pub const PIXSTANDARD: u8 = YMAJOR | YDECR;

/// Image dimensions and scanline order, as in Radiance's RESOLU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Resolution {
    /// Orientation flags (XDECR | YDECR | YMAJOR).
    pub orient: u8,
    /// Width of the true image (x resolution).
    pub xres: usize,
    /// Height of the true image (y resolution).
    pub yres: usize,
}

impl Resolution {
    /// The standard orientation `-Y yres +X xres`.
    pub fn standard(xres: usize, yres: usize) -> Self {
        Resolution {
            orient: PIXSTANDARD,
            xres,
            yres,
        }
    }

    /// Pixels per scanline in file order.
    pub fn scanlen(&self) -> usize {
        if self.orient & YMAJOR != 0 {
            self.xres
        } else {
            self.yres
        }
    }

    /// Number of scanlines in the file.
    pub fn numscans(&self) -> usize {
        if self.orient & YMAJOR != 0 {
            self.yres
        } else {
            self.xres
        }
    }

    /// Parse a resolution line as Radiance's `str2resolu`: the last `X` and the last `Y`
    /// in the line decide the order, the sign before each its direction, and the number
    /// after each (C atoi) its size, which must be positive.
    pub fn parse(line: &str) -> Result<Resolution, String> {
        let b = line.as_bytes();
        let xi = b.iter().rposition(|&c| c == b'X');
        let yi = b.iter().rposition(|&c| c == b'Y');
        let (xi, yi) = match (xi, yi) {
            (Some(x), Some(y)) => (x, y),
            _ => {
                return Err(format!(
                    "expected \"-Y <height> +X <width>\", got \"{}\"",
                    line.trim_end()
                ))
            }
        };
        let mut orient = 0;
        if xi > yi {
            orient |= YMAJOR;
        }
        if xi > 0 && b[xi - 1] == b'-' {
            orient |= XDECR;
        }
        if yi > 0 && b[yi - 1] == b'-' {
            orient |= YDECR;
        }
        // Radiance's str2resolu reads both with atoi (an int).
        let xres = atoi(&b[xi + 1..]);
        let yres = atoi(&b[yi + 1..]);
        if xres <= 0 || yres <= 0 {
            return Err(format!(
                "expected positive sizes, got \"{}\"",
                line.trim_end()
            ));
        }
        Ok(Resolution {
            orient,
            xres: xres as usize,
            yres: yres as usize,
        })
    }

    /// The line as Radiance 6's `resolu2str` writes it (sizes right-aligned in 8
    /// columns, `-Y      480 +X      640`), with the newline.
    pub fn to_line(&self) -> String {
        let s = |flag: u8| if self.orient & flag != 0 { '-' } else { '+' };
        if self.orient & YMAJOR != 0 {
            format!(
                "{}Y {:8} {}X {:8}\n",
                s(YDECR),
                self.yres,
                s(XDECR),
                self.xres
            )
        } else {
            format!(
                "{}X {:8} {}Y {:8}\n",
                s(XDECR),
                self.xres,
                s(YDECR),
                self.yres
            )
        }
    }

    /// Where the pixel at (`scan`, `pos`) of the file goes in the standard layout:
    /// returns (column from left, row from top).
    #[inline]
    pub fn file_to_standard(&self, scan: usize, pos: usize) -> (usize, usize) {
        let (mut x, mut y) = if self.orient & YMAJOR != 0 {
            (pos, scan)
        } else {
            (scan, pos)
        };
        if self.orient & XDECR != 0 {
            x = self.xres - 1 - x;
        }
        // y counts up from the bottom in Radiance; the standard layout counts rows from the top.
        if self.orient & YDECR == 0 {
            y = self.yres - 1 - y;
        }
        (x, y)
    }

    /// Radiance's `pix2loc`: the image location in [0,1)^2 (origin bottom-left) of the
    /// centre of the pixel at file position (`pos` along the scanline, `scan`).
    pub fn pix2loc(&self, pos: usize, scan: usize) -> (f64, f64) {
        self.pix2loc_signed(pos as i64, scan as i64)
    }

    /// [`Resolution::pix2loc`] for positions that may lie outside the picture (pcomb's
    /// `S(n)` steps one pixel past the edge), extrapolated as Radiance's int arithmetic does.
    pub fn pix2loc_signed(&self, pos: i64, scan: i64) -> (f64, f64) {
        let (mut x, mut y) = if self.orient & YMAJOR != 0 {
            (pos, scan)
        } else {
            (scan, pos)
        };
        if self.orient & XDECR != 0 {
            x = self.xres as i64 - 1 - x;
        }
        if self.orient & YDECR != 0 {
            y = self.yres as i64 - 1 - y;
        }
        (
            (x as f64 + 0.5) / self.xres as f64,
            (y as f64 + 0.5) / self.yres as f64,
        )
    }
}

impl Resolution {
    /// Radiance's `loc2pix`: the file position (along the scanline, scanline) of
    /// image location (lx, ly) in [0,1)^2 (origin bottom-left). Radiance rounds
    /// `lx * xres + .5`, so a pixel centre maps to the next pixel: reproduced as is.
    /// Negative results saturate at 0.
    pub fn loc2pix(&self, lx: f64, ly: f64) -> (usize, usize) {
        let mut x = (lx * self.xres as f64 + 0.5 - (lx < 0.0) as i32 as f64) as i64;
        let mut y = (ly * self.yres as f64 + 0.5 - (ly < 0.0) as i32 as f64) as i64;
        if self.orient & XDECR != 0 {
            x = self.xres as i64 - 1 - x;
        }
        if self.orient & YDECR != 0 {
            y = self.yres as i64 - 1 - y;
        }
        let (a, b) = if self.orient & YMAJOR != 0 {
            (x, y)
        } else {
            (y, x)
        };
        (a.max(0) as usize, b.max(0) as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_eight_orientations_parse_and_print_back() {
        for line in [
            "-Y 3 +X 5\n",
            "-Y 3 -X 5\n",
            "+Y 3 +X 5\n",
            "+Y 3 -X 5\n",
            "-X 5 -Y 3\n",
            "-X 5 +Y 3\n",
            "+X 5 -Y 3\n",
            "+X 5 +Y 3\n",
        ] {
            let r = Resolution::parse(line).unwrap();
            assert_eq!((r.xres, r.yres), (5, 3));
            // Radiance 6 pads the sizes to 8 columns.
            let padded = line.replace('3', "       3").replace('5', "       5");
            assert_eq!(r.to_line(), padded);
        }
    }

    #[test]
    fn standard_order_maps_identity() {
        let r = Resolution::parse("-Y 3 +X 5").unwrap();
        assert_eq!(r.orient, PIXSTANDARD);
        assert_eq!(r.file_to_standard(0, 0), (0, 0));
        assert_eq!(r.file_to_standard(2, 4), (4, 2));
    }

    #[test]
    fn bottom_up_and_column_orders_map_by_hand() {
        // +Y: first scanline is the bottom row.
        let r = Resolution::parse("+Y 3 +X 5").unwrap();
        assert_eq!(r.file_to_standard(0, 0), (0, 2));
        // +X 5 +Y 3: scanlines are columns left to right, each from bottom to top.
        let r = Resolution::parse("+X 5 +Y 3").unwrap();
        assert_eq!((r.scanlen(), r.numscans()), (3, 5));
        assert_eq!(r.file_to_standard(0, 0), (0, 2));
        assert_eq!(r.file_to_standard(4, 2), (4, 0));
        // -X 5 -Y 3: columns right to left, each top to bottom.
        let r = Resolution::parse("-X 5 -Y 3").unwrap();
        assert_eq!(r.file_to_standard(0, 0), (4, 0));
    }

    #[test]
    fn loc2pix_rounds_as_radiance_does() {
        // By hand from image.c: x = (int)(lx*xr + .5), y = yr-1 - (int)(ly*yr + .5).
        let r = Resolution::standard(10, 4);
        assert_eq!(r.loc2pix(0.0, 0.0), (0, 3));
        assert_eq!(r.loc2pix(0.05, 0.125), (1, 2));
        assert_eq!(r.loc2pix(0.04, 0.99), (0, 0));
    }

    #[test]
    fn garbled_lines_are_refused() {
        assert!(Resolution::parse("-Y 0 +X 5").is_err());
        assert!(Resolution::parse("hello").is_err());
        assert!(Resolution::parse("-Y -3 +X 5").is_err());
    }
}
