//! The `image` front end's input: a measured and a simulated picture of the same size
//! and view, per pixel their luminances and the candidates the view gives (normalised
//! image radius, angle from the view centre, azimuth in the image), the luminance level,
//! and any auxiliary pictures (their first channel, e.g. an incidence angle written by
//! rtrace).

use std::path::Path;

use rad_picture::{luminance, Picture, View};
use thiserror::Error;

use crate::engine::{Candidate, Dataset};
use crate::forms::{units_of, Units};

#[derive(Debug, Error)]
pub enum ImageError {
    #[error("{0}")]
    Picture(#[from] rad_picture::PictureError),
    #[error("{file} is {w}x{h} but {first} is {fw}x{fh}: the pictures must have the same size")]
    Size {
        file: String,
        w: usize,
        h: usize,
        first: String,
        fw: usize,
        fh: usize,
    },
    #[error("{file}: its view ({view}) differs from {first}'s ({first_view})")]
    View {
        file: String,
        view: String,
        first: String,
        first_view: String,
    },
    #[error("{file}: bad view: {what}")]
    BadView { file: String, what: String },
    #[error("{file}: the mask selects no pixel")]
    EmptyMask { file: String },
}

fn same_view(a: &View, b: &View) -> bool {
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-6 * (1.0 + x.abs());
    a.vtype == b.vtype
        && close(a.horiz, b.horiz)
        && close(a.vert, b.vert)
        && close(a.hoff, b.hoff)
        && close(a.voff, b.voff)
        && (a.vd.normalize() - b.vd.normalize()).length() < 1e-6
}

/// Pixel luminance in cd/m2 (the stored value divided by the header's exposure).
fn luminances(p: &Picture) -> Vec<f64> {
    let e = if p.header.exposure > 0.0 {
        p.header.exposure
    } else {
        1.0
    };
    p.pixels.iter().map(|&c| luminance(c) / e).collect()
}

/// Build the per-pixel dataset from pictures already read (names for messages).
pub fn image_dataset(
    measured: (&Picture, &str),
    simulated: (&Picture, &str),
    aux: &[(&Picture, &str)],
    mask: Option<(&Picture, &str)>,
) -> Result<Dataset, ImageError> {
    let (m, mname) = measured;
    let (w, h) = (m.width, m.height);
    let others = std::iter::once(simulated)
        .chain(aux.iter().copied())
        .chain(mask);
    for (p, name) in others.clone() {
        if p.width != w || p.height != h {
            return Err(ImageError::Size {
                file: name.to_string(),
                w: p.width,
                h: p.height,
                first: mname.to_string(),
                fw: w,
                fh: h,
            });
        }
    }
    let mut view = m.header.view.clone();
    if let Some(v) = view.as_mut() {
        v.setup().map_err(|e| ImageError::BadView {
            file: mname.to_string(),
            what: e.to_string(),
        })?;
    }
    if let Some(first) = &m.header.view {
        for (p, name) in std::iter::once(simulated).chain(aux.iter().copied()) {
            if let Some(v) = &p.header.view {
                if !same_view(first, v) {
                    return Err(ImageError::View {
                        file: name.to_string(),
                        view: v.to_options(),
                        first: mname.to_string(),
                        first_view: first.to_options(),
                    });
                }
            }
        }
    }
    let selected: Vec<bool> = match mask {
        Some((p, name)) => {
            let s: Vec<bool> = p
                .pixels
                .iter()
                .map(|c| c.iter().any(|&v| v > 0.0))
                .collect();
            if !s.iter().any(|&b| b) {
                return Err(ImageError::EmptyMask {
                    file: name.to_string(),
                });
            }
            s
        }
        None => vec![true; w * h],
    };
    let (lm, ls) = (luminances(m), luminances(simulated.0));
    let mut data = Dataset::default();
    let names = ["image_radius", "view_angle", "image_azimuth", "luminance"];
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len() + aux.len()];
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            if !selected[i] || lm[i] <= 0.0 || ls[i] <= 0.0 {
                continue;
            }
            let (u, v) = (
                (x as f64 + 0.5) / w as f64,
                1.0 - (y as f64 + 0.5) / h as f64,
            );
            let angle = match &view {
                Some(view) => match view.ray(u, v) {
                    Some((_, dir)) => dir
                        .dot(view.vd.normalize())
                        .clamp(-1.0, 1.0)
                        .acos()
                        .to_degrees(),
                    None => continue, // outside a fisheye's circle
                },
                None => f64::NAN,
            };
            let (dx, dy) = (2.0 * u - 1.0, 2.0 * v - 1.0);
            data.observed.push(lm[i]);
            data.predicted.push(ls[i]);
            columns[0].push((dx * dx + dy * dy).sqrt());
            columns[1].push(angle);
            columns[2].push(dy.atan2(dx).to_degrees().rem_euclid(360.0));
            columns[3].push(ls[i]);
            for (k, (p, _)) in aux.iter().enumerate() {
                columns[4 + k].push(f64::from(p.pixels[i][0]));
            }
        }
    }
    let mut columns = columns.into_iter();
    for name in names {
        let values = columns.next().unwrap_or_default();
        if name == "view_angle" && view.is_none() {
            continue;
        }
        let units = match name {
            "view_angle" => Units::Degrees,
            "image_radius" => Units::Radius,
            _ => Units::Plain,
        };
        data.candidates.push(Candidate {
            name: name.to_string(),
            values,
            units,
        });
    }
    for ((_, name), values) in aux.iter().zip(columns) {
        let file = Path::new(name)
            .file_name()
            .map_or(name.to_string(), |f| f.to_string_lossy().into_owned());
        data.candidates.push(Candidate {
            units: units_of(&file, &values),
            name: file,
            values,
        });
    }
    Ok(data)
}

/// [`image_dataset`] from files.
pub fn read_image_dataset(
    measured: &Path,
    simulated: &Path,
    aux: &[std::path::PathBuf],
    mask: Option<&Path>,
) -> Result<Dataset, ImageError> {
    let read = |p: &Path| -> Result<(Picture, String), ImageError> {
        Ok((Picture::read(p)?, p.display().to_string()))
    };
    let m = read(measured)?;
    let s = read(simulated)?;
    let a: Vec<(Picture, String)> = aux.iter().map(|p| read(p)).collect::<Result<_, _>>()?;
    let k = mask.map(read).transpose()?;
    let aux_refs: Vec<(&Picture, &str)> = a.iter().map(|(p, n)| (p, n.as_str())).collect();
    image_dataset(
        (&m.0, &m.1),
        (&s.0, &s.1),
        &aux_refs,
        k.as_ref().map(|(p, n)| (p, n.as_str())),
    )
}
