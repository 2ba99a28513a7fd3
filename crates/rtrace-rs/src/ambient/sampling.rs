//! The hemisphere sampling of a new ambient value: stratified cosine-weighted divisions
//! (-ad), variance-driven super-samples (-as), 6.0a's trade-in lot of first sample
//! positions, the corral flags, and the per-ray random streams.

use super::gradients::{amb_dir_grad, amb_hessian};
use super::*;

impl Ambient {
    /// Radiance doambient: sample the hemisphere over `r`, put the value in `rcol`
    /// (which enters as the reflectance coefficient), and when `want_cache` compute the
    /// radii and gradients of a cache value. None on sampling failure.
    pub(super) fn doambient<T: AmbientTracer>(
        &self,
        tracer: &mut T,
        rcol: &mut Rgb,
        r: &AmbientHit,
        wt: f64,
        want_dg: bool,
        want_cache: bool,
    ) -> Option<DoAmbient> {
        let mut buf = tracer.ambient_local().take_buffer();
        let out = self.doambient_in(tracer, &mut buf, rcol, r, wt, want_dg, want_cache);
        tracer.ambient_local().give_buffer(buf);
        out
    }

    #[allow(clippy::too_many_arguments)]
    pub(super) fn doambient_in<T: AmbientTracer>(
        &self,
        tracer: &mut T,
        sa: &mut Vec<HemiSample>,
        rcol: &mut Rgb,
        r: &AmbientHit,
        wt: f64,
        want_dg: bool,
        want_cache: bool,
    ) -> Option<DoAmbient> {
        let hemi = self.samp_hemi(tracer, sa, rcol, r, wt)?;
        let ns = hemi.ns;
        let mut res = DoAmbient {
            full: false,
            uv: [hemi.ux, hemi.uy],
            ra: [0.0; 2],
            pg: None,
            dg: None,
            corral: 0,
        };
        if (!want_cache && !want_dg) || hemi.sample_ok < 0 || ns < MINADIV {
            return Some(res);
        }
        res.full = true;
        let mut want_pg = want_cache;
        let mut want_dg = want_dg;
        let mut want_corral = want_cache;
        // Radiance 6.0a normalises the samples by the mean of their channels
        // (scolor_mean), not by luminance, from here on one channel.
        let b = channel_mean(rcol);
        let (d, k) = if b > FTINY {
            (0.99 * (ns * ns) as f64 / b, 0.01)
        } else {
            want_pg = false;
            want_dg = false;
            want_corral = false;
            (b, 1.0)
        };
        let (ux, uy) = (hemi.ux, hemi.uy);
        for s in sa.iter_mut() {
            s.y = channel_mean(&s.v) * d + k;
            let rel = s.p - r.point;
            s.l = DVec3::new(rel.dot(ux), rel.dot(uy), rel.dot(r.normal));
            s.rl2 = 1.0 / s.l.dot(s.l);
            s.rl = s.rl2.sqrt();
        }
        let mut uv = [hemi.ux, hemi.uy];
        let local = tracer.ambient_local();
        let mut hessrow = std::mem::take(&mut local.hess_rows);
        let mut gradrow = std::mem::take(&mut local.grad_rows);
        let (ra, pg) = amb_hessian(
            sa,
            ns,
            &mut uv,
            want_cache,
            want_pg,
            self.geo.maxarad,
            &mut hessrow,
            &mut gradrow,
        );
        let local = tracer.ambient_local();
        local.hess_rows = hessrow;
        local.grad_rows = gradrow;
        res.uv = uv;
        if want_dg {
            res.dg = Some(amb_dir_grad(sa, ns, r, &uv));
        }
        if want_cache {
            let mut ra = ra;
            let mut pg = pg;
            if let Some(pg) = pg.as_ref() {
                let d0 = pg[0].abs();
                if ra[0] * d0 > 1.0 {
                    ra[0] = 1.0 / d0;
                }
                let d1 = pg[1].abs();
                if ra[1] * d1 > 1.0 {
                    ra[1] = 1.0 / d1;
                }
                if ra[0] > ra[1] {
                    ra[0] = ra[1];
                }
            }
            let g = &self.geo;
            if ra[0] < g.minarad {
                ra[0] = g.minarad;
                if ra[1] < g.minarad {
                    ra[1] = g.minarad;
                }
            }
            let d = 1.0 / wt.sqrt();
            ra[0] *= d;
            ra[1] *= d;
            if ra[1] > 2.0 * ra[0] {
                ra[1] = 2.0 * ra[0];
            }
            if ra[1] > g.maxarad {
                ra[1] = g.maxarad;
                if ra[0] > g.maxarad {
                    ra[0] = g.maxarad;
                }
            }
            if want_corral {
                res.corral = amb_corral(
                    sa,
                    ns,
                    r,
                    &uv,
                    ra[0] * g.accuracy,
                    ra[1] * g.accuracy,
                    g.minarad,
                    g.accuracy,
                );
            }
            if let Some(pg) = pg.as_mut() {
                let d = pg[0] * pg[0] * ra[0] * ra[0] + pg[1] * pg[1] * ra[1] * ra[1];
                if d > 1.0 {
                    let d = 1.0 / d.sqrt();
                    pg[0] *= d;
                    pg[1] *= d;
                }
            }
            res.ra = ra;
            res.pg = pg;
        }
        Some(res)
    }

    /// Radiance samp_hemi: stratified cosine-weighted sampling plus super-sampling.
    pub(super) fn samp_hemi<T: AmbientTracer>(
        &self,
        tracer: &mut T,
        sa: &mut Vec<HemiSample>,
        rcol: &mut Rgb,
        r: &AmbientHit,
        wt: f64,
    ) -> Option<Hemi> {
        let p = &self.params;
        // Insignificance test on the largest channel (6.0a's sintens).
        if intens(rcol) <= FTINY {
            return None;
        }
        let mut wt = wt;
        let caching = self.geo.accuracy > FTINY;
        if !caching {
            // Avoid rays dying of low weight deep in the recursion (ambcomp.c).
            let d = 0.8 * intens(rcol) * r.weight / (p.divisions as f64 * p.min_weight + 1e-20);
            if wt > d {
                wt = d;
            }
        }
        let mut n = ((p.divisions as f64 * wt).max(0.0).sqrt() + 0.5) as usize;
        let nmin = if caching { MINADIV } else { 1 };
        if n < nmin {
            n = nmin;
        }
        sa.clear();
        sa.resize(n * n, HemiSample::default());
        let mut acoef = *rcol;
        scale(&mut acoef, 1.0 / (n * n) as f64);
        let mut rng = SampleRng::new(mix(r.seed, 0x5a17));
        let ux = perpendicular(r.normal, &mut rng)?;
        let uy = r.normal.cross(ux);
        let mut hp = Hemi {
            ns: n,
            sample_ok: 0,
            acoef,
            acol: [0.0; 3],
            ux,
            uy,
        };
        for i in (0..n).rev() {
            for j in (0..n).rev() {
                hp.sample_ok += self.ambsample(tracer, sa, &mut hp, r, i, j, 0, &mut rng) as i32;
            }
        }
        *rcol = hp.acol;
        if hp.sample_ok == 0 {
            return None;
        }
        if (hp.sample_ok as usize) < n * n {
            hp.sample_ok = -hp.sample_ok;
            return Some(hp);
        }
        if hp.sample_ok as usize <= MINADIV * MINADIV {
            return Some(hp);
        }
        let nss = (p.super_samples as f64 * wt + 0.5) as i64;
        // 6.0a super-samples only when there are at least four extra samples per row.
        if nss >= 4 * n as i64 {
            self.ambsupersamp(tracer, sa, &mut hp, r, nss, &mut rng);
            *rcol = hp.acol;
        }
        Some(hp)
    }

    #[allow(clippy::too_many_arguments)]
    pub(super) fn ambsample<T: AmbientTracer>(
        &self,
        tracer: &mut T,
        sa: &mut [HemiSample],
        hp: &mut Hemi,
        r: &AmbientHit,
        i: usize,
        j: usize,
        n: u32,
        rng: &mut SampleRng,
    ) -> bool {
        let ns = hp.ns;
        let caching = self.geo.accuracy > FTINY;
        // The ray weight assumes the average reflectance when caching (ambcomp.c).
        let weight_coef = if caching { [AVGREFL; 3] } else { hp.acoef };
        let cell_seed = mix(mix(mix(r.seed, i as u64), j as u64), n as u64);
        let mut srng = SampleRng::new(cell_seed);
        // `ss`: the position in the division (unit square), `spt` its disk point.
        let mut ss = [srng.next(), srng.next()];
        let to_disk = |ss: &[f64; 2]| {
            square_to_disk(
                (j as f64 + ss[1]) / ns as f64,
                (i as f64 + ss[0]) / ns as f64,
            )
        };
        let mut spt = to_disk(&ss);
        // Radiance 6.0a's ambsample: a first sample too close to a neighbour's is traded
        // for a position from the "used car lot" (up to 20 times), then put in the middle
        // of its division at random. The lot recycles the traded positions, so the
        // positions used stay uniform over the divisions (no collision bias).
        let mut trade_ok = if n == 0 && ns >= 4 { 21 } else { 0 };
        while trade_ok > 0 {
            trade_ok -= 1;
            if !amb_collision(sa, ns, r.point, hp.ux, hp.uy, i, j, spt) {
                break;
            }
            if trade_ok > 0 {
                tracer.ambient_local().trade_lot(rng).trade(&mut ss);
            } else {
                ss = [
                    MINSDIST + (1.0 - 2.0 * MINSDIST) * rng.next(),
                    MINSDIST + (1.0 - 2.0 * MINSDIST) * rng.next(),
                ];
            }
            spt = to_disk(&ss);
        }
        let (dx, dy) = spt;
        let zd = (1.0 - dx * dx - dy * dy).max(0.0).sqrt();
        let dir = (hp.ux * dx + hp.uy * dy + r.normal * zd).normalize();
        let child_seed = mix(cell_seed, 0xa3b1_95c4);
        let Some(res) = tracer.trace_ambient(r, dir, weight_coef, r.ambient_level + 1, child_seed)
        else {
            return false;
        };
        let mut zd = res.distance;
        if zd <= FTINY {
            return false;
        }
        let mut col = res.colour;
        mult(&mut col, &hp.acoef);
        let ap = &mut sa[i * ns + j];
        if zd * ap.d < 1.0 {
            ap.d = 1.0 / zd;
        }
        if n == 0 {
            let lim = 10.0 * self.geo.cube_size + 1000.0;
            if zd > lim {
                zd = lim;
            }
            ap.p = r.point + dir * zd;
            ap.v = col;
        } else {
            for c in 0..3 {
                hp.acol[c] -= ap.v[c];
            }
            let f = 1.0 / (n as f64 + 1.0);
            scale(&mut col, f);
            scale(&mut ap.v, f * n as f64);
            add(&mut ap.v, &col);
        }
        add(&mut hp.acol, &ap.v);
        true
    }

    pub(super) fn ambsupersamp<T: AmbientTracer>(
        &self,
        tracer: &mut T,
        sa: &mut [HemiSample],
        hp: &mut Hemi,
        r: &AmbientHit,
        mut cnt: i64,
        rng: &mut SampleRng,
    ) {
        let ns = hp.ns;
        let earr = amb_diffs(sa, ns, &hp.acoef);
        let mut e2rem: f64 = earr.iter().rev().map(|&e| e as f64).sum();
        for i in 0..ns {
            for j in 0..ns {
                if e2rem <= FTINY {
                    return;
                }
                let e = earr[i * ns + j] as f64;
                let nss = (e / e2rem * cnt as f64 + rng.next()) as i64;
                let mut k = 1;
                while k <= nss {
                    if !self.ambsample(tracer, sa, hp, r, i, j, k as u32, rng) {
                        break;
                    }
                    cnt -= 1;
                    if cnt == 0 {
                        return;
                    }
                    k += 1;
                }
                e2rem -= e;
            }
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub(super) struct DoAmbient {
    /// Whether radii/gradients were computed (Radiance's return value 1, else -1).
    pub(super) full: bool,
    pub(super) uv: [DVec3; 2],
    pub(super) ra: [f64; 2],
    pub(super) pg: Option<[f64; 2]>,
    pub(super) dg: Option<[f64; 2]>,
    pub(super) corral: u32,
}

/// One hemisphere division's sample (Radiance AMBSAMP), plus the normalised Y.
#[derive(Clone, Copy, Debug, Default)]
pub struct HemiSample {
    pub(super) v: Rgb,
    pub(super) y: f64,
    /// Reciprocal distance (0: not sampled).
    pub(super) d: f64,
    pub(super) p: DVec3,
    /// `p` relative to the hemisphere's origin in its (u, v, normal) frame, with the
    /// reciprocals of its squared length and of its length.
    pub(super) l: DVec3,
    pub(super) rl2: f64,
    pub(super) rl: f64,
}

pub(super) struct Hemi {
    pub(super) ns: usize,
    pub(super) sample_ok: i32,
    pub(super) acoef: Rgb,
    pub(super) acol: Rgb,
    pub(super) ux: DVec3,
    pub(super) uy: DVec3,
}

/// Whether disk point `spt` of division (i, j) lies within MINSDIST of a division of a
/// sampled neighbour's direction, measured on the disk (Radiance 6.0a ambcollision).
#[allow(clippy::too_many_arguments)]
pub(super) fn amb_collision(
    sa: &[HemiSample],
    ns: usize,
    org: DVec3,
    ux: DVec3,
    uy: DVec3,
    i: usize,
    j: usize,
    spt: (f64, f64),
) -> bool {
    let lim = PI * MINSDIST * MINSDIST / (ns * ns) as f64;
    for ii in i.saturating_sub(1)..(i + 2).min(ns) {
        for jj in j.saturating_sub(1)..(j + 2).min(ns) {
            if ii == i && jj == j {
                continue;
            }
            let ap = &sa[ii * ns + jj];
            if ap.d <= 0.5 / FHUGE {
                continue;
            }
            let avec = (ap.p - org).normalize_or_zero();
            let dx = avec.dot(ux) - spt.0;
            let dy = avec.dot(uy) - spt.1;
            if dx * dx + dy * dy < lim {
                return true;
            }
        }
    }
    false
}

/// Minimum spacing of first samples, in divisions (Radiance 6.0a ambcomp.c MINSDIST).
pub(super) const MINSDIST: f64 = 0.2;
/// Positions in the lot of trade_patchsamp (XLOTSIZ).
pub(super) const LOT_SIZE: usize = 512;
/// The lot's "other" class: positions in no corner of the division.
pub(super) const LOT_OTHER: usize = 4;
/// Corner positions beyond which a mid-division sample is traded for a corner one.
pub(super) const LOT_CORNER_TARGET: usize =
    (LOT_SIZE as f64 * MINSDIST / (1.0 - MINSDIST)) as usize;

/// Radiance 6.0a's "used car lot" of division positions (ambcomp.c trade_patchsamp):
/// a sample position that collides is parked here and another taken out, so colliding
/// positions are used later elsewhere instead of being thrown away. Entries stay grouped
/// by class (the four corners of the division, then the rest); `bounds[c]` ends class
/// c. Radiance keeps one lot per process; here each work unit has its own, seeded from
/// the first hemisphere that needs it, so results do not depend on threads.
#[derive(Clone, Debug)]
pub struct TradeLot {
    pos: Vec<[f64; 2]>,
    bounds: [usize; LOT_OTHER + 1],
    rng: SampleRng,
}

/// Which corner (0..3) of its division a position lies in, or LOT_OTHER.
pub(super) fn lot_class(ss: &[f64; 2]) -> usize {
    if ss[0] < MINSDIST {
        if ss[1] < MINSDIST {
            return 0;
        }
        if ss[1] > 1.0 - MINSDIST {
            return 2;
        }
    } else if ss[0] > 1.0 - MINSDIST {
        if ss[1] < MINSDIST {
            return 1;
        }
        if ss[1] > 1.0 - MINSDIST {
            return 3;
        }
    }
    LOT_OTHER
}

impl TradeLot {
    pub(super) fn new(seed: u64) -> Self {
        TradeLot {
            pos: vec![[0.0; 2]; LOT_SIZE],
            bounds: [0; LOT_OTHER + 1],
            rng: SampleRng::new(seed),
        }
    }

    pub(super) fn irandom(&mut self, m: usize) -> usize {
        ((self.rng.next() * m as f64) as usize).min(m.saturating_sub(1))
    }

    /// Exchange `ss` for a parked position (trade_patchsamp).
    pub fn trade(&mut self, ss: &mut [f64; 2]) {
        let sclass = lot_class(ss);
        let mut x;
        loop {
            while self.bounds[LOT_OTHER] < LOT_SIZE {
                let k = self.bounds[LOT_OTHER];
                self.pos[k] = [self.rng.next(), self.rng.next()];
                self.bounds[LOT_OTHER] += 1;
            }
            let b = self.bounds;
            x = match sclass {
                // A mid-division sample takes a corner one once there are enough.
                LOT_OTHER => {
                    let m = if b[LOT_OTHER - 1] > LOT_CORNER_TARGET {
                        b[LOT_OTHER - 1]
                    } else {
                        LOT_SIZE
                    };
                    self.irandom(m)
                }
                0 => b[0] + self.irandom(LOT_SIZE - b[0]),
                c => {
                    let w = b[c] - b[c - 1];
                    let x = self.irandom(LOT_SIZE - w);
                    if x >= b[c - 1] {
                        x + w
                    } else {
                        x
                    }
                }
            };
            if x < LOT_SIZE {
                break;
            }
            // Trapped in a corner: start the lot afresh (as Radiance does).
            self.bounds = [0; LOT_OTHER + 1];
        }
        let repl = self.pos[x];
        let mut rclass = (0..LOT_OTHER)
            .find(|&c| x < self.bounds[c])
            .unwrap_or(LOT_OTHER);
        // Re-park so that the classes stay grouped, opening a slot in the class of `ss`.
        while rclass > sclass {
            self.pos[x] = self.pos[self.bounds[rclass - 1]];
            rclass -= 1;
            x = self.bounds[rclass];
            self.bounds[rclass] += 1;
        }
        while rclass < sclass {
            self.bounds[rclass] -= 1;
            self.pos[x] = self.pos[self.bounds[rclass]];
            x = self.bounds[rclass];
            rclass += 1;
        }
        self.pos[x] = *ss;
        *ss = repl;
    }
}

/// Variance estimate per division from neighbour differences (Radiance 6.0a
/// getambdiffs): squared differences of neighbouring samples, corrected for the number
/// of neighbours at edges and corners, then blurred to reduce the bias of
/// super-sampling. Only `(ns-1) x (ns-1)` estimates are spread, as the reference's loop
/// does (its last row and column keep only what their neighbours spread to them).
pub(super) fn amb_diffs(sa: &[HemiSample], ns: usize, acoef: &Rgb) -> Vec<f32> {
    let normf = 1.0 / (bright(acoef) + FTINY);
    let nn = ns * ns;
    // The final map first, the raw estimates after it (the reference's one allocation).
    let mut earr = vec![0f32; 2 * nn];
    let (out, raw) = earr.split_at_mut(nn);
    let d2 = |b: f64, b1: f64| {
        let d = b - b1;
        (d * d * normf / (b + b1 + FTINY)) as f32
    };
    for i in 0..ns {
        for j in 0..ns {
            let k = i * ns + j;
            let b = bright(&sa[k].v);
            if i > 0 {
                let e = d2(b, bright(&sa[k - ns].v));
                raw[k] += e;
                raw[k - ns] += e;
            }
            if j == 0 {
                continue;
            }
            let e = d2(b, bright(&sa[k - 1].v));
            raw[k] += e;
            raw[k - 1] += e;
            if i == 0 {
                continue;
            }
            let e = d2(b, bright(&sa[k - ns - 1].v));
            raw[k] += e;
            raw[k - ns - 1] += e;
        }
    }
    // Correct for the number of neighbours at corners (3 of 6) and edges (5 of 6).
    let corner = (6.0 / 3.0) as f32;
    let edge = (6.0 / 5.0) as f32;
    raw[0] *= corner;
    raw[ns - 1] *= corner;
    raw[(ns - 1) * ns] *= corner;
    raw[(ns - 1) * ns + ns - 1] *= corner;
    for i in 1..ns.saturating_sub(1) {
        raw[i * ns] *= edge;
        raw[i * ns + ns - 1] *= edge;
    }
    for j in 1..ns.saturating_sub(1) {
        raw[j] *= edge;
        raw[(ns - 1) * ns + j] *= edge;
    }
    for i in 0..ns.saturating_sub(1) {
        for j in 0..ns - 1 {
            let k = i * ns + j;
            let e = raw[k];
            out[k] += 0.5 * e + 0.125 * (raw[k + 1] + raw[k + ns]);
            out[k + 1] += 0.125 * e;
            out[k + ns] += 0.125 * e;
        }
    }
    earr.truncate(nn);
    earr
}

/// Radiance ambcorral: flag directions where a near occluder may cause a light leak.
#[allow(clippy::too_many_arguments)]
pub(super) fn amb_corral(
    sa: &[HemiSample],
    ns: usize,
    r: &AmbientHit,
    uv: &[DVec3; 2],
    r0: f64,
    r1: f64,
    minarad: f64,
    ambacc: f64,
) -> u32 {
    let max_d = 1.0 / (minarad * ambacc + 0.001);
    let ang_res = 0.5 * PI / ns as f64;
    let ang_step = ang_res / (((16.0 / PI * ang_res) as i32) as f64 + 1.01);
    if ns < 8 {
        return 0;
    }
    let mut avg_d = 0.0;
    for i in (ns >> 2)..(ns * 3 / 4) {
        for j in (ns >> 2)..(ns * 3 / 4) {
            avg_d += sa[i * ns + j].d;
        }
    }
    avg_d *= 4.0 / (ns * ns) as f64;
    if avg_d * r0 >= 1.0 || avg_d >= max_d {
        return 0;
    }
    let mut flgs: u64 = 0;
    for i in 0..ns {
        let step = if i == 0 || i == ns - 1 { 1 } else { ns - 1 };
        let mut j = 0;
        while j < ns {
            let ap = &sa[i * ns + j];
            j += step;
            if ap.d <= FTINY || ap.d >= max_d {
                continue;
            }
            let vec = ap.p - r.point;
            let u = vec.dot(uv[0]);
            let v = vec.dot(uv[1]);
            if (r0 * r0 * u * u + r1 * r1 * v * v) * ap.d * ap.d <= u * u + v * v {
                continue;
            }
            let ang = v.atan2(u);
            let mut a1 = ang - ang_res;
            while a1 <= ang + ang_res {
                let k = (16.0 / PI * (a1 + if a1 < 0.0 { 2.0 * PI } else { 0.0 })) as u32;
                if k < 64 {
                    flgs |= 1u64 << k;
                }
                a1 += ang_step;
            }
        }
    }
    flgs as u32
}

/// Shirley-Chiu concentric map of the unit square to the unit disk (Radiance square2disk).
pub(crate) fn square_to_disk(seedx: f64, seedy: f64) -> (f64, f64) {
    let a = 2.0 * seedx - 1.0;
    let b = 2.0 * seedy - 1.0;
    let (r, phi);
    if a > -b {
        if a > b {
            r = a;
            phi = (PI / 4.0) * (b / a);
        } else {
            r = b;
            phi = (PI / 4.0) * (2.0 - a / b);
        }
    } else if a < b {
        r = -a;
        phi = (PI / 4.0) * (4.0 + b / a);
    } else {
        r = -b;
        phi = if b != 0.0 {
            (PI / 4.0) * (6.0 - a / b)
        } else {
            0.0
        };
    }
    let r = r * 0.9999999999999;
    (r * phi.cos(), r * phi.sin())
}

/// A randomly oriented unit vector perpendicular to unit `v` (Radiance getperpendicular
/// with randomize on).
pub(super) fn perpendicular(v: DVec3, rng: &mut SampleRng) -> Option<DVec3> {
    let mut v1 = DVec3::new(0.5 - rng.next(), 0.5 - rng.next(), 0.5 - rng.next());
    let ord: [usize; 3] = match (rng.next() * 6.0) as u32 {
        0 => [0, 1, 2],
        1 => [0, 2, 1],
        2 => [1, 0, 2],
        3 => [1, 2, 0],
        4 => [2, 0, 1],
        _ => [2, 1, 0],
    };
    let k = (0..3)
        .rev()
        .find(|&i| -0.6 < v[ord[i]] && v[ord[i]] < 0.6)?;
    v1[ord[k]] = 1.0;
    let p = v1.cross(v);
    let l = p.length();
    (l > 0.0).then(|| p / l)
}

/// A small, fast generator for per-ray sampling (SplitMix64).
#[derive(Clone, Debug)]
pub struct SampleRng(u64);

impl SampleRng {
    pub fn new(seed: u64) -> Self {
        SampleRng(seed)
    }

    /// Uniform in [0, 1).
    #[inline]
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Combine a seed with a value into a new seed (for per-ray, per-sample streams).
#[inline]
pub fn mix(seed: u64, v: u64) -> u64 {
    let mut z = seed ^ v.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 33)).wrapping_mul(0xff51_afd7_ed55_8ccd);
    z = (z ^ (z >> 33)).wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    z ^ (z >> 33)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The trade-in lot neither loses nor invents positions (what goes in comes out
    /// later, the rest are its own uniform draws), and keeps each corner's positions in
    /// that corner's group (ambcomp.c trade_patchsamp's invariants).
    #[test]
    fn trade_lot_conserves_positions_and_keeps_corners_grouped() {
        let mut lot = TradeLot::new(7);
        let mut rng = SampleRng::new(11);
        let mut given = Vec::new();
        let mut taken = Vec::new();
        for k in 0..5000 {
            // Many corner positions, to reach the corner target and the corner switches.
            let mut ss = if k % 3 == 0 {
                [rng.next() * 0.2, rng.next() * 0.2]
            } else if k % 3 == 1 {
                [1.0 - rng.next() * 0.2, rng.next()]
            } else {
                [rng.next(), rng.next()]
            };
            given.push(ss);
            lot.trade(&mut ss);
            taken.push(ss);
            let b = lot.bounds;
            assert_eq!(b[LOT_OTHER], LOT_SIZE);
            for c in 0..LOT_OTHER {
                let lo = if c == 0 { 0 } else { b[c - 1] };
                assert!(lo <= b[c], "bounds {b:?}");
                for p in &lot.pos[lo..b[c]] {
                    assert_eq!(lot_class(p), c, "corner {c} holds {p:?}");
                }
            }
        }
        // Every position handed in is either still parked or was handed out again.
        let key = |p: &[f64; 2]| (p[0].to_bits(), p[1].to_bits());
        let mut out: std::collections::HashMap<(u64, u64), i32> = Default::default();
        for p in taken.iter().chain(&lot.pos) {
            *out.entry(key(p)).or_default() += 1;
        }
        let mut missing = 0;
        for p in &given {
            match out.get_mut(&key(p)) {
                Some(n) if *n > 0 => *n -= 1,
                _ => missing += 1,
            }
        }
        // Only a restart after being trapped in a corner drops parked positions.
        assert!(missing <= LOT_SIZE, "{missing} positions lost");
    }

    /// 6.0a's error map on a 2 x 2 hemisphere, by hand: one sample of brightness 1 among
    /// black ones; raw estimates with the corner factor 6/3, then only cell (0, 0) spreads
    /// (half to itself, an eighth to its right and lower neighbours).
    #[test]
    fn ambient_error_map_blurs_as_radiance_6() {
        let mut sa = vec![HemiSample::default(); 4];
        sa[0].v = [1.0; 3];
        let acoef = [1.0; 3];
        let e = amb_diffs(&sa, 2, &acoef);
        // d2(1, 0) = 1 / (1 + FTINY) * normf, normf = 1 / (1 + FTINY); three neighbours
        // of cell 0 differ from it: raw = (3, 1, 1, 1) d2, times 2 at every corner.
        let d2 = 1.0 / ((1.0 + FTINY) * (1.0 + FTINY));
        let raw = [6.0 * d2, 2.0 * d2, 2.0 * d2, 2.0 * d2];
        let want = [
            0.5 * raw[0] + 0.125 * (raw[1] + raw[2]),
            0.125 * raw[0],
            0.125 * raw[0],
            0.0,
        ];
        for k in 0..4 {
            assert!(
                (e[k] as f64 - want[k]).abs() < 1e-6,
                "cell {k}: {} vs {}",
                e[k],
                want[k]
            );
        }
    }
}
