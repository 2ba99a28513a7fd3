//! Light sources as Radiance finds and samples them (source.c, srcsupp.c, srcsamp.c):
//! which surfaces are sources, their sampling vectors, the partitioning of large sources
//! by -ds, jittered sample positions (-dj), spotlight cones, and the distant-source test.

use crate::geometry::{ConeKind, FHUGE, FTINY};
use crate::ray::Ray;
use crate::scene::{ObjKind, Scene, SceneError, Shape, OVOID};
use glam::DVec3;
use std::f64::consts::PI;

pub const SDISTANT: u32 = 0o1;
pub const SSKIP: u32 = 0o2;
pub const SPROX: u32 = 0o4;
pub const SSPOT: u32 = 0o10;
pub const SVIRTUAL: u32 = 0o20;
pub const SFLAT: u32 = 0o40;
pub const SCIR: u32 = 0o100;
pub const SCYL: u32 = 0o200;
/// Shadow rays to this (virtual) source are followed through the relay (not only to it).
pub const SFOLLOW: u32 = 0o400;

/// Maximum partitions per source (MAXSPART).
pub const MAXSPART: usize = 64;

/// What kind of light-emitting material a source has.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    Light,
    Illum,
    Glow { radius: f64 },
    Spot { angle: f64, aim: DVec3 },
}

/// A spotlight cone (SPOT).
#[derive(Debug, Clone, Copy)]
pub struct Spot {
    pub aim: DVec3,
    pub siz: f64,
    pub flen: f64,
}

/// One light source (SRCREC).
#[derive(Debug, Clone)]
pub struct SrcRec {
    pub sloc: DVec3,
    pub ss: [DVec3; 3],
    pub srad: f64,
    pub ss2: f64,
    /// The source object.
    pub so: u32,
    pub prox: f64,
    pub spot: Option<Spot>,
    pub sflags: u32,
    /// For a virtual source (SVIRTUAL): the source it relays (Radiance `sa.sv.sn`).
    pub relayed: Option<usize>,
    /// For a virtual source: which of its relay's projections made it (Radiance
    /// `sa.sv.pn`; always 0 for a mirror, 0 or 1 for prism2).
    pub relay_proj: u8,
    /// Radiance `sa.success`: aims that reached the source count up, misses down by
    /// AIMREQT, and "aiming failure" is warned once when it goes negative. Shared by the
    /// clones each thread's tracer holds (so which ray warns can depend on thread order,
    /// not whether the warning comes at 1 thread).
    pub aim_success: std::sync::Arc<std::sync::atomic::AtomicI64>,
}

/// Radiance source.h AIMREQT: required aim success per failure.
pub const AIMREQT: i64 = 100;

impl SrcRec {
    pub fn snorm(&self) -> DVec3 {
        self.ss[2]
    }
}

/// Radiance getperpendicular() without randomisation.
pub fn perpendicular(v: DVec3) -> DVec3 {
    let mut v1 = DVec3::ZERO;
    let mut i = 3;
    while i > 0 {
        i -= 1;
        if -0.6 < v[i] && v[i] < 0.6 {
            break;
        }
    }
    v1[i] = 1.0;
    v1.cross(v).normalize_or_zero()
}

fn set_flat_ss(src: &mut SrcRec) {
    let u = perpendicular(src.ss[2]) * (0.5 * src.ss2.sqrt());
    src.ss[0] = u;
    src.ss[1] = src.ss[2].cross(u);
}

fn make_spot(angle: f64, aim: DVec3) -> Result<Spot, String> {
    if angle <= FTINY {
        return Err("zero angle".into());
    }
    let flen = aim.length();
    if flen == 0.0 {
        return Err("zero focus vector".into());
    }
    Ok(Spot {
        aim: aim / flen,
        siz: 2.0 * PI * (1.0 - (PI / 180.0 / 2.0 * angle).cos()),
        flen,
    })
}

/// Radiance marksources(): every surface whose material is a light source, in object order.
pub fn mark_sources(scene: &Scene) -> Result<Vec<SrcRec>, SceneError> {
    let mut out = Vec::new();
    // only the scene's own objects: those of meshes and instanced octrees never are
    // sources (marksources() runs before preload)
    for (i, o) in scene.objects[..scene.scene_objects].iter().enumerate() {
        let ObjKind::Surface(shape) = &o.kind else {
            continue;
        };
        // Radiance's instance and mesh are volumes, not surfaces (otypes.h T_V): under a
        // light material they glow where rays hit them but are no light sources
        if matches!(shape, Shape::Instance { .. }) {
            continue;
        }
        if o.modifier == OVOID || o.material == OVOID {
            continue;
        }
        let Some(m) = scene.modifier(o.material) else {
            continue;
        };
        let Some((kind, color)) = m.light_info() else {
            continue;
        };
        if color.x <= FTINY && color.y <= FTINY && color.z <= FTINY {
            continue;
        }
        if let LightKind::Glow { radius } = kind {
            if !matches!(shape, Shape::Source { .. }) && radius <= FTINY {
                continue;
            }
        }
        let err = |w: &str| SceneError(format!("{}: {} \"{}\": {}", o.loc, o.otype, o.name, w));
        let mut src = SrcRec {
            sloc: DVec3::ZERO,
            ss: [DVec3::ZERO; 3],
            srad: 0.0,
            ss2: 0.0,
            so: i as u32,
            prox: 0.0,
            spot: None,
            sflags: 0,
            relayed: None,
            relay_proj: 0,
            // srcsupp.c: warn on the second failure (a cylinder's fourth)
            aim_success: std::sync::Arc::new(std::sync::atomic::AtomicI64::new(
                if matches!(shape, Shape::Cone(c) if c.kind == ConeKind::Cylinder) {
                    4 * AIMREQT - 1
                } else {
                    2 * AIMREQT - 1
                },
            )),
        };
        match shape {
            Shape::Face(f) => {
                let nv = f.verts.len() as f64;
                src.sloc = f.verts.iter().copied().sum::<DVec3>() / nv;
                if !f.inside(src.sloc) {
                    return Err(err("cannot hit source center"));
                }
                src.sflags |= SFLAT;
                src.ss[2] = f.norm;
                src.ss2 = f.area;
                src.srad = f
                    .verts
                    .iter()
                    .map(|v| v.distance_squared(src.sloc))
                    .fold(0.0, f64::max)
                    .sqrt();
                if f.verts.len() == 4 {
                    src.ss[0] = 0.5 * (f.verts[1] - f.verts[0]);
                    src.ss[1] = 0.5 * (f.verts[3] - f.verts[0]);
                } else {
                    set_flat_ss(&mut src);
                }
            }
            Shape::Source { dir, angle } => {
                src.sflags |= SDISTANT | SCIR;
                src.sloc = *dir;
                let theta = PI / 180.0 / 2.0 * angle;
                src.ss2 = 2.0 * PI * (1.0 - theta.cos());
                src.srad = (src.ss2 / PI).sqrt();
                src.ss[2] = *dir;
                set_flat_ss(&mut src);
                src.ss[2] = DVec3::ZERO;
            }
            Shape::Sphere(s) => {
                src.sflags |= SCIR;
                src.sloc = s.center;
                src.srad = s.radius;
                src.ss2 = PI * s.radius * s.radius;
                for k in 0..3 {
                    src.ss[k] = DVec3::ZERO;
                    src.ss[k][k] = 0.7236 * s.radius;
                }
            }
            Shape::Cone(c) if c.kind == ConeKind::Ring => {
                if c.r1 <= FTINY {
                    return Err(err("illegal source radius"));
                }
                if c.r0 > 0.0 {
                    return Err(err("cannot hit source center"));
                }
                src.sloc = c.p0;
                src.sflags |= SFLAT | SCIR;
                src.ss[2] = c.ad;
                src.srad = c.r1;
                src.ss2 = PI * c.r1 * c.r1;
                set_flat_ss(&mut src);
            }
            Shape::Cone(c) if c.kind == ConeKind::Cylinder => {
                src.sflags |= SCYL;
                src.sloc = 0.5 * (c.p0 + c.p1);
                src.srad = 0.5 * c.al;
                src.ss2 = 2.0 * c.r0 * c.al;
                src.ss[0] = c.ad * (0.5 * c.al);
                src.ss[2] = perpendicular(c.ad) * (0.8559 * c.r0);
                src.ss[1] = src.ss[2].cross(c.ad);
            }
            _ => return Err(err("illegal material")),
        }
        match kind {
            LightKind::Glow { radius } => {
                src.sflags |= SPROX;
                src.prox = radius;
                if src.sflags & SDISTANT != 0 {
                    src.sflags |= SSKIP;
                }
            }
            LightKind::Spot { angle, aim } => {
                src.sflags |= SSPOT;
                src.spot = Some(make_spot(angle, aim).map_err(|e| err(&e))?);
            }
            _ => {}
        }
        out.push(src);
    }
    Ok(out)
}

/// Whether Radiance marksources() counts a light source found, or warns "no light sources
/// found" (and then makes no virtual sources either): a source it will sample, or with
/// `-ab` > 0 also a glow it leaves to the ambient calculation (a distant glow, or one of
/// zero radius on a surface).
pub fn found_sources(scene: &Scene, ambounce: i32) -> bool {
    if scene.sources.iter().any(|s| s.sflags & SSKIP == 0) {
        return true;
    }
    if ambounce <= 0 {
        return false;
    }
    if scene.sources.iter().any(|s| s.sflags & SDISTANT != 0) {
        return true;
    }
    scene.objects[..scene.scene_objects].iter().any(|o| {
        let ObjKind::Surface(shape) = &o.kind else {
            return false;
        };
        if matches!(shape, Shape::Instance { .. } | Shape::Source { .. }) || o.modifier == OVOID {
            return false;
        }
        match scene.modifier(o.material).and_then(|m| m.light_info()) {
            Some((LightKind::Glow { radius }, c)) => {
                radius <= FTINY && (c.x > FTINY || c.y > FTINY || c.z > FTINY)
            }
            _ => false,
        }
    })
}

/// A source sample index (SRCINDEX): which source and partition comes next.
#[derive(Debug, Clone)]
pub struct SrcIndex {
    pub dom: f64,
    pub sn: i32,
    pub np: i32,
    pub sp: i32,
    pub spt: [u8; MAXSPART / 2],
}

impl SrcIndex {
    pub fn new() -> SrcIndex {
        SrcIndex {
            dom: 0.0,
            sn: -1,
            np: 0,
            sp: -1,
            spt: [0; MAXSPART / 2],
        }
    }
    /// The index of one sample of source `sn`, unpartitioned (Radiance initsrcindex(),
    /// then `sn` set and nopart(), as srcscatter() aims at a mist's sources).
    pub(crate) fn single(sn: i32) -> SrcIndex {
        let mut si = SrcIndex::new();
        si.sn = sn;
        nopart(&mut si);
        si
    }
    fn setpart(&mut self, i: usize, v: u8) {
        self.spt[i >> 2] |= v << ((i & 3) << 1);
    }
    fn spart(&self, i: usize) -> u8 {
        (self.spt[i >> 2] >> ((i & 3) << 1)) & 3
    }
}

impl Default for SrcIndex {
    fn default() -> Self {
        Self::new()
    }
}

const SU: u8 = 0;
const SV: u8 = 1;
const S0: u8 = 3;

fn skipparts(ct: &mut [i32; 3], sz: &mut [i32; 3], pp: &mut [i32; 2], si: &SrcIndex) -> bool {
    let p = si.spart(pp[0] as usize);
    pp[0] += 1;
    if p == S0 {
        if pp[1] > 0 {
            pp[1] -= 1;
            return false;
        }
        return true;
    }
    let p = p as usize;
    sz[p] >>= 1;
    ct[p] -= sz[p];
    if skipparts(ct, sz, pp, si) {
        return true;
    }
    ct[p] += sz[p] << 1;
    if skipparts(ct, sz, pp, si) {
        return true;
    }
    ct[p] -= sz[p];
    sz[p] <<= 1;
    false
}

fn nopart(si: &mut SrcIndex) {
    si.spt = [0; MAXSPART / 2];
    si.setpart(0, S0);
    si.np = 1;
}

#[allow(clippy::too_many_arguments)]
fn flt_partit(
    ro: DVec3,
    si: &mut SrcIndex,
    pi: &mut usize,
    mp: usize,
    cent: DVec3,
    u: DVec3,
    v: DVec3,
    du2: f64,
    dv2: f64,
) -> i32 {
    let d2 = ro.distance_squared(cent);
    if mp < 2 || (d2 >= du2 && d2 >= dv2) {
        si.setpart(*pi, S0);
        *pi += 1;
        return 1;
    }
    let (newax, u2, v2, du2n, dv2n);
    if du2 > dv2 {
        si.setpart(*pi, SU);
        *pi += 1;
        newax = 0.5 * u;
        u2 = newax;
        v2 = v;
        du2n = du2 * 0.25;
        dv2n = dv2;
    } else {
        si.setpart(*pi, SV);
        *pi += 1;
        newax = 0.5 * v;
        u2 = u;
        v2 = newax;
        du2n = du2;
        dv2n = dv2 * 0.25;
    }
    let npl = flt_partit(ro, si, pi, mp / 2, cent - newax, u2, v2, du2n, dv2n);
    let npu = flt_partit(ro, si, pi, mp / 2, cent + newax, u2, v2, du2n, dv2n);
    npl + npu
}

fn flatpart(si: &mut SrcIndex, r: &Ray, src: &SrcRec, srcsizerat: f64) {
    si.spt = [0; MAXSPART / 2];
    let v = r.org - src.sloc;
    if v.dot(src.ss[2]) <= 0.0 {
        si.np = 0;
        return;
    }
    let mut dv2 = 2.0 * r.rweight / srcsizerat;
    dv2 *= dv2;
    let du2 = dv2 * src.ss[0].dot(src.ss[0]);
    dv2 *= src.ss[1].dot(src.ss[1]);
    let mut pi = 0;
    si.np = flt_partit(
        r.org, si, &mut pi, MAXSPART, src.sloc, src.ss[0], src.ss[1], du2, dv2,
    );
}

fn cyl_partit(
    ro: DVec3,
    si: &mut SrcIndex,
    pi: &mut usize,
    mp: usize,
    cent: DVec3,
    axis: DVec3,
    d2: f64,
) -> i32 {
    if mp < 2 || ro.distance_squared(cent) >= d2 {
        si.setpart(*pi, S0);
        *pi += 1;
        return 1;
    }
    si.setpart(*pi, SU);
    *pi += 1;
    let newax = 0.5 * axis;
    let d2 = d2 * 0.25;
    let npl = cyl_partit(ro, si, pi, mp / 2, cent - newax, newax, d2);
    let npu = cyl_partit(ro, si, pi, mp / 2, cent + newax, newax, d2);
    npl + npu
}

fn cylpart(si: &mut SrcIndex, r: &Ray, sp: &SrcRec, srcsizerat: f64) {
    si.spt = [0; MAXSPART / 2];
    let rad2 = 1.365 * sp.ss[1].dot(sp.ss[1]);
    let v = r.org - sp.sloc;
    let mut dist2 = v.dot(sp.ss[0]);
    let mut safedist2 = sp.ss[0].dot(sp.ss[0]);
    dist2 *= dist2 / safedist2;
    let dist2cent = v.dot(v);
    dist2 = dist2cent - dist2;
    if dist2 <= rad2 {
        si.np = 0;
        return;
    }
    safedist2 *= 4.0 * r.rweight * r.rweight / (srcsizerat * srcsizerat);
    if dist2 <= 4.0 * rad2 || dist2cent >= safedist2 {
        si.setpart(0, S0);
        si.np = 1;
        return;
    }
    let mut pi = 0;
    si.np = cyl_partit(r.org, si, &mut pi, MAXSPART, sp.sloc, sp.ss[0], safedist2);
}

pub(crate) fn srcskip(sp: &SrcRec, org: DVec3) -> bool {
    if sp.sflags & SSKIP != 0 {
        return true;
    }
    if sp.sflags & (SPROX | SDISTANT) != SPROX {
        return false;
    }
    org.distance_squared(sp.sloc) > (sp.prox + sp.srad) * (sp.prox + sp.srad)
}

/// Radiance nextssamp(): set `r.dir` to the next source sample from `r.org`, returning the
/// distance (FHUGE for distant sources), 0 when there are no more samples. `jitter` gives
/// the 2 or 3 uniform numbers for -dj.
pub fn next_sample(
    sources: &[SrcRec],
    r: &mut Ray,
    si: &mut SrcIndex,
    srcsizerat: f64,
    dstrsrc: f64,
    jitter: &mut dyn FnMut() -> f64,
    shape_of: &dyn Fn(usize) -> SrcShapeKind,
) -> f64 {
    loop {
        si.sp += 1;
        while si.sp >= si.np {
            si.sn += 1;
            if si.sn as usize >= sources.len() {
                return 0.0;
            }
            let src = &sources[si.sn as usize];
            if srcskip(src, r.org) {
                si.np = 0;
            } else if srcsizerat <= FTINY {
                nopart(si);
            } else {
                match shape_of(si.sn as usize) {
                    SrcShapeKind::Flat => flatpart(si, r, src, srcsizerat),
                    SrcShapeKind::Cylinder => cylpart(si, r, src, srcsizerat),
                    SrcShapeKind::Other => nopart(si),
                }
            }
            si.sp = 0;
        }
        let mut cent = [0i32; 3];
        let mut size = [MAXSPART as i32; 3];
        let mut parr = [0i32, si.sp];
        if !skipparts(&mut cent, &mut size, &mut parr, si) {
            // inconsistent partition: treat as no more samples rather than abort
            return 0.0;
        }
        let srcp = &sources[si.sn as usize];
        let mut vpos = [0.0f64; 3];
        if dstrsrc > FTINY {
            if srcp.sflags & SFLAT != 0 {
                vpos[0] = jitter();
                vpos[1] = jitter();
                vpos[2] = 0.5;
            } else {
                vpos[0] = jitter();
                vpos[1] = jitter();
                vpos[2] = jitter();
            }
            for i in 0..3 {
                vpos[i] =
                    dstrsrc * (1.0 - 2.0 * vpos[i]) * size[i] as f64 * (1.0 / MAXSPART as f64);
            }
        }
        for i in 0..3 {
            vpos[i] += cent[i] as f64 * (1.0 / MAXSPART as f64);
        }
        if srcp.sflags & SCIR != 0 && (si.np > 1 || dstrsrc > 0.7) {
            let mut trim = [0.0f64; 3];
            if srcp.sflags & (SFLAT | SDISTANT) != 0 {
                let d = std::f64::consts::FRAC_2_SQRT_PI;
                trim[0] = d * (1.0 - 0.5 * vpos[1] * vpos[1]).sqrt();
                trim[1] = d * (1.0 - 0.5 * vpos[0] * vpos[0]).sqrt();
                trim[2] = 0.0;
            } else {
                trim[2] = vpos[0] * vpos[0];
                trim[0] = trim[2];
                let mut d = vpos[1] * vpos[1];
                if d > trim[2] {
                    trim[2] = d;
                }
                trim[0] += d;
                d = vpos[2] * vpos[2];
                if d > trim[2] {
                    trim[2] = d;
                }
                trim[0] += d;
                if trim[0] > FTINY * FTINY {
                    let d = 1.0 / 0.7236;
                    let v = d * (trim[2] / trim[0]).sqrt();
                    trim = [v; 3];
                } else {
                    trim = [0.0; 3];
                }
            }
            for i in 0..3 {
                vpos[i] *= trim[i];
            }
        }
        let mut dir =
            srcp.sloc + vpos[0] * srcp.ss[0] + vpos[1] * srcp.ss[1] + vpos[2] * srcp.ss[2];
        if srcp.sflags & SDISTANT == 0 {
            dir -= r.org;
        }
        let d = dir.length();
        if d == 0.0 {
            continue;
        }
        r.dir = dir / d;
        if srcp.sflags & SFLAT != 0 {
            si.dom = -srcp.ss[2].dot(r.dir);
            si.dom *= size[0] as f64 * size[1] as f64 * (1.0 / (MAXSPART * MAXSPART) as f64);
        } else if srcp.sflags & SCYL != 0 {
            let dv = srcp.ss[0];
            let mut dd = r.dir.dot(dv);
            dd *= dd / dv.dot(dv);
            si.dom = (1.0 - dd).sqrt();
            si.dom *= size[0] as f64 * (1.0 / MAXSPART as f64);
        } else {
            si.dom = size[0] as f64
                * size[1] as f64
                * size[2] as f64
                * (1.0 / (MAXSPART * MAXSPART * MAXSPART) as f64);
        }
        if srcp.sflags & SDISTANT != 0 {
            si.dom *= srcp.ss2;
            return FHUGE;
        }
        if si.dom <= 1e-4 {
            continue;
        }
        si.dom *= srcp.ss2 / (d * d);
        return d;
    }
}

/// How a source's object is partitioned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SrcShapeKind {
    Flat,
    Cylinder,
    Other,
}

/// Radiance spotout(): is the ray outside the spotlight's cone?
pub fn spot_out(r: &Ray, s: &Spot) -> bool {
    if s.flen < -FTINY {
        let vd = s.aim - r.org;
        let d = r.dir.dot(vd);
        let d = vd.dot(vd) - d * d;
        return PI * d > s.siz;
    }
    s.siz < 2.0 * PI * (1.0 + s.aim.dot(r.dir))
}
