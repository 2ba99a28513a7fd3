//! Radiance views (src/common/image.c): the `-vt? -vp -vd -vu -vh -vv -vo -va -vs -vl -vf`
//! options and VIEW= lines, `setview`, the image-to-ray mapping (`viewray`), the
//! world-to-image mapping (`viewloc`), printing as `fprintview`, and per-pixel solid angles.

use crate::error::ViewError;
use glam::DVec3;
use rad_cli::cfmt::Spec;
use rad_cli::cnum;
use std::f64::consts::PI;

/// Radiance's FTINY for double-precision builds.
pub const FTINY: f64 = 1e-6;

/// Projection of a view (`-vt?`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewType {
    /// `-vtv` perspective.
    Perspective,
    /// `-vtl` parallel (orthographic); -vh/-vv are sizes in world units.
    Parallel,
    /// `-vtc` cylindrical panorama.
    Cylindrical,
    /// `-vth` hemispherical fisheye (orthographic projection of the hemisphere).
    Hemispherical,
    /// `-vta` angular fisheye (equidistant).
    Angular,
    /// `-vts` planispheric fisheye (stereographic).
    Planisphere,
}

impl ViewType {
    /// The letter after `-vt`.
    pub fn letter(self) -> char {
        match self {
            ViewType::Perspective => 'v',
            ViewType::Parallel => 'l',
            ViewType::Cylindrical => 'c',
            ViewType::Hemispherical => 'h',
            ViewType::Angular => 'a',
            ViewType::Planisphere => 's',
        }
    }

    pub fn from_letter(c: char) -> Option<ViewType> {
        Some(match c {
            'v' => ViewType::Perspective,
            'l' => ViewType::Parallel,
            'c' => ViewType::Cylindrical,
            'h' => ViewType::Hemispherical,
            'a' => ViewType::Angular,
            's' => ViewType::Planisphere,
            _ => return None,
        })
    }
}

/// viewloc() flag: the result is valid.
pub const VL_GOOD: u8 = 1;
/// viewloc() flag: the point is behind the fore clipping plane.
pub const VL_BEHIND: u8 = 2;
/// viewloc() flag: the point is outside the image frame.
pub const VL_OUTSIDE: u8 = 4;
/// viewloc() flag: the point is beyond the aft clipping plane.
pub const VL_BEYOND: u8 = 8;

/// A Radiance view (the VIEW struct). Fields after `aft` are derived by [`View::setup`].
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    pub vtype: ViewType,
    /// View point.
    pub vp: DVec3,
    /// View direction (unit after setup; its length before is folded into `vdist`).
    pub vd: DVec3,
    /// View up.
    pub vu: DVec3,
    /// Horizontal and vertical size: degrees, or world units for parallel views.
    pub horiz: f64,
    pub vert: f64,
    /// Image shift and lift (-vs, -vl), in image widths/heights.
    pub hoff: f64,
    pub voff: f64,
    /// Fore and aft clipping distances (-vo, -va; aft <= 0 means none).
    pub fore: f64,
    pub aft: f64,
    /// View distance (length of -vd as given; Radiance's vdist).
    pub vdist: f64,
    /// Derived horizontal and vertical image vectors and their squared scales.
    pub hvec: DVec3,
    pub vvec: DVec3,
    pub hn2: f64,
    pub vn2: f64,
}

impl Default for View {
    /// Radiance's `stdview`: -vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45.
    fn default() -> View {
        View {
            vtype: ViewType::Perspective,
            vp: DVec3::ZERO,
            vd: DVec3::Y,
            vu: DVec3::Z,
            horiz: 45.0,
            vert: 45.0,
            hoff: 0.0,
            voff: 0.0,
            fore: 0.0,
            aft: 0.0,
            vdist: 1.0,
            hvec: DVec3::ZERO,
            vvec: DVec3::ZERO,
            hn2: 0.0,
            vn2: 0.0,
        }
    }
}

/// Radiance's `normalize()`, including its first-order shortcut for vectors already
/// within FTINY of unit length (so results match Radiance to the last bit).
pub fn normalize(v: &mut DVec3) -> f64 {
    // 6.0a's -ffast-math fvect.c sums the squares as x^2 + (z^2 + y^2)
    let d = v.x * v.x + (v.z * v.z + v.y * v.y);
    if d == 0.0 {
        return 0.0;
    }
    let (len, inv) = if (1.0 - FTINY..=1.0 + FTINY).contains(&d) {
        let len = 0.5 + 0.5 * d;
        (len, 2.0 - len)
    } else {
        let len = d.sqrt();
        (len, 1.0 / len)
    };
    *v = DVec3::new(v.x * inv, v.y * inv, v.z * inv);
    len
}

fn cross(a: DVec3, b: DVec3) -> DVec3 {
    DVec3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

fn dot(a: DVec3, b: DVec3) -> f64 {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// Names whose lines in a header or view file carry view options (Radiance `isview`).
const VIEW_LINE_NAMES: [&str; 7] = [
    "VIEW=", "rpict", "rvu", "rpiece", "rxpiece", "pinterp", "rview",
];

/// Whether a header / view-file line carries a view (Radiance's `isview`: the first
/// word, without its directory, starts with VIEW=, a rendering program's name, or the
/// running program's name).
pub fn is_view_line(line: &str) -> bool {
    let first = line
        .split(|c: char| c.is_ascii_whitespace())
        .next()
        .unwrap_or("");
    let base = first.rsplit('/').next().unwrap_or(first);
    let prog = rad_cli::progname();
    VIEW_LINE_NAMES.iter().any(|n| base.starts_with(n))
        || (!prog.is_empty() && base.starts_with(&prog))
}

impl View {
    /// Radiance's `getviewopt` (plus `-vf file`): if `args[0]` is a view option, apply
    /// it and return the number of words consumed including the option.
    pub fn parse_option(&mut self, args: &[String]) -> Result<Option<usize>, ViewError> {
        let words: Vec<&str> = args.iter().map(String::as_str).collect();
        self.parse_option_words(&words)
    }

    /// [`View::parse_option`] over borrowed words.
    pub fn parse_option_words(&mut self, args: &[&str]) -> Result<Option<usize>, ViewError> {
        let Some(opt) = args.first() else {
            return Ok(None);
        };
        let b = opt.as_bytes();
        if b.len() < 3 || b[0] != b'-' || b[1] != b'v' {
            return Ok(None);
        }
        let bad = |what: &str| ViewError::BadOption {
            option: opt.to_string(),
            what: what.to_string(),
        };
        let nums = |n: usize| -> Result<Vec<f64>, ViewError> {
            if b.len() != 3 {
                return Err(bad("unexpected characters after the option"));
            }
            if args.len() < n + 1 {
                return Err(bad(&format!("expected {n} number(s)")));
            }
            let mut v = Vec::with_capacity(n);
            for w in &args[1..=n] {
                // Radiance's badarg: isfltd(w, " \t\r\n"), then atof.
                if !cnum::isfltd(w, b" \t\r\n") {
                    return Err(bad(&format!("expected a number, got \"{w}\"")));
                }
                v.push(cnum::atof(w));
            }
            Ok(v)
        };
        match b[2] {
            b't' => {
                if b.len() != 4 {
                    return Err(bad("expected one of -vtv -vtl -vtc -vth -vta -vts"));
                }
                match ViewType::from_letter(b[3] as char) {
                    Some(t) => self.vtype = t,
                    None => return Err(bad("unknown view type (expected v, l, c, h, a or s)")),
                }
                Ok(Some(1))
            }
            b'p' => {
                let v = nums(3)?;
                self.vp = DVec3::new(v[0], v[1], v[2]);
                Ok(Some(4))
            }
            b'd' => {
                let v = nums(3)?;
                self.vd = DVec3::new(v[0], v[1], v[2]);
                self.vdist = 1.0;
                Ok(Some(4))
            }
            b'u' => {
                let v = nums(3)?;
                self.vu = DVec3::new(v[0], v[1], v[2]);
                Ok(Some(4))
            }
            b'h' | b'v' | b'o' | b'a' | b's' | b'l' => {
                let v = nums(1)?[0];
                match b[2] {
                    b'h' => self.horiz = v,
                    b'v' => self.vert = v,
                    b'o' => self.fore = v,
                    b'a' => self.aft = v,
                    b's' => self.hoff = v,
                    _ => self.voff = v,
                }
                Ok(Some(2))
            }
            b'f' => {
                if b.len() != 3 {
                    return Ok(None);
                }
                let Some(file) = args.get(1) else {
                    return Err(bad("expected a view file name"));
                };
                self.read_view_file(file)?;
                Ok(Some(2))
            }
            _ => Ok(None),
        }
    }

    /// Apply the view options of a VIEW= line or a .vf line strictly: every word after
    /// the leading name must belong to a valid view option (Radiance's `sscanview`
    /// would silently skip junk; a picture with a junk VIEW= line is refused here).
    pub fn parse_view_line(&mut self, text: &str) -> Result<(), ViewError> {
        let words: Vec<&str> = text.split_ascii_whitespace().collect();
        let mut i = 0;
        while i < words.len() {
            if !words[i].starts_with('-') {
                if i == 0 {
                    i += 1; // "VIEW=" or the program name
                    continue;
                }
                return Err(ViewError::BadOption {
                    option: words[i].to_string(),
                    what: "not a view option".into(),
                });
            }
            let end = (i + 4).min(words.len());
            match self.parse_option_words(&words[i..end])? {
                Some(n) => i += n,
                None => {
                    return Err(ViewError::BadOption {
                        option: words[i].to_string(),
                        what: "not a view option".into(),
                    })
                }
            }
        }
        Ok(())
    }

    /// Radiance's `sscanview` exactly: apply the view options found in `text`, skipping
    /// anything else (used for rpict command lines recorded in headers). Returns how
    /// many options were applied.
    pub fn scan_view_lenient(&mut self, text: &str) -> usize {
        let words: Vec<&str> = text.split_ascii_whitespace().collect();
        let mut n = 0;
        let mut i = 0;
        while i < words.len() {
            if words[i].starts_with('-') && !words[i].starts_with("-vf") {
                let end = (i + 4).min(words.len());
                let mut trial = self.clone();
                if let Ok(Some(k)) = trial.parse_option_words(&words[i..end]) {
                    *self = trial;
                    n += 1;
                    i += k;
                    continue;
                }
            }
            i += 1;
        }
        n
    }

    /// Read a view file as Radiance's `viewfile`: every line that names a view
    /// (VIEW=, rpict, rview, rvu, ...) contributes its options, up to the header end.
    pub fn read_view_file(&mut self, file: &str) -> Result<(), ViewError> {
        let text = std::fs::read(file).map_err(|e| ViewError::File {
            file: file.into(),
            what: e.to_string(),
        })?;
        let text = String::from_utf8_lossy(&text);
        let mut found = 0;
        for line in text.lines() {
            if line.trim().is_empty() {
                break;
            }
            if is_view_line(line) {
                found += self.scan_view_lenient(line);
            }
        }
        if found == 0 {
            return Err(ViewError::File {
                file: file.into(),
                what: "no view in file".into(),
            });
        }
        Ok(())
    }

    /// Radiance's `setview`: check the parameters, normalise vd and vu, derive hvec,
    /// vvec, hn2, vn2. The error message is Radiance's.
    pub fn setup(&mut self) -> Result<(), ViewError> {
        let ill = |m: &str| Err(ViewError::Illegal(m.to_string()));
        if self.fore < -FTINY || self.aft < -FTINY || (self.aft > FTINY && self.aft <= self.fore) {
            return ill("illegal fore/aft clipping plane");
        }
        if self.vdist <= FTINY {
            return ill("illegal view distance");
        }
        self.vdist *= normalize(&mut self.vd);
        if self.vdist == 0.0 {
            return ill("zero view direction");
        }
        if normalize(&mut self.vu) == 0.0 {
            return ill("zero view up vector");
        }
        self.hvec = cross(self.vd, self.vu);
        if normalize(&mut self.hvec) == 0.0 {
            return ill("view up parallel to view direction");
        }
        self.vvec = cross(self.hvec, self.vd);
        const H: &str = "illegal horizontal view size";
        const V: &str = "illegal vertical view size";
        if self.horiz <= FTINY {
            return ill(H);
        }
        if self.vert <= FTINY {
            return ill(V);
        }
        let (h, v) = (self.horiz, self.vert);
        // Radiance 6 writes the half-angle factor as PI/360.
        let half = PI / 360.;
        let (hn, vn) = match self.vtype {
            ViewType::Parallel => (h, v),
            ViewType::Perspective => {
                if h >= 180.0 - FTINY {
                    return ill(H);
                }
                if v >= 180.0 - FTINY {
                    return ill(V);
                }
                (2.0 * (h * half).tan(), 2.0 * (v * half).tan())
            }
            ViewType::Cylindrical => {
                if h > 360.0 + FTINY {
                    return ill(H);
                }
                if v >= 180.0 - FTINY {
                    return ill(V);
                }
                (h * (PI / 180.0), 2.0 * (v * half).tan())
            }
            ViewType::Angular => {
                if h > 360.0 + FTINY {
                    return ill(H);
                }
                if v > 360.0 + FTINY {
                    return ill(V);
                }
                (h * (PI / 180.0), v * (PI / 180.0))
            }
            ViewType::Hemispherical => {
                if h > 180.0 + FTINY {
                    return ill(H);
                }
                if v > 180.0 + FTINY {
                    return ill(V);
                }
                (2.0 * (h * half).sin(), 2.0 * (v * half).sin())
            }
            ViewType::Planisphere => {
                if h >= 360.0 - FTINY {
                    return ill(H);
                }
                if v >= 360.0 - FTINY {
                    return ill(V);
                }
                (
                    2. * (h * half).sin() / (1.0 + (h * half).cos()),
                    2. * (v * half).sin() / (1.0 + (v * half).cos()),
                )
            }
        };
        if self.vtype != ViewType::Angular && self.vtype != ViewType::Planisphere {
            if self.vtype != ViewType::Cylindrical {
                self.hvec = DVec3::new(self.hvec.x * hn, self.hvec.y * hn, self.hvec.z * hn);
            }
            self.vvec = DVec3::new(self.vvec.x * vn, self.vvec.y * vn, self.vvec.z * vn);
        }
        self.hn2 = hn * hn;
        self.vn2 = vn * vn;
        Ok(())
    }

    /// Radiance's `viewray` for image position (x, y) in [0,1]^2, (0,0) bottom-left:
    /// ray origin, unit direction and the maximum distance (0 = unlimited).
    /// None where the position lies outside a fisheye's image circle.
    #[inline]
    pub fn ray_with_limit(&self, x: f64, y: f64) -> Option<(DVec3, DVec3, f64)> {
        // the order of 6.0a's compiled viewray (image.c, -ffast-math): the offsets added
        // after the 0.5; the view direction's term added last but for the cylinder's;
        // the parallel view's origin as (fore vdir + vp) + (x hvec + y vvec)
        let mut x = (x - 0.5) + self.hoff;
        let mut y = (y - 0.5) + self.voff;
        let comb = |z: f64, x: f64, y: f64| {
            DVec3::new(
                z * self.vd.x + x * self.hvec.x + y * self.vvec.x,
                z * self.vd.y + x * self.hvec.y + y * self.vvec.y,
                z * self.vd.z + x * self.hvec.z + y * self.vvec.z,
            )
        };
        let comb_last = |z: f64, x: f64, y: f64| {
            DVec3::new(
                (x * self.hvec.x + y * self.vvec.x) + z * self.vd.x,
                (x * self.hvec.y + y * self.vvec.y) + z * self.vd.y,
                (x * self.hvec.z + y * self.vvec.z) + z * self.vd.z,
            )
        };
        let along = |dir: DVec3| {
            DVec3::new(
                self.vp.x + dir.x * self.fore,
                self.vp.y + dir.y * self.fore,
                self.vp.z + dir.z * self.fore,
            )
        };
        let aft = |scale: f64| {
            if self.aft > FTINY {
                (self.aft - self.fore) * scale
            } else {
                0.0
            }
        };
        match self.vtype {
            ViewType::Parallel => {
                let o = DVec3::new(
                    (self.fore * self.vd.x + self.vp.x) + (x * self.hvec.x + y * self.vvec.x),
                    (self.fore * self.vd.y + self.vp.y) + (x * self.hvec.y + y * self.vvec.y),
                    (self.fore * self.vd.z + self.vp.z) + (x * self.hvec.z + y * self.vvec.z),
                );
                Some((o, self.vd, aft(1.0)))
            }
            ViewType::Perspective => {
                let mut d = DVec3::new(
                    (x * self.hvec.x + y * self.vvec.x) + self.vd.x,
                    (x * self.hvec.y + y * self.vvec.y) + self.vd.y,
                    (x * self.hvec.z + y * self.vvec.z) + self.vd.z,
                );
                let o = along(d);
                let len = normalize(&mut d);
                Some((o, d, aft(len)))
            }
            ViewType::Hemispherical => {
                // 6.0a: 1 - (x^2 hn2 + y^2 vn2), refused when the sum is over 1
                let s = x * x * self.hn2 + y * y * self.vn2;
                if s > 1.0 {
                    return None;
                }
                let d = comb_last((1.0 - s).sqrt(), x, y);
                Some((along(d), d, aft(1.0)))
            }
            ViewType::Cylindrical => {
                let a = ((PI / 180.0) * self.horiz) * x;
                let mut d = comb(a.cos(), a.sin(), y);
                let o = along(d);
                let len = normalize(&mut d);
                Some((o, d, aft(len)))
            }
            ViewType::Angular => {
                x *= (1.0 / 180.0) * self.horiz;
                y *= (1.0 / 180.0) * self.vert;
                let mut d = x * x + y * y;
                if d > 1.0 {
                    return None;
                }
                d = d.sqrt();
                let z = (PI * d).cos();
                d = if d <= FTINY {
                    PI
                } else {
                    (1.0 - z * z).sqrt() / d
                };
                let dir = comb_last(z, x * d, y * d);
                Some((along(dir), dir, aft(1.0)))
            }
            ViewType::Planisphere => {
                x *= self.hn2.sqrt();
                y *= self.vn2.sqrt();
                let d = x * x + y * y;
                let z = (1. - d) / (1. + d);
                let dir = comb_last(z, x * (1. + z), y * (1. + z));
                Some((along(dir), dir, aft(1.0)))
            }
        }
    }

    /// Radiance's `viewray`: (origin, unit direction) for image position (x, y) in
    /// [0,1]^2 with (0,0) at the bottom-left; None outside a fisheye's image.
    pub fn ray(&self, x: f64, y: f64) -> Option<(DVec3, DVec3)> {
        self.ray_with_limit(x, y).map(|(o, d, _)| (o, d))
    }

    /// Radiance's `viewloc` with its VL_* flags: image position (x, y) and distance of
    /// world point `p` (flags 0 = VL_BAD, no valid position).
    pub fn loc_flags(&self, p: DVec3) -> (DVec3, u8) {
        let mut rflags = VL_GOOD;
        let mut disp = p - self.vp;
        let mut ip = DVec3::ZERO;
        let v = self;
        match v.vtype {
            ViewType::Parallel | ViewType::Perspective | ViewType::Hemispherical => {
                match v.vtype {
                    ViewType::Parallel => ip.z = dot(disp, v.vd) - v.fore,
                    ViewType::Perspective => {
                        let mut d = dot(disp, v.vd);
                        if v.aft > FTINY && d >= v.aft {
                            rflags |= VL_BEYOND;
                        }
                        ip.z = disp.length();
                        if d < -FTINY {
                            ip.z = -ip.z;
                            d = -d;
                        } else if d <= FTINY {
                            return (ip, 0);
                        }
                        d = 1.0 / d;
                        disp = DVec3::new(disp.x * d, disp.y * d, disp.z * d);
                        if ip.z < 0.0 {
                            d = -d;
                        }
                        ip.z *= 1.0 - v.fore * d;
                    }
                    _ => {
                        let d = normalize(&mut disp);
                        ip.z = if dot(disp, v.vd) < 0.0 { -d } else { d };
                        ip.z -= v.fore;
                    }
                }
                ip.x = dot(disp, v.hvec) / v.hn2 + 0.5 - v.hoff;
                ip.y = dot(disp, v.vvec) / v.vn2 + 0.5 - v.voff;
            }
            ViewType::Cylindrical => {
                let d = dot(disp, v.hvec);
                let d2 = dot(disp, v.vd);
                ip.x = 180.0 / PI * d.atan2(d2) / v.horiz + 0.5 - v.hoff;
                let r2 = d * d + d2 * d2;
                if r2 <= FTINY * FTINY {
                    return (ip, 0);
                }
                if v.aft > FTINY && r2 >= v.aft * v.aft {
                    rflags |= VL_BEYOND;
                }
                let inv = 1.0 / r2.sqrt();
                ip.y = dot(disp, v.vvec) * inv / v.vn2 + 0.5 - v.voff;
                ip.z = disp.length() * (1.0 - v.fore * inv);
            }
            ViewType::Angular => {
                ip.x = 0.5 - v.hoff;
                ip.y = 0.5 - v.voff;
                ip.z = normalize(&mut disp) - v.fore;
                let d = dot(disp, v.vd);
                if d >= 1.0 - FTINY {
                } else if d <= -(1.0 - FTINY) {
                    ip.x += 180.0 / v.horiz;
                } else {
                    let s = (180.0 / PI) * d.acos() / (1.0 - d * d).sqrt();
                    ip.x += dot(disp, v.hvec) * s / v.horiz;
                    ip.y += dot(disp, v.vvec) * s / v.vert;
                }
            }
            ViewType::Planisphere => {
                ip.x = 0.5 - v.hoff;
                ip.y = 0.5 - v.voff;
                ip.z = normalize(&mut disp) - v.fore;
                let d = dot(disp, v.vd);
                if d >= 1.0 - FTINY {
                } else if d <= -(1.0 - FTINY) {
                    return (ip, 0);
                } else {
                    ip.x += dot(disp, v.hvec) / ((1. + d) * v.hn2.sqrt());
                    ip.y += dot(disp, v.vvec) / ((1. + d) * v.vn2.sqrt());
                }
            }
        }
        if ip.z <= 0.0 {
            rflags |= VL_BEHIND;
        } else if v.vtype != ViewType::Perspective
            && v.vtype != ViewType::Cylindrical
            && v.aft > FTINY
            && ip.z >= v.aft - v.fore
        {
            rflags |= VL_BEYOND;
        }
        if 0.0 >= ip.x || ip.x >= 1.0 || 0.0 >= ip.y || ip.y >= 1.0 {
            rflags |= VL_OUTSIDE;
        }
        (ip, rflags)
    }

    /// Radiance's `viewloc`: (x, y, distance) of world point `p` in the image; None
    /// if the point cannot be mapped, is behind the view or outside the frame.
    pub fn loc(&self, p: DVec3) -> Option<DVec3> {
        let (ip, f) = self.loc_flags(p);
        if f & VL_GOOD == 0 || f & (VL_BEHIND | VL_OUTSIDE) != 0 {
            None
        } else {
            Some(ip)
        }
    }

    /// The options as Radiance 6's `fprintview` writes them (leading space; -vp and
    /// -vd with `%.7g`, the rest with `%.5g`).
    pub fn to_options(&self) -> String {
        let g = |v: f64| Spec::g(7).show(v);
        let g5 = |v: f64| Spec::g(5).show(v);
        let vd = DVec3::new(
            self.vd.x * self.vdist,
            self.vd.y * self.vdist,
            self.vd.z * self.vdist,
        );
        format!(
            " -vt{} -vp {} {} {} -vd {} {} {} -vu {} {} {} -vh {} -vv {} -vo {} -va {} -vs {} -vl {}",
            self.vtype.letter(),
            g(self.vp.x),
            g(self.vp.y),
            g(self.vp.z),
            g(vd.x),
            g(vd.y),
            g(vd.z),
            g5(self.vu.x),
            g5(self.vu.y),
            g5(self.vu.z),
            g5(self.horiz),
            g5(self.vert),
            g5(self.fore),
            g5(self.aft),
            g5(self.hoff),
            g5(self.voff)
        )
    }

    /// The pixel (column from the left, row from the top) of a `width` x `height`
    /// picture of this view that sees world point `p` (Radiance's viewloc, then the
    /// pixel containing that image location), or None if the point is not in the picture.
    pub fn pixel_of(&self, p: DVec3, width: usize, height: usize) -> Option<(usize, usize)> {
        let ip = self.loc(p)?;
        // The pixel whose area holds the location (not Radiance's loc2pix, which
        // rounds to the nearest pixel corner).
        let col = (ip.x * width as f64).floor();
        let up = (ip.y * height as f64).floor();
        if col < 0.0 || up < 0.0 || col >= width as f64 || up >= height as f64 {
            return None;
        }
        Some((col as usize, height - 1 - up as usize))
    }

    /// Radiance's `viewaspect`: image height/width ratio of the view.
    pub fn aspect(&self) -> f64 {
        (self.vn2 / self.hn2).sqrt()
    }
}

/// Radiance's `normaspect`: fit resolution `(x, y)` to view aspect `va` and pixel
/// aspect `pa` (0 = compute it); returns the new (pa, x, y).
pub fn normaspect(va: f64, pa: f64, x: i64, y: i64) -> (f64, i64, i64) {
    if pa <= FTINY {
        (va * x as f64 / y as f64, x, y)
    } else if va * x as f64 > pa * y as f64 {
        (pa, (y as f64 / va * pa + 0.5) as i64, y)
    } else {
        (pa, x, (x as f64 * va / pa + 0.5) as i64)
    }
}

/// Solid angle (sr) of the spherical triangle with unit-vector corners (Van
/// Oosterom & Strackee 1983).
fn triangle_solid_angle(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let num = a.dot(b.cross(c)).abs();
    let den = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
    2.0 * num.atan2(den)
}

/// Direction seen at image position (x, y) if it counts.
fn kept_dir(view: &View, x: f64, y: f64, keep: &dyn Fn(DVec3) -> bool) -> Option<DVec3> {
    view.ray(x, y).map(|r| r.1).filter(|d| keep(*d))
}

/// Solid angle of the image rectangle [x0,x1] x [y0,y1], clipped to the directions
/// that exist and are kept: the corners inside plus, on each edge that crosses the
/// boundary, the crossing point (found by bisection), as a spherical polygon. Where the
/// boundary is a great circle (a fisheye's horizon) the clipping is exact.
fn clipped_solid_angle(
    view: &View,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    keep: &dyn Fn(DVec3) -> bool,
) -> f64 {
    let corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
    let dirs = corners.map(|(x, y)| kept_dir(view, x, y, keep));
    if let [Some(a), Some(b), Some(c), Some(d)] = dirs {
        return triangle_solid_angle(a, b, c) + triangle_solid_angle(a, c, d);
    }
    let mut poly: Vec<DVec3> = Vec::with_capacity(8);
    for k in 0..4 {
        let (pa, pb) = (corners[k], corners[(k + 1) % 4]);
        let (da, db) = (dirs[k], dirs[(k + 1) % 4]);
        if let Some(d) = da {
            poly.push(d);
        }
        if da.is_some() != db.is_some() {
            // Bisect between the inside and the outside end of the edge.
            let (mut inside, mut outside) = if da.is_some() { (pa, pb) } else { (pb, pa) };
            let mut best = da.or(db);
            for _ in 0..48 {
                let mid = ((inside.0 + outside.0) * 0.5, (inside.1 + outside.1) * 0.5);
                match kept_dir(view, mid.0, mid.1, keep) {
                    Some(d) => {
                        inside = mid;
                        best = Some(d);
                    }
                    None => outside = mid,
                }
            }
            if let Some(d) = best {
                poly.push(d);
            }
        }
    }
    if poly.len() < 3 {
        return 0.0;
    }
    (1..poly.len() - 1)
        .map(|i| triangle_solid_angle(poly[0], poly[i], poly[i + 1]))
        .sum()
}

/// Solid angle (sr) seen through a pixel of a `width` x `height` picture of `view`
/// (set up), pixel addressed from the top-left. The pixel is the spherical
/// quadrilateral of its corner rays, refined adaptively where the projection bends
/// and clipped to a fisheye's image circle. Parallel views see no solid angle (0).
pub fn pixel_solid_angle(
    view: &View,
    width: usize,
    height: usize,
    col: usize,
    row_from_top: usize,
) -> f64 {
    if view.vtype == ViewType::Hemispherical && width > 0 && height > 0 {
        let (w, h) = (width as f64, height as f64);
        let x0 = col as f64 / w + view.hoff - 0.5;
        let y0 = 1.0 - (row_from_top + 1) as f64 / h + view.voff - 0.5;
        let (sh, sv) = (view.hn2.sqrt(), view.vn2.sqrt());
        return hemispherical_solid_angle(
            x0 * sh,
            (x0 + 1.0 / w) * sh,
            y0 * sv,
            (y0 + 1.0 / h) * sv,
        );
    }
    pixel_solid_angle_masked(view, width, height, col, row_from_top, &|_| true)
}

/// The solid angle (sr) of every pixel of a `width` x `height` picture of `view`,
/// row-major with row 0 at the top (computed in parallel).
pub fn pixel_solid_angles(view: &View, width: usize, height: usize) -> Vec<f64> {
    use rayon::prelude::*;
    (0..width * height)
        .into_par_iter()
        .with_min_len(256)
        .map(|i| pixel_solid_angle(view, width, height, i % width, i / width))
        .collect()
}

/// Solid angle of the rectangle [u0,u1] x [w0,w1] of the unit disk under the
/// orthographic (-vth) projection, where d(omega) = du dw / sqrt(1 - u^2 - w^2): the
/// inner integral is an arcsine, the outer one adaptive Simpson (the rim of the disk
/// is a square-root singularity that pixel-corner polygons cannot follow).
fn hemispherical_solid_angle(u0: f64, u1: f64, w0: f64, w1: f64) -> f64 {
    let strip = |u: f64| {
        let c2 = 1.0 - u * u;
        if c2 <= 0.0 {
            return 0.0;
        }
        let c = c2.sqrt();
        (w1 / c).clamp(-1.0, 1.0).asin() - (w0 / c).clamp(-1.0, 1.0).asin()
    };
    // Split where the strip integrand has kinks (the rim crosses w0 or w1) and where
    // the disk ends (u = +-1, a jump when the strip spans w = 0).
    let mut cuts = vec![u0, u1, -1.0, 1.0];
    cuts.retain(|&c| c >= u0 && c <= u1);
    for w in [w0, w1] {
        if w.abs() < 1.0 {
            let k = (1.0 - w * w).sqrt();
            for c in [-k, k] {
                if c > u0 && c < u1 {
                    cuts.push(c);
                }
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    let scale = (u1 - u0) * (w1 - w0);
    cuts.windows(2)
        .map(|ab| {
            let (a, b) = (ab[0], ab[1]);
            let (fa, fm, fb) = (strip(a), strip(0.5 * (a + b)), strip(b));
            simpson(&strip, a, b, [fa, fm, fb], 1e-9 * scale, 30)
        })
        .sum()
}

fn simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, fv: [f64; 3], tol: f64, depth: u32) -> f64 {
    let [fa, fm, fb] = fv;
    let m = 0.5 * (a + b);
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    let (flm, frm) = (f(0.5 * (a + m)), f(0.5 * (m + b)));
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    if depth == 0 || (left + right - whole).abs() <= 15.0 * tol {
        return left + right + (left + right - whole) / 15.0;
    }
    simpson(f, a, m, [fa, flm, fm], tol * 0.5, depth - 1)
        + simpson(f, m, b, [fm, frm, fb], tol * 0.5, depth - 1)
}

/// [`pixel_solid_angle`] counting only directions for which `keep` holds (e.g. the
/// hemisphere in front of an angular fisheye, whose image corners look backwards).
pub fn pixel_solid_angle_masked(
    view: &View,
    width: usize,
    height: usize,
    col: usize,
    row_from_top: usize,
    keep: &dyn Fn(DVec3) -> bool,
) -> f64 {
    if view.vtype == ViewType::Parallel || width == 0 || height == 0 {
        return 0.0;
    }
    let (w, h) = (width as f64, height as f64);
    let x0 = col as f64 / w;
    let x1 = (col + 1) as f64 / w;
    let y0 = 1.0 - (row_from_top + 1) as f64 / h;
    let y1 = 1.0 - row_from_top as f64 / h;
    refined_solid_angle(view, x0, x1, y0, y1, keep, 3)
}

/// Adaptive refinement: split in four until the parts agree with the whole to 1e-6
/// (pixel edges are not great circles in fisheye and cylindrical views, and a
/// fisheye's rim is strongly curved), at most `depth` times.
fn refined_solid_angle(
    view: &View,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    keep: &dyn Fn(DVec3) -> bool,
    depth: u32,
) -> f64 {
    let whole = clipped_solid_angle(view, x0, x1, y0, y1, keep);
    if depth == 0 {
        return whole;
    }
    let (xm, ym) = ((x0 + x1) * 0.5, (y0 + y1) * 0.5);
    let quarters = [
        (x0, xm, y0, ym),
        (xm, x1, y0, ym),
        (x0, xm, ym, y1),
        (xm, x1, ym, y1),
    ];
    let parts: f64 = quarters
        .iter()
        .map(|q| clipped_solid_angle(view, q.0, q.1, q.2, q.3, keep))
        .sum();
    if (parts - whole).abs() <= 1e-6 * parts.abs() + 1e-300 {
        return parts;
    }
    quarters
        .iter()
        .map(|q| refined_solid_angle(view, q.0, q.1, q.2, q.3, keep, depth - 1))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(opts: &str) -> View {
        let mut v = View::default();
        v.parse_view_line(opts).unwrap();
        v.setup().unwrap();
        v
    }

    const ALL_TYPES: [&str; 6] = [
        "-vtv -vh 60 -vv 45",
        "-vtl -vh 4 -vv 3",
        "-vtc -vh 300 -vv 90",
        "-vth -vh 180 -vv 180",
        "-vta -vh 180 -vv 180",
        "-vts -vh 200 -vv 200",
    ];

    #[test]
    fn default_view_prints_like_fprintview() {
        // Radiance: fprintview(&stdview) after setview prints exactly this (by hand from
        // STDVIEW and the %.6g formats of image.c).
        let mut v = View::default();
        v.setup().unwrap();
        assert_eq!(
            v.to_options(),
            " -vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45 -vo 0 -va 0 -vs 0 -vl 0"
        );
    }

    #[test]
    fn view_direction_length_survives_as_vdist() {
        let v = view("-vd 0 2 0 -vp 1 2 3");
        assert_eq!(v.vdist, 2.0);
        assert_eq!(v.vd, DVec3::Y);
        assert!(v.to_options().contains("-vd 0 2 0"));
    }

    #[test]
    fn centre_ray_is_the_view_direction_for_every_type() {
        for o in ALL_TYPES {
            let v = view(o);
            let (_, d) = v.ray(0.5, 0.5).unwrap();
            // Exact up to the FTINY first-order normalisation: 1e-12.
            assert!((d - DVec3::Y).length() < 1e-12, "{o}: {d}");
        }
    }

    #[test]
    fn ray_to_pixel_to_ray_round_trips_for_every_type() {
        for o in ALL_TYPES {
            let v = view(&format!("{o} -vp 1 2 3 -vd 1 1 0.2 -vu 0 0 1"));
            for j in 1..20 {
                for i in 1..20 {
                    let (x, y) = (i as f64 / 20.0, j as f64 / 20.0);
                    // the grid's 3-4-5 points lie on the rim of the 180 degree hemisphere,
                    // where z = sqrt(1 - s) turns a round-off of 1e-16 into 1e-8 and the
                    // point may fall either side (6.0a's viewray as much as ours)
                    let rim = ((x - 0.5).powi(2) + (y - 0.5).powi(2)).sqrt() - 0.5;
                    if v.vtype == ViewType::Hemispherical && rim.abs() < 1e-9 {
                        continue;
                    }
                    let Some((orig, dir)) = v.ray(x, y) else {
                        continue;
                    };
                    let p = orig + dir * 7.5;
                    let ip = v.loc(p).unwrap_or_else(|| panic!("{o} at {x},{y}"));
                    // Round-off of trigonometry and the normalise shortcut: 1e-9 in image units.
                    assert!(
                        (ip.x - x).abs() < 1e-9 && (ip.y - y).abs() < 1e-9,
                        "{o}: {x},{y} -> {ip}"
                    );
                    let (o2, d2) = v.ray(ip.x, ip.y).unwrap();
                    assert!(
                        (d2 - dir).length() < 1e-9 && (o2 - orig).length() < 1e-8,
                        "{o}"
                    );
                    // Distance: from the fore plane (-vo 0 here) to the point, 7.5 by construction.
                    if v.vtype != ViewType::Parallel {
                        assert!((ip.z - 7.5).abs() < 1e-9, "{o}: distance {}", ip.z);
                    }
                }
            }
        }
    }

    fn total_solid_angle(v: &View, n: usize) -> f64 {
        let mut s = 0.0;
        let front = |d: DVec3| d.dot(v.vd) >= 0.0;
        for r in 0..n {
            for c in 0..n {
                s += pixel_solid_angle_masked(v, n, n, c, r, &front);
            }
        }
        s
    }

    #[test]
    fn full_180_degree_fisheyes_see_two_pi() {
        // The acceptance: a full 180-degree -vta and -vth picture covers the
        // hemisphere, 2 pi sr, within 0.1 %.
        // The corners of a -vta picture look behind the viewer (viewray goes to 180
        // degrees at the image corners), so there only the front hemisphere counts.
        let o = "-vta -vh 180 -vv 180";
        let s = total_solid_angle(&view(o), 200);
        let err = (s / (2.0 * PI) - 1.0).abs();
        assert!(err < 1e-3, "{o}: {s} sr, relative error {err}");
        eprintln!("{o}: {s} sr, relative error {err:e}");
        let v = view("-vth -vh 180 -vv 180");
        let n = 200;
        let s: f64 = (0..n * n)
            .map(|i| pixel_solid_angle(&v, n, n, i % n, i / n))
            .sum();
        let err = (s / (2.0 * PI) - 1.0).abs();
        assert!(err < 1e-3, "-vth: {s} sr, relative error {err}");
        eprintln!("-vth -vh 180 -vv 180: {s} sr, relative error {err:e}");
    }

    #[test]
    fn perspective_picture_solid_angle_matches_the_pyramid() {
        // Solid angle of a rectangular pyramid with half-angles a, b:
        // 4 asin(sin a sin b) (by hand); pixel quads are exact spherical polygons here
        // only up to the great-circle approximation of pixel edges, which is exact for
        // perspective views: 1e-9.
        let v = view("-vtv -vh 60 -vv 40");
        let (a, b) = (30f64.to_radians(), 20f64.to_radians());
        let exact = 4.0 * (a.sin() * b.sin()).asin();
        let s = total_solid_angle(&v, 64);
        assert!((s - exact).abs() < 1e-9, "{s} vs {exact}");
    }

    #[test]
    fn parallel_solid_angles_equal_the_single_ones() {
        let v = view("-vta -vh 180 -vv 180");
        let all = pixel_solid_angles(&v, 20, 16);
        // Same function per pixel: exact.
        assert_eq!(all[5 * 20 + 7], pixel_solid_angle(&v, 20, 16, 7, 5));
        assert_eq!(all.len(), 320);
    }

    #[test]
    fn world_points_land_in_the_pixel_whose_ray_saw_them() {
        for o in ALL_TYPES {
            let v = view(o);
            let (w, h) = (40, 30);
            let res = crate::resolution::Resolution::standard(w, h);
            for (col, row) in [(0, 0), (39, 29), (20, 15), (3, 27)] {
                let (x, y) = res.pix2loc(col, row);
                let Some((org, dir)) = v.ray(x, y) else {
                    continue;
                };
                assert_eq!(
                    v.pixel_of(org + dir * 3.0, w, h),
                    Some((col, row)),
                    "{o} pixel {col},{row}"
                );
            }
        }
    }

    #[test]
    fn setview_refuses_what_radiance_refuses() {
        let mut v = View::default();
        v.parse_view_line("-vtv -vh 180").unwrap();
        assert_eq!(
            v.setup(),
            Err(ViewError::Illegal("illegal horizontal view size".into()))
        );
        let mut v = View::default();
        v.parse_view_line("-vu 0 1 0").unwrap();
        assert_eq!(
            v.setup(),
            Err(ViewError::Illegal(
                "view up parallel to view direction".into()
            ))
        );
    }

    #[test]
    fn junk_in_a_view_line_is_an_error_but_lenient_scan_skips_it() {
        let mut v = View::default();
        assert!(v.parse_view_line("VIEW= -vtv -vp 1 2 x").is_err());
        assert!(v.parse_view_line("VIEW= hello").is_err());
        assert!(v.parse_view_line("VIEW= -vtq").is_err());
        let mut v = View::default();
        assert_eq!(v.scan_view_lenient("rpict -ab 2 -vta -vp 1 2 3 -x 100"), 2);
        assert_eq!(v.vtype, ViewType::Angular);
        assert_eq!(v.vp, DVec3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn parse_option_reports_words_consumed() {
        let mut v = View::default();
        let a: Vec<String> = ["-vp", "1", "2", "3", "-ab"].map(String::from).to_vec();
        assert_eq!(v.parse_option(&a), Ok(Some(4)));
        assert_eq!(v.parse_option(&a[4..]), Ok(None));
        let a: Vec<String> = ["-vh", "1e"].map(String::from).to_vec();
        assert!(v.parse_option(&a).is_err());
    }
}
