//! falsecolor's legend as the script builds it: the colour scale (pcomb on a
//! legwidth x vlegheight picture), the units and value labels (psign, helvet.fnt),
//! composed by pcompos; and the `-palettes` sampler.

use crate::colr::{setcolr, Colr, ColrImage, BLACK};
use crate::compose::{canvas_size, compose, Layer};
use crate::font::{psign, Font, SignStyle};
use crate::mapping::{MapParams, Neighbourhood};
use crate::numfmt::truncate_decimals;
use crate::options::Options;
use crate::palette::{self, clip, Channel, Palette};
use crate::{FalsecolorError, Mapper};
use rad_cli::cfmt::perl_number;
use rad_cli::cnum::{atof, atoi};

/// The numbers the legend is drawn from.
pub(crate) struct LegendScale<'a> {
    /// The top of the scale as the script holds it (for the label numbers).
    pub(crate) scale: f64,
    /// The same as pasted into pc0.cal.
    pub(crate) scale_text: &'a str,
    pub(crate) width: f64,
    pub(crate) height: f64,
}

/// The legend: the colour scale (scol.hdr) and the composed text labels (slab.hdr).
pub(crate) fn legend(
    opts: &Options,
    params: &MapParams,
    exprs: &[String; 3],
    leg: &LegendScale<'_>,
    font: &Font,
) -> Result<(ColrImage, ColrImage), FalsecolorError> {
    let (scale, legwidth, legheight) = (leg.scale, leg.width, leg.height);
    let ndivs = opts.ndivs.value;
    let sheight = (legheight / ndivs).floor();
    let theight = (legwidth / (8.0 / 1.67)).floor();
    let stheight = if sheight <= theight { sheight } else { theight };
    let vlegheight = sheight * ndivs * (1.0 + 1.5 / ndivs);
    let style = SignStyle {
        height: i64::from(atoi(&perl_number(stheight))),
        spacing: -0.15,
        fg: [1.0; 3],
        bg: [0.0; 3],
        ..SignStyle::default()
    };
    // The labels, top (units) first: psign reads "$label\n" line by line.
    let label_text = format!("{}\n", opts.label);
    let mut labels = vec![psign(font, &text_lines(label_text.as_bytes()), &style)?];
    let nloop = ndivs + if opts.has_zero() { 1.0 } else { 0.0 };
    let mut ypos = vec![sheight * nloop + sheight * 0.5];
    let mut i = 0.0;
    while i < nloop {
        let imap = (ndivs - i) / ndivs;
        let value = match params.decades {
            Some(d) => scale * 10f64.powf((imap - 1.0) * d),
            None => scale * imap,
        };
        let text = format!("{}\n", truncate_decimals(&perl_number(value), opts.digits));
        labels.push(psign(font, &text_lines(text.as_bytes()), &style)?);
        ypos.push(sheight * (nloop - i - 1.0) + sheight * 0.5);
        i += 1.0;
    }
    let layers: Vec<Layer<'_>> = labels
        .iter()
        .zip(&ypos)
        .map(|(img, y)| Layer::centred_vertically(img, 0, i64::from(atoi(&perl_number(*y)))))
        .collect();
    let extents: Vec<_> = layers
        .iter()
        .map(|l| (l.x, l.y, l.picture.width, l.picture.height))
        .collect();
    let (lw, lh) = canvas_size(&extents);
    check_size(lw, lh, "the legend's labels", MAX_LEGEND_PIXELS)?;
    let slab = compose(&layers, BLACK);

    // The colour scale: pcomb -x legwidth -y vlegheight with
    // v=(y+.5-sheight)/(yres/(1+1.5/ndivs)) and its neighbours.
    let xres = (atof(&opts.legend_width.text) + 0.5) as i64;
    let yres_var = atof(&perl_number(vlegheight));
    let yres = (yres_var + 0.5) as i64;
    let (xres, yres) = (xres.max(0) as usize, yres.max(0) as usize);
    check_size(xres, yres, "the legend's colour scale", MAX_LEGEND_PIXELS)?;
    let mut scol = ColrImage::filled(xres, yres, BLACK);
    // pcomb without input pictures: xres and yres are the -x and -y values as given.
    let leg_constants = [
        ("xres", atof(&opts.legend_width.text)),
        ("yres", yres_var),
        ("xmax", 0.0),
        ("ymax", 0.0),
        ("nfiles", 0.0),
        ("WE", rad_picture::WHITE_EFFICACY),
    ];
    // the colour scale is a pcomb without input pictures
    let mapper = Mapper::new(opts, leg.scale_text, exprs, &leg_constants, &[])?;
    let ctx = mapper.context();
    let mut ev = mapper.evaluator(ctx.as_ref());
    // (yres/(1+1.5/ndivs)) folds to a constant, and calcomp's parser turns the division
    // by it into a multiplication by its reciprocal (pcomb's E_RCONST).
    let factor = palette::recip(yres_var / (1.0 + 1.5 / ndivs));
    for y in 0..yres {
        let yf = y as f64;
        let v = (yf + 0.5 - sheight) * factor;
        let nb = Neighbourhood {
            v,
            left: v,
            right: v,
            below: (yf - 0.5 - sheight) * factor,
            above: (yf + 1.5 - sheight) * factor,
        };
        let legend_params = params.linear();
        let row = scol.row_up_mut(y);
        for (x, px) in row.iter_mut().enumerate() {
            let c = mapper
                .pixel(&mut ev, &legend_params, &nb, [0.0; 3], (x, y))
                .map_err(FalsecolorError::Expression)?;
            *px = setcolr(c[0] as f64, c[1] as f64, c[2] as f64);
            if let Mapper::Native(_) = mapper {
                // Native palettes depend on the row only: one value fills it.
                let first = *px;
                row.fill(first);
                break;
            }
        }
    }
    Ok((scol, slab))
}

/// Most pixels a legend piece may have (the -n and -lh combination that asks for more
/// is refused before anything is allocated).
const MAX_LEGEND_PIXELS: usize = 1 << 26;

pub(crate) fn check_size(
    w: usize,
    h: usize,
    what: &str,
    limit: usize,
) -> Result<(), FalsecolorError> {
    if w.saturating_mul(h) > limit {
        return Err(FalsecolorError::TooLarge(format!(
            "{what} would be {w} x {h} pixels, more than the {limit} allowed"
        )));
    }
    Ok(())
}

/// psign's `get_text`: lines as fgets reads them (at most 511 bytes), each losing its
/// last character (the newline).
pub fn text_lines(text: &[u8]) -> Vec<&[u8]> {
    let mut out = Vec::new();
    let mut rest = text;
    while !rest.is_empty() {
        let end = rest
            .iter()
            .position(|&c| c == b'\n')
            .map(|p| p + 1)
            .unwrap_or(rest.len())
            .min(511);
        let line = &rest[..end];
        out.push(&line[..line.len() - 1]);
        rest = &rest[end..];
    }
    out
}

/// `falsecolor -palettes`: a 256 x 30 ramp of each palette under its name, stacked
/// bottom-up by `pcompos -a 1`.
pub fn palettes_picture(font: &Font) -> ColrImage {
    let style = SignStyle {
        height: 20,
        fg: [1.0; 3],
        bg: [0.0; 3],
        ..SignStyle::default()
    };
    let mut pieces: Vec<ColrImage> = Vec::new();
    for pal in Palette::ALL {
        let mut bar = ColrImage::filled(256, 30, BLACK);
        let row: Vec<Colr> = (0..256)
            .map(|x| {
                let v = x as f64 * palette::recip(256.0);
                let c = [Channel::Red, Channel::Green, Channel::Blue]
                    .map(|ch| clip(pal.channel(ch, v)))
                    .map(|d| if d < 0.0 { 0.0 } else { d as f32 });
                setcolr(c[0] as f64, c[1] as f64, c[2] as f64)
            })
            .collect();
        for y in 0..30 {
            bar.row_up_mut(y).copy_from_slice(&row);
        }
        pieces.push(bar);
        // The palette names are short: their pictures are small.
        if let Ok(label) = psign(font, &[pal.name().as_bytes()], &style) {
            pieces.push(label);
        }
    }
    let mut layers = Vec::new();
    let mut y = 0i64;
    for p in &pieces {
        layers.push(Layer::at(p, 0, y));
        y += p.height as i64;
    }
    compose(&layers, BLACK)
}
