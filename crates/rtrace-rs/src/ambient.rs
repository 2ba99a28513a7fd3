//! Radiance's ambient (indirect) calculation: cosine-weighted, stratified hemisphere
//! sampling with variance-driven super-sampling (`-ab -ad -as`), the irradiance cache
//! with Hessian-based anisotropic radii and translational/rotational gradients
//! (`-aa -ar`), the ambient value and its averaging (`-av -aw`), modifier lists
//! (`-ae -ai -aE -aI`) and Radiance-format ambient files (`-af`).
//!
//! The calculation is written over [`AmbientTracer`], the few things it needs from the
//! renderer: trace an ambient ray and test a short ray for an opaque occluder.
//!
//! Determinism: every random number is derived by hashing the seed of the ray being
//! shaded (which the renderer derives from the pixel and sample, never from a thread)
//! with the hemisphere cell and sample index. The shared cache is only read while a
//! pass renders; the values made during the pass go into one [`AmbientLocal`] per work
//! unit and are merged into the shared [`Ambient`] in the fixed order of the work units
//! at the end of the pass. So the result depends on the pass/work-unit decomposition,
//! which the caller keeps independent of the thread count, and never on scheduling.
//! A lookup also skips values made later in the reference's order of filling
//! ([`AmbientHit::order`]: rpict's scan order), as 6.0a could not have had them yet.
//! Radiance itself fills the cache in scan order; values therefore differ from the
//! reference in their noise, not in their expectation. How many values the cache ends
//! up with depends on that order, though: a value made where the cache is empty
//! around it (a coarse grid first) covers more new ground than one made at the edge of
//! covered rows (scan order). The reference rtrace fed the rays in our rpict's order
//! (seeding grids, then every 16th row, then the strips) makes 13 % fewer values than
//! in scan order, as our rpict does (scripts/check-ambient-cache-counts.sh); rtrace's
//! short passes keep its counts within a few % of the reference's.
//!
//! The sampling follows the reference Radiance 6.0a's ambcomp.c, which is newer than
//! the 5.4-era source of the project's read-only tree: first samples are kept apart on
//! the disk and traded through a lot of positions ([`TradeLot`]), super-sampling
//! starts at four extra samples per row with a blurred error map, and the Hessian and
//! gradients see the mean of the channels.

use glam::DVec3;
use std::f64::consts::PI;
use std::fmt;
use std::io::{BufRead, Read, Write};

pub mod engine;
mod file;
mod gradients;
mod lookup;
mod sampling;
mod store;

pub use file::{
    decodedir, encodedir, fmt_g, parse_ambient_file, read_ambient_value, write_ambient_value,
};
pub(crate) use sampling::square_to_disk;
pub use sampling::{mix, HemiSample, SampleRng, TradeLot};

use file::AmbientFile;
use lookup::extambient;
use store::{AmbientTree, CacheGeometry, LogSum};

/// An RGB colour in Radiance's primaries.
pub type Rgb = [f64; 3];

/// Radiance's assumed average reflectance for ray weights in the cache (ambient.h AVGREFL).
pub const AVGREFL: f64 = 0.5;
const FTINY: f64 = 1e-6;
const FHUGE: f64 = 1e10;
/// Minimum divisions per hemisphere axis when caching (ambcomp.c MINADIV).
const MINADIV: usize = 7;
/// Number of bytes of one value in a portable ambient file (ambient.h AMBVALSIZ).
pub const AMBVALSIZ: usize = 67;

/// Radiance's `bright()`: CIE Y of an RGB colour (default primaries), the renderer's one
/// definition on an array.
#[inline]
pub fn bright(c: &Rgb) -> f64 {
    crate::ray::bright(DVec3::from_array(*c))
}

/// Radiance's `scolor_mean()`: the mean of the channels (6.0a's normalisation of the
/// hemisphere samples for the Hessian and gradients).
#[inline]
pub fn channel_mean(c: &Rgb) -> f64 {
    (c[0] + c[1] + c[2]) / 3.0
}

/// Radiance's `intens()`: the largest component.
#[inline]
pub fn intens(c: &Rgb) -> f64 {
    c[0].max(c[1]).max(c[2])
}

#[inline]
fn scale(c: &mut Rgb, f: f64) {
    c[0] *= f;
    c[1] *= f;
    c[2] *= f;
}

#[inline]
fn mult(c: &mut Rgb, m: &Rgb) {
    c[0] *= m[0];
    c[1] *= m[1];
    c[2] *= m[2];
}

#[inline]
fn add(c: &mut Rgb, a: &Rgb) {
    c[0] += a[0];
    c[1] += a[1];
    c[2] += a[2];
}

/// Which modifiers take part in the ambient calculation (`-ai/-aI` include, `-ae/-aE`
/// exclude; switching between the two starts a new list, as Radiance does).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum AmbientList {
    #[default]
    All,
    Include(Vec<String>),
    Exclude(Vec<String>),
}

impl AmbientList {
    /// Whether a surface with this modifier name gets an ambient calculation.
    pub fn admits(&self, modifier: Option<&str>) -> bool {
        match (self, modifier) {
            (AmbientList::All, _) | (_, None) => true,
            (AmbientList::Include(l), Some(m)) => l.iter().any(|n| n == m),
            (AmbientList::Exclude(l), Some(m)) => !l.iter().any(|n| n == m),
        }
    }
}

/// The `-a*` options of rtrace and rpict, with Radiance's defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct AmbientParams {
    /// -av: the constant ambient value.
    pub value: Rgb,
    /// -aw: weight of -av in the running average of computed values (0: -av alone).
    pub value_weight: i32,
    /// -ab: ambient bounces.
    pub bounces: i32,
    /// -aa: accuracy; 0 switches the cache off (pure Monte Carlo).
    pub accuracy: f64,
    /// -ar: resolution (scene cube size / minimum cache radius).
    pub resolution: i32,
    /// -ad: divisions per hemisphere.
    pub divisions: i32,
    /// -as: super-samples per hemisphere.
    pub super_samples: i32,
    /// -ae -ai -aE -aI.
    pub list: AmbientList,
    /// -af: ambient file.
    pub file: Option<String>,
    /// -lw: minimum ray weight (shared with the renderer; needed for the -aa 0 division count).
    pub min_weight: f64,
}

impl Default for AmbientParams {
    /// rpict's and rtrace's defaults (rpict.c, rtmain.c).
    fn default() -> Self {
        AmbientParams {
            value: [0.0; 3],
            value_weight: 0,
            bounces: 0,
            accuracy: 0.2,
            resolution: 64,
            divisions: 512,
            super_samples: 128,
            list: AmbientList::All,
            file: None,
            min_weight: 1e-3,
        }
    }
}

/// A bad ambient option or file.
#[derive(Debug)]
pub enum AmbientError {
    Option(String),
    File { file: String, message: String },
}

impl fmt::Display for AmbientError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AmbientError::Option(m) => write!(f, "{m}"),
            AmbientError::File { file, message } => write!(f, "{message} \"{file}\""),
        }
    }
}

impl std::error::Error for AmbientError {}

/// What the ambient calculation needs to know about the ray being shaded (a subset of
/// Radiance's RAY at its intersection).
#[derive(Clone, Copy, Debug)]
pub struct AmbientHit<'a> {
    /// Intersection point (rop).
    pub point: DVec3,
    /// Unperturbed surface normal facing the incoming ray (ron).
    pub normal: DVec3,
    /// Ray weight (rweight).
    pub weight: f64,
    /// Number of ambient hemispheres this ray descends from (Radiance's static rdepth).
    pub ambient_level: u32,
    /// The ray's sampling seed (hashing it replaces Radiance's ray number).
    pub seed: u64,
    /// Modifier (material) name of the surface hit, for the -ae/-ai lists.
    pub modifier: Option<&'a str>,
    /// Where the primary ray of this path comes in the order the reference fills its
    /// cache (rpict: the pixel's place in scan order); values made later in that order
    /// are not used here, see [`Ambient::multambient`]. `u64::MAX`: every value is.
    pub order: u64,
}

/// The result of an ambient ray: its colour (not yet multiplied by the coefficient) and
/// Radiance's `raydistance()` (FHUGE or more when it left the scene).
#[derive(Clone, Copy, Debug)]
pub struct AmbientSample {
    pub colour: Rgb,
    pub distance: f64,
}

/// The renderer as the ambient calculation sees it.
pub trait AmbientTracer {
    /// Spawn an ambient ray from `parent.point` in direction `dir` (unit) and trace it,
    /// as Radiance's `rayorigin(AMBIENT, parent, weight_coef)` + `rayvalue`. The child's
    /// weight is `parent.weight * min(intens(weight_coef), 1)`; return `None` when
    /// rayorigin would refuse it (weight under -lw, depth over -lr). The child must carry
    /// `child_level` and `child_seed` so that, when its material asks for the ambient,
    /// its [`AmbientHit`] reports them back.
    fn trace_ambient(
        &mut self,
        parent: &AmbientHit,
        dir: DVec3,
        weight_coef: Rgb,
        child_level: u32,
        child_seed: u64,
    ) -> Option<AmbientSample>;

    /// Whether a non-transparent surface lies between `org` and `org + dir * dist`
    /// (the test ray of Radiance's plugaleak).
    fn occluded(&self, org: DVec3, dir: DVec3, dist: f64) -> bool;

    /// The per-work-unit cache overlay, where new values go.
    fn ambient_local(&mut self) -> &mut AmbientLocal;

    /// The same, read-only.
    fn ambient_local_ref(&self) -> &AmbientLocal;
}

/// One cached ambient value (Radiance's AMBVAL).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientValue {
    pub pos: DVec3,
    /// Encoded surface normal and u axis (Radiance dircode), as stored in files.
    pub ndir: i32,
    pub udir: i32,
    pub lvl: i32,
    pub weight: f64,
    pub rad: [f64; 2],
    pub val: Rgb,
    pub gpos: [f64; 2],
    pub gdir: [f64; 2],
    pub corral: u32,
}

/// The shared ambient state of a rendering: parameters, cache, ambient file.
pub struct Ambient {
    pub params: AmbientParams,
    geo: CacheGeometry,
    tree: AmbientTree,
    logsum: LogSum,
    /// Behind a mutex so that a shared `Ambient` can flush and hand its file on.
    file: std::sync::Mutex<Option<AmbientFile>>,
}

/// A work unit's private cache overlay: values made during the current pass, visible to
/// the work unit at once and to everyone after [`Ambient::merge`].
pub struct AmbientLocal {
    tree: AmbientTree,
    logsum: LogSum,
    /// The values made, in the order they were made, with their paths' order.
    made: Vec<(AmbientValue, u64)>,
    scratch: Vec<Vec<HemiSample>>,
    /// ambHessian's row buffers, reused.
    hess_rows: Vec<[f64; 3]>,
    grad_rows: Vec<[f64; 2]>,
    /// The work unit's lot of traded sample positions (made when first needed).
    lot: Option<Box<TradeLot>>,
}

impl AmbientLocal {
    pub fn new() -> Self {
        AmbientLocal {
            tree: AmbientTree::new(),
            logsum: LogSum::default(),
            made: Vec::new(),
            scratch: Vec::new(),
            hess_rows: Vec::new(),
            grad_rows: Vec::new(),
            lot: None,
        }
    }

    /// The unit's lot of traded sample positions; a new one is seeded from `rng`.
    fn trade_lot(&mut self, rng: &mut SampleRng) -> &mut TradeLot {
        self.lot
            .get_or_insert_with(|| Box::new(TradeLot::new(mix(rng.next().to_bits(), 0x1075))))
    }

    /// Number of values made in this overlay.
    pub fn len(&self) -> usize {
        self.made.len()
    }

    pub fn is_empty(&self) -> bool {
        self.made.is_empty()
    }

    fn take_buffer(&mut self) -> Vec<HemiSample> {
        self.scratch.pop().unwrap_or_default()
    }

    fn give_buffer(&mut self, b: Vec<HemiSample>) {
        self.scratch.push(b);
    }
}

impl Default for AmbientLocal {
    fn default() -> Self {
        Self::new()
    }
}

impl Ambient {
    /// Set up the calculation for a scene whose bounding cube (as oconv makes it) is
    /// `cube_org`, `cube_size` (Radiance setambient). `header_command` is the command line
    /// recorded in a new ambient file's header.
    pub fn new(
        params: AmbientParams,
        cube_org: DVec3,
        cube_size: f64,
        header_command: &str,
    ) -> Result<Ambient, AmbientError> {
        let accuracy = params.accuracy.max(0.0);
        let (mut minarad, mut maxarad);
        // Radiance setambres.
        if params.resolution <= 0 {
            minarad = 0.0;
            maxarad = cube_size * 0.2;
        } else {
            minarad = cube_size / params.resolution as f64;
            maxarad = (64.0 * minarad).min(cube_size * 0.2);
        }
        if minarad <= FTINY {
            minarad = 10.0 * FTINY;
        }
        if maxarad <= minarad {
            maxarad = 64.0 * minarad;
        }
        let mut amb = Ambient {
            geo: CacheGeometry {
                cube_org,
                cube_size,
                accuracy,
                minarad,
                maxarad,
            },
            params,
            tree: AmbientTree::new(),
            logsum: LogSum::default(),
            file: std::sync::Mutex::new(None),
        };
        amb.params.accuracy = accuracy;
        if let Some(name) = amb.params.file.clone().filter(|n| !n.is_empty()) {
            if accuracy <= FTINY {
                crate::rtrace::diagnostics::warning(format!(
                    "zero ambient accuracy so \"{name}\" not opened"
                ));
            } else {
                amb.open_file(&name, header_command)?;
            }
        }
        Ok(amb)
    }

    /// A copy of the cache and parameters that takes over the ambient file.
    pub fn clone_state(&self) -> Ambient {
        Ambient {
            params: self.params.clone(),
            geo: self.geo,
            tree: self.tree.clone(),
            logsum: self.logsum,
            file: std::sync::Mutex::new(self.file_slot().take()),
        }
    }

    /// Whether any caching happens (-aa > 0 and -ab > 0).
    pub fn caches(&self) -> bool {
        self.geo.accuracy > FTINY && self.params.bounces > 0 && self.params.divisions > 0
    }

    /// Number of values in the shared cache.
    pub fn cached_values(&self) -> usize {
        self.tree.vals.len()
    }

    /// Add a work unit's new values to the shared cache (and the ambient file), in the
    /// order they were made. Call in a fixed order of work units for determinism.
    pub fn merge(&mut self, local: AmbientLocal) -> Result<(), AmbientError> {
        let mut file = match self.file.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        for (v, order) in &local.made {
            self.tree.insert(&self.geo, *v, *order);
            self.logsum.add(&v.val);
            if let Some(f) = file.as_mut() {
                let mut buf = [0u8; AMBVALSIZ];
                write_ambient_value(v, &mut buf);
                f.out.write_all(&buf).map_err(|_| AmbientError::File {
                    file: f.name.clone(),
                    message: "error writing to ambient file".into(),
                })?;
            }
        }
        Ok(())
    }

    /// Flush the ambient file (Radiance ambsync).
    pub fn sync(&self) -> Result<(), AmbientError> {
        if let Some(f) = self.file_slot().as_mut() {
            f.out.flush().map_err(|_| AmbientError::File {
                file: f.name.clone(),
                message: "error writing to ambient file".into(),
            })?;
        }
        Ok(())
    }

    /// Radiance's `multambient`: multiply `aval` (the diffuse reflectance seen by the
    /// ambient, incl. any specular below -st) by the ambient irradiance/pi at `hit`.
    /// `nrm` is the perturbed normal (equal to `hit.normal` without texture).
    ///
    /// Only values made at or before `hit.order` are interpolated: 6.0a's rpict fills
    /// its cache in scan order, so a pixel never sees a value made for a pixel below it
    /// or to its right. Our passes make values out of that order (a seeding grid, the
    /// shared rows of the strips first); used before their turn, such values leak
    /// where 6.0a's do not, e.g. through a PV row's support beam onto the shadowed
    /// ground behind it (issue 17; fixtures/ambient-error). The values a pass makes
    /// are still merged only at its end, so the result does not depend on the threads.
    pub fn multambient<T: AmbientTracer>(
        &self,
        tracer: &mut T,
        aval: &mut Rgb,
        hit: &AmbientHit,
        nrm: DVec3,
    ) {
        let p = &self.params;
        let textured = nrm != hit.normal;
        if p.divisions > 0
            && (hit.ambient_level as i64) < p.bounces as i64
            && p.list.admits(hit.modifier)
        {
            if self.geo.accuracy <= FTINY {
                // -aa 0: fresh Monte Carlo every time.
                let want_dg = textured && nrm.dot(hit.normal) < 0.9999;
                let mut acol = *aval;
                let res = self.doambient(tracer, &mut acol, hit, hit.weight, want_dg, false);
                if let Some(r) = res {
                    if let (true, Some(dg)) = (r.full, r.dg) {
                        let v1 = hit.normal.cross(nrm);
                        let d = 1.0 + v1.dot(r.uv[0] * dg[0] + r.uv[1] * dg[1]);
                        if d >= 0.05 {
                            scale(&mut acol, d);
                        }
                    }
                    *aval = acol;
                    return;
                }
            } else {
                let al = hit.ambient_level as i32;
                // sumambient's narrowing of the angle limit for weak rays, computed once.
                let wpow = if hit.weight < 0.6 {
                    hit.weight.powf(0.13)
                } else {
                    1.0
                };
                let mut acol = [0.0; 3];
                let mut wsum = self.sum_tree(
                    &self.tree,
                    tracer,
                    &mut acol,
                    hit,
                    nrm,
                    al,
                    wpow,
                    0,
                    self.geo.cube_org,
                    self.geo.cube_size,
                );
                let local = tracer.ambient_local_ref();
                if !local.tree.is_empty() {
                    wsum += self.sum_tree(
                        &local.tree,
                        tracer,
                        &mut acol,
                        hit,
                        nrm,
                        al,
                        wpow,
                        0,
                        self.geo.cube_org,
                        self.geo.cube_size,
                    );
                }
                if wsum > FTINY {
                    scale(&mut acol, 1.0 / wsum);
                    mult(aval, &acol);
                    return;
                }
                if let Some(acol) = self.makeambient(tracer, hit, nrm, al) {
                    mult(aval, &acol);
                    return;
                }
            }
        }
        self.dumb_ambient(tracer.ambient_local_ref(), aval);
    }

    /// The -av value, averaged with computed values by -aw (Radiance's dumbamb).
    fn dumb_ambient(&self, local: &AmbientLocal, aval: &mut Rgb) {
        let p = &self.params;
        let n = self.logsum.n + local.logsum.n;
        let sum = self.logsum.sum + local.logsum.sum;
        if p.value_weight <= 0 || n == 0 {
            mult(aval, &p.value);
            return;
        }
        let log_avg_absorp = (1.0 - AVGREFL).ln();
        let l = bright(&p.value);
        if l > FTINY {
            let d = (l.ln() * p.value_weight as f64 + sum + log_avg_absorp * n as f64)
                / (p.value_weight as f64 + n as f64);
            scale(aval, d.exp() / l);
            mult(aval, &p.value);
        } else {
            scale(aval, (sum / n as f64 + log_avg_absorp).exp());
        }
    }

    /// Compute and store a new cache value (Radiance makeambient); the value in the
    /// units of `multambient`'s multiplier.
    fn makeambient<T: AmbientTracer>(
        &self,
        tracer: &mut T,
        r: &AmbientHit,
        rn: DVec3,
        al: i32,
    ) -> Option<Rgb> {
        let mut weight = AVGREFL.powi(al);
        if r.weight < 0.1 * weight {
            weight = 1.25 * r.weight;
        }
        let mut acol = [AVGREFL; 3];
        let res = self.doambient(tracer, &mut acol, r, weight, true, true)?;
        scale(&mut acol, 1.0 / AVGREFL);
        if !res.full || res.ra[0] <= FTINY {
            return Some(acol);
        }
        let av = AmbientValue {
            pos: r.point,
            ndir: encodedir(r.normal),
            udir: encodedir(res.uv[0]),
            lvl: al,
            weight,
            rad: res.ra,
            val: acol,
            gpos: res.pg.unwrap_or([0.0; 2]),
            gdir: res.dg.unwrap_or([0.0; 2]),
            corral: res.corral,
        };
        let local = tracer.ambient_local();
        local.tree.insert(&self.geo, av, r.order);
        local.logsum.add(&av.val);
        local.made.push((av, r.order));
        // Texture: the perturbed normal departs from the surface normal (6.0a's test).
        if rn.dot(r.normal) < 0.9999 {
            let stored = local.tree.vals.last().map(|s| (s.u, s.n));
            if let Some((u, _)) = stored {
                let w = r.normal;
                let v = w.cross(u);
                if let Some(c) = extambient(&av, [u, v, w], r.point, rn) {
                    return Some(c);
                }
                let mut c = av.val;
                scale(&mut c, 0.05);
                return Some(c);
            }
        }
        Some(acol)
    }
}

#[cfg(test)]
mod tests;
