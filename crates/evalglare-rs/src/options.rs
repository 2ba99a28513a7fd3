//! evalglare 3.06's command line: its option switch (which looks only at the letter after
//! the dash), its defaults, and the view options (-vt?, -vp ..., -vf file), plus this
//! project's additions for the reflected-glare metric (-RG, -RL, -RM).

use crate::geometry::{EvalView, ViewKind};
use crate::metrics::DgpCoefficients;
use rad_cli::{cnum, ArgError};
use std::fmt;

/// Every setting of an evalglare run. Field names follow evalglare's variables.
#[derive(Debug, Clone)]
pub struct Options {
    /// -b: threshold factor (<= 100: times the task or average luminance) or absolute cd/m2.
    pub lum_thres: f32,
    pub thres_activate: bool,
    /// -r: search radius (radians).
    pub max_angle: f64,
    /// -s: smoothing.
    pub smoothing: bool,
    /// -y/-x/-Y: peak extraction and its limit.
    pub splithigh: bool,
    pub limit: f32,
    /// -c: checkfile.
    pub checkfile: Option<String>,
    /// -u r g b: uniform colour of glare sources in the checkfile.
    pub uniform: Option<[f64; 3]>,
    /// -t/-T x y angle: task area (T also colours it).
    pub task: Option<(i64, i64, f64)>,
    pub task_color: bool,
    /// -d, -D: detailed outputs.
    pub detail: bool,
    pub detail2: bool,
    /// -A mask picture.
    pub mask: Option<String>,
    /// -B band angle.
    pub band: Option<f64>,
    /// -l/-L x y angle1 [angle2]: zones.
    pub zones: u8,
    pub zone_x: i64,
    pub zone_y: i64,
    pub angle_z1: f64,
    pub angle_z2: f64,
    /// -i Ev / -I Ev ymax ymin: external vertical illuminance (and picture filling).
    pub ext_vill: Option<f64>,
    pub fill: Option<(i64, i64)>,
    /// -m lmax lnew file, -M lmax Ev file, -N x y angle Ev file, -O x y angle L file.
    pub img_corr: Option<ImageCorrection>,
    /// -q background mode: 0 (Ev-Edir)/pi, 1 mean background, 2 Ev/pi.
    pub non_cos_lb: i64,
    /// -P: position index model (0 Guth/Iwata, 1 Kim).
    pub posindex_type: i32,
    /// -p: write the position index picture to the checkfile and stop.
    pub posindex_picture: bool,
    /// -k threshold for Lveil_cie.
    pub disability_thresh: Option<f64>,
    /// -w: DGP coefficients.
    pub dgp: DgpCoefficients,
    /// -V: print only the vertical illuminance.
    pub calc_vill: bool,
    /// -G type: cut the Guth field of view and evaluate; -g type: cut, write, stop.
    pub cut_view: u8,
    pub cut_view_type: i64,
    /// -C l-/l+/0 and -4: low-light correction (off by default since 2.14).
    pub lowlight: bool,
    /// -1, -2 dir_ill, -3: reduced outputs.
    pub output: u8,
    pub dir_ill: f64,
    /// -f: force evaluation of perspective pictures with black corners.
    pub force: bool,
    /// -z angle mode: patch mode.
    pub patch: Option<(f64, i64)>,
    /// View given on the command line.
    pub user_view: Option<UserView>,
    /// -Q: the multi-image mode's pictures (None: the ordinary evaluation).
    pub multi_images: Option<Vec<MultiImage>>,
    /// Added by this project: reflected-glare metric (-RG), its threshold (-RL), mask (-RM).
    pub reflected: bool,
    pub reflected_threshold: f64,
    pub reflected_mask: Option<String>,
    /// The picture (None = stdin).
    pub picture: Option<String>,
}

/// -m/-M/-N/-O: corrections of measured pictures, written to a file.
#[derive(Debug, Clone)]
pub enum ImageCorrection {
    /// -m: pixels >= lum_max set to new_lum; evaluation goes on.
    Clip {
        lum_max: f64,
        new_lum: f64,
        file: String,
    },
    /// -M: pixels >= lum_max scaled so that Ev matches.
    ScaleToEv {
        lum_max: f64,
        e_v: f64,
        file: String,
    },
    /// -N: a disk around (x, y) scaled so that Ev matches.
    DiskToEv {
        x: i64,
        y: i64,
        angle: f64,
        e_v: f64,
        file: String,
    },
    /// -O: a disk around (x, y) set to a luminance.
    DiskLum {
        x: i64,
        y: i64,
        angle: f64,
        lum: f64,
        file: String,
    },
}

/// One picture of the multi-image mode (`-Q`): where its lower left pixel goes in the
/// main picture (pictool's x from the left, y from the bottom) and its scale factors (the
/// first is 1, the picture as it is).
#[derive(Debug, Clone, PartialEq)]
pub struct MultiImage {
    pub name: String,
    pub x: i64,
    pub y: i64,
    pub scales: Vec<f64>,
}

/// A view from the command line, with which of the required parts were given.
#[derive(Debug, Clone)]
pub struct UserView {
    pub view: EvalView,
    pub has_type: bool,
    pub has_horiz: bool,
    pub has_vert: bool,
    /// `-vt` with a letter Radiance's setview does not know (getviewopt takes any): the
    /// view then fails with "unknown view type".
    pub unknown_type: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            lum_thres: 2000.0,
            thres_activate: false,
            max_angle: 0.2,
            smoothing: false,
            splithigh: true,
            limit: 50000.0,
            checkfile: None,
            uniform: None,
            task: None,
            task_color: false,
            detail: false,
            detail2: false,
            mask: None,
            band: None,
            zones: 0,
            zone_x: 0,
            zone_y: 0,
            angle_z1: 0.0,
            angle_z2: 0.0,
            ext_vill: None,
            fill: None,
            img_corr: None,
            non_cos_lb: 0,
            posindex_type: 0,
            posindex_picture: false,
            disability_thresh: None,
            dgp: DgpCoefficients::default(),
            calc_vill: false,
            cut_view: 0,
            cut_view_type: 0,
            lowlight: false,
            output: 0,
            dir_ill: 0.0,
            force: false,
            patch: None,
            user_view: None,
            reflected: false,
            reflected_threshold: 30000.0,
            reflected_mask: None,
            multi_images: None,
            picture: None,
        }
    }
}

/// What the command line asks for.
#[derive(Debug)]
pub enum Command {
    Evaluate(Box<Options>),
    /// `-v` alone: print the release name (evalglare then exits with status 1).
    Version,
    /// `-a age`: 3.06 prints "age factor not supported any more" on stdout, status 1.
    AgeRefused,
}

/// The release this crate reproduces, as `evalglare -v` prints it.
pub const RELEASENAME: &str = "evalglare 3.06 release 01.10.2025 by J.Wienold, EPFL";

/// Command-line errors.
#[derive(Debug)]
pub enum OptionError {
    Arg(ArgError),
    Usage(String),
    Unsupported(String),
    ViewFile(String),
}

impl fmt::Display for OptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptionError::Arg(e) => write!(f, "{e}"),
            OptionError::Usage(o) => write!(f, "bad option \"{o}\"\n{USAGE}"),
            OptionError::Unsupported(m) => write!(f, "{m}"),
            OptionError::ViewFile(m) => write!(f, "{m}"),
        }
    }
}

impl From<ArgError> for OptionError {
    fn from(e: ArgError) -> Self {
        OptionError::Arg(e)
    }
}

pub const USAGE: &str = "Usage: evalglare [-s][-d][-c picture][-t xpos ypos angle] [-T xpos ypos angle] [-b fact] [-r angle] [-y] [-Y lum] [-i Ev] [-I Ev ymax ymin] [-v] picfile";

struct Cursor<'a> {
    args: &'a [String],
    i: usize,
}

impl Cursor<'_> {
    fn value(&mut self, opt: &str, what: &'static str) -> Result<String, ArgError> {
        self.i += 1;
        self.args
            .get(self.i)
            .cloned()
            .ok_or_else(|| ArgError::Missing {
                option: opt.to_string(),
                what,
            })
    }
    fn real(&mut self, opt: &str) -> Result<f64, ArgError> {
        let v = self.value(opt, "real value")?;
        v.trim().parse::<f64>().map_err(|_| ArgError::Bad {
            option: opt.to_string(),
            value: v,
            what: "real value",
        })
    }
    fn int(&mut self, opt: &str) -> Result<i64, ArgError> {
        let v = self.value(opt, "integer value")?;
        v.trim().parse::<i64>().map_err(|_| ArgError::Bad {
            option: opt.to_string(),
            value: v,
            what: "integer value",
        })
    }
}

/// A fresh command-line view: Radiance's stdview with type and sizes unset, as evalglare
/// starts it (it then insists that -vt, -vh and -vv are all given).
pub fn std_view() -> EvalView {
    EvalView::new(
        ViewKind::Perspective,
        [0.0; 3],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        45.0,
        45.0,
        0.0,
        0.0,
        0.0,
        0.0,
    )
}

/// Radiance `getviewopt`: apply the view option at `args[0]`; the number of values it
/// consumed, or None if it is not a (well-formed) view option.
pub fn view_option(v: &mut UserView, args: &[&str]) -> Option<usize> {
    let a = args.first()?;
    let b = a.as_bytes();
    if b.len() < 3 || b[0] != b'-' || b[1] != b'v' {
        return None;
    }
    // getviewopt's badarg check isfltd(s, " \t\r\n"), then atof.
    let num = |k: usize| -> Option<f64> {
        let s = args.get(k)?;
        cnum::isfltd(s, b" \t\r\n").then(|| cnum::atof(s))
    };
    let tail_ok = b.len() == 3;
    match b[2] {
        b't' => {
            if b.len() != 4 {
                return None;
            }
            v.view.kind = match b[3] {
                b'v' => ViewKind::Perspective,
                b'l' => ViewKind::Parallel,
                b'c' => ViewKind::Cylindrical,
                b'h' => ViewKind::Hemispherical,
                b'a' => ViewKind::Angular,
                b's' => ViewKind::Planisphere,
                c if c.is_ascii_whitespace() => return None,
                _ => {
                    v.unknown_type = true;
                    v.has_type = true;
                    return Some(0);
                }
            };
            v.unknown_type = false;
            v.has_type = true;
            Some(0)
        }
        b'p' | b'd' | b'u' if tail_ok => {
            let p = [num(1)?, num(2)?, num(3)?];
            match b[2] {
                b'p' => v.view.vp = p,
                b'd' => v.view.vdir = p,
                _ => v.view.vup = p,
            }
            Some(3)
        }
        b'h' | b'v' | b'o' | b'a' | b's' | b'l' if tail_ok => {
            let x = num(1)?;
            match b[2] {
                b'h' => {
                    v.view.horiz = x;
                    v.has_horiz = true;
                }
                b'v' => {
                    v.view.vert = x;
                    v.has_vert = true;
                }
                b'o' => v.view.vfore = x,
                b'a' => v.view.vaft = x,
                b's' => v.view.hoff = x,
                _ => v.view.voff = x,
            }
            Some(1)
        }
        _ => None,
    }
}

/// Radiance `sscanview` over one line of words: apply every view option found; returns
/// how many were applied.
pub fn scan_view_words(v: &mut UserView, words: &[&str]) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < words.len() {
        if let Some(k) = view_option(v, &words[i..]) {
            n += 1;
            i += k + 1;
        } else {
            i += 1;
        }
    }
    n
}

/// Radiance `viewfile`: the view of a picture header's VIEW= lines, or of a view file's
/// first line.
pub fn read_view_file(v: &mut UserView, path: &str) -> Result<(), OptionError> {
    let data = std::fs::read(path)
        .map_err(|_| OptionError::ViewFile(format!("cannot open view file \"{path}\"")))?;
    let text = String::from_utf8_lossy(&data);
    let mut n = 0;
    let mut saw_header = false;
    for (k, line) in text.lines().enumerate() {
        if k == 0 && line.starts_with("#?") {
            saw_header = true;
            continue;
        }
        if saw_header && line.trim().is_empty() {
            break;
        }
        let words: Vec<&str> = line.split_whitespace().collect();
        if saw_header {
            if let Some(rest) = line.trim_start().strip_prefix("VIEW=") {
                let w: Vec<&str> = rest.split_whitespace().collect();
                n += scan_view_words(v, &w);
            }
        } else {
            n += scan_view_words(v, &words);
            break;
        }
    }
    if n == 0 {
        return Err(OptionError::ViewFile(format!("bad view file \"{path}\"")));
    }
    Ok(())
}

/// Parse evalglare's arguments (without the program name).
pub fn parse(args: &[String]) -> Result<Command, OptionError> {
    let mut o = Options::default();
    let mut uv = UserView {
        view: std_view(),
        has_type: false,
        has_horiz: false,
        has_vert: false,
        unknown_type: false,
    };
    let mut got_view = false;
    let mut c = Cursor { args, i: 0 };
    while c.i < args.len() && args[c.i].starts_with('-') {
        let a = args[c.i].clone();
        let words: Vec<&str> = args[c.i..].iter().map(String::as_str).collect();
        if let Some(k) = view_option(&mut uv, &words) {
            c.i += k + 1;
            got_view = true;
            continue;
        }
        let letter = a.as_bytes().get(1).copied().unwrap_or(0);
        match letter {
            b'a' => {
                // 3.06 reads the age, then refuses it on standard output.
                c.value(&a, "age")?;
                return Ok(Command::AgeRefused);
            }
            b'A' => {
                o.mask = Some(c.value(&a, "mask picture")?);
                o.detail = true;
            }
            b'b' => {
                o.lum_thres = c.real(&a)? as f32;
                o.thres_activate = true;
            }
            b'c' => o.checkfile = Some(c.value(&a, "output picture")?),
            b'u' => o.uniform = Some([c.real(&a)?, c.real(&a)?, c.real(&a)?]),
            b'r' => o.max_angle = c.real(&a)?,
            b's' => o.smoothing = true,
            b'f' => o.force = true,
            b'k' => o.disability_thresh = Some(c.real(&a)?),
            b'p' => o.posindex_picture = true,
            b'P' => o.posindex_type = c.int(&a)? as i32,
            b'y' => o.splithigh = true,
            b'x' => o.splithigh = false,
            b'Y' => {
                o.splithigh = true;
                o.limit = c.real(&a)? as f32;
            }
            b'i' => o.ext_vill = Some(c.real(&a)?),
            b'I' => {
                o.ext_vill = Some(c.real(&a)?);
                let ymax = c.int(&a)?;
                let ymin = c.int(&a)?;
                o.fill = Some((ymax, ymin));
            }
            b'd' => o.detail = true,
            b'D' => o.detail2 = true,
            b'm' => {
                let lum_max = c.real(&a)?;
                let new_lum = c.real(&a)?;
                let file = c.value(&a, "output picture")?;
                o.img_corr = Some(ImageCorrection::Clip {
                    lum_max,
                    new_lum,
                    file,
                });
            }
            b'M' => {
                let lum_max = c.real(&a)?;
                let e_v = c.real(&a)?;
                let file = c.value(&a, "output picture")?;
                o.img_corr = Some(ImageCorrection::ScaleToEv { lum_max, e_v, file });
            }
            b'N' | b'O' => {
                let x = c.int(&a)?;
                let y = c.int(&a)?;
                let angle = c.real(&a)?;
                let v = c.real(&a)?;
                let file = c.value(&a, "output picture")?;
                o.img_corr = Some(if letter == b'N' {
                    ImageCorrection::DiskToEv {
                        x,
                        y,
                        angle,
                        e_v: v,
                        file,
                    }
                } else {
                    ImageCorrection::DiskLum {
                        x,
                        y,
                        angle,
                        lum: v,
                        file,
                    }
                });
            }
            b'q' => o.non_cos_lb = c.int(&a)?,
            b't' | b'T' => {
                let x = c.int(&a)?;
                let y = c.int(&a)?;
                let om = c.real(&a)?;
                o.task = Some((x, y, om));
                o.task_color = letter == b'T';
            }
            b'l' => {
                o.zones = 1;
                o.zone_x = c.int(&a)?;
                o.zone_y = c.int(&a)?;
                o.angle_z1 = c.real(&a)?;
                o.angle_z2 = -1.0;
            }
            b'L' => {
                o.zones = 2;
                o.zone_x = c.int(&a)?;
                o.zone_y = c.int(&a)?;
                o.angle_z1 = c.real(&a)?;
                o.angle_z2 = c.real(&a)?;
            }
            b'B' => o.band = Some(c.real(&a)?),
            b'w' => {
                o.dgp = DgpCoefficients {
                    a1: c.real(&a)?,
                    a2: c.real(&a)?,
                    a3: c.real(&a)?,
                    a4: c.real(&a)?,
                    a5: c.real(&a)?,
                    c1: c.real(&a)?,
                    c2: c.real(&a)?,
                    c3: c.real(&a)?,
                }
            }
            b'V' => o.calc_vill = true,
            b'G' | b'g' => {
                o.cut_view = if letter == b'G' { 1 } else { 2 };
                // evalglare reads the type with atof into an int.
                o.cut_view_type = c.real(&a)? as i64;
            }
            b'C' => match c.value(&a, "correction type")?.as_str() {
                "l-" | "0" => o.lowlight = false,
                "l+" => o.lowlight = true,
                _ => {}
            },
            b'1' => o.output = 1,
            b'2' => {
                o.output = 2;
                o.dir_ill = c.real(&a)?;
            }
            b'3' => o.output = 3,
            b'4' => o.lowlight = false,
            b'z' => {
                let angle = c.real(&a)?;
                let mode = c.int(&a)?;
                // 3.06 divides by the patch angle and sizes its patch grid from it: a
                // non-positive angle makes it loop or crash; refused here.
                if !(angle > 0.0 && angle.is_finite()) {
                    return Err(OptionError::Unsupported(format!(
                        "{a}: patch angle must be positive, not {angle}"
                    )));
                }
                o.patch = Some((angle, mode));
            }
            b'Q' => {
                // -Q nimages nscans, then per image: picture x y and nscans scale factors;
                // each image is evaluated as it is (scale 1) and once per factor.
                let n = c.int(&a)?;
                let scans = c.int(&a)?;
                if n < 0 || scans < 0 {
                    return Err(OptionError::Unsupported(format!(
                        "{a}: negative number of images or scans ({n} {scans})"
                    )));
                }
                let mut images = Vec::new();
                for _ in 0..n {
                    let name = c.value(&a, "picture")?;
                    let x = c.int(&a)?;
                    let y = c.int(&a)?;
                    let mut scales = vec![1.0];
                    for _ in 0..scans {
                        scales.push(c.real(&a)?);
                    }
                    images.push(MultiImage { name, x, y, scales });
                }
                o.multi_images = Some(images);
                o.output = 3;
            }
            b'R' if a == "-RG" => o.reflected = true,
            b'R' if a == "-RL" => {
                o.reflected = true;
                o.reflected_threshold = c.real(&a)?;
            }
            b'R' if a == "-RM" => {
                o.reflected = true;
                o.reflected_mask = Some(c.value(&a, "mask picture")?);
            }
            b'v' => {
                if a.len() == 2 {
                    return Ok(Command::Version);
                }
                if a.as_bytes()[2] != b'f' {
                    return Err(OptionError::Usage(a));
                }
                // Without a name 3.06 passes NULL to viewfile, which reports it as a bad
                // view file "(null)".
                let f = c
                    .value(&a, "view file")
                    .map_err(|_| OptionError::ViewFile("bad view file \"(null)\"".into()))?;
                read_view_file(&mut uv, &f)?;
                // A view file may set any part; evalglare only checks the result.
                uv.has_type = true;
                uv.has_horiz = true;
                uv.has_vert = true;
                got_view = true;
            }
            _ => return Err(OptionError::Usage(a)),
        }
        c.i += 1;
    }
    if o.task.is_some() && !o.thres_activate {
        // evalglare 2.06: the task method keeps its old default multiplier of 5.
        o.lum_thres = 5.0;
    }
    if got_view {
        o.user_view = Some(uv);
    }
    o.picture = args.get(c.i).cloned();
    Ok(Command::Evaluate(Box::new(o)))
}
