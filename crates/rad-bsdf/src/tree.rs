//! Tensor trees (bsdf_t.c's variable-resolution BSDFs): the tree as the files encode it
//! (nested braces, 2^n branches or a 2^(n k) grid of values per node), kept in two flat
//! arrays; lookups by Shirley-Chiu coordinates for isotropic (3D) and anisotropic (4D)
//! trees; the box averages behind the hemispherical values; and the cumulative
//! distributions for sampling, made once per input cell on first use and kept (a
//! `OnceLock` per cell: later lookups and samples never allocate or lock).

use crate::error::BsdfError;
use crate::geom::{disk_to_square, spin, square_to_disk};
use glam::DVec3;
use std::f64::consts::PI;
use std::sync::OnceLock;

const FTINY: f64 = 1e-6;
/// Deepest nesting accepted: 2^-24 of the unit square is far below any measurement.
const MAX_DEPTH: usize = 24;
/// The input-cell grid of the distribution cache is at most 1024 per dimension.
const MIN_QUANTUM: f64 = 1.0 / 1024.0;

/// A node: a branch (`log2 < 0`, its 2^ndim children from `start` in the node array) or
/// a grid of 2^(ndim log2) values from `start` in the value array (dimension 0 the most
/// significant).
#[derive(Debug, Clone, Copy)]
struct Node {
    log2: i8,
    start: u32,
}

/// Which scattering a tree holds (bsdf_t.h SD_FREFL ... SD_BXMIT).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TreeSide {
    FrontRefl,
    BackRefl,
    FrontTrans,
    BackTrans,
}

/// A tensor tree of `ndim` (3 or 4) dimensions.
#[derive(Debug, Clone)]
pub struct Tree {
    pub ndim: usize,
    nodes: Vec<Node>,
    values: Vec<f32>,
}

/// Widths and corners of exiting cells in bsdf_t.c's integer units: 2^16 per side of the
/// unit square (its iwbits, half the bits of an unsigned).
const IW_BITS: u32 = 16;
const IW_MAX: f64 = (1u64 << IW_BITS) as f64;
/// The cumulative sums run in unsigned 32-bit steps (bsdf_t.c cumlmax).
const CUML_MAX: u32 = u32::MAX;

/// One entry of a distribution: the Hilbert index (16-bit curve) of the corner where the
/// curve enters an exiting cell, and the cumulative value of the cells before it, scaled
/// to [0, 2^32) (bsdf_t.c's carr entries, sorted by index).
#[derive(Debug, Clone, Copy)]
struct Entry {
    hndx: u32,
    cuml: u32,
}

/// The cumulative distribution of exiting directions for one input cell.
#[derive(Debug, Clone)]
pub struct TreeCdf {
    /// Directional hemispherical value (pi x sum of value x area).
    pub total: f64,
    /// Projected solid angles of the smallest and the largest exiting cell.
    pub psa_min: f64,
    pub psa_max: f64,
    /// The scattering the samples are of (the reversed side under reciprocity).
    side: TreeSide,
    isotropic: bool,
    /// The cells along the Hilbert curve, then a closing entry (index and sum at their
    /// maxima) that bounds the last one.
    entries: Vec<Entry>,
}

/// A tree with its side and its distribution cache.
#[derive(Debug)]
pub struct TreeBsdf {
    pub side: TreeSide,
    pub tree: Tree,
    /// The colour of a coloured file (bsdf_t.c stc[tt_u], stc[tt_v]); None for grey.
    pub colour: Option<crate::tree_colour::TreeColour>,
    /// Input-cell size of the distribution cache (bsdf_t.c's quantum).
    quantum: f64,
    nbins: usize,
    /// Cached distributions, forward and (4D only) reversed, one per input cell.
    fwd: Vec<OnceLock<Box<TreeCdf>>>,
    rev: Vec<OnceLock<Box<TreeCdf>>>,
}

/// The text tokens of ScatteringData.
pub(crate) struct Tokens<'a> {
    pub(crate) s: &'a [u8],
    pub(crate) pos: usize,
    pub(crate) depth: usize,
}

impl<'a> Tokens<'a> {
    pub(crate) fn peek(&mut self) -> Option<u8> {
        while self.pos < self.s.len() && self.s[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        self.s.get(self.pos).copied()
    }
    pub(crate) fn eat(&mut self, c: u8) -> bool {
        if self.peek() == Some(c) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    /// Words from here to the closing brace (bsdf_t.c count_values).
    fn count_values(&self) -> usize {
        let mut n = 0;
        let mut p = self.pos;
        let s = self.s;
        loop {
            while p < s.len() && s[p].is_ascii_whitespace() {
                p += 1;
            }
            if p >= s.len() || s[p] == b'}' {
                return n;
            }
            while p < s.len() && !s[p].is_ascii_whitespace() && s[p] != b',' && s[p] != b'}' {
                p += 1;
            }
            n += 1;
            while p < s.len() && s[p].is_ascii_whitespace() {
                p += 1;
            }
            if p < s.len() && s[p] == b',' {
                p += 1;
            }
        }
    }
    /// One real number (C's atof on a word fskip() accepts); None if not a number.
    pub(crate) fn real(&mut self) -> Option<f64> {
        self.peek()?;
        let start = self.pos;
        let s = self.s;
        let mut p = start;
        if p < s.len() && (s[p] == b'+' || s[p] == b'-') {
            p += 1;
        }
        let digits = |p: &mut usize| {
            let b = *p;
            while *p < s.len() && s[*p].is_ascii_digit() {
                *p += 1;
            }
            *p > b
        };
        let mut any = digits(&mut p);
        if p < s.len() && s[p] == b'.' {
            p += 1;
            any |= digits(&mut p);
        }
        if !any {
            return None;
        }
        if p < s.len() && (s[p] == b'e' || s[p] == b'E') {
            let save = p;
            p += 1;
            if p < s.len() && (s[p] == b'+' || s[p] == b'-') {
                p += 1;
            }
            if !digits(&mut p) {
                p = save;
            }
        }
        // fskip() wants the number to end at white space, a comma or a brace
        if p < s.len() && !s[p].is_ascii_whitespace() && s[p] != b',' && s[p] != b'}' {
            return None;
        }
        let v = std::str::from_utf8(&s[start..p])
            .ok()?
            .parse::<f64>()
            .ok()?;
        self.pos = p;
        Some(v)
    }
}

/// Whether a value of a file fits the f32 the data are kept in: 6.0a stores a larger one
/// (or atof's infinity for "1e502") as an infinite float and then sums infinities, so a
/// file with one is refused here.
pub(crate) fn in_value_range(v: f64) -> bool {
    v.abs() <= f32::MAX as f64
}

impl Tree {
    /// Parse ScatteringData text (`{ ... }`) of an `ndim`-dimensional tree; negative
    /// values become 0 as in 6.0a (`negatives` counts them).
    pub fn parse(text: &str, ndim: usize, negatives: &mut usize) -> Result<Tree, String> {
        let mut t = Tree {
            ndim,
            nodes: vec![Node { log2: 0, start: 0 }],
            values: Vec::new(),
        };
        let mut tok = Tokens {
            s: text.as_bytes(),
            pos: 0,
            depth: 0,
        };
        t.parse_node(&mut tok, 0, negatives)?;
        if tok.peek().is_some() {
            return Err("Extra characters at end of ScatteringData".into());
        }
        Ok(t)
    }

    fn parse_node(
        &mut self,
        tok: &mut Tokens,
        slot: usize,
        negatives: &mut usize,
    ) -> Result<(), String> {
        if !tok.eat(b'{') {
            return Err("Missing '{' in tensor tree".into());
        }
        tok.depth += 1;
        if tok.depth > MAX_DEPTH {
            return Err(format!("tensor tree nested deeper than {MAX_DEPTH} levels"));
        }
        if tok.peek() == Some(b'{') {
            let first = self.nodes.len();
            let nch = 1usize << self.ndim;
            self.nodes
                .extend(std::iter::repeat_n(Node { log2: 0, start: 0 }, nch));
            self.nodes[slot] = Node {
                log2: -1,
                start: first as u32,
            };
            for k in 0..nch {
                self.parse_node(tok, first + k, negatives)?;
            }
        } else {
            let n = tok.count_values();
            let mut bits = 0usize;
            while bits < 64 && (1u64 << bits) != n as u64 {
                bits += self.ndim;
            }
            if bits >= 64 || bits / self.ndim > 30 {
                return Err("Illegal value count in tensor tree".into());
            }
            let start = self.values.len();
            for _ in 0..n {
                let Some(v) = tok.real() else {
                    return Err("Real format error in tensor tree".into());
                };
                if !in_value_range(v) {
                    return Err(format!("value {v:e} out of range in tensor tree"));
                }
                tok.eat(b',');
                let v = if v < 0.0 {
                    *negatives += 1;
                    0.0
                } else {
                    v
                };
                self.values.push(v as f32);
            }
            self.nodes[slot] = Node {
                log2: (bits / self.ndim) as i8,
                start: start as u32,
            };
        }
        if !tok.eat(b'}') {
            return Err("Missing '}' in tensor tree".into());
        }
        tok.depth -= 1;
        tok.eat(b',');
        Ok(())
    }

    fn grid(&self, n: Node) -> &[f32] {
        let len = 1usize << (self.ndim * n.log2 as usize);
        &self.values[n.start as usize..n.start as usize + len]
    }

    /// The value at `pos` in the unit hypercube, and the width of its leaf (SDlookupTre).
    pub fn lookup(&self, pos: &[f64; 4]) -> (f32, f64) {
        let mut p = *pos;
        let mut n = self.nodes[0];
        let mut width = 1.0;
        while n.log2 < 0 {
            let mut k = 0;
            width *= 0.5;
            for (i, x) in p.iter_mut().enumerate().take(self.ndim) {
                *x *= 2.0;
                if *x >= 1.0 {
                    k |= 1 << i;
                    *x -= 1.0;
                }
            }
            n = self.nodes[n.start as usize + k];
        }
        if n.log2 == 0 {
            return (self.values[n.start as usize], width);
        }
        let res = (1usize << n.log2) as f64;
        let mut idx = 0usize;
        let mut shift = 0;
        for i in (0..self.ndim).rev() {
            let c = ((res * p[i]) as usize).min((1 << n.log2) - 1);
            idx += c << shift;
            shift += n.log2 as usize;
        }
        (self.values[n.start as usize + idx], width / res)
    }

    /// Every leaf: its index in the value array, corner and width (SDtraverseTre over
    /// the whole tree).
    pub(crate) fn leaves(&self, f: &mut dyn FnMut(usize, &[f64; 4], f64)) {
        self.traverse(&[0.0; 4], 0, f);
    }

    /// The average over the box [bmin, bmax) of the unit hypercube (SDavgTreBox).
    pub(crate) fn avg(&self, bmin: &[f64; 4], bmax: &[f64; 4]) -> f64 {
        self.avg_box(self.nodes[0], bmin, bmax)
    }

    pub(crate) fn value_at(&self, k: usize) -> f32 {
        self.values[k]
    }

    pub(crate) fn values_mut(&mut self) -> &mut [f32] {
        &mut self.values
    }

    /// Width of the smallest leaf (SDsmallestLeaf).
    fn smallest_leaf(&self, n: Node) -> f64 {
        if n.log2 < 0 {
            let mut m: f64 = 1.0;
            for k in 0..1usize << self.ndim {
                m = m.min(self.smallest_leaf(self.nodes[n.start as usize + k]));
            }
            0.5 * m
        } else {
            1.0 / (1u64 << n.log2) as f64
        }
    }

    /// The average over the box [bmin, bmax) of the unit hypercube (SDavgTreBox).
    fn avg_box(&self, n: Node, bmin: &[f64; 4], bmax: &[f64; 4]) -> f64 {
        for i in 0..self.ndim {
            if bmin[i] >= 1.0 || bmax[i] <= 0.0 || bmin[i] >= bmax[i] {
                return 0.0;
            }
        }
        if n.log2 < 0 {
            let (mut sum, mut wsum) = (0.0, 1e-20);
            for k in (0..1usize << self.ndim).rev() {
                let mut w = 1.0;
                let (mut smin, mut smax) = ([0.0; 4], [0.0; 4]);
                for i in (0..self.ndim).rev() {
                    smin[i] = 2.0 * bmin[i];
                    smax[i] = 2.0 * bmax[i];
                    if k & (1 << i) != 0 {
                        smin[i] -= 1.0;
                        smax[i] -= 1.0;
                    }
                    smin[i] = smin[i].max(0.0);
                    smax[i] = smax[i].min(1.0);
                    if smin[i] >= smax[i] {
                        w = 0.0;
                        break;
                    }
                    w *= smax[i] - smin[i];
                }
                if w > 1e-10 {
                    sum += w * self.avg_box(self.nodes[n.start as usize + k], &smin, &smax);
                    wsum += w;
                }
            }
            return sum / wsum;
        }
        let res = 1usize << n.log2;
        let (mut imin, mut imax) = ([0usize; 4], [0usize; 4]);
        let mut count = 1usize;
        for i in 0..self.ndim {
            imin[i] = if bmin[i] <= 0.0 {
                0
            } else {
                (res as f64 * bmin[i]) as usize
            };
            imax[i] = if bmax[i] >= 1.0 {
                res
            } else {
                ((res as f64 * bmax[i] + 0.999999) as usize).min(res)
            };
            count *= imax[i].saturating_sub(imin[i]);
        }
        if count == 0 {
            return 0.0;
        }
        let g = self.grid(n);
        let mut sum = 0.0;
        let mut c = imin;
        'outer: loop {
            let idx = c[..self.ndim].iter().fold(0, |a, &x| (a << n.log2) + x);
            sum += g[idx] as f64;
            let mut i = self.ndim;
            loop {
                if i == 0 {
                    break 'outer;
                }
                i -= 1;
                c[i] += 1;
                if c[i] < imax[i] {
                    break;
                }
                c[i] = imin[i];
            }
        }
        sum / count as f64
    }

    /// Visit the leaves whose extent along the dimensions in `cmask` holds `pos`: the
    /// callback gets each leaf's index in the value array, corner and width
    /// (SDtraverseTre).
    fn traverse(&self, pos: &[f64; 4], cmask: u32, f: &mut dyn FnMut(usize, &[f64; 4], f64)) {
        self.traverse_node(self.nodes[0], pos, cmask, &[0.0; 4], 1.0, f);
    }

    fn traverse_node(
        &self,
        n: Node,
        pos: &[f64; 4],
        cmask: u32,
        cmin: &[f64; 4],
        csiz: f64,
        f: &mut dyn FnMut(usize, &[f64; 4], f64),
    ) {
        let nd = self.ndim;
        if n.log2 < 0 {
            let half = csiz * 0.5;
            for k in 0..1usize << nd {
                let mut b = *cmin;
                let mut skip = false;
                for i in 0..nd {
                    let upper = k & (1 << i) != 0;
                    if cmask & (1 << i) != 0 && (pos[i] >= cmin[i] + half) != upper {
                        skip = true;
                        break;
                    }
                    if upper {
                        b[i] += half;
                    }
                }
                if !skip {
                    self.traverse_node(self.nodes[n.start as usize + k], pos, cmask, &b, half, f);
                }
            }
            return;
        }
        if n.log2 == 0 {
            f(n.start as usize, cmin, csiz);
            return;
        }
        let res = 1usize << n.log2;
        let w = csiz / res as f64;
        let (mut lo, mut hi) = ([0usize; 4], [1usize; 4]);
        for i in 0..nd {
            if cmask & (1 << i) != 0 {
                let c = (((pos[i] - cmin[i]) / w).max(0.0) as usize).min(res - 1);
                lo[i] = c;
                hi[i] = c + 1;
            } else {
                lo[i] = 0;
                hi[i] = res;
            }
        }
        let mut c = lo;
        loop {
            let mut idx = 0;
            let mut corner = [0.0; 4];
            for i in 0..nd {
                idx = (idx << n.log2) + c[i];
                corner[i] = cmin[i] + w * c[i] as f64;
            }
            f(n.start as usize + idx, &corner, w);
            let mut i = nd;
            loop {
                if i == 0 {
                    return;
                }
                i -= 1;
                c[i] += 1;
                if c[i] < hi[i] {
                    break;
                }
                c[i] = lo[i];
            }
        }
    }

    /// The smallest value, over the half of an isotropic tree that is used (SDgetTreMin
    /// as subtract_min_Y calls it), starting from `vmin`.
    fn min_value(&self, n: Node, used_half: bool, mut vmin: f32) -> f32 {
        if n.log2 < 0 {
            for k in 0..1usize << self.ndim {
                if used_half && k & 1 != 0 {
                    continue;
                }
                vmin = self.min_value(self.nodes[n.start as usize + k], false, vmin);
            }
            return vmin;
        }
        let g = self.grid(n);
        let g = if used_half && n.log2 > 0 {
            &g[..g.len() / 2]
        } else {
            g
        };
        g.iter().copied().fold(vmin, f32::min)
    }

    /// Take the smallest value out of every leaf as a diffuse part and return its
    /// hemispherical value (bsdf_t.c subtract_min_Y: not below 0.01/pi, not at or above
    /// 1.5/pi).
    pub fn subtract_min(&mut self) -> f64 {
        let vmaxmin = (1.5 / PI) as f32;
        let root = self.nodes[0];
        let vmin = if self.ndim == 3 {
            if root.log2 == 0 {
                self.values[root.start as usize]
            } else {
                self.min_value(root, true, vmaxmin)
            }
        } else {
            self.min_value(root, false, f32::MAX)
        };
        if vmin >= vmaxmin || vmin as f64 <= 0.01 / PI {
            return 0.0;
        }
        for v in &mut self.values {
            *v = (*v - vmin).max(0.0);
        }
        PI * vmin as f64
    }

    /// Smallest projected solid angle of a leaf and the largest directional hemispherical
    /// value (bsdf_t.c get_extrema), and the leaf width that sets the cache's quantum.
    pub fn extrema(&self) -> (f64, f64, f64) {
        let root = self.nodes[0];
        let step0 = self.smallest_leaf(root);
        let min_psa = PI * step0 * step0;
        let step = step0.max(0.03125);
        let mut max_hemi: f64 = 0.0;
        let (mut bmin, mut bmax) = ([0.0; 4], [1.0; 4]);
        if self.ndim == 3 {
            let mut x = 0.0;
            while x < 0.5 - FTINY {
                bmin[0] = x;
                bmax[0] = x + step;
                max_hemi = max_hemi.max(self.avg_box(root, &bmin, &bmax));
                x += step;
            }
        } else {
            let mut x = 0.0;
            while x < 1.0 - FTINY {
                bmin[0] = x;
                bmax[0] = x + step;
                let mut y = 0.0;
                while y < 1.0 - FTINY {
                    bmin[1] = y;
                    bmax[1] = y + step;
                    max_hemi = max_hemi.max(self.avg_box(root, &bmin, &bmax));
                    y += step;
                }
                x += step;
            }
        }
        (min_psa, max_hemi * PI, step0)
    }
}

impl TreeSide {
    fn reversed(self) -> TreeSide {
        if self == TreeSide::BackTrans {
            TreeSide::FrontTrans
        } else {
            TreeSide::BackTrans
        }
    }
}

impl TreeBsdf {
    pub fn new(side: TreeSide, tree: Tree) -> TreeBsdf {
        let (_, _, leaf) = tree.extrema();
        let quantum = leaf.clamp(MIN_QUANTUM, 1.0 / 256.0);
        let nb = (1.0 / quantum).round() as usize;
        let nic = tree.ndim - 2;
        let nbins = nb.pow(nic as u32);
        let cells = |n: usize| (0..n).map(|_| OnceLock::new()).collect::<Vec<_>>();
        TreeBsdf {
            side,
            colour: None,
            quantum,
            nbins: nb,
            fwd: cells(nbins),
            rev: if tree.ndim == 4 {
                cells(nbins)
            } else {
                Vec::new()
            },
            tree,
        }
    }

    /// The grid position of a direction pair, after the side checks and the swap of a
    /// transmission given the other way round (SDqueryTre); None where this tree has
    /// nothing for the pair.
    fn grid_pos(&self, mut inv: DVec3, mut outv: DVec3) -> Option<[f64; 4]> {
        match self.side {
            TreeSide::FrontRefl => {
                if outv.z < 0.0 || inv.z < 0.0 {
                    return None;
                }
            }
            TreeSide::BackRefl => {
                if outv.z > 0.0 || inv.z > 0.0 {
                    return None;
                }
            }
            TreeSide::FrontTrans => {
                if outv.z > 0.0 {
                    if inv.z > 0.0 {
                        return None;
                    }
                    std::mem::swap(&mut inv, &mut outv);
                } else if inv.z < 0.0 {
                    return None;
                }
            }
            TreeSide::BackTrans => {
                if inv.z > 0.0 {
                    if outv.z > 0.0 {
                        return None;
                    }
                    std::mem::swap(&mut inv, &mut outv);
                } else if outv.z < 0.0 {
                    return None;
                }
            }
        }
        let mut g = [0.0; 4];
        if self.tree.ndim == 3 {
            let r = spin(outv, DVec3::Z, -(-inv.y).atan2(-inv.x));
            g[0] = (0.5 - FTINY) - 0.5 * (inv.x * inv.x + inv.y * inv.y).sqrt();
            let s = disk_to_square(r.x, r.y);
            g[1] = s[0];
            g[2] = s[1];
        } else {
            let a = disk_to_square(-inv.x, -inv.y);
            let b = disk_to_square(outv.x, outv.y);
            g = [a[0], a[1], b[0], b[1]];
        }
        for x in &mut g {
            *x = x.clamp(0.0, 1.0 - 1e-12);
        }
        Some(g)
    }

    /// The value for a pair of directions and the projected solid angle of its leaf.
    pub fn lookup(&self, inv: DVec3, outv: DVec3) -> Option<(f32, f64)> {
        let g = self.grid_pos(inv, outv)?;
        let (v, w) = self.tree.lookup(&g);
        Some((v, PI * w * w))
    }

    /// The chromaticity of the value for a pair of directions; None for a grey tree or
    /// where the tree has nothing for the pair.
    pub fn lookup_chroma(&self, inv: DVec3, outv: DVec3) -> Option<crate::Xy> {
        let g = self.grid_pos(inv, outv)?;
        match self.colour.as_ref()? {
            crate::tree_colour::TreeColour::Uv(uv) => Some(crate::tree_colour::uv_chroma(
                uv.u.lookup(&g).0 as f64,
                uv.v.lookup(&g).0 as f64,
            )),
            crate::tree_colour::TreeColour::Fixed(xy) => Some(*xy),
        }
    }

    /// The distribution of exiting directions for incident `v` (SDgetTreCDist); None
    /// where the tree has nothing on that side, Some(None) for reciprocity an isotropic
    /// tree does not handle (6.0a's empty distribution).
    pub fn cdist(&self, v: DVec3) -> Option<Option<&TreeCdf>> {
        let mut reverse = false;
        match self.side {
            TreeSide::FrontRefl if v.z < 0.0 => return None,
            TreeSide::BackRefl if v.z > 0.0 => return None,
            TreeSide::FrontTrans if v.z < 0.0 => reverse = true,
            TreeSide::BackTrans if v.z > 0.0 => reverse = true,
            _ => {}
        }
        let mut c = [0.0; 2];
        if self.tree.ndim == 3 {
            if reverse {
                return Some(None);
            }
            c[0] = (0.5 - FTINY) - 0.5 * (v.x * v.x + v.y * v.y).sqrt();
        } else if reverse {
            c = disk_to_square(v.x, v.y);
        } else {
            c = disk_to_square(-v.x, -v.y);
        }
        let q = self.quantum;
        let nic = self.tree.ndim - 2;
        let mut bin = 0usize;
        for x in c.iter_mut().take(nic) {
            let b = ((*x / q).floor().max(0.0) as usize).min(self.nbins - 1);
            *x = b as f64 * q + 0.5 * q;
            bin = bin * self.nbins + b;
        }
        let cache = if reverse { &self.rev } else { &self.fwd };
        Some(Some(
            cache[bin].get_or_init(|| Box::new(self.make_cdist(&c, reverse))),
        ))
    }

    /// Build the distribution for input coordinates `c` (bsdf_t.c make_cdist): every
    /// exiting cell of the slice through `c`, ordered along the Hilbert curve by the
    /// corner where the curve enters it, with the cumulative sum of value x area.
    fn make_cdist(&self, c: &[f64; 2], reverse: bool) -> TreeCdf {
        let nic = self.tree.ndim - 2;
        let mut pos = [0.0; 4];
        let off = if reverse { 2 } else { 0 };
        pos[off..off + nic].copy_from_slice(&c[..nic]);
        let cmask = ((1u32 << nic) - 1) << off;
        // (entry index, width in 1/2^16 units, value) per exiting cell
        let mut cells: Vec<(u32, u32, f32)> = Vec::new();
        let (mut wmin, mut wmax) = (1u32 << IW_BITS, 0u32);
        let values = &self.tree.values;
        self.tree.traverse(&pos, cmask, &mut |k, cmin, csiz| {
            let val = values[k];
            let (x, y) = if reverse {
                (1.0 - cmin[0] - csiz, 1.0 - cmin[1] - csiz)
            } else {
                (cmin[nic], cmin[nic + 1])
            };
            let wid = (csiz * IW_MAX + 0.5) as u32;
            wmin = wmin.min(wid);
            wmax = wmax.max(wid);
            let (bx, by) = ((x * IW_MAX + 0.5) as u64, (y * IW_MAX + 0.5) as u64);
            let h = crate::hilbert::cell_to_index(IW_BITS, bx, by);
            // an aligned square of side 2^k is one run of 4^k indices along the curve:
            // the curve enters it at the run's start (hilbert_box_vtx's vertex). A cell
            // below the integer resolution (width 0, weight 0) keeps its corner's index.
            let run = u64::from(wid) * u64::from(wid);
            let hent = if run > 0 { h - h % run } else { h };
            cells.push((hent as u32, wid, val));
        });
        cells.sort_unstable_by_key(|c| c.0);
        let weight = |c: &(u32, u32, f32)| c.2 as f64 * c.1 as f64 * c.1 as f64;
        // summed from 6.0a's 1e-20 in the curve's order, as make_cdist sums
        let total = cells.iter().fold(1e-20, |acc, c| acc + weight(c));
        let scale = CUML_MAX as f64 / total;
        let mut entries = Vec::with_capacity(cells.len() + 1);
        let mut cursum = 0.0;
        for c in &cells {
            entries.push(Entry {
                hndx: c.0,
                cuml: (scale * cursum + 0.5) as u32,
            });
            cursum += weight(c);
        }
        entries.push(Entry {
            hndx: u32::MAX,
            cuml: CUML_MAX,
        });
        let (wmin, wmax) = (wmin as f64 / IW_MAX, wmax as f64 / IW_MAX);
        TreeCdf {
            total: total * (PI / IW_MAX / IW_MAX),
            psa_min: PI * wmin * wmin,
            psa_max: PI * wmax * wmax,
            side: if reverse {
                self.side.reversed()
            } else {
                self.side
            },
            isotropic: nic == 1,
            entries,
        }
    }
}

impl TreeCdf {
    /// A direction drawn by `randx` in [0,1), incident direction `inv` (SDsampTreCDist).
    pub fn sample(
        &self,
        inv: DVec3,
        randx: f64,
        jitter: &mut dyn FnMut() -> f64,
    ) -> Result<DVec3, BsdfError> {
        let front_in = inv.z > 0.0;
        let ok = if front_in {
            matches!(self.side, TreeSide::FrontRefl | TreeSide::FrontTrans)
        } else {
            matches!(self.side, TreeSide::BackRefl | TreeSide::BackTrans)
        };
        if !ok {
            return Err(BsdfError::new(
                crate::ErrorKind::Argument,
                "tensor tree sampled from the wrong side",
            ));
        }
        if self.entries.len() < 2 {
            return Ok(DVec3::ZERO);
        }
        // the entry whose span of the cumulative sum holds the target (a binary search
        // as SDsampTreCDist's, landing on the last of entries with equal sums)
        let scaled = randx * CUML_MAX as f64;
        let target = scaled as u32;
        let (mut lo, mut hi) = (0usize, self.entries.len() - 1);
        loop {
            let mid = (lo + hi) / 2;
            if mid == lo {
                break;
            }
            if target >= self.entries[mid].cuml {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (a, b) = (self.entries[lo], self.entries[hi]);
        // the position within the span, carried to the same fraction of the cell's run
        // of the curve, read on a curve of 2^32 x 2^32 cells
        let t = (scaled - a.cuml as f64) / (b.cuml as f64 - a.cuml as f64);
        let h = (t * b.hndx as f64 + (1.0 - t) * a.hndx as f64) * (1u64 << 32) as f64;
        let (hx, hy) = crate::hilbert::index_to_cell(32, h as u64);
        let fine = (1u64 << 32) as f64;
        let gy = (hy as f64 + jitter()) / fine;
        let gx = (hx as f64 + jitter()) / fine;
        let (dx, dy) = square_to_disk(gx, gy);
        let z2 = 1.0 - dx * dx - dy * dy;
        let mut z = if z2 > 0.0 { z2.sqrt() } else { 0.0 };
        if matches!(self.side, TreeSide::BackRefl | TreeSide::FrontTrans) {
            z = -z;
        }
        let g = DVec3::new(dx, dy, z);
        Ok(if self.isotropic {
            spin(g, DVec3::Z, (-inv.y).atan2(-inv.x))
        } else {
            g
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nested_tree_lookup_finds_each_branch() {
        // a 3D tree of 8 leaves: value k in branch k (bit i = upper half of dimension i)
        let text = "{ {0} {1} {2} {3} {4} {5} {6} {7} }";
        let mut neg = 0;
        let t = Tree::parse(text, 3, &mut neg).unwrap();
        let (v, w) = t.lookup(&[0.7, 0.2, 0.9, 0.0]);
        assert_eq!((v, w), (5.0, 0.5));
    }

    #[test]
    fn grid_index_has_dimension_zero_most_significant() {
        // 2x2x2 grid: value = 4 c0 + 2 c1 + c2
        let t = Tree::parse("{0 1 2 3 4 5 6 7}", 3, &mut 0).unwrap();
        assert_eq!(t.lookup(&[0.6, 0.1, 0.6, 0.0]).0, 5.0);
    }

    #[test]
    fn bad_trees_are_errors() {
        for bad in [
            "{1 2 3}",
            "{ {1} {2} }",
            "{1 x 3 4 5 6 7 8}",
            "{1",
            "{1} junk",
        ] {
            assert!(Tree::parse(bad, 3, &mut 0).is_err(), "{bad}");
        }
        let deep = "{".repeat(100);
        assert!(Tree::parse(&deep, 3, &mut 0).is_err());
        // a value beyond f32 (cargo fuzz bsdf: "2.567e502" made an infinite total)
        let e = Tree::parse("{2.567e502}", 3, &mut 0).unwrap_err();
        assert!(e.contains("out of range"), "{e}");
    }
}
