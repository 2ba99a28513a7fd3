//! Rendering with the ambient cache, in passes: the seeding grid that fills the cache
//! first (in 6.0a's scan order of filling), the shared rows, then the strips between
//! them, each pass's new values merged in the fixed order of its work units.

use super::frame::BoundaryRow;
use super::*;

impl Frame<'_> {
    /// Render pixels on a coarse grid, columns `x0 .. x1` of rows `y_top` down to
    /// `y_bot`, only to fill the ambient cache.
    pub(super) fn seed_cache(&self, y_top: i64, y_bot: i64, x0: i64, x1: i64, spacing: i64) {
        let mut s = self.strip();
        // Rows spacing/2, spacing/2 + spacing, ... from the top of the picture.
        let from_top = self.vres - 1 - y_top;
        let k = (from_top - spacing / 2).max(0).div_euclid(spacing);
        let mut first = spacing / 2 + k * spacing;
        if first < from_top {
            first += spacing;
        }
        let mut y = self.vres - 1 - first;
        while y >= y_bot {
            let mut x = spacing / 2;
            while x < x1 {
                if x >= x0 {
                    s.pixvalue(x, y);
                }
                x += spacing;
            }
            y -= spacing;
        }
        self.rays.fetch_add(s.t.nrays, Ordering::Relaxed);
    }

    /// Render the rows from `rows_top` down in strips on all cores; `sink` gathers each
    /// strip's rows (top first) on the rendering thread (e.g. encoding the scanlines),
    /// and `emit` receives the strips in order, top first, as soon as each is next.
    pub fn render_strips<S: StripSink>(
        &self,
        rows_top: i64,
        sink: &S,
        mut emit: impl FnMut(S::Strip) -> Result<(), RpictError>,
    ) -> Result<(), RpictError> {
        if rows_top < 0 {
            return Ok(());
        }
        let caching = self.engine.is_some_and(|e| e.caches());
        if !caching {
            return self.render_chained(rows_top, sink, emit);
        }
        // Strips meet on shared sampled rows, as rpict's scanline blocks do: row
        // `bounds[k]` ends strip k - 1 and starts strip k, sampled once (first pass).
        let sr = self.strip_rows();
        let mut bounds = vec![rows_top];
        while let Some(&y) = bounds.last() {
            if y == 0 {
                break;
            }
            bounds.push((y - sr).max(0));
        }
        if caching {
            // Fill the cache on a grid of every 8th pixel before the picture proper, so
            // that the strips of one pass rarely compute the same value twice; in two
            // units, the picture's left and right halves (the top and bottom of a view
            // tend to differ most: sky and ground). Coarser grids first (32, then 16)
            // made fewer values but a patch of shadowed ground on the PV fisheye 85-90 %
            // too bright in half of the -u+ runs at -ab 2 (mean error 2.17 % against
            // the reference rpict's 1.93 %; with this grid alone 1.96 %).
            // A value, of the grid too, serves only the pixels after its own in scan
            // order, 6.0a's order of filling: used by the pixels before it, a grid
            // value on the ground in front of a PV row's support beam reached through
            // the beam to the shadowed ground behind it, 2.5 times too bright (the
            // corral ignores occluders nearer than -ar's spacing times -aa; 6.0a's
            // rtrace fed the rays in this order does the same; issue 17,
            // scripts/rpict-ambient-error.sh, view pv_fisheye).
            let half = self.hres / 2;
            let halves = [(rows_top, 0, 0, half), (rows_top, 0, half, self.hres)];
            self.run_pass_collect(&halves, |&(t, b, x0, x1)| self.seed_cache(t, b, x0, x1, 8))?;
        }
        // The shared rows first, in units of a few rows.
        let idx: Vec<usize> = (0..bounds.len()).collect();
        let units: Vec<&[usize]> = idx.chunks(BOUNDARY_ROWS_PER_UNIT).collect();
        let boundary_unit = |ks: &[usize]| -> Vec<BoundaryRow> {
            let mut st = self.strip();
            let out = ks
                .iter()
                .map(|&k| st.boundary_row(bounds[k], (k as i64) * (sr / self.steps().1)))
                .collect();
            self.rays.fetch_add(st.t.nrays, Ordering::Relaxed);
            out
        };
        let rows: Vec<Vec<BoundaryRow>> = self.run_pass_collect(&units, |ks| boundary_unit(ks))?;
        let rows: Vec<BoundaryRow> = rows.into_iter().flatten().collect();
        if rows.len() == 1 {
            let mut acc = sink.start();
            sink.row(&mut acc, &rows[0].drawn, &rows[0].drawn_z);
            return emit(acc);
        }
        // The groups are the passes: each merges its values before the next starts.
        let group = 8;
        let strips: Vec<usize> = (0..rows.len() - 1).collect();
        for chunk in strips.chunks(group) {
            let results = self.run_pass_collect(chunk, |&k| {
                let last = k + 2 == rows.len();
                self.render_rows(
                    bounds[k],
                    bounds[k + 1],
                    &rows[k],
                    &rows[k + 1],
                    last,
                    &mut [],
                    sink,
                )
            })?;
            for u in results {
                emit(u)?;
            }
        }
        Ok(())
    }

    /// Run work units in parallel with the ambient protocol, merging their new cache
    /// values in unit order; results in unit order.
    pub(super) fn run_pass_collect<T: Sync, R: Send>(
        &self,
        units: &[T],
        f: impl Fn(&T) -> R + Sync,
    ) -> Result<Vec<R>, RpictError> {
        let engine = self.engine;
        let out: Vec<(R, Option<crate::ambient::AmbientLocal>)> = units
            .par_iter()
            .with_max_len(1)
            .map(|u| {
                if let Some(e) = engine {
                    e.begin_unit();
                }
                let r = f(u);
                let local = engine.map(|e| e.end_unit());
                (r, local)
            })
            .collect();
        let mut results = Vec::with_capacity(out.len());
        let mut locals = Vec::with_capacity(out.len());
        for (r, l) in out {
            results.push(r);
            if let Some(l) = l {
                locals.push(l);
            }
        }
        if let Some(e) = engine {
            e.merge(locals).map_err(|e| err(e.to_string()))?;
        }
        Ok(results)
    }
}

/// Shared rows per work unit of the first pass.
pub(super) const BOUNDARY_ROWS_PER_UNIT: usize = 4;
