//! Virtual light sources (Radiance's virtuals.c with the mirror projection of m_mirror.c
//! and the prism shears of m_direct.c, see [`crate::prism`]): a light source seen in a
//! planar mirror or through a prism1/prism2 surface becomes a source of its own, so that
//! surfaces lit by the reflection or redirection receive it in their direct calculation.
//! `-dr` sets how many relays deep this goes, `-dp` how densely each new source is
//! pretested for obstruction.

use crate::geometry::{ConeKind, FTINY};
use crate::ray::{bright, rtype, Color, Eval, HitObj, Ray};
use crate::renderer::{Renderer, Tracer};
use crate::scene::{ObjKind, Scene, Shape, OVOID};
use crate::source::Spot;
use crate::source::{
    SrcIndex, SrcRec, SCIR, SDISTANT, SFLAT, SFOLLOW, SPROX, SSKIP, SSPOT, SVIRTUAL,
};
use glam::DVec3;
use std::f64::consts::PI;

/// Fewest pretest rays per virtual source (MINSAMPLES).
const MINSAMPLES: usize = 16;
/// Most tries per pretest ray to land on the relay surface (STESTMAX).
const STESTMAX: usize = 32;

/// An affine projection of the source geometry into its virtual image (Radiance's MAT4
/// in its row-vector convention): `p' = p M + t`. The mirror reflection is one case
/// (mirrorproj()), the shear of a prism's redirection another (m_direct.c dir_proj()).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine {
    /// Rows of the 3x3 part: `m[i][j]` multiplies component `i` into component `j`.
    pub m: [[f64; 3]; 3],
    pub t: DVec3,
}

impl Affine {
    pub const IDENTITY: Affine = Affine {
        m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        t: DVec3::ZERO,
    };

    /// The reflection through the plane `n . p = offs` (mirrorproj()).
    pub fn mirror(n: DVec3, offs: f64) -> Affine {
        let mut a = Affine::IDENTITY;
        for i in 0..3 {
            for j in 0..3 {
                a.m[i][j] = -2.0 * n[i] * n[j];
            }
            a.m[i][i] += 1.0;
            a.t[i] = 2.0 * offs * n[i];
        }
        a
    }

    /// A point (multp3).
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.vector(p) + self.t
    }

    /// A direction (multv3).
    pub fn vector(&self, v: DVec3) -> DVec3 {
        let m = &self.m;
        DVec3::new(
            v.x * m[0][0] + v.y * m[1][0] + v.z * m[2][0],
            v.x * m[0][1] + v.y * m[1][1] + v.z * m[2][1],
            v.x * m[0][2] + v.y * m[1][2] + v.z * m[2][2],
        )
    }

    /// Radiance isident4(): every element within FTINY of the identity's.
    fn is_identity(&self) -> bool {
        let id = Affine::IDENTITY;
        (0..3).all(|i| (0..3).all(|j| (self.m[i][j] - id.m[i][j]).abs() <= FTINY))
            && self.t.abs().max_element() <= FTINY
    }
}

/// The plane of a flat surface, unit normal and offset (getplaneq); None if not flat.
pub fn plane_of(scene: &Scene, obj: u32) -> Option<(DVec3, f64)> {
    match &scene.objects[obj as usize].kind {
        ObjKind::Surface(Shape::Face(f)) => Some((f.norm, f.offset)),
        ObjKind::Surface(Shape::Cone(c)) if c.kind == ConeKind::Ring => {
            Some((c.ad, c.ad.dot(c.p0)))
        }
        _ => None,
    }
}

/// The disk that bounds a flat surface: centre and squared radius (getmaxdisk).
pub(crate) fn max_disk(scene: &Scene, obj: u32) -> (DVec3, f64) {
    match &scene.objects[obj as usize].kind {
        ObjKind::Surface(Shape::Face(f)) => {
            if f.area == 0.0 {
                return (DVec3::ZERO, 0.0);
            }
            let mut oc = f.verts.iter().copied().sum::<DVec3>() / f.verts.len() as f64;
            oc += f.norm * (f.offset - oc.dot(f.norm));
            let r2 = f
                .verts
                .iter()
                .map(|v| v.distance_squared(oc))
                .fold(0.0, f64::max);
            (oc, r2)
        }
        ObjKind::Surface(Shape::Cone(c)) if c.kind == ConeKind::Ring => (c.p0, c.r1 * c.r1),
        _ => (DVec3::ZERO, 0.0),
    }
}

/// Is object `o` a relay surface: a surface whose material is a mirror, prism1 or prism2
/// (Radiance isvlight())?
fn is_vlight_surface(scene: &Scene, o: usize) -> bool {
    let ob = &scene.objects[o];
    // an instance or mesh under a mirror is no surface to Radiance (T_V): no relay, and
    // no "secondary sources not supported" warning either
    if !matches!(ob.kind, ObjKind::Surface(ref s) if !matches!(s, Shape::Instance { .. }))
        || ob.modifier == OVOID
        || ob.material == OVOID
    {
        return false;
    }
    matches!(
        scene.objects[ob.material as usize].otype,
        "mirror" | "prism1" | "prism2"
    )
}

/// The prism material of a relay surface, if it is one.
fn director_of(scene: &Scene, relay: u32) -> Option<&crate::prism::Director> {
    scene
        .modifier(scene.objects[relay as usize].material)?
        .director()
}

/// The mirror's projection of source `s`, if the source is in front of it (mir_proj()).
fn mirror_projection(scene: &Scene, relay: u32, s: &SrcRec) -> Option<Affine> {
    let (n, od) = plane_of(scene, relay)?;
    let offs = if s.sflags & SDISTANT != 0 { 0.0 } else { od };
    // the extreme point of the source towards the mirror, with the correction for how
    // setflatss()/sphsetsrc() scaled the sampling vectors of circular sources
    let corr = if s.sflags & SCIR != 0 {
        if s.sflags & (SFLAT | SDISTANT) != 0 {
            // 2/sqrt(pi) (Radiance writes it to 9 digits)
            std::f64::consts::FRAC_2_SQRT_PI
        } else {
            1.0 / 0.7236
        }
    } else {
        1.0
    };
    let top = if s.sflags & SFLAT != 0 { 1 } else { 2 };
    let mut sc = s.sloc;
    for i in (0..=top).rev() {
        // Radiance compares the vector's dot product with the plane offset here
        if n.dot(s.ss[i]) > offs {
            sc += s.ss[i] * corr;
        } else {
            sc -= s.ss[i] * corr;
        }
    }
    if sc.dot(n) <= offs + FTINY {
        return None;
    }
    Some(Affine::mirror(n, od))
}

/// The relay disk seen from source `sn` (getdisk()): centre and squared radius, 0 when
/// no relay is possible.
fn relay_disk(scene: &Scene, srcs: &[SrcRec], relay: u32, sn: usize) -> (DVec3, f64) {
    let (oc, rad2) = max_disk(scene, relay);
    let s = &srcs[sn];
    if s.sflags & SVIRTUAL == 0 {
        return (oc, rad2);
    }
    let Some((rnrm, roffs)) = plane_of(scene, s.so) else {
        return (oc, rad2);
    };
    let mut rd = rnrm.dot(s.sloc);
    if s.sflags & SDISTANT == 0 {
        rd -= roffs;
    }
    let d = rnrm.dot(oc) - roffs;
    if (d > 0.0) ^ (rd > 0.0) {
        return (oc, rad2);
    }
    if d * d >= rad2 {
        return (oc, 0.0);
    }
    let Some((nrm, _)) = plane_of(scene, relay) else {
        return (oc, rad2);
    };
    let rdoto = rnrm.dot(nrm);
    if d * d >= rad2 * (1.0 - rdoto * rdoto) {
        return (oc, 0.0);
    }
    (oc, rad2)
}

/// Two circles' overlap: its centre and squared radius, 0 if none (intercircle()).
fn intercircle(c1: DVec3, c2: DVec3, r1s: f64, r2s: f64) -> (DVec3, f64) {
    let disp = c2 - c1;
    let d2 = disp.dot(disp);
    if r1s < r2s {
        if r2s >= r1s + d2 {
            return (c1, r1s);
        }
    } else if r1s >= r2s + d2 {
        return (c2, r2s);
    }
    let a2 = 0.25 * (2.0 * (r1s + r2s) - d2 - (r2s - r1s) * (r2s - r1s) / d2);
    if a2 <= 0.0 {
        return (c1, 0.0);
    }
    let l = ((r1s - a2) / d2).sqrt();
    (c1 + disp * l, a2)
}

/// Narrow cone `a` to its overlap with cone `b` seen from `org` (commonspot()).
fn common_spot(a: &mut Spot, b: &Spot) -> bool {
    let cos1 = 1.0 - a.siz / (2.0 * PI);
    let cos2 = 1.0 - b.siz / (2.0 * PI);
    if b.siz >= 2.0 * PI - FTINY {
        return a.aim.dot(b.aim)
            >= cos1 * cos2 - ((1.0 - cos1 * cos1) * (1.0 - cos2 * cos2)).sqrt();
    }
    let (cent, rad2) = intercircle(
        a.aim,
        b.aim,
        1.0 / (cos1 * cos1) - 1.0,
        1.0 / (cos2 * cos2) - 1.0,
    );
    let len = cent.length();
    if rad2 <= FTINY || len == 0.0 {
        return false;
    }
    a.aim = cent / len;
    a.siz = 2.0 * PI * (1.0 - 1.0 / (1.0 + rad2).sqrt());
    true
}

/// Narrow beam `a` (a distant source's cylinder) to its overlap with beam `b` along
/// `dir` (commonbeam()).
fn common_beam(a: &mut Spot, b: &Spot, dir: DVec3) -> bool {
    let c1 = a.aim - dir * a.aim.dot(dir);
    let c2 = b.aim - dir * b.aim.dot(dir);
    let (cent, rad2) = intercircle(c1, c2, a.siz / PI, b.siz / PI);
    if rad2 <= FTINY {
        return false;
    }
    a.aim = cent;
    a.siz = PI * rad2;
    true
}

/// Is the spot's cone at least partly in front of a flat source (checkspot())?
fn check_spot(sp: &Spot, nrm: DVec3) -> bool {
    let d = sp.aim.dot(nrm);
    if d > FTINY {
        return true;
    }
    let d1 = 1.0 - sp.siz / (2.0 * PI);
    1.0 - FTINY - d * d < d1 * d1
}

/// The disk a spot from `pos` cuts on the relay plane (spotdisk()).
fn spot_disk(scene: &Scene, relay: u32, sp: &Spot, pos: DVec3) -> (DVec3, f64) {
    let Some((onorm, offs)) = plane_of(scene, relay) else {
        return (DVec3::ZERO, 0.0);
    };
    let d = -onorm.dot(sp.aim);
    if (-FTINY..=FTINY).contains(&d) {
        return (DVec3::ZERO, 0.0);
    }
    let dist = (pos.dot(onorm) - offs) / d;
    if dist < 0.0 {
        return (DVec3::ZERO, 0.0);
    }
    (pos + sp.aim * dist, sp.siz * dist * dist / PI / (d * d))
}

/// The disk a beam along `dir` cuts on the relay plane (beamdisk()).
fn beam_disk(scene: &Scene, relay: u32, sp: &Spot, dir: DVec3) -> (DVec3, f64) {
    let Some((onorm, offs)) = plane_of(scene, relay) else {
        return (DVec3::ZERO, 0.0);
    };
    let d = -onorm.dot(dir);
    if (-FTINY..=FTINY).contains(&d) {
        return (DVec3::ZERO, 0.0);
    }
    let dist = (sp.aim.dot(onorm) - offs) / d;
    (sp.aim + dir * dist, sp.siz / PI / (d * d))
}

/// The geometry of the virtual source of `srcs[sn]` in relay `relay` under projection
/// `pm`, number `pn` of the relay's (makevsrc() up to its pretest): the new record with
/// SFOLLOW set, the relay disk centre and squared radius; None where Radiance makes no
/// source.
fn project_source(
    scene: &Scene,
    srcs: &[SrcRec],
    relay: u32,
    sn: usize,
    pm: &Affine,
    pn: u8,
) -> Option<(SrcRec, DVec3, f64)> {
    let s = &srcs[sn];
    if pm.is_identity() {
        return None; // no-op (add_virtuals() handles Radiance's answer)
    }
    let mut nsflags = s.sflags | SVIRTUAL | SSPOT | SFOLLOW;
    let (mut ocent, mut maxrad2) = relay_disk(scene, srcs, relay, sn);
    if maxrad2 <= FTINY {
        return None;
    }
    let nsloc;
    let mut nsnorm = DVec3::ZERO;
    let mut ourspot = Spot {
        aim: DVec3::ZERO,
        siz: 0.0,
        flen: 0.0,
    };
    if s.sflags & SDISTANT != 0 {
        if s.sflags & SPROX != 0 {
            return None;
        }
        nsloc = pm.vector(s.sloc).normalize_or_zero();
        ourspot = Spot {
            aim: ocent,
            siz: PI * maxrad2,
            flen: -1.0,
        };
        if let Some(their) = s.spot.filter(|_| s.sflags & SSPOT != 0) {
            let aim = pm.point(their.aim);
            let d = ourspot.aim.distance(aim);
            let d = (their.siz / PI).sqrt() + d * s.srad;
            let theirs = Spot {
                aim,
                siz: PI * d * d,
                flen: their.flen,
            };
            ourspot.flen = their.flen;
            let before = ourspot.siz;
            if !common_beam(&mut ourspot, &theirs, nsloc) {
                return None;
            }
            if ourspot.siz < before - FTINY {
                let (v, d) = beam_disk(scene, relay, &ourspot, nsloc);
                if d <= FTINY {
                    return None;
                }
                if d < maxrad2 {
                    maxrad2 = d;
                    ocent = v;
                }
            }
        }
    } else {
        nsloc = pm.point(s.sloc);
        let to = ocent - nsloc;
        let d = to.length();
        if d == 0.0 {
            return None;
        }
        ourspot.aim = to / d;
        if s.sflags & SPROX != 0 && d > s.prox {
            return None;
        }
        ourspot.flen = 0.0;
        let d = (maxrad2.sqrt() + s.srad) / d;
        if d < 1.0 - FTINY {
            ourspot.siz = 2.0 * PI * (1.0 - (1.0 - d * d).sqrt());
        } else {
            nsflags &= !SSPOT;
        }
        if let Some(mut theirs) = s.spot.filter(|_| s.sflags & SSPOT != 0) {
            theirs.aim = pm.vector(theirs.aim).normalize_or_zero();
            let before;
            if nsflags & SSPOT != 0 {
                ourspot.flen = theirs.flen;
                before = ourspot.siz;
                if !common_spot(&mut ourspot, &theirs) {
                    return None;
                }
            } else {
                nsflags |= SSPOT;
                ourspot = theirs;
                before = 2.0 * ourspot.siz;
            }
            if ourspot.siz < before - FTINY {
                let (v, d) = spot_disk(scene, relay, &ourspot, nsloc);
                if d <= FTINY {
                    return None;
                }
                if d < maxrad2 {
                    maxrad2 = d;
                    ocent = v;
                }
            }
        }
        if s.sflags & SFLAT != 0 {
            nsnorm = pm.vector(s.snorm()).normalize_or_zero();
            if nsflags & SSPOT != 0 && !check_spot(&ourspot, nsnorm) {
                return None;
            }
        }
    }
    let ss = [
        pm.vector(s.ss[0]),
        pm.vector(s.ss[1]),
        if nsflags & SFLAT != 0 {
            nsnorm
        } else {
            pm.vector(s.ss[2])
        },
    ];
    let rec = SrcRec {
        sloc: nsloc,
        ss,
        srad: s.srad,
        ss2: s.ss2,
        so: relay,
        prox: s.prox,
        spot: (nsflags & SSPOT != 0).then_some(ourspot),
        sflags: nsflags,
        relayed: Some(sn),
        relay_proj: pn,
        // a virtual source's aims are not counted (srcvalue returns before)
        aim_success: Default::default(),
    };
    Some((rec, ocent, maxrad2))
}

/// Pretest a new virtual source (vstestvis()): sample points on the relay disk and trace
/// to the relayed source. Entirely blocked: SSKIP; entirely clear: SFOLLOW dropped, so that
/// shadow rays stop at the relay; otherwise the flags stay and every shadow ray is followed.
fn pretest(m: &Marking, flags: u32, relay: u32, oc: DVec3, or2: f64, sn: usize) -> u32 {
    let ren = m.ren;
    let o = &ren.opts;
    if o.vspretest <= 0 {
        return flags;
    }
    let scene = &ren.scene;
    let Some((onorm, _)) = plane_of(scene, relay) else {
        return flags;
    };
    let s = &m.srcs[sn];
    let mut n = if s.sflags & SDISTANT != 0 {
        let ext = scene.bbox.1 - scene.bbox.0;
        // oconv's cube: the largest extent plus its margins
        let cusize = ext.max_element().max(FTINY) + 2.0 * 10.0 * FTINY;
        (32.0 * or2 / (cusize * cusize) * o.vspretest as f64 + 0.5) as usize
    } else {
        let d = s.sloc.distance_squared(oc);
        if d <= FTINY {
            (2.0 * PI * o.vspretest as f64 + 0.5) as usize
        } else {
            (2.0 * PI * (1.0 - (1.0 / (1.0 + or2 / d)).sqrt()) * o.vspretest as f64 + 0.5) as usize
        }
    };
    n = n.max(MINSAMPLES);
    let or = or2.sqrt();
    let stestlim = n * STESTMAX;
    let mut ssn = 0usize;
    let (mut nhit, mut nok) = (0usize, 0usize);
    let mut t = m.tracer(5827 + 931 * sn as u64);
    let mut si = SrcIndex::new();
    for _ in 0..n {
        // a point on the relay surface, reached from one unit in front of its plane
        let hit = loop {
            if ssn >= stestlim {
                return flags; // too small a target
            }
            ssn += 1;
            let off = DVec3::new(
                or * (1.0 - 2.0 * t.rng.next_f64()),
                or * (1.0 - 2.0 * t.rng.next_f64()),
                or * (1.0 - 2.0 * t.rng.next_f64()),
            );
            let d = 1.0 - off.dot(onorm);
            let mut pr = ren.primary_ray(oc + off + onorm * d, -onorm, 0.0);
            if t.hit_source_object(relay, &mut pr) {
                break pr.rop;
            }
        };
        let mut sr = shadow_root(ren, hit);
        if si.sp >= si.np - 1 || !t.next_source_ray(&mut sr, &mut si) || sr.rsrc != sn as i32 {
            si = SrcIndex::new();
            si.sn = sn as i32 - 1;
            si.np = 0;
            sr = shadow_root(ren, hit);
            if !t.next_source_ray(&mut sr, &mut si) || sr.rsrc != sn as i32 {
                continue;
            }
        }
        let dir = sr.dir;
        sr.eval = Eval::SourceValue;
        t.rayvalue(&mut sr);
        let d = bright(sr.rcol);
        if d <= FTINY {
            continue;
        }
        nok += 1;
        let mut tr = shadow_root(ren, hit);
        tr.dir = dir;
        tr.rsrc = sn as i32;
        tr.eval = Eval::Trace;
        t.rayvalue(&mut tr);
        let d1 = bright(tr.rcol);
        if d1 > FTINY {
            if d - d1 > FTINY {
                return flags; // an intervening transmitter
            }
            nhit += 1;
        }
        if nhit > 0 && nhit < nok {
            return flags; // partly occluded: test every shadow ray
        }
    }
    if nhit == 0 {
        flags | SSKIP
    } else {
        flags & !SFOLLOW
    }
}

/// A root shadow ray from `org` (rayorigin(SHADOW) without a parent).
fn shadow_root(ren: &Renderer, org: DVec3) -> Ray {
    let mut r = ren.primary_ray(org, DVec3::Z, 0.0);
    r.rtype = rtype::SHADOW;
    r.crtype = rtype::SHADOW;
    r.ro = HitObj::None;
    r
}

/// The sources being marked: the real ones, then the virtual ones as they are added,
/// with the emitted radiance the tracers of the pretests see (the annual study's sun).
struct Marking<'r> {
    ren: &'r Renderer,
    srcs: Vec<SrcRec>,
    light_override: Option<(i32, Color)>,
}

impl<'r> Marking<'r> {
    /// A tracer that sees the sources marked so far (Radiance's pretests trace with the
    /// source list as it stands).
    fn tracer(&self, seed: u64) -> Tracer<'r> {
        let mut t = self.ren.tracer(seed);
        t.set_sources(self.srcs.clone());
        t.light_override = self.light_override;
        t
    }
}

/// The relay surfaces of a scene (mirror, prism1 or prism2 surfaces that are flat), and
/// the warnings Radiance prints for the others.
pub(crate) fn relay_surfaces(scene: &Scene) -> (Vec<u32>, Vec<String>) {
    let mut warnings = Vec::new();
    let mut relays = Vec::new();
    // Radiance markvirtuals() scans only the scene's own objects: a mirror or prism in an
    // instanced octree or a mesh reflects and redirects rays that hit it but projects no
    // virtual sources (rtrace -dr)
    for (i, o) in scene.objects[..scene.scene_objects].iter().enumerate() {
        if !is_vlight_surface(scene, i) {
            continue;
        }
        if plane_of(scene, i as u32).is_none() {
            warnings.push(format!(
                "{} \"{}\": secondary sources not supported",
                o.otype, o.name
            ));
            continue;
        }
        relays.push(i as u32);
    }
    (relays, warnings)
}

/// Radiance markvirtuals(): append the virtual sources of every source in every mirror,
/// `-dr` relays deep. Returns the warnings Radiance prints (non-flat mirrors).
pub fn mark_virtuals(ren: &mut Renderer) -> Vec<String> {
    if ren.opts.directrelay <= 0 {
        return Vec::new();
    }
    let (relays, warnings) = relay_surfaces(&ren.scene);
    if relays.is_empty() {
        return warnings;
    }
    ren.scene.sources = with_virtuals(ren, &relays, ren.scene.sources.clone(), None);
    ren.relays = relays;
    warnings
}

/// The real sources `real` (the renderer's, some of them moved) with the virtual sources
/// a scene built with them would have: markvirtuals() run again, with the same `-dr`
/// depth, the same pretests (`-dp`) and the same random numbers. `light_override` is the
/// emitted radiance the pretests see for a light material (the annual study's sun).
pub fn virtual_sources_for(
    ren: &Renderer,
    real: Vec<SrcRec>,
    light_override: Option<(i32, Color)>,
) -> Vec<SrcRec> {
    if ren.opts.directrelay <= 0 || ren.relays.is_empty() {
        return real;
    }
    with_virtuals(ren, &ren.relays, real, light_override)
}

/// markvirtuals() over the real sources `srcs`: they and their virtual sources.
fn with_virtuals(
    ren: &Renderer,
    relays: &[u32],
    srcs: Vec<SrcRec>,
    light_override: Option<(i32, Color)>,
) -> Vec<SrcRec> {
    let mut m = Marking {
        ren,
        srcs,
        light_override,
    };
    let nr = ren.opts.directrelay;
    for sn in (0..m.srcs.len()).rev() {
        add_virtuals(&mut m, relays, sn, nr);
    }
    m.srcs
}

/// addvirtuals()/vproject(): the virtual sources of source `sn`, `nr` relays deep.
fn add_virtuals(m: &mut Marking, relays: &[u32], sn: usize, nr: i32) {
    if nr <= 0 || m.srcs[sn].sflags & SSKIP != 0 {
        return;
    }
    for &relay in relays {
        if relay == m.srcs[sn].so {
            continue; // an object cannot project itself
        }
        for (pm, pn) in projections(m, relay, sn) {
            if pm.is_identity() {
                // Radiance quirk (rtrace -dr): makevsrc() answers 0 for a no-op projection
                // (a prism passing light straight on), which vproject() takes for the new
                // source's number, so the virtual sources of source 0 are added once more
                // with the relays left (its projection number lands in the real source's
                // aiming counter, which only the aiming-failure warning reads)
                add_virtuals(m, relays, 0, nr - 1);
                continue;
            }
            let Some((mut rec, oc, r2)) = project_source(&m.ren.scene, &m.srcs, relay, sn, &pm, pn)
            else {
                continue;
            };
            rec.sflags = pretest(m, rec.sflags, relay, oc, r2, sn);
            if rec.sflags & SSKIP != 0 {
                continue; // obstructed
            }
            m.srcs.push(rec);
            let ns = m.srcs.len() - 1;
            add_virtuals(m, relays, ns, nr - 1);
        }
    }
}

/// The projections of source `sn` through relay `relay` with their numbers (the
/// VSMATERIAL's vproj() for each of its nproj): a mirror's reflection, a prism's shears.
fn projections(m: &Marking, relay: u32, sn: usize) -> Vec<(Affine, u8)> {
    let scene = &m.ren.scene;
    let s = &m.srcs[sn];
    match director_of(scene, relay) {
        None => mirror_projection(scene, relay, s)
            .map(|pm| (pm, 0))
            .into_iter()
            .collect(),
        Some(d) => {
            // the test ray evaluates the prism's expressions: a tracer for its evaluator
            let mut t = m.ren.tracer(0);
            (0..d.nproj)
                .filter_map(|n| d.projection(&mut t, relay, s, n).map(|pm| (pm, n as u8)))
                .collect()
        }
    }
}
