//! Cache lookup: the weights with which stored values near a point are summed
//! (Radiance sumambient over the octree), their extrapolation by the gradients
//! (extambient) and the corral leak test (plug_a_leak).

use super::store::NIL;
use super::*;

impl Ambient {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn sum_tree<T: AmbientTracer>(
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
}

/// Extrapolate a cached value to point `pv`, normal `nv` (Radiance extambient). None
/// when the gradients drive it to the minimum.
pub(super) fn extambient(av: &AmbientValue, uvw: [DVec3; 3], pv: DVec3, nv: DVec3) -> Option<Rgb> {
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

pub(super) fn plug_a_leak<T: AmbientTracer>(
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
pub(super) fn quadratic(a: f64, b: f64, c: f64) -> Option<[f64; 2]> {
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
