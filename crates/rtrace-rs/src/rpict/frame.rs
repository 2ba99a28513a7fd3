//! A frame: what rendering one picture needs whatever the order of work, the
//! sample steps and strips of -ps, the sinks that gather finished rows, and the
//! rows two strips share.

use super::strip::{QuietTest, Strip};
use super::*;

/// The picture-independent part of rendering one frame.
pub struct Frame<'a> {
    pub ren: &'a Renderer,
    pub engine: Option<&'a Arc<AmbientEngine>>,
    pub view: View,
    pub hres: i64,
    pub vres: i64,
    pub psample: i64,
    pub maxdiff: f64,
    pub dstrpix: f64,
    pub dblur: f64,
    /// Seed of all random numbers of the frame.
    pub seed: u64,
    /// Whether distances decide the sampling too (rpict with -z).
    pub use_z: bool,
    /// -pm: motion blur between `last_view` (the previous view of a sequence) and this
    /// one (Radiance rpict pixvalue).
    pub mblur: f64,
    pub last_view: Option<View>,
    /// Sources narrower than the sample spacing, drawn in after sampling (rpict -dv).
    pub(super) srcdraw: SourceDraw,
    pub(super) rays: AtomicU64,
    /// The ambient order number of the top left pixel (AmbientEngine::frame_orders).
    pub(super) order_base: u64,
}

pub(super) type Rgbf = [f32; 3];
/// A row's base samples (colour and distance), in fillscanline's order.
pub(super) type BaseSamples = Vec<(Rgbf, f32)>;
/// A strip's scanline bar (rpict's scanbar) and its distances (zbar).
pub(super) type Bars = (Vec<Vec<Rgbf>>, Vec<Vec<f32>>);

impl<'a> Frame<'a> {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        ren: &'a Renderer,
        engine: Option<&'a Arc<AmbientEngine>>,
        view: View,
        hres: i64,
        vres: i64,
        psample: i64,
        maxdiff: f64,
        dstrpix: f64,
        dblur: f64,
        seed: u64,
    ) -> Frame<'a> {
        let psample = psample.clamp(1, MAXDIV);
        // rpict calls init_drawsources only with direct visibility (-dv+).
        let srcdraw = if ren.opts.directvis {
            SourceDraw::new(ren, &view, hres, psample)
        } else {
            SourceDraw::default()
        };
        Frame {
            ren,
            engine,
            view,
            hres,
            vres,
            psample,
            maxdiff,
            dstrpix,
            dblur,
            seed,
            use_z: false,
            mblur: 0.0,
            last_view: None,
            srcdraw,
            rays: AtomicU64::new(0),
            order_base: engine.map_or(0, |e| e.frame_orders((hres * vres).max(0) as u64)),
        }
    }

    /// Rays traced so far.
    pub fn rays(&self) -> u64 {
        self.rays.load(Ordering::Relaxed)
    }

    pub(super) fn steps(&self) -> (i64, i64) {
        let hstep = (self.psample * 140 + 49) / 99;
        let ystep = (self.psample * 99 + 70) / 140;
        (hstep, ystep)
    }

    /// rpict render()'s bar (first row, rows) whose base row is `y`: its rows go up to
    /// the base row before, `ystep` above, but the last bar ends at row 0 and is shorter.
    pub(super) fn bar_of_base(&self, y: i64) -> (i64, i64) {
        let (_, ystep) = self.steps();
        let rest = (self.vres - 1) % ystep;
        if y == 0 && rest != 0 {
            (0, rest)
        } else {
            (y, ystep)
        }
    }

    /// Rows per work unit: a multiple of the vertical sample step.
    pub(super) fn strip_rows(&self) -> i64 {
        let (_, ystep) = self.steps();
        (16 / ystep).max(1) * ystep
    }

    pub(super) fn strip<'f>(&'f self) -> Strip<'f, 'a> {
        Strip {
            frame: self,
            t: self.ren.tracer(self.seed),
            quiet: QuietTest::new(self.maxdiff),
        }
    }

    /// Rows `y_top` down to `y_bot + 1` (and `y_bot` too when `last`), between the
    /// shared rows `top` (at `y_top`) and `bottom` (at `y_bot`), gathered by `sink`
    /// (top first, with their distances when the frame keeps them).
    #[allow(clippy::too_many_arguments)]
    /// `interior`: the strip's sampled rows between the two, if already made (else
    /// sampled here, continuing from `top`).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn render_rows<S: StripSink>(
        &self,
        y_top: i64,
        y_bot: i64,
        top: &BoundaryRow,
        bottom: &BoundaryRow,
        last: bool,
        interior: &mut [BoundaryRow],
        sink: &S,
    ) -> S::Strip {
        let mut s = self.strip();
        let mut acc = sink.start();
        if self.use_z {
            s.render_strip::<true>(y_top, y_bot, top, bottom, last, interior, &mut |r, z| {
                sink.row(&mut acc, r, z)
            });
        } else {
            s.render_strip::<false>(y_top, y_bot, top, bottom, last, interior, &mut |r, z| {
                sink.row(&mut acc, r, z)
            });
        }
        self.rays.fetch_add(s.t.nrays, Ordering::Relaxed);
        acc
    }

    /// Render the rows of `rows` (top first) on all cores, in passes when the ambient
    /// cache is on; `emit` receives each finished row (top first), with distances when
    /// the frame keeps them (`use_z`; otherwise the distance row is empty).
    pub fn render(
        &self,
        rows_top: i64,
        mut emit: impl FnMut(&[Rgbf], &[f32]) -> Result<(), RpictError>,
    ) -> Result<(), RpictError> {
        let w = self.hres as usize;
        self.render_strips(rows_top, &RowCopies, |(c, z)| {
            let zw = if z.is_empty() { 0 } else { w };
            for (k, row) in c.chunks(w).enumerate() {
                emit(row, &z[k * zw..(k + 1) * zw])?;
            }
            Ok(())
        })
    }
}

/// What gathers a strip's finished rows on its rendering thread: `start` makes an
/// empty strip, `row` adds the next row down with its distances (empty unless the
/// frame keeps them).
pub trait StripSink: Sync {
    type Strip: Send;
    fn start(&self) -> Self::Strip;
    fn row(&self, strip: &mut Self::Strip, row: &[Rgbf], z: &[f32]);
}

/// The rows themselves, copied out (Frame::render).
pub(super) struct RowCopies;

impl StripSink for RowCopies {
    type Strip = (Vec<Rgbf>, Vec<f32>);
    fn start(&self) -> Self::Strip {
        (Vec::new(), Vec::new())
    }
    fn row(&self, strip: &mut Self::Strip, row: &[Rgbf], z: &[f32]) {
        strip.0.extend_from_slice(row);
        strip.1.extend_from_slice(z);
    }
}

/// A row that two strips share: as sampled (the strip above interpolates from it) and
/// with the small sources drawn in (the picture's row, which the strip below starts
/// from), with the fillscanline state that the next row down continues.
#[derive(Clone)]
pub(super) struct BoundaryRow {
    pub(super) row: Vec<Rgbf>,
    pub(super) z: Vec<f32>,
    pub(super) sd: Option<Vec<i64>>,
    pub(super) drawn: Vec<Rgbf>,
    pub(super) drawn_z: Vec<f32>,
}
