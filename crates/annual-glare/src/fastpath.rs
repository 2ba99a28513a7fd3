//! The study's fast path: which pixels can pass the threshold at a step, found without
//! shading them. Each record's luminance at -ab 0 is bounded once by what does not depend
//! on the sun (a probe shading), and its sun term by a bound of its material's lobe that
//! falls with the angle between the sun and the record's mirror direction; the records are
//! indexed by mirror direction in cells on the sphere, so a step looks at cells, then at
//! the records of the cells whose bound reaches the threshold, then shades only those.
//!
//! Why the bound holds (at -ab 0, the annual sun the only light source, no participating
//! medium, no pattern or texture on the hit): every record starts its own random
//! sequence ([`rtrace_rs::annual::record_seed`]), so the rays it spawns do not depend on
//! the sun or the sky except through three things, each bounded here:
//!
//! 1. The escaping rays: a probe shading with no light source and a recording sky finds
//!    every ray the record spawns (Radiance's ray counter) and where each leaves the scene.
//!    Only records whose every spawned ray leaves the scene are indexed (others are shaded
//!    every step). Such a ray returns the sky (linear in the sky: at most its weight times
//!    the step's largest sky radiance, the weights measured by a second probe with a unit
//!    sky), or the sun itself when it points into the solar disk: the records with an
//!    escaping ray within the sun's radius (plus a margin) of the sun are shaded.
//! 2. What needs no light (light surfaces seen by the rays, -av): the first probe's value.
//! 3. The direct term at the hit (the only shading node), Radiance's direct(): the
//!    material's coefficient for the sun's sample direction `l` times the sun's radiance,
//!    times a visibility of at most 1. With `m` the record's mirror direction and `h` the
//!    half vector of `l` and the view, `l` is the reflection of the view about `h` and `m`
//!    its reflection about the normal; reflection about a unit vector is 2-Lipschitz in
//!    that vector, so angle(h, n) >= angle(l, m) / 2. Every `l` of the sun lies within the
//!    sun's radius of its centre, so with `a` = angle(sun, m) - radius - margin:
//!    - ashik2 (ashikhmin.c): the lobe is (n.h)^e with e >= min(nu, nv) (the exponent is
//!      the nu, nv mean weighted by the tangent components of h, or their harmonic mean),
//!      so at most cos(a/2)^min(nu,nv) x sqrt((nu+1)(nv+1)) / (8 pi (l.h)) x specular
//!      colour with Fresnel; l.h >= cos(pi/4 + acos(n.v)/2) as l and v are both above the
//!      surface; ldot / max(ldot, pdot) <= 1.
//!    - plastic, metal (normal.c, Ward's isotropic lobe): exp(-tan^2 d / s) (1 + tan^2 d)^2
//!      / (4 pi s (l.h)^2) x specular colour, d = angle(h, n), s = alpha^2 (+ the source
//!      blur on flat surfaces); with s < 0.5 it falls with tan^2 d, so tan^2(a/2) bounds it.
//!    - the diffuse parts: at most the diffuse colour / pi (ldot <= 1, Fresnel <= 1).
//!    - mirror and glass have no direct term (their rays are the escaping ones of 1).
//!
//! The bound is summed with a safety factor for rounding (the luminance is then computed
//! in f32), and compared with the threshold. Anything else (other materials, patterns,
//! rays that hit surfaces, several light sources such as a mirror's virtual suns, -ab > 0,
//! a medium) is shaded at every step, so the result is the one of shading every pixel.

use glam::DVec3;
use rtrace_rs::annual::{self, SunSky, ViewRecords};
use rtrace_rs::renderer::Renderer;
use std::cell::RefCell;
use std::f64::consts::PI;

/// Multiplies every bound (covers rounding in the bound's own arithmetic and the f32
/// luminance of the shaded colour; the terms are exact upper bounds before it).
const SAFETY: f64 = 1.02;
/// Angle added to the sun's radius (radians): angles near zero come from acos of a dot
/// product (at most sqrt(2 x 1e-7) = 4.5e-4 rad off) and the mirror and escape
/// directions are stored packed, each within [`QERR`] of its exact value.
const MARGIN: f64 = 2e-3 + QERR;
/// The largest angle (radians) between a direction and its packed form (16-bit
/// octahedral coordinates: about 5e-5 at worst); a record whose packing is further off
/// is not indexed (it is shaded at every step), so the margin holds for every record.
const QERR: f64 = 2e-4;
/// Cells on the sphere: squares of the octahedral map, `1 << CELL_BITS` a side.
const CELL_BITS: u32 = 6;

/// How a record's direct term falls off with the angle from its mirror direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum LobeKind {
    /// No lobe (mirror, glass, pure specular or diffuse-only plastic/metal).
    None,
    /// ashik2: cos(a/2)^n.
    Ashik,
    /// plastic/metal: Ward's isotropic Gaussian with alpha^2 = shape.
    Ward,
}

/// The index's bytes per record (an entry and, for escaping rays, one direction).
pub const BYTES_PER_RECORD: u64 =
    std::mem::size_of::<Lobe>() as u64 + 8 + std::mem::size_of::<Block>().div_ceil(BLOCK) as u64;

/// One indexed record, packed: its coefficients are bfloat16 rounded up (so each stays a
/// bound), its mirror direction octahedral; what its material (and for ashik2 its surface
/// frame) shares with other records is in [`Mat`].
#[derive(Debug, Clone, Copy)]
struct Lobe {
    pixel: u32,
    /// Mirror direction ([`oct_encode`]).
    m: [u16; 2],
    /// Luminance (cd/m2) that needs no light: the probe's value.
    k0: u16,
    /// Weights of the escaping rays per channel (times the sky radiance).
    w: [u16; 3],
    /// Specular coefficient of the direct term (times sun radiance x solid angle x 179 x
    /// the lobe's fall-off).
    ks: u16,
    /// ashik2: the specular colour with Fresnel.
    scol: u16,
    mat: u32,
}

/// What records of one material (and, for ashik2, one surface frame) share.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Mat {
    kind: LobeKind,
    /// Diffuse coefficient of the direct term.
    kd: f64,
    /// ashik2: the smallest exponent; Ward: alpha^2.
    shape: f64,
    /// ashik2: the (turned) surface normal, the tangent of the exponent `nu` (ashikhmin.c's
    /// u), the two exponents.
    n: DVec3,
    u: DVec3,
    nu: f64,
    nv: f64,
}

impl Mat {
    fn key(&self) -> [u64; 12] {
        let b = |x: f64| x.to_bits();
        [
            self.kind as u64,
            b(self.kd),
            b(self.shape),
            b(self.n.x),
            b(self.n.y),
            b(self.n.z),
            b(self.u.x),
            b(self.u.y),
            b(self.u.z),
            b(self.nu),
            b(self.nv),
            0,
        ]
    }
}

/// bfloat16 of a non-negative value, rounded up (the stored value is never below it).
fn bf16_up(x: f32) -> u16 {
    let x = if x.is_nan() {
        f32::INFINITY
    } else {
        x.max(0.0)
    };
    let bits = x.to_bits();
    let hi = (bits >> 16) as u16;
    if bits & 0xffff != 0 && hi < 0x7f80 {
        hi + 1
    } else {
        hi
    }
}

fn bf16(v: u16) -> f64 {
    f32::from_bits((v as u32) << 16) as f64
}

/// Octahedral coordinates of a unit direction, 16 bits each.
fn oct_encode(d: DVec3) -> [u16; 2] {
    let l1 = d.x.abs() + d.y.abs() + d.z.abs();
    let (mut x, mut y) = if l1 > 0.0 {
        (d.x / l1, d.y / l1)
    } else {
        (0.0, 0.0)
    };
    if d.z < 0.0 {
        let (ox, oy) = (x, y);
        x = (1.0 - oy.abs()) * ox.signum();
        y = (1.0 - ox.abs()) * oy.signum();
    }
    let q = |v: f64| ((v.clamp(-1.0, 1.0) + 1.0) * 0.5 * 65535.0).round() as u16;
    [q(x), q(y)]
}

fn oct_decode(c: [u16; 2]) -> DVec3 {
    let x = c[0] as f64 / 65535.0 * 2.0 - 1.0;
    let y = c[1] as f64 / 65535.0 * 2.0 - 1.0;
    let z = 1.0 - x.abs() - y.abs();
    let (x, y) = if z < 0.0 {
        ((1.0 - y.abs()) * x.signum(), (1.0 - x.abs()) * y.signum())
    } else {
        (x, y)
    };
    DVec3::new(x, y, z).normalize()
}

/// The packed direction of `d` when it is within [`QERR`] of `d` (the angle from the
/// cross and dot products, exact near zero).
fn pack_dir(d: DVec3) -> Option<[u16; 2]> {
    let c = oct_encode(d);
    let e = oct_decode(c);
    let err = d.cross(e).length().atan2(d.dot(e));
    (err < QERR).then_some(c)
}

/// The ashik2 lobe of a record for the tighter per-record bound: normal, u tangent, nu,
/// nv, specular colour with Fresnel.
type Aniso = (DVec3, DVec3, f64, f64, f64);

/// A cell of records with nearby mirror (or escape) directions.
#[derive(Debug, Clone)]
struct Cell {
    kind: LobeKind,
    centre: DVec3,
    /// Largest angle from the centre to a member's direction (radians).
    radius: f64,
    /// Members: indices into `lobes` (or `escapes`).
    first: usize,
    count: usize,
    k0: f64,
    w: [f64; 3],
    kd: f64,
    ks: f64,
    /// ashik2: smallest exponent; Ward: largest alpha^2.
    shape: f64,
    /// Its ashik2 groups (indices into `subs`).
    sub_first: usize,
    sub_count: usize,
}

/// ashik2 records of one cell that share the normal, the tangent and the exponents (a
/// planar surface of one material): the per-record bound at the group's centre, widened
/// by the group's radius (a mirror direction within `radius` of the centre has, for the
/// same normal, a view direction within `radius` of the centre's: reflection about a
/// fixed normal is an isometry).
#[derive(Debug, Clone)]
struct Sub {
    mat: Mat,
    /// The members' mean mirror direction and the largest coefficients.
    m: DVec3,
    k0: f64,
    w: DVec3,
    scol: f64,
    radius: f64,
    /// Its blocks (indices into `blocks`).
    block_first: usize,
    block_count: usize,
}

/// Up to [`BLOCK`] records of a [`Sub`], near one another in mirror direction (in the
/// order of their packed directions' Morton codes): the group's bound again, on fewer
/// records, so that a step tests few records one by one (and one test stands for the
/// records of every view whose mirror directions fall in the block).
#[derive(Debug, Clone)]
struct Block {
    m: DVec3,
    radius: f64,
    k0: f64,
    w: DVec3,
    scol: f64,
    first: u32,
    count: u32,
}

/// Records a [`Block`] holds at most.
const BLOCK: usize = 32;

/// The fast-path index of one variant.
pub struct FastIndex {
    /// False: the variant is shaded every step (see the module comment for when).
    pub eligible: bool,
    /// Counted pixels that see anything but plain diffuse plastic or metal (a specular,
    /// patterned or other material: what can reflect the sun).
    pub reflector_pixels: usize,
    /// Counted pixels shaded at every step (records the bound does not cover).
    pub always: Vec<u32>,
    lobes: Vec<Lobe>,
    mats: Vec<Mat>,
    cells: Vec<Cell>,
    subs: Vec<Sub>,
    blocks: Vec<Block>,
    /// Per kind, the largest coefficients of all its cells (None: no cell of the kind),
    /// and the largest cell radius.
    global: [Option<Cell>; 3],
    max_radius: f64,
    /// Escaping rays: (pixel, packed direction).
    escapes: Vec<(u32, [u16; 2])>,
    escape_cells: Vec<Cell>,
}

/// What a record's material allows: (kind, kd, ks, shape) and for ashik2 its lobe;
/// None: no bound.
type Bound = ((LobeKind, f64, f64, f64), Option<Aniso>);
fn material_bound(ren: &Renderer, rec: &annual::HitRecord) -> Option<Bound> {
    if rec.obj >= u32::MAX - 1 || rec.modifier < 0 || rec.modifier != rec.material {
        return None; // the sky seen directly, or a pattern or texture in the chain
    }
    let m = ren.scene.objects.get(rec.material as usize)?;
    let p = m.src.as_ref()?;
    let a = &p.rargs;
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let pdot = rec.rod.abs().min(1.0);
    // l.h >= cos(pi/4 + acos(n.v)/2): l and v both above the surface
    let lh = (PI / 4.0 + pdot.acos() / 2.0).cos();
    if lh < 1e-3 {
        return None;
    }
    let maxc = |c: &[f64]| c.iter().cloned().fold(0.0f64, f64::max);
    match m.otype {
        "plastic" | "metal" => {
            if a.len() != 5 || a[..4].iter().any(|&c| c < 0.0) || a[4] < 0.0 {
                return None;
            }
            let kd = maxc(&a[..3]) / PI;
            let (spec, alpha2) = (a[3], a[4] * a[4]);
            if alpha2 <= 1e-6 || spec <= 1e-6 {
                // pure specular (its reflected ray is an escaping ray) or no specular:
                // no lobe in dirnorm()
                return Some(((LobeKind::None, kd, 0.0, 0.0), None));
            }
            if alpha2 >= 0.3 {
                return None; // the fall-off argument needs alpha^2 well under 0.5
            }
            let scol = if m.otype == "metal" {
                maxc(&a[..3]) * spec
            } else {
                spec
            };
            let ks = scol / (4.0 * PI * alpha2 * lh * lh);
            Some(((LobeKind::Ward, kd, ks, alpha2), None))
        }
        "ashik2" => {
            if a.len() != 8 || a[..6].iter().any(|&c| c < 0.0) || a[6] < 0.0 || a[7] < 0.0 {
                return None;
            }
            let kd = maxc(&a[..3]) / PI;
            if a[3..6].iter().sum::<f64>() <= 1e-6 {
                return Some(((LobeKind::None, kd, 0.0, 0.0), None));
            }
            let pd = pdot.max(0.001);
            let fres = (1.0 - pd).powi(5);
            let scol = a[3..6]
                .iter()
                .map(|&s| s + (1.0 - s).max(0.0) * fres)
                .fold(0.0f64, f64::max);
            let ks = scol * ((a[6] + 1.0) * (a[7] + 1.0)).sqrt() / (8.0 * PI * lh);
            let n = if rec.rod < 0.0 { -rec.ron } else { rec.ron };
            // the tangent frame of ashikhmin.c: v = n x orientation, u = v x n (nu along
            // u); an orientation given by expressions or transformed, or parallel to the
            // normal (then the exponents' harmonic mean, >= the smaller), gets the smaller
            // exponent both ways
            let orient: Option<DVec3> = (p.sargs.len() == 4)
                .then(|| {
                    let v: Vec<f64> = p.sargs[..3].iter().filter_map(|x| x.parse().ok()).collect();
                    (v.len() == 3).then(|| DVec3::new(v[0], v[1], v[2]))
                })
                .flatten();
            let (mut nu, mut nv) = (a[6], a[7]);
            let u = match orient.and_then(|o| n.cross(o).try_normalize()) {
                Some(vv) => vv.cross(n),
                None => {
                    nu = nu.min(nv);
                    nv = nu;
                    n.any_orthonormal_vector()
                }
            };
            Some((
                (LobeKind::Ashik, kd, ks, a[6].min(a[7])),
                Some((n, u, nu, nv, scol)),
            ))
        }
        "mirror" if a.len() == 3 && p.sargs.is_empty() => {
            Some(((LobeKind::None, 0.0, 0.0, 0.0), None))
        }
        "glass" => Some(((LobeKind::None, 0.0, 0.0, 0.0), None)),
        _ => None,
    }
}

/// Whether every material of the scene lets the bound hold on shadow rays too: opaque
/// ones stop them, glass without a pattern transmits at most what arrives; light sources
/// other than the annual sun, mixtures, media and antimatter make the variant ineligible.
fn scene_materials_ok(ren: &Renderer) -> bool {
    const MATERIALS: &[&str] = &[
        "plastic",
        "metal",
        "trans",
        "plastic2",
        "metal2",
        "trans2",
        "ashik2",
        "mirror",
        "glass",
        "dielectric",
        "interface",
        "prism1",
        "prism2",
        "mist",
        "light",
        "glow",
        "illum",
        "spotlight",
        "antimatter",
        "BRTDfunc",
        "BSDF",
        "aBSDF",
        "plasfunc",
        "metfunc",
        "transfunc",
        "plasdata",
        "metdata",
        "transdata",
        "mixfunc",
        "mixdata",
        "mixpict",
        "mixtext",
    ];
    ren.scene.objects.iter().all(|o| {
        let t = o.otype;
        if !MATERIALS.contains(&t) {
            return true; // a surface, pattern or texture
        }
        match t {
            "plastic" | "metal" | "plastic2" | "metal2" | "ashik2" | "mirror" => true,
            "glass" => o.modifier < 0,
            "light" => o.name == annual::SUN_MATERIAL,
            _ => false,
        }
    })
}

/// A hit on plastic or metal without specularity, pattern or texture.
fn plain_diffuse(ren: &Renderer, rec: &annual::HitRecord) -> bool {
    if rec.obj >= u32::MAX - 1 || rec.modifier < 0 || rec.modifier != rec.material {
        return false;
    }
    let Some(m) = ren.scene.objects.get(rec.material as usize) else {
        return false;
    };
    (m.otype == "plastic" || m.otype == "metal")
        && m.src
            .as_ref()
            .is_some_and(|p| p.rargs.len() == 5 && p.rargs[3] == 0.0)
}

thread_local! {
    /// Directions of the rays that left the scene during a probe shading.
    static ESCAPED: RefCell<Vec<DVec3>> = const { RefCell::new(Vec::new()) };
}

fn probe_sky(value: f64, record: bool) -> SunSky {
    SunSky {
        sun_dir: DVec3::NEG_Z,
        sun_radiance: DVec3::ZERO,
        sun_angle: 0.5,
        sky: Some(std::sync::Arc::new(move |d: DVec3| {
            if record {
                ESCAPED.with(|e| e.borrow_mut().push(d));
            }
            DVec3::splat(value)
        })),
        ambient: None,
    }
}

fn lum(c: DVec3) -> f64 {
    179.0 * (0.265 * c.x + 0.670 * c.y + 0.065 * c.z)
}

/// Each of `part` (materials numbered within a part: a row, a view) as a number in the
/// whole's `mats`, each material once (by its key), added when new.
fn remap_mats(
    part: &[Mat],
    mats: &mut Vec<Mat>,
    mat_of: &mut std::collections::HashMap<[u64; 12], u32>,
) -> Vec<u32> {
    part.iter()
        .map(|m| {
            *mat_of.entry(m.key()).or_insert_with(|| {
                mats.push(*m);
                (mats.len() - 1) as u32
            })
        })
        .collect()
}

/// What the bound of an ashik2 group (records of one material and surface frame) needs
/// of its records: their mean mirror direction, the largest angle from it, the largest
/// coefficients.
struct GroupBound {
    m: DVec3,
    radius: f64,
    k0: f64,
    w: DVec3,
    scol: f64,
}

fn group_bound(lobes: &[Lobe]) -> GroupBound {
    let sum: DVec3 = lobes.iter().map(|l| oct_decode(l.m)).sum();
    let m = sum
        .try_normalize()
        .unwrap_or_else(|| lobes.first().map_or(DVec3::Z, |l| oct_decode(l.m)));
    let mut g = GroupBound {
        m,
        radius: 0.0,
        k0: 0.0,
        w: DVec3::ZERO,
        scol: 0.0,
    };
    for l in lobes {
        g.radius = g.radius.max(angle(m, oct_decode(l.m)));
        g.k0 = g.k0.max(bf16(l.k0));
        g.w =
            g.w.max(DVec3::new(bf16(l.w[0]), bf16(l.w[1]), bf16(l.w[2])));
        g.scol = g.scol.max(bf16(l.scol));
    }
    g
}

/// The Morton code of a packed direction (its two 16-bit coordinates interleaved):
/// records near in the code are near on the octahedral map.
fn morton(c: [u16; 2]) -> u32 {
    let spread = |v: u16| {
        let mut x = v as u32;
        x = (x | x << 8) & 0x00ff_00ff;
        x = (x | x << 4) & 0x0f0f_0f0f;
        x = (x | x << 2) & 0x3333_3333;
        (x | x << 1) & 0x5555_5555
    };
    spread(c[0]) << 1 | spread(c[1])
}

/// The cell of a packed direction: its square of the octahedral map.
fn cell_of_code(c: [u16; 2]) -> usize {
    let shift = 16 - CELL_BITS;
    ((c[0] >> shift) as usize) << CELL_BITS | (c[1] >> shift) as usize
}

fn angle(a: DVec3, b: DVec3) -> f64 {
    a.dot(b).clamp(-1.0, 1.0).acos()
}

/// Group items, sorted by (kind, cell), into cells with bounds.
fn build_cells<T>(
    items: &[T],
    dir: impl Fn(&T) -> DVec3,
    key: impl Fn(&T) -> (LobeKind, usize),
    fold: impl Fn(&mut Cell, &T),
) -> Vec<Cell> {
    let mut cells = Vec::new();
    let mut i = 0;
    while i < items.len() {
        let k = key(&items[i]);
        let mut j = i;
        let mut sum = DVec3::ZERO;
        while j < items.len() && key(&items[j]) == k {
            sum += dir(&items[j]);
            j += 1;
        }
        let centre = sum.try_normalize().unwrap_or(dir(&items[i]));
        let mut cell = Cell {
            kind: k.0,
            centre,
            radius: 0.0,
            first: i,
            count: j - i,
            k0: 0.0,
            w: [0.0; 3],
            kd: 0.0,
            ks: 0.0,
            shape: if k.0 == LobeKind::Ashik {
                f64::INFINITY
            } else {
                0.0
            },
            sub_first: 0,
            sub_count: 0,
        };
        for it in &items[i..j] {
            cell.radius = cell.radius.max(angle(centre, dir(it)));
            fold(&mut cell, it);
        }
        if cell.shape == f64::INFINITY {
            cell.shape = 0.0;
        }
        cells.push(cell);
        i = j;
    }
    cells
}

/// The lobe's fall-off at angle `a` (radians, >= 0) from the mirror direction.
#[inline]
fn falloff(kind: LobeKind, shape: f64, a: f64, omega: f64) -> f64 {
    let half = 0.5 * a;
    match kind {
        LobeKind::None => 0.0,
        LobeKind::Ashik => {
            if half >= PI / 2.0 {
                0.0
            } else {
                half.cos().powf(shape)
            }
        }
        LobeKind::Ward => {
            if half >= PI / 2.0 - 1e-9 {
                return 0.0;
            }
            // dirnorm() widens alpha^2 by the source's blur on flat surfaces
            let s = shape + omega * (0.25 / PI);
            let x = half.tan().powi(2);
            (1.0 + x) * (1.0 + x) * (-x / s).exp()
        }
    }
}

/// The largest radiance (per channel) the sky of a step can send along any direction:
/// the glows times a bound of gensky's skybright.cal (clear: indicatrix <= 0.91 + 10 +
/// 0.45, gradation <= 1; intermediate: its terms at their extremes; the horizon blend is a
/// weighted mean of sky and ground).
pub fn sky_radiance_bound(cfg: &crate::study::StudyConfig, sky: &gensky_rs::Sky) -> [f64; 3] {
    let a = sky.skyfunc_args();
    let get = |i: usize| a.get(i).copied().unwrap_or(0.0);
    let (zenith, ground) = (get(1).abs(), get(2).abs());
    let norm = get(3);
    let scale = if norm != 0.0 {
        zenith / norm.abs()
    } else {
        zenith
    };
    let b = match (get(0) + 0.5).floor() as i32 {
        1 => scale * (0.91 + 10.0 + 0.45),
        4 => {
            let zs = get(6).clamp(-1.0, 1.0).acos();
            let sine = (4.396 - 2.6 * zs).sin().abs();
            let offset = 1.562 - zs;
            let t1 = (1.35 + 3.12) * sine + 6.37;
            let q = ((2.629) * offset + 0.812).min((2.629 - PI) * offset + 0.812);
            let e = if q >= 0.0 {
                1.0
            } else {
                (PI * 0.563 * -q).exp()
            };
            scale * t1 / 2.326 * e
        }
        _ => zenith,
    };
    let b = b.max(ground);
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        *o = cfg.sky_glow[c].abs().max(cfg.ground_glow[c].abs()) * b;
    }
    out
}

/// The tighter bound of an ashik2 record's specular term for the sun at `s` (its
/// radius `half`), per unit of sun radiance x solid angle: with a_u, a_v the tangent
/// components of the half vector h (u and v of ashikhmin.c) and n.h = sqrt(1 - a^2),
/// (n.h)^e = exp(e ln(n.h)) <= exp(-e a^2 / 2) = exp(-(nu a_u^2 + nv a_v^2) / 2), since
/// ln(1 - x) <= -x and e a^2 = nu a_u^2 + nv a_v^2. Over the solar disk h moves at most
/// rho = delta / cos(angle(s, v) / 2) from the half vector of the sun's centre (the
/// normalisation of s + v at most doubles a change of delta over |s + v|), so each
/// component is at least its value at the centre less rho; l.h >= cos((angle(s, v) +
/// delta) / 2). `m` is the mirror direction (of a record, or a group's centre with `half`
/// widened by the group's radius: for the same normal, reflection is an isometry, so the
/// view direction moves as far as the mirror direction does).
#[inline]
fn ashik_lobe(mat: &Mat, m: DVec3, scol: f64, s: DVec3, half: f64) -> f64 {
    let n = mat.n;
    let v = n * (2.0 * n.dot(m)) - m;
    let delta = half + MARGIN;
    // cos and sin of angle(s, v) / 2 from the dot product; cos((angle + delta) / 2) by
    // the sum formula
    let sv = s.dot(v).clamp(-1.0, 1.0);
    let c2 = (0.5 * (1.0 + sv)).sqrt();
    let s2 = (0.5 * (1.0 - sv)).sqrt();
    let (sd, cd) = (0.5 * delta).min(PI / 2.0).sin_cos();
    // (angle + delta) / 2 < pi / 2 for sure when the angle is under pi / 2 and delta < 1
    let inside = (sv > 0.0 && delta < 1.0) || 0.5 * (sv.acos() + delta) < PI / 2.0;
    let lh = if inside { c2 * cd - s2 * sd } else { 0.0 };
    if c2 <= 1e-6 || lh <= 1e-6 {
        return f64::INFINITY;
    }
    let hs = (s + v) / (2.0 * c2);
    let rho = delta / c2;
    let u = mat.u;
    let t = n.cross(u);
    let au = (u.dot(hs).abs() - rho).max(0.0);
    let av = (t.dot(hs).abs() - rho).max(0.0);
    let (nu, nv) = (mat.nu, mat.nv);
    scol * ((nu + 1.0) * (nv + 1.0)).sqrt() / (8.0 * PI * lh)
        * (-0.5 * (nu * au * au + nv * av * av)).exp()
}

impl FastIndex {
    /// An index that shades every counted pixel at every step.
    pub fn shade_all(counted: &[bool]) -> FastIndex {
        FastIndex {
            eligible: false,
            reflector_pixels: 0,
            always: (0..counted.len() as u32)
                .filter(|&p| counted[p as usize])
                .collect(),
            lobes: Vec::new(),
            mats: Vec::new(),
            cells: Vec::new(),
            subs: Vec::new(),
            blocks: Vec::new(),
            global: [None, None, None],
            max_radius: 0.0,
            escapes: Vec::new(),
            escape_cells: Vec::new(),
        }
    }

    /// Build the index of a variant's records (probe shadings in parallel).
    pub fn build(ren: &Renderer, rec: &ViewRecords, counted: &[bool]) -> FastIndex {
        let per = rec.samples;
        let records_of = |p: usize, out: &mut Vec<annual::HitRecord>| {
            out.clear();
            out.extend_from_slice(&rec.records[p * per..(p + 1) * per]);
        };
        Self::build_from(ren, rec.width, rec.height, &records_of, counted)
    }

    /// [`FastIndex::build`] reading each pixel's records through `records_of` (which fills
    /// the vector with them: the stored records, or the pixel traced again), rows a few at
    /// a time so that nothing but the index grows with the view.
    pub fn build_from(
        ren: &Renderer,
        width: usize,
        height: usize,
        records_of: &(dyn Fn(usize, &mut Vec<annual::HitRecord>) + Sync),
        counted: &[bool],
    ) -> FastIndex {
        use rayon::prelude::*;
        use std::collections::HashMap;
        let o = &ren.opts;
        let eligible = o.ambounce == 0
            && o.cextinction.iter().all(|&c| c == 0.0)
            && !o.do_irrad
            && o.dstrsrc >= 0.0
            && o.dstrsrc <= 1.0
            && ren.scene.sources.len() == 1
            && scene_materials_ok(ren);
        let w = width;
        let none = annual::no_sources();
        let (dark, unit) = (probe_sky(0.0, true), probe_sky(1.0, false));
        // per row: indexed lobes (their `mat` an index into the row's materials), the
        // row's materials, escapes, the pixels to shade always, the reflector pixels
        struct RowOut {
            lobes: Vec<Lobe>,
            mats: Vec<Mat>,
            escapes: Vec<(u32, [u16; 2])>,
            always: Vec<u32>,
            reflectors: usize,
        }
        let row_out = |row: usize| -> RowOut {
            let mut t0 = ren.tracer(1);
            annual::apply_sun(&mut t0, &none, &dark);
            let mut t1 = ren.tracer(1);
            annual::apply_sun(&mut t1, &none, &unit);
            let mut out = RowOut {
                lobes: Vec::new(),
                mats: Vec::new(),
                escapes: Vec::new(),
                always: Vec::new(),
                reflectors: 0,
            };
            let mut recs = Vec::new();
            for p in row * w..(row + 1) * w {
                if !counted.get(p).copied().unwrap_or(false) {
                    continue;
                }
                records_of(p, &mut recs);
                if recs.iter().any(|r| !plain_diffuse(ren, r)) {
                    out.reflectors += 1;
                }
                if !eligible {
                    out.always.push(p as u32);
                    continue;
                }
                let mut ok = true;
                let (nl, ne) = (out.lobes.len(), out.escapes.len());
                for (k, r) in recs.iter().enumerate() {
                    let Some(((kind, kd, ks, shape), aniso)) = material_bound(ren, r) else {
                        ok = false;
                        break;
                    };
                    ESCAPED.with(|e| e.borrow_mut().clear());
                    let (a, spawned) = annual::probe_hit(&mut t0, r, p, k);
                    let esc: Vec<DVec3> = ESCAPED.with(|e| e.borrow().clone());
                    if spawned != esc.len() as u64 || !a.is_finite() {
                        ok = false; // a spawned ray hit a surface (or was not traced)
                        break;
                    }
                    let (b, _) = annual::probe_hit(&mut t1, r, p, k);
                    let wgt = (b - a).max(DVec3::ZERO);
                    let n = if r.rod < 0.0 { -r.ron } else { r.ron };
                    let m = r.dir + n * (2.0 * r.rod.abs());
                    let m = m.try_normalize().unwrap_or(n);
                    let Some(mc) = pack_dir(m) else {
                        ok = false;
                        break;
                    };
                    let mat = Mat {
                        kind,
                        kd,
                        shape,
                        n: aniso.map_or(DVec3::ZERO, |x| x.0),
                        u: aniso.map_or(DVec3::ZERO, |x| x.1),
                        nu: aniso.map_or(0.0, |x| x.2),
                        nv: aniso.map_or(0.0, |x| x.3),
                    };
                    let mi = match out.mats.iter().rposition(|x| *x == mat) {
                        Some(i) => i,
                        None => {
                            out.mats.push(mat);
                            out.mats.len() - 1
                        }
                    };
                    out.lobes.push(Lobe {
                        pixel: p as u32,
                        m: mc,
                        k0: bf16_up((lum(a.max(DVec3::ZERO)) * 1.000_01) as f32),
                        w: [
                            bf16_up(wgt.x as f32),
                            bf16_up(wgt.y as f32),
                            bf16_up(wgt.z as f32),
                        ],
                        ks: bf16_up(ks as f32),
                        scol: bf16_up(aniso.map_or(0.0, |x| x.4) as f32),
                        mat: mi as u32,
                    });
                    for d in esc {
                        match pack_dir(d) {
                            Some(c) => out.escapes.push((p as u32, c)),
                            None => ok = false,
                        }
                    }
                    if !ok {
                        break;
                    }
                }
                if !ok {
                    out.lobes.truncate(nl);
                    out.escapes.truncate(ne);
                    out.always.push(p as u32);
                }
            }
            out
        };
        let mut lobes: Vec<Lobe> = Vec::new();
        let mut mats: Vec<Mat> = Vec::new();
        let mut mat_of: HashMap<[u64; 12], u32> = HashMap::new();
        let mut escapes = Vec::new();
        let mut always = Vec::new();
        let mut reflector_pixels = 0;
        // rows in chunks: each chunk's rows in parallel, then appended in order
        const CHUNK: usize = 64;
        for c0 in (0..height).step_by(CHUNK) {
            let rows: Vec<RowOut> = (c0..(c0 + CHUNK).min(height))
                .into_par_iter()
                .map(row_out)
                .collect();
            for r in rows {
                let remap = remap_mats(&r.mats, &mut mats, &mut mat_of);
                lobes.extend(r.lobes.into_iter().map(|mut l| {
                    l.mat = remap[l.mat as usize];
                    l
                }));
                escapes.extend(r.escapes);
                always.extend(r.always);
                reflector_pixels += r.reflectors;
            }
        }
        if !eligible {
            return FastIndex {
                reflector_pixels,
                ..FastIndex::shade_all(counted)
            };
        }
        Self::from_parts(reflector_pixels, always, lobes, mats, escapes)
    }

    /// The index of several views' indexes of one scene variant (built by
    /// [`FastIndex::build_from`] with the same renderer), for one query a step for all of
    /// them: view `i`'s pixel `p` is `bases[i] + p` in it. None when a part is not
    /// eligible or the numbers would not fit in 32 bits. A pixel's record keeps its bound,
    /// and the cells' and groups' bounds are maxima over their members, so a pixel whose
    /// own bound passes a step is a candidate of the merged index as of its own, and each
    /// candidate is shaded and compared with the threshold: the pixels over threshold are
    /// those of the views run one by one.
    pub fn merge(parts: &[&FastIndex], bases: &[usize]) -> Option<FastIndex> {
        use std::collections::HashMap;
        if parts.len() != bases.len() || parts.iter().any(|p| !p.eligible) {
            return None;
        }
        let offset = |b: usize, p: u32| u32::try_from(b + p as usize).ok();
        let mut lobes = Vec::with_capacity(parts.iter().map(|p| p.lobes.len()).sum());
        let mut mats: Vec<Mat> = Vec::new();
        let mut mat_of: HashMap<[u64; 12], u32> = HashMap::new();
        let mut escapes = Vec::new();
        let mut always = Vec::new();
        let mut reflector_pixels = 0;
        for (part, &base) in parts.iter().zip(bases) {
            let remap = remap_mats(&part.mats, &mut mats, &mut mat_of);
            for l in &part.lobes {
                lobes.push(Lobe {
                    pixel: offset(base, l.pixel)?,
                    mat: remap[l.mat as usize],
                    ..*l
                });
            }
            for &(p, d) in &part.escapes {
                escapes.push((offset(base, p)?, d));
            }
            for &p in &part.always {
                always.push(offset(base, p)?);
            }
            reflector_pixels += part.reflector_pixels;
        }
        Some(Self::from_parts(
            reflector_pixels,
            always,
            lobes,
            mats,
            escapes,
        ))
    }

    /// The index of the records gathered (the pixels to shade always, the indexed records
    /// with their materials, the escaping rays): records sorted into cells and groups.
    fn from_parts(
        reflector_pixels: usize,
        always: Vec<u32>,
        mut lobes: Vec<Lobe>,
        mats: Vec<Mat>,
        mut escapes: Vec<(u32, [u16; 2])>,
    ) -> FastIndex {
        lobes.shrink_to_fit();
        escapes.shrink_to_fit();
        // by kind, cell, then material (and surface frame): the ashik2 groups below
        let key = |l: &Lobe| (mats[l.mat as usize].kind, cell_of_code(l.m));
        lobes.sort_unstable_by_key(|l| {
            let (k, c) = key(l);
            (
                (k as u64) << 48 | (c as u64) << 32 | l.mat as u64,
                morton(l.m),
            )
        });
        let mut cells = build_cells(
            &lobes,
            |l| oct_decode(l.m),
            key,
            |c, l| {
                let mat = &mats[l.mat as usize];
                c.k0 = c.k0.max(bf16(l.k0));
                for i in 0..3 {
                    c.w[i] = c.w[i].max(bf16(l.w[i]));
                }
                c.kd = c.kd.max(mat.kd);
                c.ks = c.ks.max(bf16(l.ks));
                c.shape = match mat.kind {
                    LobeKind::Ashik => c.shape.min(mat.shape),
                    _ => c.shape.max(mat.shape),
                };
            },
        );
        let mut subs = Vec::new();
        let mut blocks = Vec::new();
        for c in cells.iter_mut().filter(|c| c.kind == LobeKind::Ashik) {
            c.sub_first = subs.len();
            let mut i = c.first;
            while i < c.first + c.count {
                let mi = lobes[i].mat;
                let mut j = i;
                while j < c.first + c.count && lobes[j].mat == mi {
                    j += 1;
                }
                let g = group_bound(&lobes[i..j]);
                let block_first = blocks.len();
                for b0 in (i..j).step_by(BLOCK) {
                    let b1 = (b0 + BLOCK).min(j);
                    let b = group_bound(&lobes[b0..b1]);
                    blocks.push(Block {
                        m: b.m,
                        radius: b.radius,
                        k0: b.k0,
                        w: b.w,
                        scol: b.scol,
                        first: b0 as u32,
                        count: (b1 - b0) as u32,
                    });
                }
                subs.push(Sub {
                    mat: mats[mi as usize],
                    m: g.m,
                    k0: g.k0,
                    w: g.w,
                    scol: g.scol,
                    radius: g.radius,
                    block_first,
                    block_count: blocks.len() - block_first,
                });
                i = j;
            }
            c.sub_count = subs.len() - c.sub_first;
        }
        escapes.sort_unstable_by_key(|e| (cell_of_code(e.1), e.0));
        let escape_cells = build_cells(
            &escapes,
            |e| oct_decode(e.1),
            |e| (LobeKind::None, cell_of_code(e.1)),
            |_, _| {},
        );
        let mut global: [Option<Cell>; 3] = [None, None, None];
        let mut max_radius = 0.0f64;
        for c in &cells {
            max_radius = max_radius.max(c.radius);
            let g = global[c.kind as usize].get_or_insert_with(|| c.clone());
            g.k0 = g.k0.max(c.k0);
            for i in 0..3 {
                g.w[i] = g.w[i].max(c.w[i]);
            }
            g.kd = g.kd.max(c.kd);
            g.ks = g.ks.max(c.ks);
            g.shape = match c.kind {
                LobeKind::Ashik => g.shape.min(c.shape),
                _ => g.shape.max(c.shape),
            };
        }
        FastIndex {
            eligible: true,
            reflector_pixels,
            global,
            max_radius,
            always,
            lobes,
            mats,
            cells,
            subs,
            blocks,
            escapes,
            escape_cells,
        }
    }

    /// Let the index go once the year is run (the result files need the hits, not the
    /// index: at 4000 x 4000 it is 384 MB): the variant is then shaded whole at any
    /// further step, which gives the same result.
    pub fn release(&mut self) {
        self.eligible = false;
        self.always = Vec::new();
        self.lobes = Vec::new();
        self.mats = Vec::new();
        self.cells = Vec::new();
        self.subs = Vec::new();
        self.blocks = Vec::new();
        self.global = [None, None, None];
        self.escapes = Vec::new();
        self.escape_cells = Vec::new();
    }

    /// Number of indexed records (those the bound covers).
    pub fn indexed(&self) -> usize {
        self.lobes.len()
    }

    /// The pixels that may pass `threshold` at the sun and sky of `ss` (sorted, unique),
    /// `skymax` the step's sky radiance bound per channel.
    pub fn candidates(&self, ss: &SunSky, skymax: [f64; 3], threshold: f64) -> Vec<u32> {
        let s = ss.sun_dir.normalize();
        let half = PI / 360.0 * ss.sun_angle;
        let omega = 2.0 * PI * (1.0 - half.cos());
        let e = 179.0 * ss.sun_radiance.max_element().max(0.0) * omega;
        let sky = DVec3::from_array(skymax);
        let bound = |kind, k0: f64, w: DVec3, kd: f64, ks: f64, shape: f64, a: f64| {
            let a = (a - half - MARGIN).max(0.0);
            SAFETY * (k0 + lum(w * sky) + e * (kd + ks * falloff(kind, shape, a, omega)))
        };
        let mut out = self.always.clone();
        // A first cut with one dot product per cell: the largest angle from the sun at
        // which the index's largest coefficients could still pass the threshold (per
        // kind, by bisection of the fall-off, which decreases with the angle); a cell
        // further than that plus the largest cell radius is passed over.
        let mut reach = [f64::NEG_INFINITY; 3];
        for (k, g) in self.global.iter().enumerate() {
            let Some(g) = g else { continue };
            let base = SAFETY * (g.k0 + lum(DVec3::from_array(g.w) * sky) + e * g.kd);
            if base > threshold || g.ks * e <= 0.0 {
                reach[k] = if base > threshold {
                    PI
                } else {
                    f64::NEG_INFINITY
                };
                continue;
            }
            let need = (threshold / SAFETY - g.k0 - lum(DVec3::from_array(g.w) * sky) - e * g.kd)
                / (e * g.ks);
            let fall = |a: f64| falloff(g.kind, g.shape, a, omega);
            if fall(0.0) <= need {
                continue; // not even the peak passes
            }
            let (mut lo, mut hi) = (0.0f64, PI);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if fall(mid) > need {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            reach[k] = hi;
        }
        let cos_reach = reach.map(|r| {
            let a = r + self.max_radius + half + MARGIN;
            if r == f64::NEG_INFINITY {
                2.0
            } else if a >= PI {
                -2.0
            } else {
                a.cos()
            }
        });
        for c in &self.cells {
            if s.dot(c.centre) < cos_reach[c.kind as usize] {
                continue;
            }
            let a = angle(s, c.centre) - c.radius;
            let w = DVec3::from_array(c.w);
            if bound(c.kind, c.k0, w, c.kd, c.ks, c.shape, a) <= threshold {
                continue;
            }
            if c.kind == LobeKind::Ashik {
                for g in &self.subs[c.sub_first..c.sub_first + c.sub_count] {
                    // a group, then its blocks, passes when its bound does (the records'
                    // largest coefficients, the lobe widened by its radius)
                    let passes = |m: DVec3, scol: f64, radius: f64, k0: f64, w: DVec3| {
                        let wide = ashik_lobe(&g.mat, m, scol, s, half + radius);
                        SAFETY * (k0 + lum(w * sky) + e * (g.mat.kd + wide)) > threshold
                    };
                    if !passes(g.m, g.scol, g.radius, g.k0, g.w) {
                        continue;
                    }
                    for b in &self.blocks[g.block_first..g.block_first + g.block_count] {
                        if !passes(b.m, b.scol, b.radius, b.k0, b.w) {
                            continue;
                        }
                        let first = b.first as usize;
                        for l in &self.lobes[first..first + b.count as usize] {
                            let w = DVec3::new(bf16(l.w[0]), bf16(l.w[1]), bf16(l.w[2]));
                            let lobe = ashik_lobe(&g.mat, oct_decode(l.m), bf16(l.scol), s, half);
                            let b = SAFETY * (bf16(l.k0) + lum(w * sky) + e * (g.mat.kd + lobe));
                            if b > threshold {
                                out.push(l.pixel);
                            }
                        }
                    }
                }
                continue;
            }
            for l in &self.lobes[c.first..c.first + c.count] {
                let mat = &self.mats[l.mat as usize];
                let w = DVec3::new(bf16(l.w[0]), bf16(l.w[1]), bf16(l.w[2]));
                let a = angle(s, oct_decode(l.m));
                let b = bound(mat.kind, bf16(l.k0), w, mat.kd, bf16(l.ks), mat.shape, a);
                if b > threshold {
                    out.push(l.pixel);
                }
            }
        }
        // escaping rays that may meet the solar disk
        for c in &self.escape_cells {
            if angle(s, c.centre) - c.radius > half + MARGIN {
                continue;
            }
            for &(p, d) in &self.escapes[c.first..c.first + c.count] {
                if angle(s, oct_decode(d)) <= half + MARGIN {
                    out.push(p);
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}
