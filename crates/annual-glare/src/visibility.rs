//! Visibility of the reflector groups from other viewpoints (the paper's Figure 7): for the
//! view point, the landing paths of the study file (runway threshold, heading, glide slope,
//! a point every 100 ft of descent) and a file of points, the solid angle of each group's
//! front faces and back faces seen from each point, per variant; as CSV and a PNG chart.
//!
//! From each point a perspective view is aimed at the groups' bounding box, just wide
//! enough to hold it, and traced once at [`RES`] x [`RES`]: a pixel counts for the group of
//! the surface its primary ray hits, on the front when the ray meets the surface's front
//! (Radiance's rod > 0).

use crate::groups::NONE;
use crate::products::Context;
use crate::study::StudyError;
use crate::studyfile::glob_match;
use glam::DVec3;
use std::fmt::Write;

/// Resolution of each visibility view.
pub const RES: usize = 256;
const FT: f64 = 0.3048;

/// A named viewpoint; `path` and `height_ft` for landing-path points.
#[derive(Debug, Clone)]
pub struct Viewpoint {
    pub name: String,
    pub path: Option<String>,
    pub height_ft: f64,
    pub position: DVec3,
}

/// Points of a landing path: every 100 ft from 100 ft to `top_ft`, on the glide slope
/// toward the threshold along the landing heading (degrees from north, clockwise).
pub fn landing_path(
    name: &str,
    threshold: DVec3,
    heading: f64,
    glide: f64,
    top_ft: f64,
) -> Vec<Viewpoint> {
    let h = heading.to_radians();
    let along = DVec3::new(h.sin(), h.cos(), 0.0);
    let mut out = Vec::new();
    let mut ft = 100.0;
    while ft <= top_ft + 1e-9 {
        let z = ft * FT;
        let back = z / glide.to_radians().tan();
        out.push(Viewpoint {
            name: format!("path {name} {ft:.0} ft"),
            path: Some(name.to_string()),
            height_ft: ft,
            position: threshold - along * back + DVec3::new(0.0, 0.0, z),
        });
        ft += 100.0;
    }
    out
}

/// Read a file of points: `name x y z` per line, `#` comments.
pub fn read_points(path: &std::path::Path) -> Result<Vec<Viewpoint>, String> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: {e}"))?;
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let l = line.split('#').next().unwrap_or("").trim();
        if l.is_empty() {
            continue;
        }
        let w: Vec<&str> = l.split_whitespace().collect();
        let xyz: Vec<f64> = w.iter().skip(1).filter_map(|s| s.parse().ok()).collect();
        if w.len() != 4 || xyz.len() != 3 || xyz.iter().any(|v| !v.is_finite()) {
            return Err(format!("{file}:{}: expected 'name x y z'", n + 1));
        }
        out.push(Viewpoint {
            name: w[0].to_string(),
            path: None,
            height_ft: xyz[2] / FT,
            position: DVec3::new(xyz[0], xyz[1], xyz[2]),
        });
    }
    Ok(out)
}

/// Solid angle (sr) of each group's front and back faces seen from `p`, in one variant.
pub fn visible_from(
    ren: &rtrace_rs::renderer::Renderer,
    object_group: &[u16],
    ngroups: usize,
    bbox: (DVec3, DVec3),
    p: DVec3,
) -> Vec<(f64, f64)> {
    let mut out = vec![(0.0, 0.0); ngroups];
    let centre = (bbox.0 + bbox.1) * 0.5;
    let dir = centre - p;
    if dir.length() < 1e-6 {
        return out;
    }
    let d = dir.normalize();
    // the widest angle to a corner of the box, plus a margin
    let mut half = 0.0f64;
    for k in 0..8 {
        let c = DVec3::new(
            if k & 1 == 0 { bbox.0.x } else { bbox.1.x },
            if k & 2 == 0 { bbox.0.y } else { bbox.1.y },
            if k & 4 == 0 { bbox.0.z } else { bbox.1.z },
        );
        let v = (c - p).normalize();
        half = half.max(v.dot(d).clamp(-1.0, 1.0).acos());
    }
    let fov = (2.0 * half.to_degrees() * 1.05 + 0.2).min(170.0);
    let mut view = rad_picture::View {
        vtype: rad_picture::view::ViewType::Perspective,
        vp: p,
        vd: d,
        vu: if d.z.abs() > 0.999 {
            DVec3::Y
        } else {
            DVec3::Z
        },
        horiz: fov,
        vert: fov,
        ..rad_picture::View::default()
    };
    if view.setup().is_err() {
        return out;
    }
    let rec = rtrace_rs::annual::trace_view(ren, &view, RES, RES, 1);
    for (i, r) in rec.records.iter().enumerate() {
        if r.obj >= u32::MAX - 1 {
            continue;
        }
        let g = object_group.get(r.obj as usize).copied().unwrap_or(NONE);
        if g == NONE {
            continue;
        }
        let o = rec.solid_angle[i];
        if r.rod > 0.0 {
            out[g as usize].0 += o;
        } else {
            out[g as usize].1 += o;
        }
    }
    out
}

/// One row of the result.
#[derive(Debug, Clone)]
pub struct VisRow {
    pub variant: String,
    pub point: Viewpoint,
    /// (front, back) sr per group.
    pub per_group: Vec<(f64, f64)>,
}

impl VisRow {
    pub fn front(&self) -> f64 {
        self.per_group.iter().map(|g| g.0).sum()
    }
    pub fn back(&self) -> f64 {
        self.per_group.iter().map(|g| g.1).sum()
    }
}

/// The visibility study of a study file (nothing without groups or viewpoints): writes
/// visibility.csv and NAME_visibility.png; returns the rows.
pub fn run_all(ctx: &Context) -> Result<Vec<VisRow>, StudyError> {
    let Some(file) = ctx.file else {
        return Ok(Vec::new());
    };
    let specs = &file.file.groups;
    if specs.is_empty() {
        return Ok(Vec::new());
    }
    let mut points = vec![Viewpoint {
        name: "view point".into(),
        path: None,
        height_ft: ctx.study.config.view.vp.z / FT,
        position: ctx.study.config.view.vp,
    }];
    for lp in &file.file.landing_paths {
        points.extend(landing_path(
            &lp.name,
            DVec3::from_array(lp.threshold),
            lp.heading,
            lp.glide_slope,
            lp.top_ft,
        ));
    }
    if let Some(vf) = &file.viewpoints {
        points.extend(read_points(vf).map_err(StudyError::Scene)?);
    }
    let mut rows = Vec::new();
    for v in &ctx.study.variants {
        let scene = &v.renderer.scene;
        let object_group = crate::groups::object_groups(scene, specs);
        // the groups' bounding box from the polygons of the scene files
        let prims = rtrace_rs::scene_input::load_files(&v.files)
            .map_err(|e| StudyError::Scene(e.to_string()))?;
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for p in &prims {
            let grouped = specs.iter().any(|g| match (&g.pattern, &g.modifier) {
                (Some(pat), _) => glob_match(pat, &p.name),
                (None, Some(m)) => &p.modifier == m,
                _ => false,
            });
            if grouped && p.kind == "polygon" {
                for c in p.rargs.chunks_exact(3) {
                    let q = DVec3::new(c[0], c[1], c[2]);
                    lo = lo.min(q);
                    hi = hi.max(q);
                }
            }
        }
        if !lo.is_finite() {
            continue;
        }
        for pt in &points {
            let per_group = visible_from(
                &v.renderer,
                &object_group,
                specs.len(),
                (lo, hi),
                pt.position,
            );
            rows.push(VisRow {
                variant: v.name.clone(),
                point: pt.clone(),
                per_group,
            });
        }
    }
    let mut csv = String::from("variant,viewpoint,path,height_ft,x,y,z,group,front_sr,back_sr\n");
    for r in &rows {
        let mut line = |g: &str, f: f64, b: f64| {
            let _ = writeln!(
                csv,
                "{},{},{},{:.0},{:.2},{:.2},{:.2},{g},{f:e},{b:e}",
                r.variant,
                r.point.name,
                r.point.path.as_deref().unwrap_or(""),
                r.point.height_ft,
                r.point.position.x,
                r.point.position.y,
                r.point.position.z
            );
        };
        for (g, spec) in specs.iter().enumerate() {
            line(&spec.name, r.per_group[g].0, r.per_group[g].1);
        }
        line("all", r.front(), r.back());
    }
    crate::output::write_text(&ctx.outdir.join("visibility.csv"), &csv)?;
    for v in &ctx.study.variants {
        let mine: Vec<&VisRow> = rows.iter().filter(|r| r.variant == v.name).collect();
        if mine.is_empty() {
            continue;
        }
        chart(&v.name, &mine)
            .save(&ctx.outdir.join(format!("{}_visibility.png", v.name)))
            .map_err(|e| StudyError::Write {
                file: format!("{}_visibility.png", v.name),
                what: e,
            })?;
    }
    Ok(rows)
}

/// Front-face solid angle against height on each landing path (log scale), the view
/// point's as a dashed line.
fn chart(variant: &str, rows: &[&VisRow]) -> crate::plot::Canvas {
    use crate::plot::Align;
    let (pw, ph, left, top) = (520i64, 340i64, 80i64, 50i64);
    let mut c = crate::plot::Canvas::new((left + pw + 150) as u32, (top + ph + 70) as u32);
    let (ylo, yhi) = (-7i32, 0i32);
    let top_ft = rows
        .iter()
        .map(|r| r.point.height_ft)
        .filter(|_| true)
        .fold(100.0f64, f64::max)
        .min(1000.0);
    let to_y = |sr: f64| {
        let l = sr.max(1e-12).log10().clamp(f64::from(ylo), f64::from(yhi));
        top + ph - ((l - f64::from(ylo)) / f64::from(yhi - ylo) * ph as f64) as i64
    };
    let to_x = |ft: f64| left + (ft / top_ft * pw as f64) as i64;
    c.frame(left, top, pw, ph);
    for d in ylo..=yhi {
        let y = to_y(10f64.powi(d));
        c.rect(left - 6, y, 6, 1, [0, 0, 0]);
        c.text(&format!("1e{d}"), left - 9, y - 6, 13, Align::Right);
    }
    let mut ft = 0.0;
    while ft <= top_ft {
        let x = to_x(ft);
        c.rect(x, top + ph, 1, 6, [0, 0, 0]);
        c.text(&format!("{ft:.0}"), x, top + ph + 9, 13, Align::Centre);
        ft += 200.0;
    }
    c.text(
        "height above threshold (ft)",
        left + pw / 2,
        top + ph + 30,
        15,
        Align::Centre,
    );
    c.text("front-face solid angle (sr)", 8, top - 22, 15, Align::Left);
    c.text(
        &format!("{variant}: reflectors visible from the landing paths"),
        left,
        6,
        17,
        Align::Left,
    );
    let colours = [
        [200, 40, 40],
        [40, 120, 200],
        [40, 160, 60],
        [180, 120, 20],
        [120, 60, 160],
    ];
    if let Some(vp) = rows.iter().find(|r| r.point.path.is_none()) {
        let y = to_y(vp.front());
        let mut x = left;
        while x < left + pw {
            c.rect(x, y, 6, 1, [0, 0, 0]);
            x += 10;
        }
        c.text(
            &format!("view point {:.2e} sr", vp.front()),
            left + pw - 8,
            y - 18,
            13,
            Align::Right,
        );
    }
    let mut paths: Vec<&str> = rows
        .iter()
        .filter_map(|r| r.point.path.as_deref())
        .collect();
    paths.dedup();
    for (k, p) in paths.iter().enumerate() {
        let col = colours[k % colours.len()];
        let pts: Vec<(i64, i64)> = rows
            .iter()
            .filter(|r| r.point.path.as_deref() == Some(p))
            .map(|r| (to_x(r.point.height_ft), to_y(r.front())))
            .collect();
        for w in pts.windows(2) {
            let n = (w[1].0 - w[0].0).abs().max((w[1].1 - w[0].1).abs()).max(1);
            for i in 0..=n {
                let x = w[0].0 + (w[1].0 - w[0].0) * i / n;
                let y = w[0].1 + (w[1].1 - w[0].1) * i / n;
                c.rect(x, y, 2, 2, col);
            }
        }
        for &(x, y) in &pts {
            c.rect(x - 2, y - 2, 5, 5, col);
        }
        c.rect(left + pw + 8, top + 40 + 20 * k as i64, 14, 3, col);
        c.text(
            &format!("path {p}"),
            left + pw + 26,
            top + 34 + 20 * k as i64,
            13,
            Align::Left,
        );
    }
    c
}
