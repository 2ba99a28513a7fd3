//! Glare-source detection: the first scan over the threshold (or the -z patches), merging
//! within the search radius, smoothing (-s), peak extraction (-y/-Y), zone splits, and the
//! sources' direct illuminance.

use super::*;

/// The first scan: pixels over the threshold become primary source pixels, joining the
/// source of a near pixel found before them or starting a new one (patches in -z mode).
/// Returns the highest source luminance.
pub(super) fn first_scan(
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
pub(super) fn merge_sources(f: &mut Frame, near_thr: f64, igs: i32) {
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

/// A new source for split-off peak pixels (evalglare starts its minimum at 1e14).
fn new_split_source(f: &mut Frame, igs: &mut i32) -> i32 {
    *igs = f.new_source();
    f.src[*igs as usize].lum_min = 99999999999999.999;
    *igs
}

/// Peak extraction (-y, -Y): the pixels of each source over the limit split off into new
/// sources of their own, merged among themselves within half the search radius.
pub(super) fn extract_peaks(
    f: &mut Frame,
    opts: &Options,
    i_max: i32,
    igs: &mut i32,
    near_thr: f64,
) {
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
                            i_split = new_split_source(f, igs);
                        } else {
                            i_split = f.find_split(x, y, split_thr, split_start, *igs);
                        }
                        if i_split == 0 {
                            i_split = new_split_source(f, igs);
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
pub(super) fn direct_illuminance(f: &mut Frame, opts: &Options) -> f64 {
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

/// evalglare's smoothing window along one axis: int truncation of c -/+ r, clipped (the
/// upper clip to size - 2 is evalglare's).
fn smoothing_window(c: usize, r: f32, size: usize) -> (i64, i64) {
    let mut lo = (c as f32 - r) as i64;
    if lo < 0 {
        lo = 0;
    }
    let mut hi = (c as f32 + r) as i64;
    if hi > size as i64 - 1 {
        hi = size as i64 - 2;
    }
    (lo, hi)
}

/// evalglare's smoothing (`add_secondary_gs` over all sources): a pixel not in a source
/// joins source i when i's primary pixels cover more than 20 % of the solid angle of the
/// pixel disc of radius `r` around it. A pixel can join several sources in turn (as in
/// evalglare); only sources whose primary pixels come near the disc can qualify.
pub(super) fn smooth(f: &mut Frame, r: f32, i_max: i32) {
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
            let (x_min, x_max) = smoothing_window(x, r, nx);
            let (y_min, y_max) = smoothing_window(y, r, ny);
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
pub(super) fn zone_split(f: &mut Frame, x: usize, y: usize, act_gsn: i32, zone: u8, igs: &mut i32) {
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
pub(super) fn first_scan_patches(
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
