//! The cache store: an octree of ambient values over the scene cube (Radiance's AMBTREE),
//! each value tagged with its place in the order of filling that lookups honour, and the
//! running log-average of the values for -aw.

use super::*;

/// A value in the tree, with what sumambient's tests read first in its first 64 bytes
/// (list link, level, weight, normal, position) and the decoded frame next to them.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
pub(super) struct StoredValue {
    pub(super) next: u32,
    pub(super) lvl: i32,
    pub(super) weight: f64,
    pub(super) n: DVec3,
    pub(super) pos: DVec3,
    pub(super) rad: [f64; 2],
    pub(super) u: DVec3,
    /// n x u, the frame's v axis.
    pub(super) v_ax: DVec3,
    pub(super) v: AmbientValue,
    /// The [`AmbientHit::order`] of the path that made the value (0: read from a file).
    pub(super) order: u64,
}

pub(super) const NIL: u32 = u32::MAX;

/// An octree node. `lo`/`hi` bound the reach of every value in the node and below it:
/// a lookup outside them can take nothing from this subtree, so sumambient's traversal
/// skips it (the same values, in the same order, are summed as without the bound).
#[derive(Clone, Copy, Debug)]
pub(super) struct TreeNode {
    pub(super) kid: u32,
    pub(super) head: u32,
    pub(super) lo: [f64; 3],
    pub(super) hi: [f64; 3],
    /// Bit i set: child i holds values (the others need no look).
    pub(super) occupied: u8,
}

impl TreeNode {
    pub(super) const EMPTY: TreeNode = TreeNode {
        kid: 0,
        head: NIL,
        lo: [f64::INFINITY; 3],
        hi: [f64::NEG_INFINITY; 3],
        occupied: 0,
    };

    #[inline]
    pub(super) fn reaches(&self, p: DVec3) -> bool {
        p.x >= self.lo[0]
            && p.x <= self.hi[0]
            && p.y >= self.lo[1]
            && p.y <= self.hi[1]
            && p.z >= self.lo[2]
            && p.z <= self.hi[2]
    }

    pub(super) fn extend(&mut self, pos: DVec3, reach: f64) {
        for i in 0..3 {
            self.lo[i] = self.lo[i].min(pos[i] - reach);
            self.hi[i] = self.hi[i].max(pos[i] + reach);
        }
    }
}

/// An octree of ambient values over the scene cube (Radiance's AMBTREE), values in
/// each node ordered by increasing level and decreasing weight.
#[derive(Clone, Debug)]
pub(super) struct AmbientTree {
    pub(super) nodes: Vec<TreeNode>,
    pub(super) vals: Vec<StoredValue>,
}

impl AmbientTree {
    pub(super) fn new() -> Self {
        AmbientTree {
            nodes: vec![TreeNode::EMPTY],
            vals: Vec::new(),
        }
    }

    pub(super) fn is_empty(&self) -> bool {
        self.vals.is_empty()
    }

    pub(super) fn insert(&mut self, geo: &CacheGeometry, av: AmbientValue, order: u64) {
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
pub(super) struct CacheGeometry {
    pub(super) cube_org: DVec3,
    pub(super) cube_size: f64,
    pub(super) accuracy: f64,
    pub(super) minarad: f64,
    pub(super) maxarad: f64,
}

/// Running log-average of computed values, for -aw (Radiance avsum/navsum).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct LogSum {
    pub(super) sum: f64,
    pub(super) n: u32,
}

impl LogSum {
    pub(super) fn add(&mut self, v: &Rgb) {
        let d = bright(v);
        if d > FTINY {
            self.sum += d.ln();
            self.n += 1;
        }
    }
}
