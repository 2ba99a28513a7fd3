//! Nearest-photon lookups in a map's kd-tree and the density estimates built on them, as
//! 6.0a's pmapkdt.c, pmapdata.c and pmutil.c compute them (single precision where 6.0a
//! stores floats, the same visiting order, the same adaptive search radius).
//!
//! A [`Lookup`] is one thread's search state for one photon map: the bounded max-heap of
//! candidates and the adaptive radius. 6.0a keeps that radius per photon map and adapts it
//! over every lookup of the process; here each thread adapts its own (the estimate of a
//! lookup whose k nearest photons lie within the radius does not depend on it).

use crate::file::{PhotonMap, PmapType};

/// pmapdata.c: the adaptive search radius grows by this factor (squared) after a short
/// lookup, and shrinks by [`MAXDIST_DEC`] every [`MAXDIST_CNT`] full ones.
const MAXDIST_INC: f32 = 4.0;
const MAXDIST_DEC: f32 = 0.9;
const MAXDIST_CNT: u32 = 1000;
/// pmapdata.c: the initial squared radius is this times the queue length times the mean
/// squared distance to the centre of gravity over the photon count.
const MAXDIST_COEFF: u32 = 100;
/// Lookups finding no more than this many photons do not grow the radius.
const SHORT_LOOKUP_THRESH: usize = 1;
/// pmapparm.c gatherTolerance: a lookup is short below this fraction of the queue.
const GATHER_TOLERANCE: f32 = 0.5;
/// pmapdata.h PMAP_NORM_TOL: photons whose normal is within this tolerance (times 127,
/// times a random number) of perpendicular to the query normal are rejected.
const NORM_TOL: f64 = 0.02;

/// One candidate of the search queue.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct QueueNode {
    /// Photon index into the map's arrays.
    pub idx: u32,
    /// Squared distance to the query point.
    pub dist2: f32,
}

/// The rendering options of one photon map: `-ap file bwidth` and `-am`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LookupParams {
    /// Photons per density estimate (6.0a's minGather = maxGather without bias
    /// compensation).
    pub bandwidth: u32,
    /// `-am`: a fixed search radius (0: adaptive).
    pub max_dist_fix: f32,
}

/// One thread's search state for one photon map; looking up allocates nothing.
#[derive(Debug, Clone)]
pub struct Lookup {
    queue: Vec<QueueNode>,
    tail: usize,
    bandwidth: u32,
    max_dist_fix: f32,
    max_dist2: f32,
    max_dist0: f32,
    max_dist2_limit: f32,
    num_lookups: u32,
    caustic_only: bool,
}

impl Lookup {
    /// Search state for `map` with `params` (the queue holds bandwidth + 1 photons: the
    /// farthest only sets the radius).
    pub fn new(map: &PhotonMap, params: LookupParams) -> Lookup {
        let len = params.bandwidth as usize + 1;
        // pmapdata.c findPhotons' lazy initialisation (an unsigned product, then floats)
        let d0 = if params.max_dist_fix > 0.0 {
            params.max_dist_fix * params.max_dist_fix
        } else {
            (MAXDIST_COEFF.wrapping_mul(len as u32)) as f32 * map.cog_dist
                / map.num_photons() as f32
        };
        Lookup {
            queue: vec![QueueNode::default(); len],
            tail: 0,
            bandwidth: params.bandwidth,
            max_dist_fix: params.max_dist_fix,
            max_dist2: d0,
            max_dist0: d0,
            max_dist2_limit: d0,
            num_lookups: 0,
            caustic_only: false,
        }
    }

    /// The photons the last lookup found, the farthest first (a max-heap).
    pub fn found(&self) -> &[QueueNode] {
        &self.queue[..self.tail]
    }

    /// The squared search radius after the last lookup.
    pub fn max_dist2(&self) -> f32 {
        self.max_dist2
    }

    /// Find the bandwidth + 1 photons nearest `pos` whose normal faces `norm`
    /// (pmapdata.c findPhotons with its radius adaptation). `caustic_only` keeps only
    /// caustic photons of a contribution map (6.0a's lookupCaustic). `rand` gives numbers
    /// in [0, 1) for the normal test near perpendicular.
    pub fn find(
        &mut self,
        map: &PhotonMap,
        pos: [f64; 3],
        norm: Option<[f64; 3]>,
        caustic_only: bool,
        rand: &mut impl FnMut() -> f64,
    ) {
        self.tail = 0;
        self.max_dist2 = self.max_dist0;
        self.caustic_only = caustic_only && map.kind == PmapType::Contrib;
        let p = pos.map(|x| x as f32);
        let n = norm.map(|n| n.map(|x| x as f32));
        if !map.nodes.is_empty() {
            self.nearest(map, &p, n.as_ref(), rand);
        }
        let len = self.queue.len();
        if (self.tail as f32) < len as f32 * GATHER_TOLERANCE {
            if self.tail > SHORT_LOOKUP_THRESH {
                if self.max_dist_fix > 0.0 {
                    return;
                }
                if self.max_dist0 < self.max_dist2_limit {
                    self.max_dist0 *= MAXDIST_INC;
                }
            }
            self.num_lookups = 0;
        } else {
            if self.max_dist_fix > 0.0 {
                return;
            }
            self.num_lookups = (self.num_lookups + 1) % MAXDIST_CNT;
            if self.num_lookups == 0 {
                self.max_dist0 *= MAXDIST_DEC;
            }
        }
    }

    /// Visit the kd-tree below `node` (1-based) as pmapkdt.c does: the subtree on the
    /// query's side of the split first, the other only if its plane is nearer than the
    /// current radius, then the node itself (`visit` gets its 0-based index).
    fn walk(
        &mut self,
        map: &PhotonMap,
        pos: &[f32; 3],
        node: usize,
        visit: &mut impl FnMut(&mut Lookup, usize),
    ) {
        let p = &map.nodes[node - 1];
        let axis = p.axis();
        let d = pos[axis] - p.pos[axis];
        let d2 = d * d;
        let (near, far) = if d < 0.0 {
            (node << 1, (node << 1) + 1)
        } else {
            ((node << 1) + 1, node << 1)
        };
        let n = map.nodes.len();
        if near <= n {
            self.walk(map, pos, near, visit);
        }
        if d2 < self.max_dist2 && far <= n {
            self.walk(map, pos, far, visit);
        }
        visit(self, node - 1);
    }

    fn nearest(
        &mut self,
        map: &PhotonMap,
        pos: &[f32; 3],
        norm: Option<&[f32; 3]>,
        rand: &mut impl FnMut() -> f64,
    ) {
        self.walk(map, pos, 1, &mut |l: &mut Lookup, i: usize| {
            let p = &map.nodes[i];
            if let Some(nv) = norm {
                if facing(nv, &p.norm) as f64 <= NORM_TOL * 127.0 * rand() {
                    return;
                }
            }
            if l.caustic_only && !p.caustic() {
                return;
            }
            let d2 = dist2(pos, &p.pos);
            if d2 < l.max_dist2 {
                l.push(i as u32, d2);
            }
        });
    }

    /// Insert into the bounded max-heap (1-based in the arithmetic, as pmapkdt.c).
    fn push(&mut self, idx: u32, d2: f32) {
        let sq = &mut self.queue;
        let size = sq.len();
        if self.tail < size {
            self.tail += 1;
            let mut i = self.tail;
            while i > 1 && sq[(i >> 1) - 1].dist2 <= d2 {
                sq[i - 1] = sq[(i >> 1) - 1];
                i >>= 1;
            }
            sq[i - 1] = QueueNode { idx, dist2: d2 };
            if self.tail >= size {
                self.max_dist2 = sq[0].dist2;
            }
        } else {
            let mut i = 1;
            while i <= size >> 1 {
                let mut j = i << 1;
                if j < size && sq[j - 1].dist2 < sq[j].dist2 {
                    j += 1;
                }
                if d2 >= sq[j - 1].dist2 {
                    break;
                }
                sq[i - 1] = sq[j - 1];
                i = j;
            }
            sq[i - 1] = QueueNode { idx, dist2: d2 };
            self.max_dist2 = sq[0].dist2;
        }
    }

    /// The photon irradiance over pi at `pos` (pmutil.c photonDensity without bias
    /// compensation): the flux of the bandwidth nearest photons over the disk whose radius
    /// lies between the farthest two, over pi once more for the ambient normalisation.
    /// Zero with fewer than two photons found.
    pub fn density(
        &mut self,
        map: &PhotonMap,
        pos: [f64; 3],
        norm: Option<[f64; 3]>,
        caustic_only: bool,
        rand: &mut impl FnMut() -> f64,
    ) -> [f32; 3] {
        if self.bandwidth == 0 {
            return [0.0; 3];
        }
        self.find(map, pos, norm, caustic_only, rand);
        if self.tail < 2 {
            return [0.0; 3];
        }
        // queue entries 1 and 2 are the root's children: the larger is the second
        // farthest. With exactly two found, entry 2 is left from an earlier lookup (or
        // zero), as in 6.0a.
        let r2 = self.queue[1]
            .dist2
            .max(self.queue[2.min(self.queue.len() - 1)].dist2);
        let md = self.max_dist2;
        let r2 = (0.25 * ((md + r2) as f64 + 2.0 * ((md * r2) as f64).sqrt())) as f32;
        let mut irrad = [0f32; 3];
        for q in &self.queue[1..self.tail] {
            let f = &map.flux[q.idx as usize];
            irrad[0] += f[0];
            irrad[1] += f[1];
            irrad[2] += f[2];
        }
        let s = 1.0 / (std::f64::consts::PI * std::f64::consts::PI * r2 as f64);
        irrad.map(|c| (c as f64 * s) as f32)
    }

    /// A precomputed map's irradiance at `pos`: the flux of the one nearest photon facing
    /// `norm` within the mean distance to the centre of gravity (pmutil.c
    /// photonPreCompDensity), zero if there is none.
    pub fn precomputed(
        &mut self,
        map: &PhotonMap,
        pos: [f64; 3],
        norm: Option<[f64; 3]>,
        rand: &mut impl FnMut() -> f64,
    ) -> [f32; 3] {
        self.max_dist2 = map.cog_dist;
        let p = pos.map(|x| x as f32);
        let n = norm.map(|n| n.map(|x| x as f32));
        let mut best = None;
        if !map.nodes.is_empty() {
            self.nearest1(map, &p, n.as_ref(), &mut best, rand);
        }
        best.map_or([0.0; 3], |i| map.flux[i])
    }

    fn nearest1(
        &mut self,
        map: &PhotonMap,
        pos: &[f32; 3],
        norm: Option<&[f32; 3]>,
        best: &mut Option<usize>,
        rand: &mut impl FnMut() -> f64,
    ) {
        self.walk(map, pos, 1, &mut |l: &mut Lookup, i: usize| {
            let p = &map.nodes[i];
            let d2 = dist2(pos, &p.pos);
            if d2 < l.max_dist2
                && norm.is_none_or(|nv| facing(nv, &p.norm) as f64 > NORM_TOL * 127.0 * rand())
            {
                l.max_dist2 = d2;
                *best = Some(i);
            }
        });
    }
}

/// The query normal dotted with a photon's (times 127), in single precision.
fn facing(n: &[f32; 3], photon: &[i8; 3]) -> f32 {
    n[0] * photon[0] as f32 + n[1] * photon[1] as f32 + n[2] * photon[2] as f32
}

/// Squared distance in single precision (pmapkdt.c's float difference vector).
fn dist2(a: &[f32; 3], b: &[f32; 3]) -> f32 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
}
