//! What a run prints after the detection: band (-B), masking (-A) and zone (-l/-L)
//! statistics, the background terms, the -z 3 coefficients, the -d source table and the
//! glare-index lines.

use super::detect::zone_split;
use super::*;

pub(super) struct ZoneStats {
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

    /// Count pixel `i` of luminance `lum` in the zone.
    fn add(&mut self, f: &Frame, i: usize, lum: f64) {
        self.n += 1;
        self.samples.add(lum);
        self.omega += f.omega[i];
        self.lum_av += f.omega[i] * lum;
        self.e += dot(&f.view.vdir, &f.dir[i]) * f.omega[i] * lum;
    }
}

/// -B: luminance statistics of the horizontal band of the given angle around the middle
/// row (painted green in the checkfile).
pub(super) fn band_luminance(f: &mut Frame, band_angle: f64, out: &mut String) {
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
pub(super) fn background(f: &Frame, opts: &Options, sums: &Sums, lum_backg_cos: f64) -> Background {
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
pub(super) fn masking(run: &mut Run, m: &Input, sums: &Sums, lum_task: f32) {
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
pub(super) fn zones(run: &mut Run, igs: &mut i32) {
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
                z1.add(f, i, lum_actual);
                set_glare_colour(&mut f.color[i], 1, Some([0.66, 0.01, 0.33]));
                if act_gsn > 0 {
                    zone_split(f, x, y, act_gsn, 1, igs);
                }
            }
            // evalglare tests "r > angle_z1 && r <= angle_z2"; a NaN angle fails both.
            let r_gt_z1 = !in1 && d <= 1.0;
            if r_gt_z1 && within(d, thr2) {
                z2.add(f, i, lum_actual);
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
pub(super) fn fmt_values(vals: &[f64], tail: &str) -> String {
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
pub(super) fn patch_coefficients(f: &Frame, opts: &Options, out: &mut String) {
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
pub(super) fn source_table(f: &Frame, opts: &Options, g: &Glare, out: &mut String) -> f64 {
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
pub(super) fn glare_indices(
    opts: &Options,
    g: &mut Glare,
    output: u8,
    lveil_cie_sum: f64,
    out: &mut String,
) {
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
