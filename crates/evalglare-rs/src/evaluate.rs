//! One evalglare run: glare-source detection (threshold, first scan, merging, smoothing,
//! peak extraction, zones), the statistics and the glare indices, printed in evalglare 3.06's
//! output format, in its order of operations.

use crate::frame::{luminance, Frame, CIE_BF, CIE_GF, CIE_RF, WHTEFFICACY};
use crate::geometry::{cos_threshold, dot, EvalView, ViewKind};
use crate::metrics::{self, counted_sources, posindex_at, Counted};
use crate::options::{ImageCorrection, Options};
use crate::stats::Samples;
use rad_cli::cfmt::fmt_f;
use rayon::prelude::*;
use std::fmt::{self, Write as _};

/// A picture prepared for evaluation, in pictool's layout: index `x * ny + y`, `y` from the
/// bottom row, colours divided by the header's exposure.
#[derive(Debug, Clone)]
pub struct Input {
    pub nx: usize,
    pub ny: usize,
    pub color: Vec<[f32; 3]>,
    /// The header's view after `setview`, or None when it has none or it does not set up.
    pub view: Option<EvalView>,
}

/// A picture evalglare writes (checkfile, -m/-M/-N/-O, -p, -g outputs).
#[derive(Debug, Clone)]
pub struct OutPicture {
    pub nx: usize,
    pub ny: usize,
    pub view: EvalView,
    /// Header text after the CAPDATE/GMT lines: the command line and the release name.
    pub comment: String,
    /// pictool layout, as `Input::color`.
    pub color: Vec<[f32; 3]>,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct Report {
    /// Text for standard output.
    pub stdout: String,
    /// Pictures to write, with their file names.
    pub files: Vec<(String, OutPicture)>,
    /// Exit status (evalglare exits with 1 after -V, -g, -p, -M/-N/-O and when stopping).
    pub status: u8,
    /// The glare sources counted in the indices (after zones), for library users.
    pub sources: Vec<Counted>,
}

/// Errors that stop an evaluation (the reference's messages).
#[derive(Debug, Clone, PartialEq)]
pub enum EvalError {
    NoView,
    IncompleteUserView,
    InvalidView(String),
    ParallelView,
    PatchNeedsAngular,
    MaskAndZones,
    MaskSize {
        main: (usize, usize),
        mask: (usize, usize),
    },
    TaskOutside,
    BadCutType,
    MissingOutputFile(&'static str),
    Empty,
    /// A picture of the multi-image mode (-Q) that cannot be read or does not fit.
    Multi(String),
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::NoView => write!(f, "error: no valid view specified"),
            EvalError::IncompleteUserView => write!(
                f,
                "error: if specified, a view must at least contain -vt -vv and -vh"
            ),
            EvalError::InvalidView(m) => write!(f, "error: invalid view specified: {m}"),
            EvalError::ParallelView => write!(f, "error: wrong view type! must not be parallel ! "),
            EvalError::PatchNeedsAngular => write!(
                f,
                "error: Patchmode only possible with view type vta  !  Stopping..."
            ),
            EvalError::MaskAndZones => {
                write!(f, "masking and zoning cannot be activated at the same time!")
            }
            // 3.06's stderr part; the sizes go to stdout (see the binary)
            EvalError::MaskSize { .. } => write!(
                f,
                "error: masking image has other resolution than main image ! \nsize must be identical "
            ),
            EvalError::TaskOutside => write!(f, "error: task position outside picture!! exit..."),
            EvalError::BadCutType => write!(f, "error: no valid option for view cutting!!"),
            EvalError::MissingOutputFile(o) => {
                write!(f, "option {o} writes a picture: give its name with -c")
            }
            EvalError::Empty => write!(f, "error: picture has no pixels"),
            EvalError::Multi(m) => write!(f, "evalglare: fatal - -Q: {m}"),
        }
    }
}

impl EvalError {
    /// The text evalglare 3.06 writes to stderr for this error, newline (or none) included.
    pub fn stderr_text(&self) -> String {
        match self {
            // pictool's pict_update_view line, then evalglare's words without a newline
            EvalError::InvalidView(m) => {
                format!("pict_update_view: {m}\nerror: invalid view specified")
            }
            EvalError::TaskOutside | EvalError::BadCutType => self.to_string(),
            EvalError::PatchNeedsAngular => format!("{self} \n"),
            EvalError::MaskAndZones => format!(" {self}\n"),
            _ => format!("{self}\n"),
        }
    }
}

impl std::error::Error for EvalError {}

const PI_EG: f64 = 3.1415927;

/// Colours of evalglare's `setglcolor` (index 998 = uniform colour, 999 = grey).
fn glare_colour(acol: i32, uniform: Option<[f64; 3]>) -> [f64; 3] {
    if let Some([r, g, b]) = uniform {
        let l = r + g + b;
        return [r / (l * CIE_RF), g / (l * CIE_GF), b / (l * CIE_BF)];
    }
    let icol = if acol == -1 {
        999
    } else if acol > 0 {
        acol % 5 + 1
    } else {
        acol
    };
    match icol {
        0 => [1.0 / CIE_RF, 0.0 / CIE_GF, 0.0 / CIE_BF],
        1 => [0.0 / CIE_RF, 1.0 / CIE_GF, 0.0 / CIE_BF],
        2 => [0.15 / CIE_RF, 0.15 / CIE_GF, 0.7 / CIE_BF],
        3 => [0.5 / CIE_RF, 0.5 / CIE_GF, 0.0 / CIE_BF],
        4 => [0.5 / CIE_RF, 0.0 / CIE_GF, 0.5 / CIE_BF],
        5 => [0.0 / CIE_RF, 0.5 / CIE_GF, 0.5 / CIE_BF],
        6 => [0.333 / CIE_RF, 0.333 / CIE_GF, 0.333 / CIE_BF],
        _ => [1.0 / WHTEFFICACY, 1.0 / WHTEFFICACY, 1.0 / WHTEFFICACY],
    }
}

fn set_glare_colour(c: &mut [f32; 3], acol: i32, uniform: Option<[f64; 3]>) {
    let p = glare_colour(acol, uniform);
    let l = luminance(c);
    for k in 0..3 {
        c[k] = (p[k] * l / WHTEFFICACY) as f32;
    }
}

#[inline]
fn set_grey(c: &mut [f32; 3], v: f64) {
    let v = v as f32;
    *c = [v, v, v];
}

#[inline]
fn within(d: f64, thr: f64) -> bool {
    d >= thr && d <= 1.0
}

/// The Guth field-of-view borders (evalglare `get_upper_cut_2eyes` etc., float arguments).
fn upper_cut_2eyes(teta: f32) -> f64 {
    let t = teta as f64;
    (7.7458218 + 0.00057407915 * t - 0.00021746318 * t * t + 8.5572726e-6 * t * t * t).powi(2)
}
fn lower_cut_2eyes(teta: f32) -> f64 {
    let t = teta as f64;
    1.0 / (-0.014699242 - 1.5541106e-5 * t + 4.6898068e-6 * t * t - 5.1539687e-8 * t * t * t)
}
fn lower_cut_central(teta: f32) -> f64 {
    let t = teta as f64;
    if t > 73.0 {
        return 60.0;
    }
    (68.227109 - 2.9524084 * t + 0.046674262 * t * t)
        / (1.0 - 0.042317294 * t + 0.00075698419 * t * t - 6.5364285e-7 * t * t * t)
}

/// evalglare `cut_view_1/2/3`: black out what lies outside the Guth field of view.
fn cut_view(f: &mut Frame, kind: i64, postype: i32) -> Result<(), EvalError> {
    if !(1..=3).contains(&kind) {
        return Err(EvalError::BadCutType);
    }
    if kind == 3 {
        eprint!("warning: pixel luminance is weighted by position index - do not use image for glare evaluations!!");
    }
    let deg = 180.0 / 3.1415927;
    for x in 0..f.nx {
        for y in 0..f.ny {
            let i = f.idx(x, y);
            if !f.ray_ok[i] {
                continue;
            }
            let inside = if kind == 3 {
                dot(&f.dir[i], &f.view.vdir) >= 0.0
            } else {
                f.valid[i]
            };
            if !inside {
                f.color[i] = [0.0; 3];
                continue;
            }
            let a = crate::geometry::angles(&f.view.vdir, &f.view.vup, &f.angle_dir[i]);
            if kind == 3 {
                let lum = f.lum(i);
                let nl = lum / posindex_at(f, i, 0) as f64;
                set_grey(&mut f.color[i], nl / WHTEFFICACY);
            }
            let _ = postype;
            let phi = a.sigma * deg;
            let phi2 = a.phi * deg;
            let mut teta = a.tau * deg;
            if teta < 0.0 {
                teta = -teta;
            }
            let cut = if kind == 1 {
                if phi2 > 0.0 {
                    phi > upper_cut_2eyes(teta as f32)
                } else {
                    -phi < lower_cut_2eyes((180.0 - teta) as f32) && teta > 135.0
                }
            } else if phi2 > 0.0 {
                phi > 60.0
            } else {
                phi > lower_cut_central((180.0 - teta) as f32)
            };
            if cut {
                f.color[i] = [0.0; 3];
            }
        }
    }
    Ok(())
}

struct ZoneStats {
    samples: Samples,
    omega: f64,
    lum_av: f64,
    e: f64,
    n: i64,
}

impl ZoneStats {
    fn new() -> Self {
        ZoneStats {
            samples: Samples::new(),
            omega: 0.0,
            lum_av: 0.0,
            e: 0.0,
            n: 0,
        }
    }
}

/// What an evaluation carries from step to step: the working picture, the text for standard
/// output and the pictures to write.
struct Run<'a> {
    f: Frame,
    opts: &'a Options,
    out: String,
    files: Vec<(String, OutPicture)>,
    /// The command line as evalglare records it in output pictures.
    comment: String,
}

impl Run<'_> {
    /// Queue the working picture, as it is now, for writing to `file`.
    fn write_picture(&mut self, file: String) {
        let f = &self.f;
        let p = OutPicture {
            nx: f.nx,
            ny: f.ny,
            view: f.view.clone(),
            comment: self.comment.clone(),
            color: f.color.clone(),
        };
        self.files.push((file, p));
    }

    /// The report of a run that ends here.
    fn finish(self, status: u8, sources: Vec<Counted>) -> Report {
        Report {
            stdout: self.out,
            files: self.files,
            status,
            sources,
        }
    }

    /// Write the picture named by -c and stop with status 1 (-g, -p).
    fn stop_with_checkfile(mut self, option: &'static str) -> Result<Report, EvalError> {
        let file = self
            .opts
            .checkfile
            .clone()
            .ok_or(EvalError::MissingOutputFile(option))?;
        self.write_picture(file);
        Ok(self.finish(1, Vec::new()))
    }
}

/// evalglare's search radius in pixels at the picture's centre, and what it switches off.
struct Search {
    /// -r in pixels (from the angle between the centre pixel and one 10 pixels off).
    pix: f64,
    /// The pixel 10 pixels off the centre (clamped to the picture).
    rx: usize,
    ry: usize,
    splithigh: bool,
    smoothing: bool,
}

/// Sums over the picture's pixels (evalglare's first loop over the picture).
struct Sums {
    sang: f64,
    e_v: f64,
    /// Mean luminance once divided by `sang` (in `threshold`); the sum before.
    avlum: f64,
    abs_max: f64,
    lum_pos_mean: f64,
    lum_pos2_mean: f64,
    /// Luminance samples for the -d medians: plain, over the position index, over its square.
    s_nopos: Samples,
    s_pos: Samples,
    s_pos2: Samples,
}

/// The -N/-M pixels' share of the sums: their illuminance and cosine-weighted solid angle.
struct Contribution {
    e_v: f64,
    omega_cos: f64,
}

/// The background and source terms of the indices, from the sources before zoning.
struct Background {
    sum_glare: f64,
    lum_backg: f64,
    lum_backg_cos: f64,
    lum_sources: f64,
    omega_sources: f64,
}

/// What the source table and the index lines print from.
struct Glare<'a> {
    /// The sources counted in the indices (after zoning).
    post: &'a [Counted],
    sums: &'a mut Sums,
    bg: &'a Background,
    e_v_dir: f64,
    lum_task: f32,
    /// A source was found (before zoning and counting).
    any_source: bool,
    calcfast: i32,
    e_vl_ext: f64,
}

/// Run evalglare on a picture. `mask` is the -A picture (same layout). `cline` is the
/// command line as evalglare records it in output pictures.
pub fn evaluate(
    input: Input,
    mask: Option<&Input>,
    opts: &Options,
    cline: &str,
) -> Result<Report, EvalError> {
    if input.nx == 0 || input.ny == 0 {
        return Err(EvalError::Empty);
    }
    if opts.mask.is_some() && opts.zones > 0 {
        return Err(EvalError::MaskAndZones);
    }
    // Fast modes of gen_dgp_profile: -1/-2 with an external Ev.
    let mut calcfast = 0;
    if opts.output == 1 && opts.ext_vill.is_some() {
        calcfast = 1;
    }
    if opts.output == 2 && opts.ext_vill.is_some() {
        calcfast = 2;
    }
    // -M and -N set evalglare's external Ev too (the same variable as -i).
    let e_vl_ext = match &opts.img_corr {
        Some(ImageCorrection::ScaleToEv { e_v, .. })
        | Some(ImageCorrection::DiskToEv { e_v, .. }) => *e_v,
        _ => opts.ext_vill.unwrap_or(0.0),
    };
    let (nx, ny) = (input.nx, input.ny);
    let (view, regrey) = evaluation_view(input.view, opts)?;
    let mut f = Frame::new(nx, ny, view, input.color);
    if regrey {
        f.color.par_iter_mut().for_each(crate::frame::grey);
    }
    if let Some(m) = mask {
        if m.nx != nx || m.ny != ny {
            return Err(EvalError::MaskSize {
                main: (nx, ny),
                mask: (m.nx, m.ny),
            });
        }
    }
    let search = search_radius(&f, opts);
    if let Some((xt, yt, _)) = opts.task {
        if xt >= nx as i64 || yt >= ny as i64 || xt < 0 || yt < 0 {
            return Err(EvalError::TaskOutside);
        }
    }
    f.new_source();
    let mut run = Run {
        f,
        opts,
        out: String::new(),
        files: Vec::new(),
        comment: cline.to_string(),
    };

    if let Some(images) = &opts.multi_images {
        run.out = crate::multi::evaluate_multi(&mut run.f, images, opts, search.pix)?;
        if let Some(file) = &opts.checkfile {
            run.write_picture(file.clone());
        }
        return Ok(run.finish(0, Vec::new()));
    }
    if opts.cut_view == 2 {
        cut_view(&mut run.f, opts.cut_view_type, opts.posindex_type)?;
        return run.stop_with_checkfile("-g");
    }
    if opts.posindex_picture {
        posindex_picture(&mut run.f, opts.posindex_type);
        return run.stop_with_checkfile("-p");
    }
    if let Some((_, yfillmin)) = opts.fill {
        fill_from_above(&mut run.f, yfillmin);
    }

    let mut sums = if calcfast == 0 {
        let (sums, contribution, corners) = picture_sums(&mut run.f, opts);
        if black_corners_stop(&run.f, corners, opts.force, &mut run.out) {
            return Ok(run.finish(1, Vec::new()));
        }
        if let Some(file) = correct_picture(
            &mut run.f,
            opts,
            &sums,
            &contribution,
            e_vl_ext,
            &mut run.out,
        ) {
            run.write_picture(file);
            return Ok(run.finish(1, Vec::new()));
        }
        if let Some(ImageCorrection::Clip { file, .. }) = &opts.img_corr {
            run.write_picture(file.clone());
        }
        if opts.calc_vill {
            let _ = writeln!(run.out, "{}", fmt_f(sums.e_v, 6));
            return Ok(run.finish(1, Vec::new()));
        }
        sums
    } else {
        external_sums(e_vl_ext)
    };

    if opts.cut_view == 1 {
        cut_view(&mut run.f, opts.cut_view_type, opts.posindex_type)?;
    }
    let (lum_task, lum_source) =
        task_and_threshold(&mut run.f, opts, &mut sums, calcfast, e_vl_ext);

    // Source detection: first scan, merging, smoothing, peak extraction.
    let near_thr = cos_threshold(opts.max_angle as f32 as f64);
    let mut igs: i32 = 0;
    let lum_total_max = first_scan(&mut run.f, opts, lum_source, search.pix, near_thr, &mut igs);
    let skip_second =
        calcfast == 1 || search.pix <= 1.0 || calcfast == 2 || opts.patch.is_some_and(|p| p.1 > 0);
    if !skip_second {
        merge_sources(&mut run.f, near_thr, igs);
    }
    let i_max = igs;
    if search.smoothing {
        let f = &mut run.f;
        let (cx, cy) = (f.nx / 2, f.ny / 2);
        let r_c =
            dot(&f.dir[f.idx(cx, cy)], &f.dir[f.idx(search.rx, search.ry)]).acos() * 2.0 / 10.0;
        let smooth_pix = opts.max_angle / r_c / 1.75;
        smooth(f, smooth_pix as f32, i_max);
    }
    if search.splithigh && lum_total_max > opts.limit as f64 {
        extract_peaks(&mut run.f, opts, i_max, &mut igs, near_thr);
    }

    let mut e_v_dir = 0.0;
    let mut lum_backg_cos = 0.0;
    if calcfast == 0 || calcfast == 2 {
        e_v_dir = direct_illuminance(&mut run.f, opts);
        lum_backg_cos = (sums.e_v - e_v_dir) / PI_EG;
    }
    if let Some(band_angle) = opts.band {
        band_luminance(&mut run.f, band_angle, &mut run.out);
    }
    let bg = background(&run.f, opts, &sums, lum_backg_cos);
    if let Some(m) = mask {
        masking(&mut run, m, &sums, lum_task);
    }
    if opts.zones > 0 {
        zones(&mut run, &mut igs);
    }

    let post = counted_sources(&run.f, opts.posindex_type);
    if opts.patch.is_some_and(|p| p.1 == 3) {
        patch_coefficients(&run.f, opts, &mut run.out);
    }
    let output = if opts.patch.is_some_and(|p| p.1 == 3) {
        4
    } else {
        opts.output
    };
    let mut glare = Glare {
        post: &post,
        sums: &mut sums,
        bg: &bg,
        e_v_dir,
        lum_task,
        any_source: igs > 0,
        calcfast,
        e_vl_ext,
    };
    let mut lveil_cie_sum = 0.0;
    if opts.detail && output < 3 {
        lveil_cie_sum = source_table(&run.f, opts, &glare, &mut run.out);
    }
    if output < 3 {
        glare_indices(opts, &mut glare, output, lveil_cie_sum, &mut run.out);
    }
    if let Some(file) = &opts.checkfile {
        run.write_picture(file.clone());
    }
    Ok(run.finish(0, post))
}

/// The view to evaluate: the command line's (-vt.. options, checked as 3.06 does) or the
/// header's; whether pictool greys the picture again for it; 3.06's refusals and warnings.
fn evaluation_view(
    header_view: Option<EvalView>,
    opts: &Options,
) -> Result<(EvalView, bool), EvalError> {
    let mut regrey = false;
    let view = if let Some(uv) = &opts.user_view {
        if header_view.is_some() {
            eprintln!("warning: overriding image view by commandline argument");
        }
        if !(uv.has_type && uv.has_horiz && uv.has_vert) {
            return Err(EvalError::IncompleteUserView);
        }
        let mut v = uv.view.clone();
        if uv.unknown_type {
            // setview's checks before its switch on the type, then "unknown view type";
            // the angular limits (360 degrees) are the loosest of the switch's.
            v.kind = ViewKind::Angular;
        }
        v.setup()
            .map_err(|m| EvalError::InvalidView(m.to_string()))?;
        if uv.unknown_type {
            return Err(EvalError::InvalidView("unknown view type".to_string()));
        }
        // pictool greys the picture again when the caches are rebuilt for the new view.
        regrey = true;
        v
    } else {
        header_view.ok_or(EvalError::NoView)?
    };
    if view.kind == ViewKind::Parallel {
        return Err(EvalError::ParallelView);
    }
    if opts.patch.is_some_and(|(_, m)| m > 0) && view.kind != ViewKind::Angular {
        return Err(EvalError::PatchNeedsAngular);
    }
    if view.kind == ViewKind::Perspective {
        eprintln!("warning: image has perspective view type specified in header ! ");
    }
    Ok((view, regrey))
}

/// evalglare's check of -r: the search radius in pixels at the centre, with its warnings.
fn search_radius(f: &Frame, opts: &Options) -> Search {
    let (nx, ny) = (f.nx, f.ny);
    let rmx = nx / 2;
    let rmy = ny / 2;
    let rx = (nx / 2 + 10).min(nx - 1);
    let ry = (ny / 2 + 10).min(ny - 1);
    let r_center = dot(&f.dir[f.idx(rmx, rmy)], &f.dir[f.idx(rx, ry)]).acos() * 2.0 / 10.0;
    let mut pix = opts.max_angle / r_center;
    if nx / 2 + 10 >= nx || ny / 2 + 10 >= ny {
        // evalglare reads 10 pixels beyond the centre here; in pictures smaller than that
        // (1x1 ...) it finds a radius below one pixel, so searching is switched off.
        pix = 0.0;
    }
    let mut splithigh = opts.splithigh;
    let mut smoothing = opts.smoothing;
    if pix < 1.0 {
        eprintln!("warning: search radius less than 1 pixel! deactivating smoothing and peak extraction...");
        splithigh = false;
        smoothing = false;
    } else if pix < 3.0 {
        eprintln!(
            "warning: search radius less than 3 pixels! -> {} ",
            fmt_f(pix, 6)
        );
    }
    Search {
        pix,
        rx,
        ry,
        splithigh,
        smoothing,
    }
}

/// -p: the picture of each pixel's position index (as luminance) instead of an evaluation.
fn posindex_picture(f: &mut Frame, posindex_type: i32) {
    for i in 0..f.nx * f.ny {
        if f.usable(i) {
            let l = posindex_at(f, i, posindex_type) as f64 / WHTEFFICACY;
            set_grey(&mut f.color[i], l);
        }
    }
}

/// -I's fill below: rows from `yfillmin` down to 1 take the luminance of the row above.
fn fill_from_above(f: &mut Frame, yfillmin: i64) {
    let ny = f.ny;
    for x in 0..f.nx {
        let mut y = yfillmin;
        while y > 0 {
            let y1 = y + 1;
            if (y1 as usize) < ny && (y as usize) < ny {
                let l = f.lum(f.idx(x, y1 as usize));
                let i = f.idx(x, y as usize);
                set_grey(&mut f.color[i], l / WHTEFFICACY);
            }
            y -= 1;
        }
    }
}

impl Sums {
    fn zero() -> Sums {
        Sums {
            sang: 0.0,
            e_v: 0.0,
            avlum: 0.0,
            abs_max: 0.0,
            lum_pos_mean: 0.0,
            lum_pos2_mean: 0.0,
            s_nopos: Samples::new(),
            s_pos: Samples::new(),
            s_pos2: Samples::new(),
        }
    }
}

/// The sums of the fast modes (-1/-2 with -i): the external Ev over a hemisphere.
fn external_sums(e_vl_ext: f64) -> Sums {
    Sums {
        sang: 2.0 * 3.14159265359,
        e_v: e_vl_ext,
        ..Sums::zero()
    }
}

/// evalglare's first loop over the picture: solid angle, vertical illuminance, mean and
/// maximum luminance, the -d position-weighted means and median samples, with -I (fill
/// above), -C (clip) and the -N/-M pixels' share applied as it goes.
fn picture_sums(f: &mut Frame, opts: &Options) -> (Sums, Contribution, [f64; 2]) {
    let (nx, ny) = (f.nx, f.ny);
    let (rmx, rmy) = (nx / 2, ny / 2);
    // Position indices of all pixels in parallel; the sums then in evalglare's order.
    // Only the -d summary line prints the position-weighted means and the medians.
    let need_pos = opts.detail && opts.output == 0 && opts.patch.is_none_or(|p| p.1 != 3);
    let pos: Vec<f32> = (0..if need_pos { nx * ny } else { 0 })
        .into_par_iter()
        .map(|i| {
            if f.usable(i) {
                posindex_at(f, i, opts.posindex_type)
            } else {
                0.0
            }
        })
        .collect();
    let mut s = Sums::zero();
    let mut n_corner = 0.0;
    let mut zero_corner = 0.0;
    let mut contribution = Contribution {
        e_v: 0.0,
        omega_cos: 0.0,
    };
    let disk = match &opts.img_corr {
        Some(ImageCorrection::DiskToEv { x, y, angle, .. }) => Some((*x, *y, *angle)),
        _ => None,
    };
    let disk_thr = disk.map(|(_, _, a)| cos_threshold(a));
    let disk_dir = disk.map(|(x, y, _)| {
        f.dir[f.idx(
            (x.clamp(0, nx as i64 - 1)) as usize,
            (y.clamp(0, ny as i64 - 1)) as usize,
        )]
    });
    if need_pos {
        s.s_nopos = Samples::with_capacity(nx * ny);
        s.s_pos = Samples::with_capacity(nx * ny);
        s.s_pos2 = Samples::with_capacity(nx * ny);
    }
    let half = ((rmx + rmy) / 2) as f64;
    for x in 0..nx {
        for y in 0..ny {
            let i = f.idx(x, y);
            let mut lum = f.lum(i);
            let dx = x as i64 - rmx as i64;
            let dy = y as i64 - rmy as i64;
            let dist = ((dx * dx + dy * dy) as f64).sqrt();
            if dist > half {
                n_corner += 1.0;
                if lum < 7.0 {
                    zero_corner += 1.0;
                }
            }
            if !f.usable(i) {
                f.color[i] = [0.0; 3];
                continue;
            }
            if let Some((yfillmax, _)) = opts.fill {
                if y as i64 >= yfillmax && y > 0 {
                    // evalglare -I: the pixel takes the luminance of the one below, and
                    // that value is what the sums below use.
                    lum = f.lum(f.idx(x, y - 1));
                    set_grey(&mut f.color[i], lum / WHTEFFICACY);
                }
            }
            if lum > s.abs_max {
                s.abs_max = lum;
            }
            match &opts.img_corr {
                Some(ImageCorrection::Clip {
                    lum_max, new_lum, ..
                }) if lum >= *lum_max => {
                    set_grey(&mut f.color[i], new_lum / WHTEFFICACY);
                    lum = f.lum(i);
                }
                Some(ImageCorrection::ScaleToEv { lum_max, .. }) if lum >= *lum_max => {
                    let c = dot(&f.view.vdir, &f.dir[i]) * f.omega[i];
                    contribution.e_v += c * lum;
                    contribution.omega_cos += c * 1.0;
                }
                Some(ImageCorrection::DiskToEv { x: xd, y: yd, .. }) => {
                    let d = dot(disk_dir.as_ref().unwrap_or(&[0.0; 3]), &f.dir[i]);
                    let hit = (*xd == x as i64 && *yd == y as i64)
                        || within(d, disk_thr.unwrap_or(f64::INFINITY));
                    if hit {
                        let c = dot(&f.view.vdir, &f.dir[i]) * f.omega[i];
                        contribution.e_v += c * lum;
                        contribution.omega_cos += c * 1.0;
                    }
                }
                _ => {}
            }
            let om = f.omega[i];
            s.sang += om;
            s.e_v += dot(&f.view.vdir, &f.dir[i]) * om * lum;
            s.avlum += om * lum;
            if need_pos {
                let p = pos[i] as f64;
                s.s_nopos.add(lum);
                let l1 = lum / p;
                s.lum_pos_mean += l1 * om;
                s.s_pos.add(l1);
                let l2 = l1 / p;
                s.lum_pos2_mean += l2 * om;
                s.s_pos2.add(l2);
            }
        }
    }
    s.lum_pos_mean /= s.sang;
    s.lum_pos2_mean /= s.sang;
    (s, contribution, [n_corner, zero_corner])
}

/// evalglare's check of a perspective header on a fisheye picture: more than 70 % of the
/// corner pixels black. Prints 3.06's lines; true when it stops there (no -f).
fn black_corners_stop(f: &Frame, corners: [f64; 2], force: bool, out: &mut String) -> bool {
    let [n_corner, zero_corner] = corners;
    if zero_corner / n_corner > 0.70 && f.view.kind == ViewKind::Perspective {
        let _ = writeln!(
            out,
            " corner pixels are to  {} % black! ",
            fmt_f(zero_corner / n_corner * 100.0, 6)
        );
        out.push_str(
            "error! The image has black corners AND header contains a perspective view type definition !!!\n",
        );
        if !force {
            out.push_str("stopping...!!!!\n");
            return true;
        }
    }
    false
}

/// -M, -N, -O: set the pixels over the -M limit, or of the -N/-O disc, to the luminance that
/// gives the external Ev (-M/-N) or the given one (-O). Returns the picture's file name when
/// the picture was corrected (evalglare then writes it and stops).
fn correct_picture(
    f: &mut Frame,
    opts: &Options,
    sums: &Sums,
    contribution: &Contribution,
    e_vl_ext: f64,
    out: &mut String,
) -> Option<String> {
    let (nx, ny) = (f.nx, f.ny);
    let e_v = sums.e_v;
    let set_lum_max2 = match &opts.img_corr {
        Some(ImageCorrection::ScaleToEv { .. }) => 1,
        Some(ImageCorrection::DiskToEv { .. }) => 2,
        Some(ImageCorrection::DiskLum { .. }) => 3,
        _ => 0,
    };
    if !((set_lum_max2 >= 1 && contribution.e_v > 0.0 && (e_vl_ext - e_v) > 0.0)
        || set_lum_max2 == 3)
    {
        return None;
    }
    let mut setvalue = 2e09;
    if set_lum_max2 < 3 {
        let ev_target = match &opts.img_corr {
            Some(ImageCorrection::ScaleToEv { e_v, .. })
            | Some(ImageCorrection::DiskToEv { e_v, .. }) => *e_v,
            _ => 0.0,
        };
        let lum_ideal = (ev_target - e_v + contribution.e_v) / contribution.omega_cos;
        if set_lum_max2 == 2 && lum_ideal >= 2e9 {
            out.push_str("warning! luminance of replacement pixels would be larger than 2e9 cd/m2. Value set to 2e9cd/m2!\n");
        }
        if lum_ideal > 0.0 && lum_ideal < setvalue {
            setvalue = lum_ideal;
        }
        let _ = writeln!(
            out,
            "change luminance values!! lum_ideal,setvalue,E_vl_ext,E_v,E_v_contr {}  {} {} {} {}",
            fmt_f(lum_ideal, 6),
            fmt_f(setvalue, 6),
            fmt_f(ev_target, 6),
            fmt_f(e_v, 6),
            fmt_f(contribution.e_v, 6)
        );
    } else if let Some(ImageCorrection::DiskLum { lum, .. }) = &opts.img_corr {
        setvalue = *lum;
    }
    let (dthr, ddir, dxy) = match &opts.img_corr {
        Some(ImageCorrection::DiskToEv { x, y, angle, .. })
        | Some(ImageCorrection::DiskLum { x, y, angle, .. }) => (
            cos_threshold(*angle),
            f.dir[f.idx(
                ((*x).clamp(0, nx as i64 - 1)) as usize,
                ((*y).clamp(0, ny as i64 - 1)) as usize,
            )],
            (*x, *y),
        ),
        _ => (f64::INFINITY, [0.0; 3], (-1, -1)),
    };
    let lum_max = match &opts.img_corr {
        Some(ImageCorrection::ScaleToEv { lum_max, .. }) => *lum_max,
        _ => 0.0,
    };
    for x in 0..nx {
        for y in 0..ny {
            let i = f.idx(x, y);
            if !f.usable(i) {
                continue;
            }
            let lum = f.lum(i);
            if set_lum_max2 == 1 && lum >= lum_max {
                set_grey(&mut f.color[i], setvalue / WHTEFFICACY);
            } else if set_lum_max2 > 1 {
                let hit =
                    (dxy.0 == x as i64 && dxy.1 == y as i64) || within(dot(&ddir, &f.dir[i]), dthr);
                if hit {
                    set_grey(&mut f.color[i], setvalue / WHTEFFICACY);
                }
            }
        }
    }
    match &opts.img_corr {
        Some(ImageCorrection::ScaleToEv { file, .. })
        | Some(ImageCorrection::DiskToEv { file, .. })
        | Some(ImageCorrection::DiskLum { file, .. }) => Some(file.clone()),
        _ => Some(String::new()),
    }
}

/// The task luminance (-t/-T around the task position, else the mean luminance; Ev over a
/// hemisphere in the fast modes) and the source threshold from it (-b: a factor of it, or
/// cd/m2 when over 100). Turns `sums.avlum` into the mean.
fn task_and_threshold(
    f: &mut Frame,
    opts: &Options,
    sums: &mut Sums,
    calcfast: i32,
    e_vl_ext: f64,
) -> (f32, f64) {
    let mut lum_task = if calcfast == 0 {
        sums.avlum /= sums.sang;
        sums.avlum as f32
    } else {
        (e_vl_ext / sums.sang) as f32
    };
    if let Some((xt, yt, omegat)) = opts.task {
        lum_task = task_luminance(f, xt as usize, yt as usize, omegat, opts.task_color);
    }
    let mut lum_source = (opts.lum_thres * lum_task) as f64;
    if opts.lum_thres > 100.0 {
        lum_source = opts.lum_thres as f64;
    }
    (lum_task, lum_source)
}

/// The first scan: pixels over the threshold become primary source pixels, joining the
/// source of a near pixel found before them or starting a new one (patches in -z mode).
/// Returns the highest source luminance.
fn first_scan(
    f: &mut Frame,
    opts: &Options,
    lum_source: f64,
    search_pix: f64,
    near_thr: f64,
    igs: &mut i32,
) -> f64 {
    let mut lum_total_max = 0.0f64;
    if let Some((patch_angle, _)) = opts.patch.filter(|p| p.1 > 0) {
        first_scan_patches(f, patch_angle, lum_source, igs, &mut lum_total_max);
        return lum_total_max;
    }
    let (nx, ny) = (f.nx, f.ny);
    let mut actual_igs = 0;
    for x in 0..nx {
        let mut last_was_gs = 0;
        for y in 0..ny {
            let i = f.idx(x, y);
            if !f.usable(i) {
                continue;
            }
            let act_lum = f.lum(i);
            if act_lum > lum_source {
                if act_lum > lum_total_max {
                    lum_total_max = act_lum;
                }
                if last_was_gs == 0 || search_pix <= 1.0 {
                    actual_igs = f.find_near(x, y, near_thr, 0, *igs, 1);
                }
                if actual_igs == 0 {
                    *igs = f.new_source();
                    f.src[*igs as usize].lum_min = f64::INFINITY;
                    actual_igs = *igs;
                }
                f.gsn[i] = actual_igs;
                f.pgs[i] = 1;
                f.add_pixel(x, y, actual_igs);
                last_was_gs = actual_igs;
            } else {
                f.pgs[i] = 0;
                last_was_gs = 0;
            }
        }
    }
    lum_total_max
}

/// The second scan: sources within the search radius of each other merge into the larger
/// one, until nothing changes (pixels inside a source of their own are skipped).
fn merge_sources(f: &mut Frame, near_thr: f64, igs: i32) {
    let (nx, ny) = (f.nx, f.ny);
    let mut change = true;
    while change {
        change = false;
        for x in 0..nx {
            for y in 0..ny {
                let i = f.idx(x, y);
                if !f.ray_ok[i] {
                    continue;
                }
                let before = f.gsn[i];
                let mut check = true;
                if x > 1 && x < nx - 2 && y > 1 && y < ny - 2 {
                    let g = |xx: usize, yy: usize| f.gsn[xx * ny + yy];
                    if before == g(x - 1, y)
                        && before == g(x + 1, y)
                        && before == g(x, y - 1)
                        && before == g(x, y + 1)
                        && before == g(x - 1, y - 1)
                        && before == g(x + 1, y - 1)
                        && before == g(x - 1, y + 1)
                        && before == g(x + 1, y + 1)
                    {
                        check = false;
                    }
                }
                if f.valid[i] && before > 0 && check {
                    let a = f.find_near(x, y, near_thr, before, igs, 1);
                    if a != before {
                        change = true;
                    }
                }
            }
        }
    }
}

/// Peak extraction (-y, -Y): the pixels of each source over the limit split off into new
/// sources of their own, merged among themselves within half the search radius.
fn extract_peaks(f: &mut Frame, opts: &Options, i_max: i32, igs: &mut i32, near_thr: f64) {
    let (nx, ny) = (f.nx, f.ny);
    let limit = opts.limit as f64;
    let split_thr = cos_threshold(opts.max_angle / 2.0);
    for i in 0..=i_max {
        if f.src[i as usize].npix <= 0.0 {
            continue;
        }
        let l_max = f.src[i as usize].lum_max;
        let split_start = *igs + 1;
        if l_max >= limit {
            for x in 0..nx {
                for y in 0..ny {
                    let k = f.idx(x, y);
                    if f.usable(k) && f.lum(k) >= limit && f.gsn[k] == i {
                        let mut i_split;
                        if split_start == *igs + 1 {
                            *igs = f.new_source();
                            f.src[*igs as usize].lum_min = 99999999999999.999;
                            i_split = *igs;
                        } else {
                            i_split = f.find_split(x, y, split_thr, split_start, *igs);
                        }
                        if i_split == 0 {
                            *igs = f.new_source();
                            f.src[*igs as usize].lum_min = 99999999999999.999;
                            i_split = *igs;
                        }
                        f.split_pixel(x, y, i_split);
                    }
                }
            }
        }
        let mut change = true;
        while change {
            change = false;
            for x in 0..nx {
                for y in 0..ny {
                    let k = f.idx(x, y);
                    let before = f.gsn[k];
                    if before >= split_start && f.usable(k) && before > 0 {
                        let a = f.find_near(x, y, near_thr, before, *igs, split_start);
                        if a != before {
                            change = true;
                        }
                    }
                }
            }
        }
    }
}

/// Each source's direct illuminance (and their sum, returned), and the sources' colours in
/// the checkfile.
fn direct_illuminance(f: &mut Frame, opts: &Options) -> f64 {
    let mut e_v_dir = 0.0;
    for i in 0..f.nx * f.ny {
        if f.usable(i) && f.gsn[i] > 0 {
            let g = f.gsn[i];
            let d_e = dot(&f.view.vdir, &f.dir[i]) * f.omega[i] * f.lum(i);
            f.src[g as usize].eglare += d_e;
            e_v_dir += d_e;
            set_glare_colour(&mut f.color[i], g, opts.uniform);
        }
    }
    e_v_dir
}

/// -B: luminance statistics of the horizontal band of the given angle around the middle
/// row (painted green in the checkfile).
fn band_luminance(f: &mut Frame, band_angle: f64, out: &mut String) {
    let (nx, ny) = (f.nx, f.ny);
    let y_mid = (ny - 1) / 2;
    let thr = cos_threshold(2.0 * band_angle);
    let mut s = Samples::new();
    let mut lum_band_av = 0.0;
    let mut omega_band = 0.0;
    for x in 0..nx {
        let dmid = f.dir[f.idx(x, y_mid)];
        for y in 0..ny {
            let i = f.idx(x, y);
            if !f.usable(i) {
                continue;
            }
            if within(dot(&dmid, &f.dir[i]), thr) || y == y_mid {
                let l = f.lum(i);
                s.add(l);
                lum_band_av += f.omega[i] * l;
                omega_band += f.omega[i];
                f.color[i] = [0.0, (l / WHTEFFICACY / CIE_GF) as f32, 0.0];
            }
        }
    }
    lum_band_av /= omega_band;
    let std = s.variance().sqrt();
    let p75 = s.percentile(0.75);
    let p95 = s.percentile(0.95);
    let med = s.median();
    let _ = writeln!(
        out,
        "band:band_omega,band_av_lum,band_median_lum,band_std_lum,band_perc_75,band_perc_95,band_lum_min,band_lum_max: {} {} {} {} {} {} {} {}",
        fmt_f(omega_band, 6),
        fmt_f(lum_band_av, 6),
        fmt_f(med, 6),
        fmt_f(std, 6),
        fmt_f(p75, 6),
        fmt_f(p95, 6),
        fmt_f(s.min(), 6),
        fmt_f(s.max(), 6)
    );
}

/// The sources before zoning: the DGP contrast term, the sources' mean luminance and solid
/// angle, and the background luminance (-q: as 3.06 chooses it).
fn background(f: &Frame, opts: &Options, sums: &Sums, lum_backg_cos: f64) -> Background {
    let k = &opts.dgp;
    let pre = counted_sources(f, opts.posindex_type);
    let mut sum_glare = 0.0;
    let mut lum_sources = 0.0;
    let mut omega_sources = 0.0;
    for s in &pre {
        sum_glare += s.lum.powf(2.0) * s.omega / s.pos.powf(2.0);
        lum_sources += s.lum * s.omega;
        omega_sources += s.omega;
    }
    sum_glare = k.c2 * (1.0 + sum_glare / sums.e_v.powf(k.a3)).log10();
    let (sang, avlum) = (sums.sang, sums.avlum);
    let mut lum_backg = if sang == omega_sources {
        avlum
    } else {
        (sang * avlum - lum_sources) / (sang - omega_sources)
    };
    lum_sources = if pre.is_empty() {
        0.0
    } else {
        lum_sources / omega_sources
    };
    if opts.non_cos_lb == 0 {
        lum_backg = lum_backg_cos;
    }
    if opts.non_cos_lb == 2 {
        lum_backg = sums.e_v / PI_EG;
    }
    Background {
        sum_glare,
        lum_backg,
        lum_backg_cos,
        lum_sources,
        omega_sources,
    }
}

/// -A: statistics and PGSV within the mask's pixels (luminance over 0.1); the rest of the
/// checkfile turns black.
fn masking(run: &mut Run, m: &Input, sums: &Sums, lum_task: f32) {
    let (f, opts) = (&mut run.f, run.opts);
    let (e_v, avlum) = (sums.e_v, sums.avlum);
    let mut s = Samples::new();
    let mut omega_mask = 0.0;
    let mut lum_mask_av = 0.0;
    let mut e_v_mask = 0.0;
    let mut n_mask = 0i64;
    for i in 0..f.nx * f.ny {
        if !f.usable(i) {
            continue;
        }
        if luminance(&m.color[i]) > 0.1 {
            n_mask += 1;
            let l = f.lum(i);
            s.add(l);
            omega_mask += f.omega[i];
            lum_mask_av += f.omega[i] * l;
            e_v_mask += dot(&f.view.vdir, &f.dir[i]) * f.omega[i] * l;
        } else {
            f.color[i] = [0.0; 3];
        }
    }
    lum_mask_av /= omega_mask;
    let std = s.variance().sqrt();
    let p75 = s.percentile(0.75);
    let p95 = s.percentile(0.95);
    let med = s.median();
    let pgsv = if opts.task.is_none() || lum_task == 0.0 {
        eprintln!(" warning: Task area not set or task luminance=0 ! pgsv cannot be calculated (set to -99)!!");
        -99.0
    } else {
        metrics::pgsv(e_v, omega_mask, lum_mask_av, lum_task as f64, avlum)
    };
    let pgsv_con = metrics::pgsv_con(omega_mask, lum_mask_av, avlum);
    let pgsv_sat = metrics::pgsv_sat(e_v);
    if opts.detail {
        let _ = writeln!(
            run.out,
            "masking:no_pixels,omega,av_lum,median_lum,std_lum,perc_75,perc_95,lum_min,lum_max,pgsv_con,pgsv_sat,pgsv,Ev_mask: {} {} {} {} {} {} {} {} {} {} {} {} {}",
            n_mask,
            fmt_f(omega_mask, 6),
            fmt_f(lum_mask_av, 6),
            fmt_f(med, 6),
            fmt_f(std, 6),
            fmt_f(p75, 6),
            fmt_f(p95, 6),
            fmt_f(s.min(), 6),
            fmt_f(s.max(), 6),
            fmt_f(pgsv_con as f64, 6),
            fmt_f(pgsv_sat as f64, 6),
            fmt_f(pgsv as f64, 6),
            fmt_f(e_v_mask, 6)
        );
    }
}

/// -l/-L: the pixels within the zone angles around the zone centre, their statistics, and
/// the sources' pixels there split off into zone sources.
fn zones(run: &mut Run, igs: &mut i32) {
    let (f, opts) = (&mut run.f, run.opts);
    let (nx, ny) = (f.nx, f.ny);
    let zx = opts.zone_x.clamp(0, nx as i64 - 1) as usize;
    let zy = opts.zone_y.clamp(0, ny as i64 - 1) as usize;
    let zdir = f.dir[f.idx(zx, zy)];
    let thr1 = cos_threshold(opts.angle_z1);
    let thr2 = cos_threshold(opts.angle_z2);
    let mut z1 = ZoneStats::new();
    let mut z2 = ZoneStats::new();
    for x in 0..nx {
        for y in 0..ny {
            let i = f.idx(x, y);
            if !f.usable(i) {
                continue;
            }
            let d = dot(&f.dir[i], &zdir);
            let lum_actual = f.lum(i);
            let act_gsn = f.gsn[i];
            let in1 = within(d, thr1);
            if in1 {
                z1.n += 1;
                z1.samples.add(lum_actual);
                z1.omega += f.omega[i];
                z1.lum_av += f.omega[i] * lum_actual;
                z1.e += dot(&f.view.vdir, &f.dir[i]) * f.omega[i] * lum_actual;
                set_glare_colour(&mut f.color[i], 1, Some([0.66, 0.01, 0.33]));
                if act_gsn > 0 {
                    zone_split(f, x, y, act_gsn, 1, igs);
                }
            }
            // evalglare tests "r > angle_z1 && r <= angle_z2"; a NaN angle fails both.
            let r_gt_z1 = !in1 && d <= 1.0;
            if r_gt_z1 && within(d, thr2) {
                z2.n += 1;
                z2.samples.add(lum_actual);
                z2.omega += f.omega[i];
                z2.lum_av += f.omega[i] * lum_actual;
                z2.e += dot(&f.view.vdir, &f.dir[i]) * f.omega[i] * lum_actual;
                set_glare_colour(&mut f.color[i], 1, Some([0.65, 0.33, 0.02]));
                if act_gsn > 0 {
                    zone_split(f, x, y, act_gsn, 2, igs);
                }
            }
        }
    }
    let stats = |z: &mut ZoneStats| {
        let av = z.lum_av / z.omega;
        let std = z.samples.variance().sqrt();
        let p75 = z.samples.percentile(0.75);
        let p95 = z.samples.percentile(0.95);
        let med = z.samples.median();
        [
            z.omega,
            av,
            med,
            std,
            p75,
            p95,
            z.samples.min(),
            z.samples.max(),
            z.e,
        ]
    };
    let v1 = stats(&mut z1);
    let v2 = if opts.zones == 2 {
        Some(stats(&mut z2))
    } else {
        None
    };
    if opts.detail {
        let _ = writeln!(
            run.out,
            "zoning:z1_omega,z1_av_lum,z1_median_lum,z1_std_lum,z1_perc_75,z1_perc_95,z1_lum_min,z1_lum_max,Ez1,i_z1: {} {}",
            fmt_values(&v1, ""),
            z1.n
        );
        if let Some(v2) = v2 {
            // evalglare 3.06 prints the pixel count of zone 1 here too.
            let _ = writeln!(
                run.out,
                "zoning:z2_omega,z2_av_lum,z2_median_lum,z2_std_lum,z2_perc_75,z2_perc_95,z2_lum_min,z2_lum_max,Ez2,i_z2:  {} {}",
                fmt_values(&v2, ""),
                z1.n
            );
        }
    }
}

/// Values printed with 6 decimals, separated by spaces, then `tail`.
fn fmt_values(vals: &[f64], tail: &str) -> String {
    let mut s = vals
        .iter()
        .map(|v| fmt_f(*v, 6))
        .collect::<Vec<_>>()
        .join(" ");
    s.push_str(tail);
    s
}

/// Patch mode 3 (-z angle 3): each source as a line of coefficients, then every source
/// pixel with its source and direction.
fn patch_coefficients(f: &Frame, opts: &Options, out: &mut String) {
    let mut number = vec![0usize; f.src.len()];
    let mut n = 0;
    for (k, s) in f.src.iter().enumerate() {
        if s.npix > 0.0 {
            n += 1;
            number[k] = n;
            let c = f.dir[f.pixel_at(s.av_posx, s.av_posy)];
            let _ = writeln!(
                out,
                "{} {} {} {} {} {} {} {} {} {} ",
                n,
                fmt_f(s.npix, 6),
                fmt_f(s.av_posx, 6),
                fmt_f(s.av_posy, 6),
                fmt_f(s.av_lum, 6),
                fmt_f(s.av_omega, 10),
                fmt_f(metrics::source_posindex(f, s, opts.posindex_type) as f64, 6),
                fmt_f(c[0], 6),
                fmt_f(c[1], 6),
                fmt_f(c[2], 6)
            );
        }
    }
    for y in 0..f.ny {
        for x in 0..f.nx {
            let i = f.idx(x, y);
            if f.usable(i) && f.gsn[i] > 0 {
                let g = f.gsn[i] as usize;
                let _ = writeln!(
                    out,
                    "{} {} {} {} {} ",
                    g,
                    number[g],
                    fmt_f(f.dir[i][0], 6),
                    fmt_f(f.dir[i][1], 6),
                    fmt_f(f.dir[i][2], 6)
                );
            }
        }
    }
}

/// -d: the table of the counted sources (or a line of zeros without any), in 3.06's
/// columns. Returns the sum of the sources' CIE veiling luminances.
fn source_table(f: &Frame, opts: &Options, g: &Glare, out: &mut String) -> f64 {
    let k = &opts.dgp;
    let (e_v, abs_max) = (g.sums.e_v, g.sums.abs_max);
    let (lum_backg, lum_task, e_v_dir) = (g.bg.lum_backg, g.lum_task as f64, g.e_v_dir);
    let mut lveil_cie_sum = 0.0;
    let dgp_plain = metrics::dgp(g.post, e_v, g.any_source, k);
    let _ = writeln!(
        out,
        "{} No pixels x-pos y-pos L_s Omega_s Posindx L_b L_t E_v Edir Max_Lum Sigma xdir ydir zdir Eglare Lveil_cie teta glare_zone r_contrast r_dgp",
        g.post.len()
    );
    if g.post.is_empty() {
        let mut line = format!(
            "0 {} {} {} {} {} {}",
            fmt_f(0.0, 6),
            fmt_f(0.0, 6),
            fmt_f(0.0, 6),
            fmt_f(0.0, 6),
            fmt_f(0.0, 10),
            fmt_f(0.0, 6)
        );
        for v in [lum_backg, lum_task, e_v, e_v_dir, abs_max] {
            line.push(' ');
            line.push_str(&fmt_f(v, 6));
        }
        for _ in 0..11 {
            line.push(' ');
            line.push_str(&fmt_f(0.0, 6));
        }
        let _ = writeln!(out, "{line}");
        return lveil_cie_sum;
    }
    let mut n = 0;
    for s in f.src.iter() {
        if s.npix <= 0.0 {
            continue;
        }
        n += 1;
        let c = f.pixel_at(s.av_posx, s.av_posy);
        let sigma = crate::geometry::sigma_of(&f.view.vdir, &f.angle_dir[c]);
        let teta = 180.0 / 3.1415927 * dot(&f.view.vdir, &f.dir[c]).acos();
        let mut lveil_cie = 10.0 * s.eglare / (teta * teta + 0.0000000000000001);
        if let Some(t) = opts.disability_thresh {
            if lveil_cie <= t {
                lveil_cie = 0.0;
            }
        }
        lveil_cie_sum += lveil_cie;
        let pos = metrics::source_posindex(f, s, opts.posindex_type) as f64;
        let r_glare =
            k.c2 * (1.0 + s.av_lum.powi(2) * s.av_omega / pos.powf(2.0) / e_v.powf(k.a3)).log10();
        let r_contrast = r_glare / g.bg.sum_glare;
        let r_dgp = r_glare / dgp_plain;
        let zone = if s.z1_gsn < 0.0 {
            (-s.z1_gsn) as i64
        } else {
            0
        };
        let _ = writeln!(
            out,
            "{} {} {} {} {} {} {} {} {} {} {} {} {} {} {} {} {} {} {} {} {} {} ",
            n,
            fmt_f(s.npix, 6),
            fmt_f(s.av_posx, 6),
            fmt_f(f.ny as f64 - s.av_posy, 6),
            fmt_f(s.av_lum, 6),
            fmt_f(s.av_omega, 10),
            fmt_f(pos, 6),
            fmt_f(lum_backg, 6),
            fmt_f(lum_task, 6),
            fmt_f(e_v, 6),
            fmt_f(e_v_dir, 6),
            fmt_f(abs_max, 6),
            fmt_f(sigma * 180.0 / 3.1415927, 6),
            fmt_f(f.dir[c][0], 6),
            fmt_f(f.dir[c][1], 6),
            fmt_f(f.dir[c][2], 6),
            fmt_f(s.eglare, 6),
            fmt_f(lveil_cie, 6),
            fmt_f(teta, 6),
            zone,
            fmt_f(r_contrast, 6),
            fmt_f(r_dgp, 6)
        );
    }
    lveil_cie_sum
}

/// The glare indices of the counted sources (DGI, UGR, UGP, CGI, DGR, VCP, the veiling
/// luminance; zero without sources), the low-brightness notices, and the line evalglare
/// prints for the output mode (-d, -D, plain, or -1/-2's DGP only).
fn glare_indices(opts: &Options, g: &mut Glare, output: u8, lveil_cie_sum: f64, out: &mut String) {
    let k = &opts.dgp;
    let (post, bg) = (g.post, g.bg);
    let sums = &mut *g.sums;
    let (e_v, avlum, e_vl_ext) = (sums.e_v, sums.avlum, g.e_vl_ext);
    let lum_backg = bg.lum_backg;
    if e_v < 100.0 {
        eprintln!("Notice: Vertical illuminance is below 100 lux !!");
    }
    let mut dgp = metrics::dgp(post, e_v, g.any_source, k);
    if opts.lowlight {
        dgp *= metrics::low_light_factor(e_v);
    }
    if opts.ext_vill.is_some() && e_vl_ext < 100.0 {
        eprintln!("Notice: Vertical illuminance is below 100 lux !!");
    }
    let (mut dgi, mut ugr, mut ugp, mut ugp2, mut ugr_exp, mut dgi_mod, mut cgi, mut dgr) =
        (0f32, 0f32, 0f32, 0f32, 0f32, 0f32, 0f32, 0f32);
    let mut vcp = 0f32;
    let mut lveil = 0f32;
    if g.calcfast == 0 {
        let lum_a = e_v / PI_EG;
        dgi = metrics::dgi(post, lum_backg as f32);
        ugr = metrics::ugr(post, lum_backg);
        ugp = metrics::ugp(post, lum_backg);
        ugp2 = metrics::ugp2(post, lum_backg);
        ugr_exp = metrics::ugr_exp(post, bg.lum_backg_cos, lum_a);
        dgi_mod = metrics::dgi_mod(post, lum_a as f32);
        cgi = metrics::cgi(post, e_v, g.e_v_dir);
        dgr = metrics::dgr(post, avlum);
        vcp = metrics::vcp(dgr);
        lveil = metrics::lveil_poynter(post);
        if post.is_empty() {
            dgi = 0.0;
            ugr = 0.0;
            ugp = 0.0;
            ugp2 = 0.0;
            ugr_exp = 0.0;
            dgi_mod = 0.0;
            cgi = 0.0;
            dgr = 0.0;
            vcp = 100.0;
        }
    }
    if dgp <= 0.2 {
        eprintln!(
            "Notice: Low brightness scene. dgp below 0.2! dgp might underestimate glare sources"
        );
    }
    if e_v < 380.0 {
        eprintln!("Notice: Low brightness scene. Vertical illuminance less than 380 lux! dgp might underestimate glare sources");
    }
    let ext_dgp = |dgp_in: f64| -> f64 {
        let mut d = dgp_in;
        if e_vl_ext < 1000.0 && opts.lowlight {
            d *= metrics::low_light_factor(e_vl_ext);
        }
        d
    };
    let mut dgp_ext = 0.0;
    if output != 0 {
        dgp_ext = metrics::dgp(post, e_vl_ext, g.any_source, k);
        dgp = ext_dgp(dgp_ext);
        if g.calcfast == 2 {
            let lb = (e_vl_ext - opts.dir_ill) / PI_EG;
            let u = metrics::ugr(post, lb);
            let _ = writeln!(out, "{} {} ", fmt_f(dgp, 6), fmt_f(u as f64, 6));
        } else {
            let _ = writeln!(out, "{}", fmt_f(dgp, 6));
        }
    } else if opts.detail {
        if opts.ext_vill.is_some() {
            dgp_ext = metrics::dgp(post, e_vl_ext, g.any_source, k);
            dgp = ext_dgp(dgp_ext);
        }
        let vals = [
            dgp,
            avlum,
            e_v,
            lum_backg,
            g.e_v_dir,
            dgi as f64,
            ugr as f64,
            vcp as f64,
            cgi as f64,
            bg.lum_sources,
            bg.omega_sources,
            lveil as f64,
            lveil_cie_sum,
            dgr as f64,
            ugp as f64,
            ugr_exp as f64,
            dgi_mod as f64,
            sums.lum_pos_mean,
            sums.lum_pos2_mean / sums.sang,
            sums.s_nopos.median(),
            sums.s_pos.median(),
            sums.s_pos2.median(),
            ugp2 as f64,
        ];
        let _ = writeln!(
            out,
            "dgp,av_lum,E_v,lum_backg,E_v_dir,dgi,ugr,vcp,cgi,lum_sources,omega_sources,Lveil,Lveil_cie,dgr,ugp,ugr_exp,dgi_mod,av_lum_pos,av_lum_pos2,med_lum,med_lum_pos,med_lum_pos2,ugp2: {}",
            fmt_values(&vals, "")
        );
    } else if opts.detail2 {
        let vals = [
            dgp,
            dgi as f64,
            ugr as f64,
            vcp as f64,
            cgi as f64,
            dgp_ext,
            e_v,
            sums.abs_max,
            lveil as f64,
        ];
        let _ = writeln!(
            out,
            "dgp,dgi,ugr,vcp,cgi,dgp_ext,Ev_calc,abs_max,Lveil: {}",
            fmt_values(&vals, " ")
        );
    } else {
        if opts.ext_vill.is_some() {
            dgp_ext = metrics::dgp(post, e_vl_ext, g.any_source, k);
            dgp = ext_dgp(dgp_ext);
        }
        let vals = [
            dgp,
            dgi as f64,
            ugr as f64,
            vcp as f64,
            cgi as f64,
            lveil as f64,
        ];
        let _ = writeln!(
            out,
            "dgp,dgi,ugr,vcp,cgi,Lveil: {}",
            fmt_values(&vals, "  ")
        );
    }
}

/// evalglare `get_task_lum`: mean luminance within the task angle around (x, y); -T paints
/// the task area blue in the checkfile. Like evalglare it sums over every pixel of the
/// picture, invalid ones included (their luminance is 0 by then).
fn task_luminance(f: &mut Frame, x: usize, y: usize, r: f64, colour: bool) -> f32 {
    let thr = cos_threshold(r as f32 as f64);
    let d0 = f.dir[f.idx(x, y)];
    let mut av = 0.0;
    let mut om = 0.0;
    for iy in 0..f.ny {
        for ix in 0..f.nx {
            let i = f.idx(ix, iy);
            if within(dot(&d0, &f.dir[i]), thr) {
                let l = f.lum(i);
                av += f.omega[i] * l;
                om += f.omega[i];
                if colour {
                    f.color[i] = [0.0, 0.0, (l / WHTEFFICACY / CIE_BF) as f32];
                }
            }
        }
    }
    (av / om) as f32
}

/// evalglare's smoothing (`add_secondary_gs` over all sources): a pixel not in a source
/// joins source i when i's primary pixels cover more than 20 % of the solid angle of the
/// pixel disc of radius `r` around it. A pixel can join several sources in turn (as in
/// evalglare); only sources whose primary pixels come near the disc can qualify.
fn smooth(f: &mut Frame, r: f32, i_max: i32) {
    let (nx, ny) = (f.nx, f.ny);
    let n_src = (i_max + 1) as usize;
    // Bounding boxes of each source's primary pixels (they do not change while smoothing).
    let mut bbox = vec![(usize::MAX, usize::MAX, 0usize, 0usize); n_src];
    for x in 0..nx {
        for y in 0..ny {
            let i = f.idx(x, y);
            if f.pgs[i] == 1 {
                let g = f.gsn[i];
                if g > 0 && (g as usize) < n_src {
                    let b = &mut bbox[g as usize];
                    b.0 = b.0.min(x);
                    b.1 = b.1.min(y);
                    b.2 = b.2.max(x);
                    b.3 = b.3.max(y);
                }
            }
        }
    }
    let rf = r as f64;
    for x in 0..nx {
        for y in 0..ny {
            let i = f.idx(x, y);
            if !(f.usable(i) && f.gsn[i] == 0) {
                continue;
            }
            // evalglare's window: int truncation of x -/+ r, clipped (the upper clip to
            // size-2 is evalglare's).
            let mut x_min = (x as f32 - r) as i64;
            if x_min < 0 {
                x_min = 0;
            }
            let mut x_max = (x as f32 + r) as i64;
            if x_max > nx as i64 - 1 {
                x_max = nx as i64 - 2;
            }
            let mut y_min = (y as f32 - r) as i64;
            if y_min < 0 {
                y_min = 0;
            }
            let mut y_max = (y as f32 + r) as i64;
            if y_max > ny as i64 - 1 {
                y_max = ny as i64 - 2;
            }
            for g in 1..=i_max {
                let s = g as usize;
                if f.src[s].npix <= 0.0 {
                    continue;
                }
                let b = bbox[s];
                if b.0 == usize::MAX
                    || (b.2 as i64) < x_min
                    || (b.0 as i64) > x_max
                    || (b.3 as i64) < y_min
                    || (b.1 as i64) > y_max
                {
                    continue;
                }
                let mut omega_gs = 0.0;
                let mut omega_total = 0.0;
                for ix in x_min..=x_max {
                    for iy in y_min..=y_max {
                        let ddx = x as i64 - ix;
                        let ddy = y as i64 - iy;
                        let ra = ((ddx * ddx + ddy * ddy) as f64).sqrt();
                        if ra <= rf {
                            let j = ix as usize * ny + iy as usize;
                            let om = f.omega[j];
                            omega_total += om;
                            if f.gsn[j] == g && f.pgs[j] == 1 {
                                omega_gs += om;
                            }
                        }
                    }
                }
                if omega_gs / omega_total > 0.2 {
                    f.add_pixel(x, y, g);
                }
            }
        }
    }
}

/// A zone pixel of source `act_gsn` moves to the source's zone-`zone` part (created on
/// first use), and its direct illuminance with it. evalglare credits the illuminance to the
/// newest source number rather than to the zone part; reproduced on purpose.
fn zone_split(f: &mut Frame, x: usize, y: usize, act_gsn: i32, zone: u8, igs: &mut i32) {
    let a = act_gsn as usize;
    let part = if zone == 1 {
        f.src[a].z1_gsn
    } else {
        f.src[a].z2_gsn
    };
    if part == 0.0 {
        *igs = f.new_source();
        let tag = if zone == 1 { -1.0 } else { -2.0 };
        if zone == 1 {
            f.src[a].z1_gsn = *igs as f64;
        } else {
            f.src[a].z2_gsn = *igs as f64;
        }
        f.src[*igs as usize].z1_gsn = tag;
        f.src[*igs as usize].z2_gsn = tag;
    }
    let split = if zone == 1 {
        f.src[a].z1_gsn
    } else {
        f.src[a].z2_gsn
    } as i32;
    f.split_pixel(x, y, split);
    let i = f.idx(x, y);
    let d_e = dot(&f.view.vdir, &f.dir[i]) * f.omega[i] * f.lum(i);
    f.src[a].eglare -= d_e;
    f.src[*igs as usize].eglare += d_e;
}

/// evalglare 3.0's patch mode (-z): sources are fixed patches of an angular fisheye in a
/// staggered grid; each pixel above the threshold joins the nearer of two candidate patches.
fn first_scan_patches(
    f: &mut Frame,
    patch_angle: f64,
    lum_source: f64,
    igs: &mut i32,
    lum_total_max: &mut f64,
) {
    let (nx, ny) = (f.nx, f.ny);
    let angle_v = f.view.vert;
    let angle_h = f.view.horiz;
    let pdx = (nx as f64 / angle_h * patch_angle).floor() as i64;
    let pdy = (ny as f64 / angle_v * patch_angle).floor() as i64;
    // A patch angle far below a pixel would make more patches than pixels (3.06 allocates
    // them all); each side of the grid is capped at the picture's larger side.
    let cap = nx.max(ny) as f64 + 1.0;
    let nx_patch = (angle_v / patch_angle).floor().min(cap) as i64 + 1;
    let ny_patch = (angle_h / patch_angle).floor().min(cap) as i64 + 1;
    let y_offset = (pdy as f64 / 2.0).floor() as i64;
    let x_offset = (pdx as f64 / 2.0).floor() as i64;
    let mut ix_offset = 0;
    for iy in 1..=ny_patch {
        for ix in 1..=nx_patch {
            *igs = f.new_source();
            let s = &mut f.src[*igs as usize];
            s.lum_min = f64::INFINITY;
            s.dx_max = (x_offset + ix_offset * x_offset + (ix - 1) * pdx) as f64;
            s.dy_max = (y_offset + (iy - 1) * pdy) as f64;
        }
        ix_offset += 1;
        if ix_offset == 2 {
            ix_offset = 0;
        }
    }
    if pdx <= 0 || pdy <= 0 {
        return;
    }
    for y in 0..ny {
        for x in 0..nx {
            let i = f.idx(x, y);
            if !f.usable(i) {
                continue;
            }
            let act_lum = f.lum(i);
            if act_lum <= lum_source {
                continue;
            }
            if act_lum > *lum_total_max {
                *lum_total_max = act_lum;
            }
            let y_lines = y as i64 / pdy;
            // The reference (a fast-math build) divides by the patch width as a multiplication
            // by its reciprocal; at exact multiples that decides the patch column.
            let mut xxx = x as f64 * (1.0 / pdx as f64) - 0.5 * (y_lines % 2) as f64;
            if xxx < 0.0 {
                xxx = 0.0;
            }
            let i1 = y_lines * nx_patch + xxx.floor() as i64 + 1;
            let add = if y_lines % 2 == 1 { 1 } else { 0 };
            let get = |k: i64| -> (f64, f64) {
                if k >= 0 && (k as usize) < f.src.len() {
                    (f.src[k as usize].dx_max, f.src[k as usize].dy_max)
                } else {
                    (0.0, 0.0)
                }
            };
            let (dx1, dy1) = get(i1);
            let i2 = if y as f64 > dy1 {
                if x as f64 > dx1 {
                    i1 + nx_patch + add
                } else {
                    i1 + nx_patch - 1 + add
                }
            } else if x as f64 > dx1 {
                i1 - nx_patch + add
            } else {
                i1 - nx_patch - 1 + add
            };
            let actual = if i2 > *igs as i64 || i2 < 1 {
                i1
            } else {
                let (dx2, dy2) = get(i2);
                let (xf, yf) = (x as f64, y as f64);
                if (xf - dx1) * (xf - dx1) + (yf - dy1) * (yf - dy1)
                    < (xf - dx2) * (xf - dx2) + (yf - dy2) * (yf - dy2)
                {
                    i1
                } else {
                    i2
                }
            };
            if actual < 1 || actual as usize >= f.src.len() {
                continue;
            }
            f.gsn[i] = actual as i32;
            f.pgs[i] = 1;
            f.add_pixel(x, y, actual as i32);
        }
    }
}
