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
/// Magic number of Radiance 5.x ambient files (colour after the directions).
const AMBMAGIC_OLD: i64 = 559;
/// Magic number of the reference Radiance 6.0a's files (colour last, as an NCOMP=3
/// spectral colour, same bytes as RGBE), which this project writes.
const AMBMAGIC: i64 = 561;
const AMBFMT: &str = "Radiance_ambval";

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

/// A value in the tree, with what sumambient's tests read first in its first 64 bytes
/// (list link, level, weight, normal, position) and the decoded frame next to them.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
struct StoredValue {
    next: u32,
    lvl: i32,
    weight: f64,
    n: DVec3,
    pos: DVec3,
    rad: [f64; 2],
    u: DVec3,
    /// n x u, the frame's v axis.
    v_ax: DVec3,
    v: AmbientValue,
    /// The [`AmbientHit::order`] of the path that made the value (0: read from a file).
    order: u64,
}

const NIL: u32 = u32::MAX;

/// An octree node. `lo`/`hi` bound the reach of every value in the node and below it:
/// a lookup outside them can take nothing from this subtree, so sumambient's traversal
/// skips it (the same values, in the same order, are summed as without the bound).
#[derive(Clone, Copy, Debug)]
struct TreeNode {
    kid: u32,
    head: u32,
    lo: [f64; 3],
    hi: [f64; 3],
    /// Bit i set: child i holds values (the others need no look).
    occupied: u8,
}

impl TreeNode {
    const EMPTY: TreeNode = TreeNode {
        kid: 0,
        head: NIL,
        lo: [f64::INFINITY; 3],
        hi: [f64::NEG_INFINITY; 3],
        occupied: 0,
    };

    #[inline]
    fn reaches(&self, p: DVec3) -> bool {
        p.x >= self.lo[0]
            && p.x <= self.hi[0]
            && p.y >= self.lo[1]
            && p.y <= self.hi[1]
            && p.z >= self.lo[2]
            && p.z <= self.hi[2]
    }

    fn extend(&mut self, pos: DVec3, reach: f64) {
        for i in 0..3 {
            self.lo[i] = self.lo[i].min(pos[i] - reach);
            self.hi[i] = self.hi[i].max(pos[i] + reach);
        }
    }
}

/// An octree of ambient values over the scene cube (Radiance's AMBTREE), values in
/// each node ordered by increasing level and decreasing weight.
#[derive(Clone, Debug)]
struct AmbientTree {
    nodes: Vec<TreeNode>,
    vals: Vec<StoredValue>,
}

impl AmbientTree {
    fn new() -> Self {
        AmbientTree {
            nodes: vec![TreeNode::EMPTY],
            vals: Vec::new(),
        }
    }

    fn is_empty(&self) -> bool {
        self.vals.is_empty()
    }

    fn insert(&mut self, geo: &CacheGeometry, av: AmbientValue, order: u64) {
        let n = decodedir(av.ndir);
        let u = decodedir(av.udir);
        let mut at = 0usize;
        let mut ck0 = geo.cube_org;
        let mut s = geo.cube_size;
        // sumambient accepts a value only where (d/r0)^2 + (u/r0)^2 + (v/r1)^2 is under
        // the accuracy squared, so within accuracy * max(r0, r1) of its position; the
        // margin covers the encoded directions' departure from an orthonormal frame.
        let reach = geo.accuracy * av.rad[0].abs().max(av.rad[1].abs()) * 1.01 + 1e-9;
        let reach = if reach.is_nan() { f64::INFINITY } else { reach };
        self.nodes[0].extend(av.pos, reach);
        // Radiance avinsert: descend while the cell is larger than the value's reach.
        while s * 0.5 > av.rad[1] * geo.accuracy {
            if self.nodes[at].kid == 0 {
                let k = self.nodes.len() as u32;
                self.nodes.extend(std::iter::repeat_n(TreeNode::EMPTY, 8));
                self.nodes[at].kid = k;
            }
            s *= 0.5;
            let mut branch = 0;
            for i in 0..3 {
                if av.pos[i] > ck0[i] + s {
                    ck0[i] += s;
                    branch |= 1 << i;
                }
            }
            self.nodes[at].occupied |= 1 << branch;
            at = self.nodes[at].kid as usize + branch;
            self.nodes[at].extend(av.pos, reach);
        }
        let idx = self.vals.len() as u32;
        self.vals.push(StoredValue {
            next: NIL,
            lvl: av.lvl,
            weight: av.weight,
            n,
            pos: av.pos,
            rad: av.rad,
            u,
            v_ax: n.cross(u),
            v: av,
            order,
        });
        // Keep the list sorted by level, then by decreasing weight (sumambient relies on it).
        let mut prev = NIL;
        let mut cur = self.nodes[at].head;
        while cur != NIL {
            let c = &self.vals[cur as usize];
            if c.lvl > av.lvl || (c.lvl == av.lvl && c.weight <= av.weight) {
                break;
            }
            prev = cur;
            cur = self.vals[cur as usize].next;
        }
        self.vals[idx as usize].next = cur;
        if prev == NIL {
            self.nodes[at].head = idx;
        } else {
            self.vals[prev as usize].next = idx;
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct CacheGeometry {
    cube_org: DVec3,
    cube_size: f64,
    accuracy: f64,
    minarad: f64,
    maxarad: f64,
}

/// Running log-average of computed values, for -aw (Radiance avsum/navsum).
#[derive(Clone, Copy, Debug, Default)]
struct LogSum {
    sum: f64,
    n: u32,
}

impl LogSum {
    fn add(&mut self, v: &Rgb) {
        let d = bright(v);
        if d > FTINY {
            self.sum += d.ln();
            self.n += 1;
        }
    }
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

struct AmbientFile {
    name: String,
    out: std::io::BufWriter<std::fs::File>,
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

    fn open_file(&mut self, name: &str, header_command: &str) -> Result<(), AmbientError> {
        let ferr = |m: &str| AmbientError::File {
            file: name.to_string(),
            message: m.to_string(),
        };
        if std::path::Path::new(name).exists() {
            let data = std::fs::read(name).map_err(|_| ferr("cannot open ambient file"))?;
            let (vals, good_len) = parse_ambient_file(&data).map_err(|m| ferr(&m))?;
            for v in vals {
                self.tree.insert(&self.geo, v, 0);
                self.logsum.add(&v.val);
            }
            let f = std::fs::OpenOptions::new().append(true).open(name);
            match f {
                Ok(f) => {
                    if good_len != data.len() {
                        crate::rtrace::diagnostics::warning(format!(
                            "ignoring last {} values in ambient file (corrupted)",
                            (data.len() - good_len) / AMBVALSIZ
                        ));
                        f.set_len(good_len as u64)
                            .map_err(|_| ferr("cannot truncate ambient file"))?;
                    }
                    *self.file_slot() = Some(AmbientFile {
                        name: name.to_string(),
                        out: std::io::BufWriter::new(f),
                    });
                }
                Err(_) => crate::rtrace::diagnostics::warning(format!(
                    "loaded {} values from read-only ambient file",
                    self.tree.vals.len()
                )),
            }
        } else {
            let f = std::fs::File::create(name).map_err(|_| ferr("cannot open ambient file"))?;
            let mut out = std::io::BufWriter::new(f);
            let p = &self.params;
            let head = format!(
                "#?RADIANCE\n{} -av {} {} {} -aw {} -ab {} -aa {} -ad {} -as {} -ar {} {}\nSOFTWARE= {}\n{}WAVELENGTH_SPLITS= 780 588 480 380\nNCOMP=3\nFORMAT={}\n\n",
                rad_cli::progname(),
                fmt_g(p.value[0]),
                fmt_g(p.value[1]),
                fmt_g(p.value[2]),
                p.value_weight,
                p.bounces,
                fmt_g(p.accuracy),
                p.divisions,
                p.super_samples,
                p.resolution,
                header_command,
                crate::rtrace::software_id(),
                rad_picture::header::capdate_lines(),
                AMBFMT
            );
            out.write_all(head.as_bytes())
                .and_then(|_| out.write_all(&[(AMBMAGIC >> 8) as u8, (AMBMAGIC & 0xff) as u8]))
                .map_err(|_| ferr("error writing to ambient file"))?;
            *self.file_slot() = Some(AmbientFile {
                name: name.to_string(),
                out,
            });
        }
        Ok(())
    }

    fn file_slot(&self) -> std::sync::MutexGuard<'_, Option<AmbientFile>> {
        match self.file.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        }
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

    #[allow(clippy::too_many_arguments)]
    fn sum_tree<T: AmbientTracer>(
        &self,
        tree: &AmbientTree,
        tracer: &T,
        acol: &mut Rgb,
        r: &AmbientHit,
        rn: DVec3,
        al: i32,
        wpow: f64,
        node: usize,
        c0: DVec3,
        s: f64,
    ) -> f64 {
        let g = &self.geo;
        let ambacc = g.accuracy;
        let minangle = 10.0 * PI / 180.0;
        let mut maxangle = minangle + ambacc;
        let mut wsum = 0.0;
        let nd = &tree.nodes[node];
        if !nd.reaches(r.point) {
            return 0.0;
        }
        if nd.kid != 0 {
            let s2 = s * 0.5;
            for i in 0..8 {
                if nd.occupied & (1 << i) == 0 || !tree.nodes[nd.kid as usize + i].reaches(r.point)
                {
                    continue;
                }
                let mut ck0 = c0;
                let mut inside = true;
                for j in 0..3 {
                    if (1 << j) & i != 0 {
                        ck0[j] += s2;
                    }
                    // OCTSCALE = 1: a value's reach may extend one cell width around it.
                    if r.point[j] < ck0[j] - s2 || r.point[j] > ck0[j] + 2.0 * s2 {
                        inside = false;
                        break;
                    }
                }
                if inside {
                    wsum += self.sum_tree(
                        tree,
                        tracer,
                        acol,
                        r,
                        rn,
                        al,
                        wpow,
                        nd.kid as usize + i,
                        ck0,
                        s2,
                    );
                }
            }
            // Radiance 6.0a's sumambient: a cell is good enough once its children gave
            // weight and the cell is larger than the smallest reach (minarad / -aa).
            if wsum >= 0.05 && s2 * ambacc > g.minarad {
                return wsum;
            }
        }
        if nd.head != NIL {
            let first = &tree.vals[nd.head as usize];
            if first.lvl <= al && r.weight < 0.6 {
                maxangle = (maxangle - PI / 2.0) * wpow + PI / 2.0;
            }
        }
        let mut cur = nd.head;
        let behind = -g.minarad * ambacc;
        let acc2 = ambacc * ambacc;
        let maxangle2 = maxangle * maxangle;
        let wlim = 0.9 * r.weight;
        while cur != NIL {
            let sv = &tree.vals[cur as usize];
            cur = sv.next;
            if sv.lvl > al || (sv.lvl == al && sv.weight < wlim) {
                break;
            }
            // Not yet made in the reference's order (see multambient).
            if sv.order > r.order {
                continue;
            }
            let w = sv.n;
            let d = w.dot(r.normal);
            if d <= 0.0 {
                continue;
            }
            let delta_r2 = 2.0 - 2.0 * d;
            if delta_r2 >= maxangle2 {
                continue;
            }
            let ck0 = r.point - sv.pos;
            let d = ck0.dot(w);
            if d < behind {
                continue;
            }
            let d = d / sv.rad[0];
            let mut delta_t2 = d * d;
            if delta_t2 >= acc2 {
                continue;
            }
            let u_ax = sv.u;
            let v_ax = sv.v_ax;
            let u = ck0.dot(u_ax);
            let d = u / sv.rad[0];
            delta_t2 += d * d;
            let v = ck0.dot(v_ax);
            let d = v / sv.rad[1];
            delta_t2 += d * d;
            if delta_t2 >= acc2 {
                continue;
            }
            let av = &sv.v;
            if av.corral != 0 && plug_a_leak(tracer, r, av, w, v.atan2(u)) {
                continue;
            }
            let Some(mut ct) = extambient(av, [u_ax, v_ax, w], r.point, rn) else {
                continue;
            };
            let d = (1.0 - delta_r2.sqrt() / maxangle) * (1.0 - delta_t2.sqrt() / ambacc);
            scale(&mut ct, d);
            add(acol, &ct);
            wsum += d;
        }
        wsum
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

    /// Radiance doambient: sample the hemisphere over `r`, put the value in `rcol`
    /// (which enters as the reflectance coefficient), and when `want_cache` compute the
    /// radii and gradients of a cache value. None on sampling failure.
    fn doambient<T: AmbientTracer>(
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
    fn doambient_in<T: AmbientTracer>(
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
    fn samp_hemi<T: AmbientTracer>(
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
    fn ambsample<T: AmbientTracer>(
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

    fn ambsupersamp<T: AmbientTracer>(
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

/// Extrapolate a cached value to point `pv`, normal `nv` (Radiance extambient). None
/// when the gradients drive it to the minimum.
fn extambient(av: &AmbientValue, uvw: [DVec3; 3], pv: DVec3, nv: DVec3) -> Option<Rgb> {
    let min_d = 0.05;
    let max_d = 20.0;
    let mut d = 1.0 + (pv - av.pos).dot(uvw[0] * av.gpos[0] + uvw[1] * av.gpos[1]);
    let v1 = uvw[2].cross(nv);
    d += v1.dot(uvw[0] * av.gdir[0] + uvw[1] * av.gdir[1]);
    let ok = d > min_d;
    d = d.clamp(min_d, max_d);
    let mut c = av.val;
    scale(&mut c, d);
    ok.then_some(c)
}

fn plug_a_leak<T: AmbientTracer>(
    tracer: &T,
    r: &AmbientHit,
    av: &AmbientValue,
    anorm: DVec3,
    ang: f64,
) -> bool {
    let cost70sq = 0.1169778;
    let ang = ang + if ang < 0.0 { 2.0 * PI } else { 0.0 };
    let bit = ((ang * (16.0 / PI)) as u32).min(31);
    if (av.corral >> bit) & 1 == 0 {
        return false;
    }
    // Aim 20 degrees above the cache value's plane, from the lookup point.
    let vdif = av.pos - r.point;
    let normdot = anorm.dot(r.normal);
    let ndotd = vdif.dot(r.normal);
    let nadotd = vdif.dot(anorm);
    let a = normdot * normdot - cost70sq;
    let b = 2.0 * (normdot * ndotd - nadotd * cost70sq);
    let c = ndotd * ndotd - vdif.dot(vdif) * cost70sq;
    let Some(t) = quadratic(a, b, c) else {
        return true;
    };
    if t[1] <= FTINY {
        return false;
    }
    let dir = vdif + anorm * t[1];
    let len = dir.length();
    if len <= 0.0 {
        return false;
    }
    tracer.occluded(r.point, dir / len, len)
}

/// Two real roots in ascending order (Radiance quadratic with 2 roots), else None.
fn quadratic(a: f64, b: f64, c: f64) -> Option<[f64; 2]> {
    let first = if a < -FTINY {
        1
    } else if a > FTINY {
        0
    } else {
        return None;
    };
    let b = b * 0.5;
    let disc = b * b - a * c;
    if disc <= FTINY * FTINY {
        return None;
    }
    let disc = disc.sqrt();
    let mut r = [0.0; 2];
    r[first] = (-b - disc) / a;
    r[1 - first] = (-b + disc) / a;
    Some(r)
}

/// Roots of x^2 + b x + c for the Hessian eigenvalues: (count, roots).
fn quadratic_roots(a: f64, b: f64, c: f64) -> (usize, [f64; 2]) {
    let first = if a < -FTINY {
        1
    } else if a > FTINY {
        0
    } else if b.abs() > FTINY {
        return (1, [-c / b, 0.0]);
    } else {
        return (0, [0.0; 2]);
    };
    let b = b * 0.5;
    let disc = b * b - a * c;
    if disc < -FTINY * FTINY {
        return (0, [0.0; 2]);
    }
    if disc <= FTINY * FTINY {
        return (1, [-b / a, 0.0]);
    }
    let disc = disc.sqrt();
    let mut r = [0.0; 2];
    r[first] = (-b - disc) / a;
    r[1 - first] = (-b + disc) / a;
    (2, r)
}

#[derive(Clone, Copy, Debug)]
struct DoAmbient {
    /// Whether radii/gradients were computed (Radiance's return value 1, else -1).
    full: bool,
    uv: [DVec3; 2],
    ra: [f64; 2],
    pg: Option<[f64; 2]>,
    dg: Option<[f64; 2]>,
    corral: u32,
}

/// One hemisphere division's sample (Radiance AMBSAMP), plus the normalised Y.
#[derive(Clone, Copy, Debug, Default)]
pub struct HemiSample {
    v: Rgb,
    y: f64,
    /// Reciprocal distance (0: not sampled).
    d: f64,
    p: DVec3,
    /// `p` relative to the hemisphere's origin in its (u, v, normal) frame, with the
    /// reciprocals of its squared length and of its length.
    l: DVec3,
    rl2: f64,
    rl: f64,
}

struct Hemi {
    ns: usize,
    sample_ok: i32,
    acoef: Rgb,
    acol: Rgb,
    ux: DVec3,
    uy: DVec3,
}

/// Whether disk point `spt` of division (i, j) lies within MINSDIST of a division of a
/// sampled neighbour's direction, measured on the disk (Radiance 6.0a ambcollision).
#[allow(clippy::too_many_arguments)]
fn amb_collision(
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
const MINSDIST: f64 = 0.2;
/// Positions in the lot of trade_patchsamp (XLOTSIZ).
const LOT_SIZE: usize = 512;
/// The lot's "other" class: positions in no corner of the division.
const LOT_OTHER: usize = 4;
/// Corner positions beyond which a mid-division sample is traded for a corner one.
const LOT_CORNER_TARGET: usize = (LOT_SIZE as f64 * MINSDIST / (1.0 - MINSDIST)) as usize;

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
fn lot_class(ss: &[f64; 2]) -> usize {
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
    fn new(seed: u64) -> Self {
        TradeLot {
            pos: vec![[0.0; 2]; LOT_SIZE],
            bounds: [0; LOT_OTHER + 1],
            rng: SampleRng::new(seed),
        }
    }

    fn irandom(&mut self, m: usize) -> usize {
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
fn amb_diffs(sa: &[HemiSample], ns: usize, acoef: &Rgb) -> Vec<f32> {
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

/// Vectors and coefficients of one edge for the Hessian/gradient (Radiance FFTRI), in
/// the tangent frame (u, v, n) of the hemisphere, where the normal is (0, 0, 1).
struct FfTri {
    r_i: DVec3,
    r_i1: DVec3,
    e_i: DVec3,
    rcp: DVec3,
    ri2_ej2: DVec3,
    i1: f64,
    i2: f64,
    rdot_r: f64,
    rdot_r1: f64,
    dot_e: f64,
    rdot_e: f64,
    dot_er: f64,
    rdot_cp: f64,
}

/// The angle between two vectors from the sine and cosine of it: arcsine by its series
/// for the small angles of neighbouring hemisphere samples (error under 3e-12 relative
/// for a sine below 0.25), atan2 otherwise. Radiance takes acos of the cosine.
#[inline]
fn vector_angle(sin_t: f64, cos_t: f64) -> f64 {
    if cos_t > 0.0 && sin_t < 0.25 {
        let x2 = sin_t * sin_t;
        let p = 143.0 / 10240.0;
        let p = p * x2 + 231.0 / 13312.0;
        let p = p * x2 + 63.0 / 2816.0;
        let p = p * x2 + 35.0 / 1152.0;
        let p = p * x2 + 5.0 / 112.0;
        let p = p * x2 + 3.0 / 40.0;
        let p = p * x2 + 1.0 / 6.0;
        sin_t * (1.0 + p * x2)
    } else {
        sin_t.atan2(cos_t)
    }
}

#[inline(always)]
fn comp_fftri(sa: &[HemiSample], n0: usize, n1: usize) -> FfTri {
    let (s0, s1) = (&sa[n0], &sa[n1]);
    let r_i = s0.l;
    let r_i1 = s1.l;
    let e_i = r_i1 - r_i;
    let rcp = r_i.cross(r_i1);
    let cp2 = rcp.dot(rcp);
    let rcp_len = 1.0 / cp2.sqrt();
    let rdot_cp = rcp_len * rcp_len;
    let dot_e = e_i.dot(e_i);
    let dot_er = e_i.dot(r_i);
    let rdot_r = s0.rl2;
    let rdot_r1 = s1.rl2;
    let norm = s0.rl * s1.rl;
    let i1 = vector_angle(cp2 * rcp_len * norm, r_i.dot(r_i1) * norm) * rcp_len;
    let i2 = (e_i.dot(r_i1) * rdot_r1 - dot_er * rdot_r + dot_e * i1) * 0.5 * rdot_cp;
    let rdot_e = 1.0 / dot_e;
    let j2 = (0.5 * (rdot_r - rdot_r1) - dot_er * i2) * rdot_e;
    FfTri {
        r_i,
        r_i1,
        e_i,
        rcp,
        ri2_ej2: r_i * i2 + e_i * j2,
        i1,
        i2,
        rdot_r,
        rdot_r1,
        dot_e,
        rdot_e,
        dot_er,
        rdot_cp,
    }
}

/// The tangent-plane part (uu, uv, vv) of Radiance's comp_hessian 3x3 matrix: only its
/// projection on the hemisphere's u and v axes reaches the radii (ambHessian's
/// eigenvectors), and in the (u, v, n) frame that projection is the upper-left block.
/// Radiance's compose_matrix(a, b) is a b^T + b a^T.
#[inline(always)]
fn comp_hessian(f: &FfTri) -> [f64; 3] {
    let d1 = f.rdot_r;
    let d2 = f.rdot_r1;
    let d3 = f.rdot_e;
    let d4 = f.dot_er;
    let i3 = (f.e_i.dot(f.r_i1) * d2 * d2 - d4 * d1 * d1 + 3.0 * f.dot_e * f.i2) * 0.25 * f.rdot_cp;
    let j3 = 0.25 * d3 * (d1 * d1 - d2 * d2) - d4 * d3 * i3;
    let k3 = d3 * (f.i2 - i3 * f.r_i.dot(f.r_i) - 2.0 * d4 * j3);
    // n x e_i with n = (0, 0, 1).
    let (nx, ny) = (-f.e_i.y, f.e_i.x);
    let (q, r, e) = (f.ri2_ej2, f.r_i, f.e_i);
    let dn = f.rcp.z;
    let dd2 = -dn * f.i2;
    let dd1 = 2.0 * dn;
    let c = -1.0 / PI;
    let m = |a: [f64; 2], b: [f64; 2]| {
        [
            2.0 * a[0] * b[0],
            a[0] * b[1] + a[1] * b[0],
            2.0 * a[1] * b[1],
        ]
    };
    let m1 = m([nx, ny], [q.x, q.y]);
    let m2 = m([r.x, r.y], [r.x, r.y]);
    let m3 = m([e.x, e.y], [e.x, e.y]);
    let m4 = m([r.x, r.y], [e.x, e.y]);
    let mut h = [0.0; 3];
    for k in 0..3 {
        let mut v = m1[k] + dd1 * (i3 * m2[k] + k3 * m3[k] + 2.0 * j3 * m4[k]);
        if k != 1 {
            v += dd2;
        }
        h[k] = v * c;
    }
    h
}

/// The tangent-plane components (u, v) of Radiance's comp_gradient.
#[inline(always)]
fn comp_gradient(f: &FfTri) -> [f64; 2] {
    let f1 = 2.0 * f.rcp.z;
    let c = 0.5 / PI;
    [
        (-f.e_i.y * f.i1 + f.ri2_ej2.x * f1) * c,
        (f.e_i.x * f.i1 + f.ri2_ej2.y * f1) * c,
    ]
}

#[inline]
fn acc3(h: &mut [f64; 3], a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], v: f64) {
    for k in 0..3 {
        h[k] += v * (a[k] + b[k] + c[k]);
    }
}

#[inline]
fn neg3(h: &mut [f64; 3]) {
    for v in h.iter_mut() {
        *v = -*v;
    }
}

/// Y of the farthest of three samples (Radiance back_ambval).
#[inline(always)]
fn back_ambval(sa: &[HemiSample], n1: usize, n2: usize, n3: usize) -> f64 {
    if sa[n1].d <= sa[n2].d {
        if sa[n1].d <= sa[n3].d {
            return sa[n1].y;
        }
        return sa[n3].y;
    }
    if sa[n2].d <= sa[n3].d {
        return sa[n2].y;
    }
    sa[n3].y
}

/// Radiance ambHessian: anisotropic radii and the translational gradient from the
/// triangulated hemisphere samples (Schwarzhaupt, Jensen & Jarosz 2012). The samples'
/// `l` must hold their positions in the (uv[0], uv[1], normal) frame.
#[allow(clippy::too_many_arguments)]
fn amb_hessian(
    sa: &[HemiSample],
    ns: usize,
    uv: &mut [DVec3; 2],
    want_ra: bool,
    want_pg: bool,
    maxarad: f64,
    hessrow: &mut Vec<[f64; 3]>,
    gradrow: &mut Vec<[f64; 2]>,
) -> ([f64; 2], Option<[f64; 2]>) {
    let ai = |i: usize, j: usize| i * ns + j;
    hessrow.clear();
    gradrow.clear();
    if want_ra {
        hessrow.resize(ns - 1, [0.0; 3]);
    }
    if want_pg {
        gradrow.resize(ns - 1, [0.0; 2]);
    }
    let mut hessian = [0.0; 3];
    let mut gradient = [0.0; 2];
    for j in 0..ns - 1 {
        let f = comp_fftri(sa, ai(0, j), ai(0, j + 1));
        if want_ra {
            hessrow[j] = comp_hessian(&f);
        }
        if want_pg {
            gradrow[j] = comp_gradient(&f);
        }
    }
    for i in 0..ns - 1 {
        let f = comp_fftri(sa, ai(i, 0), ai(i + 1, 0));
        let mut hesscol = if want_ra { comp_hessian(&f) } else { [0.0; 3] };
        let mut gradcol = if want_pg { comp_gradient(&f) } else { [0.0; 2] };
        for j in 0..ns - 1 {
            let backg = back_ambval(sa, ai(i, j), ai(i, j + 1), ai(i + 1, j));
            let f = comp_fftri(sa, ai(i, j + 1), ai(i + 1, j));
            let mut hessdia = [0.0; 3];
            let mut graddia = [0.0; 2];
            if want_ra {
                hessdia = comp_hessian(&f);
                neg3(&mut hesscol);
                acc3(&mut hessian, &hessrow[j], &hessdia, &hesscol, backg);
            }
            if want_pg {
                graddia = comp_gradient(&f);
                for k in 0..2 {
                    gradcol[k] = -gradcol[k];
                    gradient[k] += (gradrow[j][k] + graddia[k] + gradcol[k]) * backg;
                }
            }
            let f = comp_fftri(sa, ai(i + 1, j + 1), ai(i + 1, j));
            if want_ra {
                hessrow[j] = comp_hessian(&f);
            }
            if want_pg {
                gradrow[j] = comp_gradient(&f);
            }
            let backg = back_ambval(sa, ai(i + 1, j + 1), ai(i + 1, j), ai(i, j + 1));
            let f = comp_fftri(sa, ai(i, j + 1), ai(i + 1, j + 1));
            if want_ra {
                hesscol = comp_hessian(&f);
                neg3(&mut hessdia);
                acc3(&mut hessian, &hessrow[j], &hessdia, &hesscol, backg);
                if i < ns - 2 {
                    neg3(&mut hessrow[j]);
                }
            }
            if want_pg {
                gradcol = comp_gradient(&f);
                for k in 0..2 {
                    graddia[k] = -graddia[k];
                    gradient[k] += (gradrow[j][k] + graddia[k] + gradcol[k]) * backg;
                    if i < ns - 2 {
                        gradrow[j][k] = -gradrow[j][k];
                    }
                }
            }
        }
    }
    let (u0, v0) = (uv[0], uv[1]);
    let mut ra = [0.0; 2];
    if want_ra {
        ra = eigenvectors(uv, hessian, maxarad);
    }
    // The gradient on the axes as eigenvectors() left them (u, v components in the
    // original frame; its normal component is orthogonal to both axes).
    let pg = want_pg.then(|| {
        let g = u0 * gradient[0] + v0 * gradient[1];
        [g.dot(uv[0]), g.dot(uv[1])]
    });
    (ra, pg)
}

/// Radii from the eigenvalues of the tangent-plane Hessian `h` = (uu, uv, vv), turning
/// `uv` to its principal axes (Radiance eigenvectors).
fn eigenvectors(uv: &mut [DVec3; 2], h: [f64; 3], maxarad: f64) -> [f64; 2] {
    let (h00, h01, h11) = (h[0], h[1], h[2]);
    let h10 = h01;
    let (n, mut ev) = quadratic_roots(1.0, -h00 - h11, h00 * h11 - h01 * h10);
    if n == 1 {
        ev[1] = ev[0];
    }
    if n == 0 {
        return [maxarad; 2];
    }
    ev[0] = ev[0].abs();
    ev[1] = ev[1].abs();
    if ev[0] <= FTINY * FTINY || ev[1] <= FTINY * FTINY {
        return [maxarad; 2];
    }
    let (ra, slope1) = if ev[0] > ev[1] {
        (
            [(4.0 / ev[0]).sqrt().sqrt(), (4.0 / ev[1]).sqrt().sqrt()],
            ev[1],
        )
    } else {
        (
            [(4.0 / ev[1]).sqrt().sqrt(), (4.0 / ev[0]).sqrt().sqrt()],
            ev[0],
        )
    };
    if h01.abs() <= FTINY {
        return ra;
    }
    let slope1 = (slope1 - h00) / h01;
    let xmag1 = (1.0 / (1.0 + slope1 * slope1)).sqrt();
    let nb = uv[0] * xmag1 + uv[1] * (slope1 * xmag1);
    let na = uv[0] * (slope1 * xmag1) - uv[1] * xmag1;
    uv[0] = na;
    uv[1] = nb;
    ra
}

/// Radiance ambdirgrad: gradient of the value with respect to surface rotation.
fn amb_dir_grad(sa: &[HemiSample], ns: usize, r: &AmbientHit, uv: &[DVec3; 2]) -> [f64; 2] {
    let mut s = [0.0; 2];
    for ap in sa.iter() {
        let vd = ap.p - r.point;
        let gfact = ap.y / r.normal.dot(vd);
        s[0] -= uv[1].dot(vd) * gfact;
        s[1] += uv[0].dot(vd) * gfact;
    }
    let nn = (ns * ns) as f64;
    [s[0] / nn, s[1] / nn]
}

/// Radiance ambcorral: flag directions where a near occluder may cause a light leak.
#[allow(clippy::too_many_arguments)]
fn amb_corral(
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
fn perpendicular(v: DVec3, rng: &mut SampleRng) -> Option<DVec3> {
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

const DCSCALE: f64 = 11584.5;
const F1X: i32 = 0o10;
const F2Z: i32 = 0o20;
const F1SFT: i32 = 5;
const F2SFT: i32 = 18;
const FMASK: i32 = 0x1fff;

/// Radiance's 4-byte direction code (dircode.c encodedir).
pub fn encodedir(dv: DVec3) -> i32 {
    let mut dc: i32 = 0;
    let mut cd = [0i32; 3];
    for i in 0..3 {
        if dv[i] < 0.0 {
            cd[i] = (dv[i] * -DCSCALE + 0.5) as i32;
            dc |= 1 << i;
        } else {
            cd[i] = (dv[i] * DCSCALE + 0.5) as i32;
        }
    }
    if cd[0] | cd[1] | cd[2] == 0 {
        return 0;
    }
    let cm = if cd[0] <= cd[1] {
        dc |= F1X | (cd[0] << F1SFT);
        cd[1]
    } else {
        dc |= cd[1] << F1SFT;
        cd[0]
    };
    if cd[2] <= cm {
        dc |= F2Z | (cd[2] << F2SFT);
    } else {
        dc |= cm << F2SFT;
    }
    if dc == 0 {
        dc = F1X;
    }
    dc
}

/// Inverse of [`encodedir`].
pub fn decodedir(dc: i32) -> DVec3 {
    const ITAB: [[usize; 3]; 4] = [[1, 0, 2], [0, 1, 2], [1, 2, 0], [0, 2, 1]];
    if dc == 0 {
        return DVec3::ZERO;
    }
    let ndx = (((dc & F2Z) != 0) as usize) << 1 | ((dc & F1X) != 0) as usize;
    let d1 = ((dc >> F1SFT) & FMASK) as f64 * (1.0 / DCSCALE);
    let d2 = ((dc >> F2SFT) & FMASK) as f64 * (1.0 / DCSCALE);
    let der = (1.0 - d1 * d1 - d2 * d2).max(0.0).sqrt();
    let mut dv = DVec3::ZERO;
    dv[ITAB[ndx][0]] = d1;
    dv[ITAB[ndx][1]] = d2;
    dv[ITAB[ndx][2]] = der;
    for i in 0..3 {
        if dc & (1 << i) != 0 {
            dv[i] = -dv[i];
        }
    }
    dv
}

/// `%g` formatting as C printf prints it (6 significant digits).
pub fn fmt_g(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let exp = v.abs().log10().floor() as i32;
    let s = if !(-5..6).contains(&exp) {
        let m = format!("{:.5e}", v);
        // Rust prints 1.50000e3; C prints 1.5e+03.
        let (mant, e) = m.split_once('e').unwrap_or((&m, "0"));
        let mant = trim_zeros(mant);
        let e: i32 = e.parse().unwrap_or(0);
        format!("{mant}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
    } else {
        let decimals = (5 - exp).max(0) as usize;
        trim_zeros(&format!("{:.*}", decimals, v)).to_string()
    };
    // Rounding can carry into a new digit (e.g. 999999.5): recheck with the exponent form.
    s
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

fn put_int(buf: &mut Vec<u8>, v: i64, siz: usize) {
    for k in (0..siz).rev() {
        buf.push(((v >> (8 * k)) & 0xff) as u8);
    }
}

fn put_flt(buf: &mut Vec<u8>, f: f64) {
    // Radiance putflt: 4-byte mantissa of frexp scaled by 2^31-1, 1-byte exponent.
    let (mut m, mut e) = if f == 0.0 || !f.is_finite() {
        (0i64, 0i32)
    } else {
        let e = f.abs().log2().floor() as i32 + 1;
        let fr = f / 2f64.powi(e);
        ((fr * 2147483647.0) as i64, e)
    };
    if e > 127 {
        m = if m > 0 { 0x7fffffff } else { -0x7fffffff };
        e = 127;
    } else if e < -128 {
        m = 0;
        e = 0;
    }
    put_int(buf, m, 4);
    put_int(buf, e as i64, 1);
}

fn setcolr(c: &Rgb) -> [u8; 4] {
    let d = c[0].max(c[1]).max(c[2]);
    if d <= 1e-32 {
        return [0; 4];
    }
    let e = d.log2().floor() as i32 + 1;
    let f = 2f64.powi(-e) * 255.9999;
    [
        (c[0].max(0.0) * f) as u8,
        (c[1].max(0.0) * f) as u8,
        (c[2].max(0.0) * f) as u8,
        (e + 128) as u8,
    ]
}

fn colr_color(c: [u8; 4]) -> Rgb {
    if c[3] == 0 {
        return [0.0; 3];
    }
    let f = 2f64.powi(c[3] as i32 - (128 + 8));
    [
        (c[0] as f64 + 0.5) * f,
        (c[1] as f64 + 0.5) * f,
        (c[2] as f64 + 0.5) * f,
    ]
}

/// Serialise one value in Radiance's portable 67-byte layout (ambio.c writambval).
/// Serialise one value in the reference 6.0a's 67-byte layout: as ambio.c writambval,
/// but with the colour moved to the end (magic 561).
pub fn write_ambient_value(av: &AmbientValue, out: &mut [u8; AMBVALSIZ]) {
    let mut b = Vec::with_capacity(AMBVALSIZ);
    put_int(&mut b, av.lvl as i64, 1);
    put_flt(&mut b, av.weight);
    for i in 0..3 {
        put_flt(&mut b, av.pos[i] as f32 as f64);
    }
    put_int(&mut b, av.ndir as i64, 4);
    put_int(&mut b, av.udir as i64, 4);
    for v in av.rad.iter().chain(av.gpos.iter()).chain(av.gdir.iter()) {
        put_flt(&mut b, *v as f32 as f64);
    }
    put_int(&mut b, av.corral as i64, 4);
    b.extend_from_slice(&setcolr(&av.val));
    out.copy_from_slice(&b[..AMBVALSIZ]);
}

fn get_int(b: &[u8], siz: usize) -> i64 {
    let mut r: i64 = if b[0] & 0x80 != 0 {
        -256 | b[0] as i64
    } else {
        b[0] as i64
    };
    for &c in &b[1..siz] {
        r = (r << 8) | c as i64;
    }
    r
}

fn get_flt(b: &[u8]) -> f64 {
    let l = get_int(b, 4);
    if l == 0 {
        return 0.0;
    }
    let d = (l as f64 + 0.5 - if l < 0 { 1.0 } else { 0.0 }) * (1.0 / 2147483647.0);
    d * 2f64.powi(get_int(&b[4..5], 1) as i32)
}

/// Parse one 67-byte value (ambio.c readambval); None if it fails Radiance's checks.
pub fn read_ambient_value(b: &[u8]) -> Option<AmbientValue> {
    read_ambient_value_as(b, true)
}

/// Parse one value, in the 6.0a layout (`colour_last`) or the 5.x one.
fn read_ambient_value_as(b: &[u8], colour_last: bool) -> Option<AmbientValue> {
    if b.len() < AMBVALSIZ {
        return None;
    }
    let (co, fo) = if colour_last { (63, 29) } else { (29, 33) };
    let lvl = (get_int(&b[0..1], 1) & 0xff) as i32;
    let weight = get_flt(&b[1..6]);
    let pos = DVec3::new(get_flt(&b[6..11]), get_flt(&b[11..16]), get_flt(&b[16..21]));
    let ndir = get_int(&b[21..25], 4) as i32;
    let udir = get_int(&b[25..29], 4) as i32;
    let val = colr_color([b[co], b[co + 1], b[co + 2], b[co + 3]]);
    let f = |o: usize| get_flt(&b[fo + o..fo + o + 5]);
    let rad = [f(0), f(5)];
    let gpos = [f(10), f(15)];
    let gdir = [f(20), f(25)];
    let corral = get_int(&b[fo + 30..fo + 34], 4) as u32;
    let av = AmbientValue {
        pos,
        ndir,
        udir,
        lvl,
        weight,
        rad,
        val,
        gpos,
        gdir,
        corral,
    };
    let bad = |x: f64| !(-FHUGE..=FHUGE).contains(&x);
    let ok = !(bad(pos.x) || bad(pos.y) || bad(pos.z))
        && ndir != 0
        && udir != 0
        && weight > 0.0
        && weight <= 1.0
        && rad[0] > 0.0
        && rad[0] < FHUGE
        && rad[1] > 0.0
        && rad[1] < FHUGE
        && rad[0] <= rad[1] + FTINY
        && val.iter().all(|&c| (0.0..FHUGE).contains(&c))
        && !(bad(gpos[0]) || bad(gpos[1]) || bad(gdir[0]) || bad(gdir[1]));
    ok.then_some(av)
}

/// Parse a whole ambient file: its values, and the byte length up to the last good one.
pub fn parse_ambient_file(data: &[u8]) -> Result<(Vec<AmbientValue>, usize), String> {
    let mut r = std::io::Cursor::new(data);
    let mut line = String::new();
    let mut format_ok = false;
    let mut first = true;
    loop {
        line.clear();
        let n = r
            .read_line(&mut line)
            .map_err(|_| "bad ambient file".to_string())?;
        if n == 0 {
            return Err("bad ambient file".into());
        }
        if first && !line.starts_with("#?") {
            return Err("bad ambient file".into());
        }
        first = false;
        if line == "\n" {
            break;
        }
        if let Some(f) = line.strip_prefix("FORMAT=") {
            format_ok = f.trim_end() == AMBFMT;
        }
    }
    let mut magic = [0u8; 2];
    if !format_ok || r.read_exact(&mut magic).is_err() {
        return Err("bad ambient file".into());
    }
    let colour_last = match get_int(&magic, 2) {
        AMBMAGIC => true,
        AMBMAGIC_OLD => false,
        _ => return Err("bad ambient file".into()),
    };
    let start = r.position() as usize;
    let mut vals = Vec::new();
    let mut off = start;
    while off + AMBVALSIZ <= data.len() {
        match read_ambient_value_as(&data[off..off + AMBVALSIZ], colour_last) {
            Some(v) => vals.push(v),
            None => break,
        }
        off += AMBVALSIZ;
    }
    Ok((vals, off))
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

    /// An environment of radiance `sky` for directions with dir.z > 0 and `ground` below,
    /// as seen from anywhere (no geometry): the analytic case of a tilted plane under a
    /// uniform sky.
    struct Dome {
        sky: f64,
        ground: f64,
        local: AmbientLocal,
        rays: usize,
    }

    impl AmbientTracer for Dome {
        fn trace_ambient(
            &mut self,
            _p: &AmbientHit,
            dir: DVec3,
            _c: Rgb,
            _l: u32,
            _s: u64,
        ) -> Option<AmbientSample> {
            self.rays += 1;
            let l = if dir.z > 0.0 { self.sky } else { self.ground };
            Some(AmbientSample {
                colour: [l; 3],
                distance: FHUGE,
            })
        }
        fn occluded(&self, _o: DVec3, _d: DVec3, _l: f64) -> bool {
            false
        }
        fn ambient_local(&mut self) -> &mut AmbientLocal {
            &mut self.local
        }
        fn ambient_local_ref(&self) -> &AmbientLocal {
            &self.local
        }
    }

    fn hit(normal: DVec3, seed: u64) -> AmbientHit<'static> {
        AmbientHit {
            point: DVec3::ZERO,
            normal,
            weight: 1.0,
            ambient_level: 0,
            seed,
            modifier: None,
            order: u64::MAX,
        }
    }

    fn params(aa: f64, ad: i32) -> AmbientParams {
        AmbientParams {
            bounces: 1,
            accuracy: aa,
            divisions: ad,
            ..AmbientParams::default()
        }
    }

    #[test]
    fn uniform_environment_gives_its_radiance_exactly() {
        // Every sample returns L, so the cosine-weighted estimate is L whatever the
        // sample directions: only rounding error (1e-12) is allowed.
        for aa in [0.0, 0.1] {
            let amb = Ambient::new(params(aa, 256), DVec3::splat(-1.0), 2.0, "").unwrap();
            let mut t = Dome {
                sky: 3.0,
                ground: 3.0,
                local: AmbientLocal::new(),
                rays: 0,
            };
            let mut aval = [0.5, 0.25, 0.1];
            amb.multambient(&mut t, &mut aval, &hit(DVec3::Z, 7), DVec3::Z);
            for (a, e) in aval.iter().zip([1.5, 0.75, 0.3]) {
                assert!((a - e).abs() < 1e-12, "aa {aa}: {a} vs {e}");
            }
        }
    }

    #[test]
    fn tilted_plane_sees_sky_view_factor() {
        // A plane tilted by beta under a sky of radiance L, black ground: the ambient
        // value is L (1 + cos beta) / 2 (view factor to the sky). With -ad 4096
        // stratified samples the estimate's error is well under 1 % (the sky/ground
        // edge crosses about 64 of 4096 cells); the tolerance is 1 %.
        for beta in [0.0f64, 30.0, 60.0, 90.0, 120.0] {
            let b = beta.to_radians();
            let n = DVec3::new(b.sin(), 0.0, b.cos());
            let amb = Ambient::new(params(0.0, 4096), DVec3::splat(-1.0), 2.0, "").unwrap();
            let mut t = Dome {
                sky: 1.0,
                ground: 0.0,
                local: AmbientLocal::new(),
                rays: 0,
            };
            let mut aval = [1.0; 3];
            amb.multambient(&mut t, &mut aval, &hit(n, 11), n);
            let expect = (1.0 + b.cos()) / 2.0;
            assert!(
                (aval[1] - expect).abs() < 0.01,
                "beta {beta}: {} vs {expect}",
                aval[1]
            );
        }
    }

    #[test]
    fn super_sampling_keeps_the_expected_value() {
        // -ad 64 -as 64 on the tilted plane: super-samples go where neighbours differ
        // (along the sky/ground edge); averaged over 200 seeds the estimate stays within
        // 1 % of the view factor (the per-seed error is a few %; 200 seeds divide it by 14).
        let beta = 60f64.to_radians();
        let n = DVec3::new(beta.sin(), 0.0, beta.cos());
        let mut p = params(0.0, 64);
        p.super_samples = 64;
        let amb = Ambient::new(p, DVec3::splat(-1.0), 2.0, "").unwrap();
        let mut sum = 0.0;
        let mut rays = 0;
        for seed in 0..200 {
            let mut t = Dome {
                sky: 1.0,
                ground: 0.0,
                local: AmbientLocal::new(),
                rays: 0,
            };
            let mut aval = [1.0; 3];
            amb.multambient(&mut t, &mut aval, &hit(n, seed), n);
            sum += aval[1];
            rays += t.rays;
        }
        assert!(rays > 200 * 64, "super-sampling happened");
        let expect = (1.0 + beta.cos()) / 2.0;
        assert!(
            (sum / 200.0 - expect).abs() < 0.01,
            "{} vs {expect}",
            sum / 200.0
        );
    }

    #[test]
    fn same_seed_same_value_different_seed_different_noise() {
        let amb = Ambient::new(params(0.0, 64), DVec3::splat(-1.0), 2.0, "").unwrap();
        let n = DVec3::new(0.8, 0.0, 0.6);
        let run = |seed| {
            let mut t = Dome {
                sky: 1.0,
                ground: 0.2,
                local: AmbientLocal::new(),
                rays: 0,
            };
            let mut aval = [1.0; 3];
            amb.multambient(&mut t, &mut aval, &hit(n, seed), n);
            aval[0]
        };
        assert_eq!(run(5), run(5));
        assert_ne!(run(5), run(6));
    }

    /// A cache at -aa .1 -ad 128 in a 20 m cube under a uniform sky of radiance 1.
    fn open_sky_cache() -> (Ambient, Dome) {
        let amb = Ambient::new(params(0.1, 128), DVec3::splat(-10.0), 20.0, "").unwrap();
        let t = Dome {
            sky: 1.0,
            ground: 0.0,
            local: AmbientLocal::new(),
            rays: 0,
        };
        (amb, t)
    }

    #[test]
    fn cache_reuses_values_near_a_computed_one() {
        // Second lookup 1 mm away on the same plane must come from the cache (no rays).
        let (amb, mut t) = open_sky_cache();
        let mut a1 = [1.0; 3];
        amb.multambient(&mut t, &mut a1, &hit(DVec3::Z, 1), DVec3::Z);
        let rays = t.rays;
        // -ad 128 at weight 1: floor(sqrt(128) + 0.5) = 11 divisions per axis; equal
        // samples leave no variance for super-sampling.
        assert_eq!(rays, 121);
        let mut h = hit(DVec3::Z, 2);
        h.point = DVec3::new(0.001, 0.0, 0.0);
        let mut a2 = [1.0; 3];
        amb.multambient(&mut t, &mut a2, &h, DVec3::Z);
        assert_eq!(t.rays, rays);
        assert_eq!(t.local.len(), 1);
        // Open sky: the value is 1 to rounding (1e-9); 1 mm away the translational
        // gradient of sample points clamped at 1200 units moves it by ~1e-3/1200 at most.
        assert!((a1[1] - 1.0).abs() < 1e-9);
        assert!((a1[1] - a2[1]).abs() < 1e-6, "{a1:?} {a2:?}");
    }

    #[test]
    fn cache_skips_values_made_later_in_the_order_of_filling() {
        // 6.0a's rpict fills its cache in scan order: a pixel cannot use a value made
        // for a pixel after it (issue 17's seams). A value made at order 50 is not
        // used at order 49 (a new one is computed: 121 more rays, see above) and is
        // used at 50 and after (no rays); merged into the shared cache, the values
        // keep their orders; a lookup at u64::MAX (rtrace's) may use every value.
        let (amb, mut t) = open_sky_cache();
        let at = |order: u64, x: f64| {
            let mut h = hit(DVec3::Z, order.wrapping_add(1));
            h.point = DVec3::new(x, 0.0, 0.0);
            h.order = order;
            h
        };
        let mut a = [1.0; 3];
        amb.multambient(&mut t, &mut a, &at(50, 0.0), DVec3::Z);
        assert_eq!((t.rays, t.local.len()), (121, 1));
        amb.multambient(&mut t, &mut a, &at(51, 0.001), DVec3::Z);
        amb.multambient(&mut t, &mut a, &at(50, 0.001), DVec3::Z);
        assert_eq!((t.rays, t.local.len()), (121, 1));
        amb.multambient(&mut t, &mut a, &at(49, 0.001), DVec3::Z);
        assert_eq!((t.rays, t.local.len()), (242, 2));
        // The value made at 49 serves order 49 from now on.
        amb.multambient(&mut t, &mut a, &at(49, 0.002), DVec3::Z);
        assert_eq!(t.rays, 242);
        // Merged into the shared cache the orders stay with the values.
        let mut amb = amb;
        amb.merge(std::mem::take(&mut t.local)).unwrap();
        amb.multambient(&mut t, &mut a, &at(48, 0.0), DVec3::Z);
        assert_eq!(t.rays, 363);
        amb.multambient(&mut t, &mut a, &at(u64::MAX, 0.0), DVec3::Z);
        assert_eq!(t.rays, 363);
    }

    #[test]
    fn ambient_bounce_limit_and_lists_fall_back_to_av() {
        let mut p = params(0.0, 64);
        p.value = [0.1, 0.2, 0.3];
        p.list = AmbientList::Exclude(vec!["glass_mat".into()]);
        let amb = Ambient::new(p, DVec3::splat(-1.0), 2.0, "").unwrap();
        let mut t = Dome {
            sky: 1.0,
            ground: 1.0,
            local: AmbientLocal::new(),
            rays: 0,
        };
        let mut h = hit(DVec3::Z, 3);
        h.modifier = Some("glass_mat");
        let mut a = [1.0; 3];
        amb.multambient(&mut t, &mut a, &h, DVec3::Z);
        assert_eq!(a, [0.1, 0.2, 0.3]);
        h.modifier = Some("wall");
        h.ambient_level = 1; // -ab 1 reached
        let mut a = [1.0; 3];
        amb.multambient(&mut t, &mut a, &h, DVec3::Z);
        assert_eq!(a, [0.1, 0.2, 0.3]);
        assert_eq!(t.rays, 0);
    }

    #[test]
    fn direction_code_round_trips_within_radiance_accuracy() {
        // dircode.c states a maximum error of 0.0058 degrees.
        let mut rng = SampleRng::new(9);
        for _ in 0..1000 {
            let v = DVec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5).normalize();
            let w = decodedir(encodedir(v));
            let ang = v.dot(w).clamp(-1.0, 1.0).acos().to_degrees();
            assert!(ang < 0.0058, "{v} -> {w}: {ang}");
        }
    }

    #[test]
    fn ambient_value_round_trips_through_portable_format() {
        let av = AmbientValue {
            pos: DVec3::new(1.25, -3.5, 100.0),
            ndir: encodedir(DVec3::Z),
            udir: encodedir(DVec3::X),
            lvl: 1,
            weight: 0.5,
            rad: [0.25, 0.5],
            val: [0.5, 0.25, 0.125],
            gpos: [0.1, -0.2],
            gdir: [0.0, 0.3],
            corral: 0x8000_0001,
        };
        let mut b = [0u8; AMBVALSIZ];
        write_ambient_value(&av, &mut b);
        let back = read_ambient_value(&b).unwrap();
        // putflt keeps 31 bits of mantissa; f32 positions keep 24: 1e-6 relative.
        assert!((back.pos - av.pos).length() < 1e-4);
        assert_eq!(back.ndir, av.ndir);
        assert_eq!(back.corral, av.corral);
        assert!((back.rad[1] - 0.5).abs() < 1e-6);
        assert!((back.gpos[1] + 0.2).abs() < 1e-6);
        // RGBE keeps 8 bits: 1/256 relative at the largest component.
        assert!((back.val[0] - 0.5).abs() < 0.5 / 128.0);
    }

    #[test]
    fn printf_g_format() {
        assert_eq!(fmt_g(0.1), "0.1");
        assert_eq!(fmt_g(512.0), "512");
        assert_eq!(fmt_g(1e-7), "1e-07");
        assert_eq!(fmt_g(0.05), "0.05");
        assert_eq!(fmt_g(1234567.0), "1.23457e+06");
    }
}
/// The tangent-plane Hessian and gradient against Radiance's full 3x3 formulation
/// (ambcomp.c comp_hessian/comp_gradient, kept here as the oracle).
#[cfg(test)]
mod hesscmp {
    use super::*;
    /// Vectors and coefficients of one edge for the Hessian/gradient (Radiance FFTRI).
    struct OldFfTri {
        r_i: DVec3,
        r_i1: DVec3,
        e_i: DVec3,
        rcp: DVec3,
        ri2_ej2: DVec3,
        i1: f64,
        i2: f64,
    }

    fn old_comp_fftri(sa: &[HemiSample], org: DVec3, n0: usize, n1: usize) -> OldFfTri {
        let r_i = sa[n0].p - org;
        let r_i1 = sa[n1].p - org;
        let e_i = sa[n1].p - sa[n0].p;
        let rcp = r_i.cross(r_i1);
        let rdot_cp = 1.0 / rcp.dot(rcp);
        let dot_e = e_i.dot(e_i);
        let dot_er = e_i.dot(r_i);
        let rdot_r = 1.0 / r_i.dot(r_i);
        let rdot_r1 = 1.0 / r_i1.dot(r_i1);
        let i1 = (r_i.dot(r_i1) * (rdot_r * rdot_r1).sqrt())
            .clamp(-1.0, 1.0)
            .acos()
            * rdot_cp.sqrt();
        let i2 = (e_i.dot(r_i1) * rdot_r1 - dot_er * rdot_r + dot_e * i1) * 0.5 * rdot_cp;
        let j2 = (0.5 * (rdot_r - rdot_r1) - dot_er * i2) / dot_e;
        OldFfTri {
            r_i,
            r_i1,
            e_i,
            rcp,
            ri2_ej2: r_i * i2 + e_i * j2,
            i1,
            i2,
        }
    }

    type OldMat3 = [[f64; 3]; 3];

    fn old_compose_matrix(va: DVec3, vb: DVec3) -> OldMat3 {
        let mut m = [[0.0; 3]; 3];
        m[0][0] = 2.0 * va[0] * vb[0];
        m[1][1] = 2.0 * va[1] * vb[1];
        m[2][2] = 2.0 * va[2] * vb[2];
        m[0][1] = va[0] * vb[1] + va[1] * vb[0];
        m[1][0] = m[0][1];
        m[0][2] = va[0] * vb[2] + va[2] * vb[0];
        m[2][0] = m[0][2];
        m[1][2] = va[1] * vb[2] + va[2] * vb[1];
        m[2][1] = m[1][2];
        m
    }

    fn old_comp_hessian(f: &OldFfTri, nrm: DVec3) -> OldMat3 {
        let d1 = 1.0 / f.r_i.dot(f.r_i);
        let d2 = 1.0 / f.r_i1.dot(f.r_i1);
        let d3 = 1.0 / f.e_i.dot(f.e_i);
        let d4 = f.e_i.dot(f.r_i);
        let i3 = (f.e_i.dot(f.r_i1) * d2 * d2 - d4 * d1 * d1 + 3.0 / d3 * f.i2)
            / (4.0 * f.rcp.dot(f.rcp));
        let j3 = 0.25 * d3 * (d1 * d1 - d2 * d2) - d4 * d3 * i3;
        let k3 = d3 * (f.i2 - i3 / d1 - 2.0 * d4 * j3);
        let ncp = nrm.cross(f.e_i);
        let m1 = old_compose_matrix(ncp, f.ri2_ej2);
        let m2 = old_compose_matrix(f.r_i, f.r_i);
        let m3 = old_compose_matrix(f.e_i, f.e_i);
        let m4 = old_compose_matrix(f.r_i, f.e_i);
        let dn = nrm.dot(f.rcp);
        let dd2 = -dn * f.i2;
        let dd1 = 2.0 * dn;
        let mut h = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let mut v = m1[i][j] + dd1 * (i3 * m2[i][j] + k3 * m3[i][j] + 2.0 * j3 * m4[i][j]);
                if i == j {
                    v += dd2;
                }
                h[i][j] = v * (-1.0 / PI);
            }
        }
        h
    }

    fn old_neg_mat(h: &mut OldMat3) {
        for row in h.iter_mut() {
            for v in row.iter_mut() {
                *v = -*v;
            }
        }
    }

    fn old_add2hessian(hess: &mut OldMat3, a: &OldMat3, b: &OldMat3, c: &OldMat3, v: f64) {
        for i in 0..3 {
            for j in 0..3 {
                hess[i][j] += v * (a[i][j] + b[i][j] + c[i][j]);
            }
        }
    }

    fn old_comp_gradient(f: &OldFfTri, nrm: DVec3) -> DVec3 {
        let f1 = 2.0 * nrm.dot(f.rcp);
        let ncp = nrm.cross(f.e_i);
        (ncp * f.i1 + f.ri2_ej2 * f1) * (0.5 / PI)
    }

    /// Y of the farthest of three samples (Radiance old_back_ambval).
    fn old_back_ambval(sa: &[HemiSample], n1: usize, n2: usize, n3: usize) -> f64 {
        if sa[n1].d <= sa[n2].d {
            if sa[n1].d <= sa[n3].d {
                return sa[n1].y;
            }
            return sa[n3].y;
        }
        if sa[n2].d <= sa[n3].d {
            return sa[n2].y;
        }
        sa[n3].y
    }

    /// Radiance ambHessian: anisotropic radii and the translational gradient from the
    /// triangulated hemisphere samples (Schwarzhaupt, Jensen & Jarosz 2012).
    fn old_amb_hessian(
        sa: &[HemiSample],
        ns: usize,
        r: &AmbientHit,
        uv: &mut [DVec3; 2],
        want_ra: bool,
        want_pg: bool,
        maxarad: f64,
    ) -> ([f64; 2], Option<[f64; 2]>) {
        let org = r.point;
        let nrm = r.normal;
        let ai = |i: usize, j: usize| i * ns + j;
        let mut hessrow: Vec<OldMat3> = if want_ra {
            vec![[[0.0; 3]; 3]; ns - 1]
        } else {
            Vec::new()
        };
        let mut gradrow: Vec<DVec3> = if want_pg {
            vec![DVec3::ZERO; ns - 1]
        } else {
            Vec::new()
        };
        let mut hessian = [[0.0; 3]; 3];
        let mut gradient = DVec3::ZERO;
        for j in 0..ns - 1 {
            let f = old_comp_fftri(sa, org, ai(0, j), ai(0, j + 1));
            if want_ra {
                hessrow[j] = old_comp_hessian(&f, nrm);
            }
            if want_pg {
                gradrow[j] = old_comp_gradient(&f, nrm);
            }
        }
        for i in 0..ns - 1 {
            let f = old_comp_fftri(sa, org, ai(i, 0), ai(i + 1, 0));
            let mut hesscol = if want_ra {
                old_comp_hessian(&f, nrm)
            } else {
                [[0.0; 3]; 3]
            };
            let mut gradcol = if want_pg {
                old_comp_gradient(&f, nrm)
            } else {
                DVec3::ZERO
            };
            for j in 0..ns - 1 {
                let backg = old_back_ambval(sa, ai(i, j), ai(i, j + 1), ai(i + 1, j));
                let f = old_comp_fftri(sa, org, ai(i, j + 1), ai(i + 1, j));
                let mut hessdia = [[0.0; 3]; 3];
                let mut graddia = DVec3::ZERO;
                if want_ra {
                    hessdia = old_comp_hessian(&f, nrm);
                    old_neg_mat(&mut hesscol);
                    old_add2hessian(&mut hessian, &hessrow[j], &hessdia, &hesscol, backg);
                }
                if want_pg {
                    graddia = old_comp_gradient(&f, nrm);
                    gradcol = -gradcol;
                    gradient += (gradrow[j] + graddia + gradcol) * backg;
                }
                let f = old_comp_fftri(sa, org, ai(i + 1, j + 1), ai(i + 1, j));
                if want_ra {
                    hessrow[j] = old_comp_hessian(&f, nrm);
                }
                if want_pg {
                    gradrow[j] = old_comp_gradient(&f, nrm);
                }
                let backg = old_back_ambval(sa, ai(i + 1, j + 1), ai(i + 1, j), ai(i, j + 1));
                let f = old_comp_fftri(sa, org, ai(i, j + 1), ai(i + 1, j + 1));
                if want_ra {
                    hesscol = old_comp_hessian(&f, nrm);
                    old_neg_mat(&mut hessdia);
                    old_add2hessian(&mut hessian, &hessrow[j], &hessdia, &hesscol, backg);
                    if i < ns - 2 {
                        old_neg_mat(&mut hessrow[j]);
                    }
                }
                if want_pg {
                    gradcol = old_comp_gradient(&f, nrm);
                    graddia = -graddia;
                    gradient += (gradrow[j] + graddia + gradcol) * backg;
                    if i < ns - 2 {
                        gradrow[j] = -gradrow[j];
                    }
                }
            }
        }
        let mut ra = [0.0; 2];
        if want_ra {
            ra = old_eigenvectors(uv, &hessian, maxarad);
        }
        let pg = want_pg.then(|| [gradient.dot(uv[0]), gradient.dot(uv[1])]);
        (ra, pg)
    }

    /// The full 3x3 Hessian projected onto the tangent plane, then the same eigen step
    /// (the part under test is the Hessian assembly, not the eigen solution).
    fn old_eigenvectors(uv: &mut [DVec3; 2], hessian: &OldMat3, maxarad: f64) -> [f64; 2] {
        let row = |i: usize| DVec3::new(hessian[i][0], hessian[i][1], hessian[i][2]);
        let a = DVec3::new(row(0).dot(uv[0]), row(1).dot(uv[0]), row(2).dot(uv[0]));
        let b = DVec3::new(row(0).dot(uv[1]), row(1).dot(uv[1]), row(2).dot(uv[1]));
        eigenvectors(uv, [uv[0].dot(a), uv[0].dot(b), uv[1].dot(b)], maxarad)
    }

    /// Same radii and gradients up to rounding (1e-6 relative: the two differ only in
    /// the order of floating-point operations).
    #[test]
    fn tangent_plane_hessian_matches_full_matrix_form() {
        let mut rng = SampleRng::new(3);
        for trial in 0..200 {
            let ns = 7 + (trial % 20);
            let nrm = DVec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() + 0.2).normalize();
            let org = DVec3::new(rng.next(), rng.next(), rng.next());
            let ux = perpendicular(nrm, &mut rng).unwrap();
            let uy = nrm.cross(ux);
            let mut sa = vec![HemiSample::default(); ns * ns];
            for i in 0..ns {
                for j in 0..ns {
                    let (dx, dy) = square_to_disk(
                        (j as f64 + rng.next()) / ns as f64,
                        (i as f64 + rng.next()) / ns as f64,
                    );
                    let zd = (1.0 - dx * dx - dy * dy).max(0.0).sqrt();
                    let dir = (ux * dx + uy * dy + nrm * zd).normalize();
                    let dist = 0.5 + 3.0 * rng.next();
                    let s = &mut sa[i * ns + j];
                    s.p = org + dir * dist;
                    s.d = 1.0 / dist;
                    s.y = rng.next() * 10.0;
                    let rel = s.p - org;
                    s.l = DVec3::new(rel.dot(ux), rel.dot(uy), rel.dot(nrm));
                    s.rl2 = 1.0 / s.l.dot(s.l);
                    s.rl = s.rl2.sqrt();
                }
            }
            let hit = AmbientHit {
                point: org,
                normal: nrm,
                weight: 1.0,
                ambient_level: 0,
                seed: 0,
                modifier: None,
                order: u64::MAX,
            };
            let mut uv_old = [ux, uy];
            let (ra_o, pg_o) = old_amb_hessian(&sa, ns, &hit, &mut uv_old, true, true, 100.0);
            let mut uv_new = [ux, uy];
            let (mut hr, mut gr) = (Vec::new(), Vec::new());
            let (ra_n, pg_n) =
                amb_hessian(&sa, ns, &mut uv_new, true, true, 100.0, &mut hr, &mut gr);
            for k in 0..2 {
                assert!((ra_o[k] - ra_n[k]).abs() <= 1e-6 * ra_o[k].abs(), "ra");
                let (a, b) = (pg_o.unwrap()[k], pg_n.unwrap()[k]);
                assert!((a - b).abs() <= 1e-6 * (a.abs() + b.abs()) + 1e-12, "pg");
            }
        }
    }
}
