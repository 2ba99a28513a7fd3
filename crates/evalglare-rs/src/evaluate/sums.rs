//! evalglare's first pass over the picture: the sums of solid angle, illuminance and
//! luminance, the -C/-M/-N/-O corrections, the perspective-on-fisheye check, and the task
//! luminance and source threshold that follow from the sums.

use super::*;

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
pub(super) fn external_sums(e_vl_ext: f64) -> Sums {
    Sums {
        sang: 2.0 * 3.14159265359,
        e_v: e_vl_ext,
        ..Sums::zero()
    }
}

/// evalglare's first loop over the picture: solid angle, vertical illuminance, mean and
/// maximum luminance, the -d position-weighted means and median samples, with -I (fill
/// above), -C (clip) and the -N/-M pixels' share applied as it goes.
pub(super) fn picture_sums(f: &mut Frame, opts: &Options) -> (Sums, Contribution, [f64; 2]) {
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
pub(super) fn black_corners_stop(
    f: &Frame,
    corners: [f64; 2],
    force: bool,
    out: &mut String,
) -> bool {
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
pub(super) fn correct_picture(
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
pub(super) fn task_and_threshold(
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

/// evalglare `get_task_lum`: mean luminance within the task angle around (x, y); -T paints
/// the task area blue in the checkfile. Like evalglare it sums over every pixel of the
/// picture, invalid ones included (their luminance is 0 by then).
pub(super) fn task_luminance(f: &mut Frame, x: usize, y: usize, r: f64, colour: bool) -> f32 {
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
