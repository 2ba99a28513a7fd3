//! Materials, patterns, textures and mixtures: each is a value behind the one narrow
//! [`Modifier`] interface. A material reads the hit from the ray and asks the integrator
//! ([`Tracer`]) for child rays, the direct component and the ambient value; it never
//! touches geometry or the BVH. The formulas are those of Radiance's normal.c (plastic,
//! metal, trans), aniso.c (plastic2, metal2, trans2), ashikhmin.c (ashik2), m_mirror.c,
//! glass.c, dielectric.c, m_clip.c (antimatter) and source.c's m_light (light, illum,
//! glow, spotlight). [`build`] also makes the modifiers of the neighbouring modules:
//! function and data patterns ([`crate::patterns`], [`crate::datapatterns`]), the
//! m_brdf.c materials ([`crate::brdf`]), text ([`crate::text`]) and mist ([`crate::mist`]).

use crate::geometry::FTINY;
use crate::ray::{bright, intens, rtype, Color, HitObj, Ray};
use crate::renderer::Tracer;
use crate::scene::{ObjKind, OVOID};
use crate::scene_input::Primitive;
use crate::source::{LightKind, SVIRTUAL};
use glam::DVec3;
use std::f64::consts::PI;

mod aniso;
mod antimatter;
mod ashik2;
mod dielectric;
mod glass;
mod light;
mod mirror;
mod normal;

pub use aniso::AnisoMat;
pub use antimatter::Antimatter;
pub use ashik2::{Ashik2, AshikDat, LobeByIncidence};
pub use dielectric::Dielectric;
pub use glass::Glass;
pub use light::Light;
pub use mirror::{Mirror, MirrorAlt};
pub use normal::{NormalKind, NormalMat};

/// A scene modifier (material, pattern, texture, mixture): Radiance's `ofun[].funp`.
pub trait Modifier: Send + Sync {
    /// Shade `r` as object `this` (its index, for the modifier chain). A material returns
    /// true when it has shaded the ray; patterns and textures modify `r.pcol`/`r.pert` and
    /// return false.
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool;
    /// A material (ends a modifier chain).
    fn is_material(&self) -> bool {
        true
    }
    fn is_mixture(&self) -> bool {
        false
    }
    fn is_antimatter(&self) -> bool {
        false
    }
    /// Radiance istransp(): lets light through (for coincident-surface priority and -i).
    fn is_transparent(&self) -> bool {
        false
    }
    /// For light-source materials: the kind and the emitted radiance.
    fn light_info(&self) -> Option<(LightKind, Color)> {
        None
    }
    /// An illum with no alternate material (source.c transillum()).
    fn is_transparent_illum(&self) -> bool {
        false
    }
    /// For prism1/prism2: the light-redirecting material, whose projections make
    /// virtual sources (Radiance's VSMATERIAL of m_direct.c).
    fn director(&self) -> Option<&crate::prism::Director> {
        None
    }
    /// Diffuse reflectance seen by the annual-study records (0 if not meaningful).
    fn diffuse_reflectance(&self) -> Color {
        Color::ZERO
    }
}

fn nargs(p: &Primitive, n: usize) -> Result<(), String> {
    if p.rargs.len() != n {
        Err(format!(
            "bad number of real arguments ({} given, {} expected)",
            p.rargs.len(),
            n
        ))
    } else {
        Ok(())
    }
}

fn col(a: &[f64]) -> Color {
    DVec3::new(a[0], a[1], a[2])
}

/// The orientation vector of plastic2, metal2, trans2 and ashik2: three expressions in the
/// modifier's function context, turned by its forward transform (aniso.c getacoords()).
/// Numbers are evaluated once.
pub enum Orientation {
    Fixed(DVec3),
    Func(Box<crate::patterns::FuncCtx>),
}

impl Orientation {
    fn build(p: &Primitive, env: &mut crate::patterns::FuncEnv) -> Result<Orientation, String> {
        if p.sargs.len() < 4 {
            return Err(format!(
                "bad # arguments ({} string arguments given, at least 4 expected)",
                p.sargs.len()
            ));
        }
        let ctx = crate::patterns::build_ctx(p, env, 3, &[0, 1, 2], &[])?;
        let nums: Vec<f64> = p.sargs[..3]
            .iter()
            .filter_map(rad_cli::cnum::flt_value)
            .collect();
        Ok(if nums.len() == 3 {
            Orientation::Fixed(ctx.fwd.vector(DVec3::new(nums[0], nums[1], nums[2])))
        } else {
            Orientation::Func(Box::new(ctx))
        })
    }

    /// The vector at the hit of `r` (zero after an evaluation error, as getacoords() does).
    fn at(&self, t: &mut Tracer, r: &Ray) -> DVec3 {
        match self {
            Orientation::Fixed(v) => *v,
            Orientation::Func(ctx) => {
                let mut u = [0.0; 3];
                if ctx.eval_all(t, r, &mut u) {
                    ctx.fwd.vector(DVec3::from_array(u))
                } else {
                    DVec3::ZERO
                }
            }
        }
    }
}

/// Look for a .cal file along RAYPATH (and the current directory).
pub fn find_cal(name: &str) -> Option<std::path::PathBuf> {
    let p = std::path::Path::new(name);
    if p.is_absolute() || name.starts_with("./") {
        return p.exists().then(|| p.to_path_buf());
    }
    let rp = std::env::var("RAYPATH").unwrap_or_else(|_| ".".into());
    for d in rp.split(':') {
        let c = std::path::Path::new(if d.is_empty() { "." } else { d }).join(name);
        if c.exists() {
            return Some(c);
        }
    }
    None
}

/// Build the modifier for a primitive; `lookup` finds earlier modifiers by name
/// (Radiance lastmod()).
pub fn build(
    p: &Primitive,
    lookup: &dyn Fn(&str) -> Option<i32>,
    funcs: &mut crate::patterns::FuncEnv,
) -> Result<Box<dyn Modifier>, String> {
    if let Some(m) = crate::patterns::build(p, funcs, lookup) {
        return m;
    }
    if let Some(m) = crate::brdf::build(p, funcs) {
        return m;
    }
    if let Some(m) = crate::text::build(p, lookup) {
        return m;
    }
    if p.kind == "mist" {
        return crate::mist::Mist::build(p).map(|m| Box::new(m) as Box<dyn Modifier>);
    }
    let alt = |name: &str| -> Result<i32, String> {
        if name == "void" {
            return Ok(OVOID);
        }
        lookup(name).ok_or_else(|| format!("unknown modifier \"{name}\""))
    };
    Ok(match p.kind.as_str() {
        "plastic" | "metal" => {
            nargs(p, 5)?;
            Box::new(NormalMat {
                kind: if p.kind == "metal" {
                    NormalKind::Metal
                } else {
                    NormalKind::Plastic
                },
                color: col(&p.rargs),
                spec: p.rargs[3],
                rough: p.rargs[4],
                trans: 0.0,
                tspec: 0.0,
            })
        }
        "trans" => {
            nargs(p, 7)?;
            Box::new(NormalMat {
                kind: NormalKind::Trans,
                color: col(&p.rargs),
                spec: p.rargs[3],
                rough: p.rargs[4],
                trans: p.rargs[5],
                tspec: p.rargs[6],
            })
        }
        "plastic2" | "metal2" | "trans2" => {
            let n = if p.kind == "trans2" { 8 } else { 6 };
            nargs(p, n)?;
            if p.rargs[4] <= FTINY || p.rargs[5] <= FTINY {
                return Err("roughness too small".into());
            }
            Box::new(AnisoMat {
                kind: match p.kind.as_str() {
                    "plastic2" => NormalKind::Plastic,
                    "metal2" => NormalKind::Metal,
                    _ => NormalKind::Trans,
                },
                orient: Orientation::build(p, funcs)?,
                color: col(&p.rargs),
                spec: p.rargs[3],
                ualpha: p.rargs[4],
                valpha: p.rargs[5],
                trans: if n == 8 { p.rargs[6] } else { 0.0 },
                tspec: if n == 8 { p.rargs[7] } else { 0.0 },
            })
        }
        "ashik2" => {
            nargs(p, 8)?;
            Box::new(Ashik2 {
                orient: Orientation::build(p, funcs)?,
                dcolor: col(&p.rargs),
                scolor: col(&p.rargs[3..]),
                upow: p.rargs[6],
                vpow: p.rargs[7],
                lobe: LobeByIncidence::from_funcfile(&p.sargs[3])?,
            })
        }
        "mirror" => {
            if p.rargs.len() != 3 || p.sargs.len() > 1 {
                return Err("bad number of arguments".into());
            }
            // 6.0a's m_mirror.c looks the alternate up when shading (lastmod()): a name
            // that is no earlier modifier is no error, the mirror just goes unshaded
            let alt = p.sargs.first().map(|s| match alt(s) {
                Ok(OVOID) => MirrorAlt::Void,
                Ok(m) => MirrorAlt::Modifier(m),
                Err(_) => MirrorAlt::Missing,
            });
            Box::new(Mirror {
                color: col(&p.rargs),
                alt,
            })
        }
        "glass" => {
            if p.rargs.len() != 3 && p.rargs.len() != 4 {
                return Err("bad arguments".into());
            }
            Box::new(Glass {
                color: col(&p.rargs),
                rindex: p.rargs.get(3).copied().unwrap_or(1.52),
            })
        }
        "dielectric" | "interface" => {
            let n = if p.kind == "dielectric" { 5 } else { 8 };
            nargs(p, n)?;
            Box::new(Dielectric {
                interface: n == 8,
                a: p.rargs.clone(),
            })
        }
        "light" | "illum" | "glow" | "spotlight" => {
            let n = match p.kind.as_str() {
                "glow" => 4,
                "spotlight" => 7,
                _ => 3,
            };
            nargs(p, n)?;
            let kind = match p.kind.as_str() {
                "light" => LightKind::Light,
                "illum" => LightKind::Illum,
                "glow" => LightKind::Glow { radius: p.rargs[3] },
                _ => LightKind::Spot {
                    angle: p.rargs[3],
                    aim: DVec3::new(p.rargs[4], p.rargs[5], p.rargs[6]),
                },
            };
            let alt_mat = if kind == LightKind::Illum {
                match p.sargs.first() {
                    Some(s) if s != "void" => Some(alt(s)?),
                    _ => None,
                }
            } else {
                None
            };
            let spot = match kind {
                LightKind::Spot { angle, aim } => {
                    let fl = aim.length();
                    if angle <= FTINY || fl == 0.0 {
                        return Err("bad spotlight angle or direction".into());
                    }
                    Some(crate::source::Spot {
                        aim: aim / fl,
                        siz: 2.0 * PI * (1.0 - (PI / 360.0 * angle).cos()),
                        flen: fl,
                    })
                }
                _ => None,
            };
            Box::new(Light {
                kind,
                color: col(&p.rargs),
                alt: alt_mat,
                spot,
            })
        }
        "antimatter" => {
            if p.sargs.is_empty() {
                return Err("bad # arguments".into());
            }
            let mut mods = Vec::new();
            for s in &p.sargs {
                if s == "void" {
                    continue;
                }
                match lookup(s) {
                    Some(m) => {
                        if !mods.contains(&m) {
                            mods.push(m)
                        }
                    }
                    None => return Err(format!("unknown modifier \"{s}\"")),
                }
            }
            let first = if p.sargs[0] == "void" {
                OVOID
            } else {
                alt(&p.sargs[0])?
            };
            Box::new(Antimatter { mods, first })
        }
        "prism1" | "prism2" => Box::new(crate::prism::Director::build(p, funcs)?),
        "BSDF" | "aBSDF" => Box::new(crate::bsdf_mat::BsdfMat::build(p, funcs)?),
        other => return Err(format!("unknown object type \"{other}\"")),
    })
}

pub(crate) fn is_flat_hit(t: &Tracer, r: &Ray) -> bool {
    match r.ro {
        HitObj::Obj(o) => match &t.scene().objects[o as usize].kind {
            ObjKind::Surface(s) => s.is_flat(),
            _ => false,
        },
        _ => false,
    }
}

/// Whether the hit surface's own modifier is named "Phong": 6.0a's usesPhongSmoothing(),
/// the texfunc that gensurf -s, genrev, obj2rad and mgf2rad write for normal smoothing;
/// such a perturbation does not bend transmitted rays (normal.c, aniso.c, glass.c, m_brdf.c).
pub(crate) fn uses_phong_smoothing(t: &Tracer, r: &Ray) -> bool {
    match r.ro {
        HitObj::Obj(o) => {
            let objs = &t.scene().objects;
            let m = objs[o as usize].modifier;
            m >= 0 && objs[m as usize].name == "Phong"
        }
        _ => false,
    }
}

/// The common start of the opaque materials (normal.c, aniso.c, ashikhmin.c, m_brdf.c's
/// m_brdf2): a back-side hit without -bv passes the ray on and returns false; otherwise
/// the textures are applied and a back-side hit is turned to face the ray.
pub(crate) fn texture_facing(t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
    let omod = modifier_of(t, this);
    if r.rod < 0.0 {
        if !t.opts().backvis {
            t.raytrans(r);
            return false;
        }
        t.raytexture(r, omod);
        r.flip_surface();
    } else {
        t.raytexture(r, omod);
    }
    true
}

/// The modifier of object `this` (OVOID for none).
pub(crate) fn modifier_of(t: &Tracer, this: i32) -> i32 {
    if this < 0 {
        OVOID
    } else {
        t.scene().objects[this as usize].modifier
    }
}

/// One sample of a Gaussian lobe around `axis` (Radiance gaussamp/agaussamp's loop body):
/// returns the half-vector offset scale `d` and the angle for uniform numbers.
fn specjitter_rv1(specjitter: f64, rv1: f64) -> f64 {
    if (0.0..1.0).contains(&specjitter) {
        1.0 - specjitter * rv1
    } else {
        rv1
    }
}
