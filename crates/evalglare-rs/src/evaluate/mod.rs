//! One evalglare run: glare-source detection (threshold, first scan, merging, smoothing,
//! peak extraction, zones), the statistics and the glare indices, printed in evalglare 3.06's
//! output format, in its order of operations. [`evaluate`] runs the steps in that order;
//! `picture` holds the modes that change the picture instead (-g/-G, -p, -I), `sums` the
//! first pass over the pixels, `detect` the source detection, `report` what is printed.

use crate::frame::{luminance, Frame, CIE_BF, CIE_GF, CIE_RF, WHTEFFICACY};
use crate::geometry::{cos_threshold, dot, EvalView, ViewKind};
use crate::metrics::{self, counted_sources, posindex_at, Counted};
use crate::options::{ImageCorrection, Options};
use crate::stats::Samples;
use rad_cli::cfmt::fmt_f;
use rayon::prelude::*;
use std::fmt::{self, Write as _};

mod detect;
mod picture;
mod report;
mod sums;

use detect::{direct_illuminance, extract_peaks, first_scan, merge_sources, smooth};
use picture::{cut_view, fill_from_above, posindex_picture};
use report::{
    background, band_luminance, glare_indices, masking, patch_coefficients, source_table, zones,
};
use sums::{black_corners_stop, correct_picture, external_sums, picture_sums, task_and_threshold};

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
