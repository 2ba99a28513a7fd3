//! Rendering without the ambient cache: the chained -ps sampling, one chain of sampled
//! rows down the picture as rpict's render() makes it, with the base samples traced
//! ahead and the strips between chain rows filled in on the other threads.

use super::frame::{BaseSamples, BoundaryRow, Rgbf};
use super::*;

impl Frame<'_> {
    /// The picture without the ambient cache, sampled as rpict samples it: one chain of
    /// sampled rows down the picture, each continuing the sample densities of the row
    /// above (rpict render()'s sampdens), so that no row starts afresh. The chain is
    /// the only sequential part: the other threads (this one among them) trace the
    /// chain rows' base samples ahead of it (they do not depend on the densities), and
    /// fill the strips between chain rows (fillscanbar, small sources, encoding) as
    /// soon as their rows are done; this thread hands the strips to `emit` in order.
    /// Every unit of work (a row's base samples, a chain row, a strip) has its own
    /// tracer, so the picture is the same for any number of threads.
    pub(super) fn render_chained<S: StripSink>(
        &self,
        rows_top: i64,
        sink: &S,
        mut emit: impl FnMut(S::Strip) -> Result<(), RpictError>,
    ) -> Result<(), RpictError> {
        use crate::ambient::AmbientLocal;
        use std::sync::atomic::{AtomicBool, AtomicUsize};
        use std::sync::{Condvar, Mutex};
        let (hstep, ystep0) = self.steps();
        // The sampled rows, top first, as rpict's render() visits them.
        let mut ys = vec![rows_top];
        let (mut ystep, mut ypos) = (ystep0, rows_top - ystep0);
        while ypos > -ystep {
            if ypos < 0 {
                ystep += ypos;
                ypos = 0;
            }
            ys.push(ypos);
            ypos -= ystep;
        }
        let n = ys.len();
        // Strips of CHAIN_ROWS_PER_STRIP bars: strip s runs from chain row s * m to
        // the next multiple of m (or the last row).
        let m = CHAIN_ROWS_PER_STRIP;
        let nstrips = (n - 1).div_ceil(m);
        let strip_ends = |s: usize| (s * m, ((s + 1) * m).min(n - 1));
        // Chain rows whose sources-drawn copy a strip starts from (or ends with).
        let needs_drawn = |j: usize| j.is_multiple_of(m) || j + 1 == n;
        let engine = self.engine;
        let locals = Mutex::new(Vec::<AmbientLocal>::new());
        let unit = |f: &mut dyn FnMut()| {
            if let Some(e) = engine {
                e.begin_unit();
            }
            f();
            if let Some(l) = engine.map(|e| e.end_unit()) {
                if let Ok(mut v) = locals.lock() {
                    v.push(l);
                }
            }
        };
        let sd0 = (hstep > 2).then(|| {
            // rpict's sampdens, and the one entry past it fillscanline may read.
            let mut v = vec![hstep; (self.hres / hstep + 2) as usize];
            v.push(0);
            v
        });
        // Chain row j's base samples, taken by the chain once `base_ready[j]`; their
        // buffers go back to `spare_base` for the rows further down (fresh memory costs
        // a page fault per page).
        let base: Vec<Mutex<Option<BaseSamples>>> = (0..n).map(|_| Mutex::new(None)).collect();
        let base_ready: Vec<AtomicBool> = (0..n).map(|_| AtomicBool::new(false)).collect();
        let base_claimed: Vec<AtomicBool> = (0..n).map(|_| AtomicBool::new(false)).collect();
        let spare_base = Mutex::new(Vec::<BaseSamples>::new());
        // The chain rows, each freed when the last strip using it is done (so that
        // their memory serves the rows further down).
        let rows: Vec<Mutex<Option<Arc<BoundaryRow>>>> = (0..n).map(|_| Mutex::new(None)).collect();
        let uses: Vec<std::sync::atomic::AtomicU8> = (0..n)
            .map(|j| {
                let ends = |s: usize| strip_ends(s);
                let n_uses = (0..nstrips)
                    .filter(|&s| (ends(s).0..=ends(s).1).contains(&j))
                    .count();
                std::sync::atomic::AtomicU8::new(n_uses as u8)
            })
            .collect();
        let lock_row = |j: usize| rows[j].lock().unwrap_or_else(|p| p.into_inner());
        // Row buffers of rows no strip needs any more, for the rows further down.
        let spare_rows = Mutex::new(Vec::<Vec<Rgbf>>::new());
        let spare_row = || {
            let w = self.hres as usize;
            let mut r = spare_rows
                .lock()
                .ok()
                .and_then(|mut s| s.pop())
                .unwrap_or_default();
            r.resize(w, [0f32; 3]);
            r
        };
        let published = AtomicUsize::new(0);
        let next_strip = AtomicUsize::new(0);
        let failed = AtomicBool::new(false);
        let signal = (Mutex::new(()), Condvar::new());
        // Threads about to wait (or waiting) on `signal`: a notice costs a lock and a
        // system call, so it is skipped when nobody waits, the usual case.
        let waiters = AtomicUsize::new(0);
        // Taking the lock before notifying: a waiter that found nothing to do under the
        // lock is waiting by now, so it wakes (the timeout is only a safety net). The
        // fences pair a change with a waiter's count: either the waiter, counted, sees
        // the change when it checks, or the change's notice sees the waiter counted.
        let notify = || {
            std::sync::atomic::fence(Ordering::SeqCst);
            if waiters.load(Ordering::SeqCst) > 0 {
                drop(signal.0.lock());
                signal.1.notify_all();
            }
        };
        let pause_unless = |ready: &dyn Fn() -> bool| {
            if let Ok(g) = signal.0.lock() {
                waiters.fetch_add(1, Ordering::SeqCst);
                std::sync::atomic::fence(Ordering::SeqCst);
                if !ready() && !failed.load(Ordering::Relaxed) {
                    let _ = signal
                        .1
                        .wait_timeout(g, std::time::Duration::from_millis(1));
                }
                waiters.fetch_sub(1, Ordering::SeqCst);
            }
        };
        // The base samples of chain row j (the parity of its zig-zag start is j + 1's,
        // as the chain's fillscanline counts), if nobody has started them.
        let make_base = &|j: usize| {
            if base_claimed[j].load(Ordering::Relaxed)
                || base_claimed[j].swap(true, Ordering::AcqRel)
            {
                return false;
            }
            let mut v = spare_base
                .lock()
                .ok()
                .and_then(|mut s| s.pop())
                .unwrap_or_default();
            unit(&mut || {
                let mut st = self.strip();
                st.base_samples(&mut v, ys[j], (j + 1) & 1 == 1, hstep);
                self.rays.fetch_add(st.t.nrays, Ordering::Relaxed);
            });
            if let Ok(mut b) = base[j].lock() {
                *b = Some(v);
            }
            base_ready[j].store(true, Ordering::Release);
            notify();
            true
        };
        // Chain row j's base samples once done; while another thread makes them, the
        // waiting chain makes those of rows further on.
        let wait_base = |j: usize| -> Option<BaseSamples> {
            loop {
                if base_ready[j].load(Ordering::Acquire) {
                    return base[j].lock().ok().and_then(|mut b| b.take());
                }
                if failed.load(Ordering::Relaxed) {
                    return None;
                }
                if !(j + 1..n.min(j + BASE_LOOKAHEAD)).any(make_base) {
                    pause_unless(&|| base_ready[j].load(Ordering::Acquire));
                }
            }
        };
        let chain = || {
            /// Stops the helpers if the chain unwinds.
            struct Fail<'a>(&'a AtomicBool, bool);
            impl Drop for Fail<'_> {
                fn drop(&mut self) {
                    if !self.1 {
                        self.0.store(true, Ordering::Relaxed);
                    }
                }
            }
            let mut guard = Fail(&failed, false);
            let mut sd = sd0.clone();
            let mut nc = 0u64;
            for j in 0..n {
                make_base(j);
                let Some(bv) = wait_base(j) else { return };
                let y = ys[j];
                let w = self.hres as usize;
                // fillscanline writes every pixel: a recycled row needs no clearing.
                let mut row = spare_row();
                let mut z = vec![0f32; if self.use_z { w } else { 0 }];
                let mut drawn = Vec::new();
                let mut drawn_z = Vec::new();
                unit(&mut || {
                    let mut st = self.strip();
                    if self.use_z {
                        st.fillscanline::<true>(
                            &mut row,
                            &mut z,
                            &mut sd,
                            &mut nc,
                            y,
                            hstep,
                            Some(&bv),
                        );
                    } else {
                        st.fillscanline::<false>(
                            &mut row,
                            &mut z,
                            &mut sd,
                            &mut nc,
                            y,
                            hstep,
                            Some(&bv),
                        );
                    }
                    if needs_drawn(j) {
                        let mut copy = spare_row();
                        copy.copy_from_slice(&row);
                        let mut d = vec![copy];
                        let mut dz = vec![z.clone()];
                        // rpict never draws into the picture's top row.
                        if y < self.vres - 1 {
                            st.draw_sources(&mut d, &mut dz, y, self.bar_of_base(y));
                        }
                        drawn = d.pop().unwrap_or_default();
                        drawn_z = dz.pop().unwrap_or_default();
                    }
                    self.rays.fetch_add(st.t.nrays, Ordering::Relaxed);
                });
                if let Ok(mut s) = spare_base.lock() {
                    s.push(bv);
                }
                *lock_row(j) = Some(Arc::new(BoundaryRow {
                    row,
                    z,
                    sd: None,
                    drawn,
                    drawn_z,
                }));
                published.store(j + 1, Ordering::Release);
                notify();
            }
            guard.1 = true;
        };
        let strip = |s: usize| -> Option<S::Strip> {
            let (j0, j1) = strip_ends(s);
            let (Some(top), Some(bottom)) = (lock_row(j0).clone(), lock_row(j1).clone()) else {
                return None;
            };
            // The rows between are this strip's alone: taken, so that their buffers
            // become the strip's rows rather than being copied into them.
            let mut interior: Vec<BoundaryRow> = (j0 + 1..j1)
                .filter_map(|j| lock_row(j).take())
                .map(|r| Arc::try_unwrap(r).unwrap_or_else(|r| (*r).clone()))
                .collect();
            if interior.len() != j1 - j0 - 1 {
                return None;
            }
            let mut out = None;
            unit(&mut || {
                out = Some(self.render_rows(
                    ys[j0],
                    ys[j1],
                    &top,
                    &bottom,
                    j1 + 1 == n,
                    &mut interior,
                    sink,
                ));
            });
            drop((top, bottom));
            if let Ok(mut spare) = spare_rows.lock() {
                // The strip's old row buffers, swapped into the rows taken.
                spare.extend(interior.into_iter().map(|r| r.row));
            }
            for j in j0..=j1 {
                if uses[j].fetch_sub(1, Ordering::AcqRel) == 1 {
                    let freed = lock_row(j).take().and_then(|r| Arc::try_unwrap(r).ok());
                    if let (Some(r), Ok(mut spare)) = (freed, spare_rows.lock()) {
                        spare.push(r.row);
                        if !r.drawn.is_empty() {
                            spare.push(r.drawn);
                        }
                    }
                }
            }
            out
        };
        if n == 1 {
            // A single row (rpict writes it as sampled).
            chain();
            let mut acc = sink.start();
            if let Some(r) = lock_row(0).as_ref() {
                sink.row(&mut acc, &r.drawn, &r.drawn_z);
            }
            return emit(acc);
        }
        let mut result = Ok(());
        if rayon::current_thread_index().is_some() {
            // Inside the pool (a caller's own parallel loop): the same work in order
            // on this thread, since waiting on the pool could wait on this very thread.
            chain();
            for s in 0..nstrips {
                match strip(s) {
                    Some(u) => emit(u)?,
                    None => return Err(err("render failed")),
                }
            }
        } else {
            // Threads of their own rather than the pool's: a new thread starts on the
            // idlest core, where a pool thread woken from here may be put on this
            // thread's core and share it for milliseconds before Linux moves it.
            std::thread::scope(|sc| {
                let (failed, next_strip, published) = (&failed, &next_strip, &published);
                let (strip, make_base, chain, pause_unless) =
                    (&strip, &make_base, &chain, &pause_unless);
                let (tx, rx) = std::sync::mpsc::channel::<(usize, S::Strip)>();
                // A worker's step: the next strip if its rows are done (handed to
                // `deliver`), else base samples ahead of the chain, else a short wait
                // for the chain; false once every strip is taken (or the render failed).
                let work = move |deliver: &mut dyn FnMut(usize, S::Strip)| -> bool {
                    if failed.load(Ordering::Relaxed) {
                        return false;
                    }
                    let s = next_strip.load(Ordering::Acquire);
                    if s >= nstrips {
                        return false;
                    }
                    // Base samples ahead of the chain come first (the chain is
                    // the one sequential part), unless strips are waiting (their
                    // rows' memory serves the rows further down once they are done).
                    let done = published.load(Ordering::Acquire);
                    let waiting = s + STRIPS_WAITING <= nstrips
                        && strip_ends(s + STRIPS_WAITING - 1).1 < done;
                    if !waiting && (done + 1..n.min(done + BASE_LOOKAHEAD)).any(make_base) {
                        return true;
                    }
                    if done > strip_ends(s).1 {
                        if next_strip
                            .compare_exchange(s, s + 1, Ordering::AcqRel, Ordering::Relaxed)
                            .is_ok()
                        {
                            match strip(s) {
                                Some(u) => deliver(s, u),
                                None => failed.store(true, Ordering::Relaxed),
                            }
                        }
                        return true;
                    }
                    pause_unless(&|| {
                        published.load(Ordering::Acquire) != done
                            || next_strip.load(Ordering::Acquire) != s
                    });
                    true
                };
                let helper = {
                    let tx = tx.clone();
                    move || {
                        let mut send = |s: usize, u: S::Strip| {
                            let _ = tx.send((s, u));
                        };
                        while work(&mut send) {}
                    }
                };
                let chain_then_help = {
                    let helper = helper.clone();
                    move || {
                        chain();
                        helper();
                    }
                };
                // As many threads as the pool has: the chain on a new one; with more
                // than one, this thread is one of the helpers (writing the strips out
                // in order between its steps, so that nobody wakes it for each strip),
                // new threads the others.
                let threads = rayon::current_num_threads();
                let spawn = |f| std::thread::Builder::new().spawn_scoped(sc, f).is_ok();
                // Without a thread for it (the system refused one), the chain goes
                // first on this thread (and the helpers, if any, do the rest).
                let chain_here = chain_then_help.clone();
                let chain_spawned = spawn(Box::new(chain_then_help) as Box<dyn FnOnce() + Send>);
                for _ in 2..threads {
                    spawn(Box::new(helper.clone()));
                }
                drop(helper);
                drop(tx);
                if !chain_spawned {
                    chain_here();
                }
                drop(chain_here);
                let mut pending: Vec<Option<S::Strip>> = (0..nstrips).map(|_| None).collect();
                let mut next = 0;
                // Strips in order from `next` on while they are there; false on a write error.
                let mut write_out = |pending: &mut Vec<Option<S::Strip>>, next: &mut usize| {
                    while let Some(u) = pending.get_mut(*next).and_then(Option::take) {
                        *next += 1;
                        if let Err(e) = emit(u) {
                            failed.store(true, Ordering::Relaxed);
                            result = Err(e);
                            return false;
                        }
                    }
                    true
                };
                if threads > 1 {
                    loop {
                        let more = work(&mut |s, u| pending[s] = Some(u));
                        for (s, u) in rx.try_iter() {
                            pending[s] = Some(u);
                        }
                        if !write_out(&mut pending, &mut next) {
                            return;
                        }
                        if !more {
                            break;
                        }
                    }
                }
                for (s, u) in rx {
                    pending[s] = Some(u);
                    if !write_out(&mut pending, &mut next) {
                        return;
                    }
                }
                if next < nstrips {
                    result = Err(err("render failed"));
                }
            });
        }
        result?;
        if let Some(e) = engine {
            let l = locals.into_inner().unwrap_or_else(|p| p.into_inner());
            e.merge(l).map_err(|e| err(e.to_string()))?;
        }
        Ok(())
    }
}

/// Sampled rows per strip of the chained rendering (Frame::render_chained): about 15
/// rows at rpict's default -ps 4.
pub(super) const CHAIN_ROWS_PER_STRIP: usize = 5;

/// How many chain rows ahead of the chain the pool traces base samples.
pub(super) const BASE_LOOKAHEAD: usize = 16;

/// How many finished-row strips may wait while the pool traces base samples.
pub(super) const STRIPS_WAITING: usize = 2;

#[cfg(test)]
mod tests {
    use super::*;

    /// rpict.c render() transcribed, one row after the other with one tracer: the
    /// oracle of the chained rendering (rows top first).
    fn render_sequentially(frame: &Frame) -> Vec<Vec<Rgbf>> {
        let mut st = frame.strip();
        let w = frame.hres as usize;
        let (hstep, mut ystep) = frame.steps();
        let mut bar: Vec<Vec<Rgbf>> = vec![vec![[0.0; 3]; w]; frame.psample as usize + 1];
        let mut zbar: Vec<Vec<f32>> = vec![Vec::new(); frame.psample as usize + 1];
        let mut sd = (hstep > 2).then(|| {
            let mut v = vec![hstep; (frame.hres / hstep + 2) as usize];
            v.push(0);
            v
        });
        let mut nc = 0;
        let mut out = Vec::new();
        let mut ypos = frame.vres - 1;
        st.fillscanline::<false>(&mut bar[0], &mut [], &mut sd, &mut nc, ypos, hstep, None);
        ypos -= ystep;
        while ypos > -ystep {
            if ypos < 0 {
                ystep += ypos;
                ypos = 0;
            }
            let ys = ystep as usize;
            bar.swap(0, ys);
            st.fillscanline::<false>(&mut bar[0], &mut [], &mut sd, &mut nc, ypos, hstep, None);
            st.fillscanbar::<false>(&mut bar, &mut zbar, ypos, ystep);
            st.draw_sources(&mut bar[..ys], &mut zbar[..ys], ypos, (ypos, ystep));
            for i in (1..=ys).rev() {
                out.push(bar[i].clone());
            }
            ypos -= ystep;
        }
        out.push(bar[0].clone());
        out
    }

    /// The chained rendering samples exactly as rpict's render() loop: the same pixels
    /// bit for bit (tolerance 0: the same computations in another order of work), on
    /// the pool and inside a caller's pool alike, for the PV scene (its sun drawn in by
    /// drawsources at -ps 4) in a fisheye and a perspective view with -ps 2, 3, 4, 6
    /// and heights that end on a partial step.
    #[test]
    fn chained_rendering_is_rpict_render_loop() {
        let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
        std::env::set_var("RADIANCE_RS_LIB", root.join("lib"));
        let files: Vec<String> = ["sky_jun21_10h.rad", "skyenv.rad", "pv_array.rad"]
            .iter()
            .map(|f| {
                root.join("fixtures/scenes-rpict")
                    .join(f)
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        let prims = scene_input::load_files(&files).expect("PV scene");
        let scene = Scene::build(&prims).expect("PV scene builds");
        let ren = Renderer::new(scene, rpict_render_defaults());
        let views = [
            "-vta -vp -7.8 -0.1 6.6 -vd 0.6527 0.5944 -0.4696 -vu 0 0 1 -vh 180 -vv 180",
            "-vtv -vp -7.8 -0.1 6.6 -vd 0.6527 0.5944 -0.4696 -vu 0 0 1 -vh 60 -vv 45",
        ];
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .expect("pool");
        for (vi, vargs) in views.iter().enumerate() {
            let mut view = View::default();
            let words: Vec<String> = vargs.split_whitespace().map(String::from).collect();
            let mut i = 0;
            while i < words.len() {
                i += view
                    .parse_option(&words[i..])
                    .expect("view")
                    .expect("view option");
            }
            view.setup().expect("view setup");
            for (ps, (w, h)) in [
                (4, (120, 121)),
                (2, (61, 47)),
                (3, (90, 64)),
                (6, (130, 101)),
            ] {
                let frame = Frame::new(&ren, None, view.clone(), w, h, ps, 0.05, 0.67, 0.0, 0);
                let want = render_sequentially(&frame);
                let mut got = Vec::new();
                frame
                    .render(h - 1, |row, _| {
                        got.push(row.to_vec());
                        Ok(())
                    })
                    .expect("render");
                assert_eq!(got, want, "view {vi}, -ps {ps}, {w} x {h}");
                let mut inside = Vec::new();
                pool.install(|| {
                    frame.render(h - 1, |row, _| {
                        inside.push(row.to_vec());
                        Ok(())
                    })
                })
                .expect("render in a pool");
                assert_eq!(
                    inside, want,
                    "inside a pool: view {vi}, -ps {ps}, {w} x {h}"
                );
            }
        }
    }
}
