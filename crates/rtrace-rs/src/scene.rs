//! The scene: objects in definition order (Radiance object numbers), their modifier
//! chains resolved, surfaces compiled to geometry, and obvhs CWBVHs: one over the scene's
//! surfaces, one per `instance` octree and one per `mesh` file, entered through the
//! instance's transform (Radiance o_instance/o_mesh). `Scene::intersect` is Radiance's
//! localhit(), including rayreject()'s rule for coincident surfaces.
//!
//! An octree or mesh file is loaded once, its objects and modifiers shared by every
//! placement, as in Radiance: a hit through void-modifier instances carries their
//! transform (r->rox) as a placement number ([`Ray::rox`]), which the patterns, textures
//! and materials that see it turn back into the transform ([`Scene::ray_xf`]).

use crate::geometry::{Cone, ConeKind, ConeProblem, Face, FaceWarning, Sphere, FHUGE, FTINY};
use crate::instance::{padded_aabb, rad_normalize, InstanceXf, MeshGeom, RoxXf};
use crate::material::{self, Modifier};
use crate::ray::{HitObj, Ray};
use crate::scene_input::{Location, Primitive};
use crate::source::{self, SrcRec};
use glam::{DVec3, UVec2, Vec3A};
use obvhs::aabb::Aabb;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::Ray as BRay;
use std::collections::HashMap;
use std::fmt;
use std::sync::Arc;

/// The void modifier.
pub const OVOID: i32 = -1;

/// A scene construction error, naming the primitive where it could.
#[derive(Debug, Clone)]
pub struct SceneError(pub String);

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SceneError {}

/// A surface's geometry.
#[derive(Debug, Clone)]
pub enum Shape {
    Face(Face),
    Sphere(Sphere),
    /// Boxed: the largest shape, which would make every object as large.
    Cone(Box<Cone>),
    /// Distant source: unit direction, full angle in degrees.
    Source {
        dir: DVec3,
        angle: f64,
    },
    /// A `mesh` or `instance`: index into `Scene::instances`.
    Instance {
        inst: u32,
    },
    /// Radiance's mesh pseudo object ("M-Tri") standing for the triangles of a
    /// void-modifier mesh that carry one of the mesh's own materials. mesh.c gives it the
    /// face type, yet the reference rtrace shades its hits as not flat (no SP_FLAT widening
    /// of the highlight: checked by the twomat golden), so `is_flat` is false here.
    MeshTri,
}

impl Shape {
    /// Radiance isflat(): polygons and rings.
    pub fn is_flat(&self) -> bool {
        matches!(self, Shape::Face(_)) || matches!(self, Shape::Cone(c) if c.kind == ConeKind::Ring)
    }
}

/// What an object is.
pub enum ObjKind {
    Surface(Shape),
    Modifier(Box<dyn Modifier>),
}

/// One scene object.
pub struct Object {
    pub name: String,
    /// The type's name (`polygon`, `plastic` ...).
    pub otype: &'static str,
    pub modifier: i32,
    pub loc: Location,
    pub kind: ObjKind,
    /// For surfaces: the material at the end of the modifier chain (findmaterial), or OVOID.
    pub material: i32,
    /// For modifiers: the primitive as written (aliases copy it); shared with the parsed
    /// scene of an instanced octree, which may be placed many times.
    pub src: Option<Arc<Primitive>>,
}

/// A primitive as [`Builder::add_prims`] takes it: borrowed from the caller's scene, or
/// owned (an octree's or mesh's scene read for the purpose), which a modifier then keeps
/// as its `src` without a copy.
trait ScenePrimitive {
    fn prim(&self) -> &Primitive;
    /// The primitive to keep as a modifier's `src`.
    fn into_shared(self) -> Arc<Primitive>;
}

impl ScenePrimitive for &Primitive {
    fn prim(&self) -> &Primitive {
        self
    }
    fn into_shared(self) -> Arc<Primitive> {
        Arc::new(Primitive::clone(self))
    }
}

impl ScenePrimitive for Primitive {
    fn prim(&self) -> &Primitive {
        self
    }
    fn into_shared(self) -> Arc<Primitive> {
        Arc::new(self)
    }
}

/// What an instance places.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InstTarget {
    /// `Scene::meshes` index.
    Mesh(u32),
    /// `Scene::groups` index (an octree's scene).
    Octree(u32),
}

/// A `mesh` or `instance` object: its transform and what it places.
#[derive(Debug, Clone)]
pub struct Instance {
    pub obj: u32,
    pub xf: InstanceXf,
    pub target: InstTarget,
    /// The first placement number of hits through this instance in the numbering of the
    /// group it belongs to (see [`Group`]); 0 where its hits carry no
    /// transform: an instance with a modifier of its own (o_instance clears r->rox), or
    /// one whose target has nothing that sees a transform.
    pub rox_base: u32,
}

/// A loaded mesh file: geometry (shared, possibly from a cache) and the objects made for it.
pub struct MeshEntry {
    pub geom: Arc<MeshGeom>,
    /// Object index of the mesh's first material and of its first pseudo object.
    pub mat0: i32,
    pub pseudo0: i32,
    /// Whether one of its materials sees the instance transform.
    sees_rox: bool,
}

/// A set of surfaces under one BVH: the scene, or an instanced octree's scene.
///
/// Placement numbers: a hit inside the group carries 0 (no transform) or the number of
/// the chain of void-modifier instances, innermost first, it was placed through. The
/// group's own instances whose targets see a transform each take a run of numbers: the
/// first for a hit of the target itself, the next ones for the target's own placement
/// numbers, shifted. A hit found through an instance thus only adds the instance's base
/// (o_instance composing r->rox with its own transform, done as a sum of integers).
#[derive(Default)]
pub struct Group {
    /// BVH primitive codes in leaf order: object index, or `INST_BIT | instance index`.
    prims: Vec<u32>,
    bvh: CwBvh,
    pub lo: DVec3,
    pub hi: DVec3,
    rox: Placements,
}

/// The placement numbers of a group's hits (see [`Group`]).
#[derive(Default)]
struct Placements {
    /// (base, instance) of the instances that pass a transform, by increasing base.
    table: Vec<(u32, u32)>,
    /// Numbers in use, 0 included.
    count: u32,
    /// Whether a hit inside may see a transform: a modifier of the group's own sees one,
    /// or an instance in it passes one.
    sees_rox: bool,
}

/// Code of a BVH primitive that is an instance.
const INST_BIT: u32 = 1 << 31;

/// How mesh files become geometry (read the .rtm and build its BVH, or a prebuilt cache).
pub type MeshLoader<'a> = dyn Fn(&str) -> Result<Arc<MeshGeom>, String> + 'a;

/// The compiled scene.
pub struct Scene {
    pub objects: Vec<Object>,
    /// How many of `objects` are the scene's own (Radiance nsceneobjs); those after them
    /// came with meshes and instanced octrees, and are never light sources or relays.
    pub scene_objects: usize,
    top: Group,
    /// Instanced octree scenes.
    pub groups: Vec<Group>,
    pub meshes: Vec<MeshEntry>,
    pub instances: Vec<Instance>,
    /// Light sources (marksources()).
    pub sources: Vec<SrcRec>,
    pub warnings: Vec<String>,
    /// Scene bounding box.
    pub bbox: (DVec3, DVec3),
    /// Function files and expressions of patterns, textures and mixtures.
    pub funcs: crate::patterns::FuncEnv,
}

fn prim_err(p: &Primitive, what: &str) -> SceneError {
    SceneError(format!("{}: {} \"{}\": {}", p.loc, p.kind, p.name, what))
}

/// Find a mesh or octree file as Radiance's getpath() does (RAYPATH for relative names).
pub fn find_scene_file(name: &str) -> Option<String> {
    if let Some(p) = rad_expr::find_file(name) {
        return Some(p.to_string_lossy().into_owned());
    }
    std::path::Path::new(name)
        .is_file()
        .then(|| name.to_string())
}

/// A mesh's geometry: prebuilt (from our oconv's scene file, or loaded earlier), else
/// the .rtm file read and its BVH built.
pub fn load_mesh_file(file: &str) -> Result<Arc<MeshGeom>, String> {
    if let Some(g) = crate::bvh_cache::lookup(file) {
        return Ok(g);
    }
    let path = find_scene_file(file).ok_or_else(|| format!("cannot find mesh file \"{file}\""))?;
    let m = crate::rtm::read_rtm(&path)?;
    Ok(Arc::new(MeshGeom::from_rtm(file, m)))
}

struct Builder<'a> {
    objects: Vec<Object>,
    warnings: Vec<String>,
    funcs: crate::patterns::FuncEnv,
    instances: Vec<Instance>,
    /// Instances whose target is still to load: (instance, file, is mesh, where).
    pending: Vec<(u32, String, bool, Location)>,
    meshes: Vec<MeshEntry>,
    mesh_ids: HashMap<String, u32>,
    groups: Vec<Group>,
    group_ids: HashMap<String, u32>,
    /// Octree files being loaded (instance recursion check).
    loading: Vec<String>,
    load_mesh: &'a MeshLoader<'a>,
}

/// How deep octree instances may nest (Radiance has no limit but its stack; a file
/// that places itself is caught by name first).
const MAX_OCTREE_NESTING: usize = 17;

/// The name of an object type the scene accepted (each is one of [`rad_parse::ObjType`]'s:
/// surfaces are matched by name, and building a modifier of another type fails).
fn type_name(kind: &str) -> &'static str {
    rad_parse::ObjType::from_name(kind).map_or("unknown", |t| t.name())
}

/// Whether a modifier type sees the transform of the instances its object was placed by.
fn sees_instance_xf(kind: &str) -> bool {
    rad_parse::ObjType::from_name(kind).is_some_and(|t| t.sees_instance_transform())
}

impl Builder<'_> {
    /// Add primitives in order with their own modifier name space; returns the surfaces
    /// that go into the BVH of this set.
    fn add_prims<P: ScenePrimitive>(
        &mut self,
        prims: impl IntoIterator<Item = P>,
        last_mod: &mut HashMap<String, i32>,
    ) -> Result<Vec<u32>, SceneError> {
        let mut surfaces = Vec::new();
        for sp in prims {
            let p: &Primitive = sp.prim();
            let modifier = if p.modifier == "void" {
                OVOID
            } else if p.kind == "alias" && p.modifier == "inherit" {
                -2
            } else {
                match last_mod.get(&p.modifier) {
                    Some(&m) => m,
                    None => {
                        return Err(SceneError(format!(
                            "{}: undefined modifier \"{}\"",
                            p.loc, p.modifier
                        )))
                    }
                }
            };
            let idx = self.objects.len() as i32;
            if p.kind == "alias" {
                // `mod alias name target`: a copy of target under a new name (with `mod` as
                // its modifier unless mod is void... Radiance: the alias takes the target's
                // modifier if given void)
                let target = p.sargs.first().ok_or_else(|| {
                    SceneError(format!("{}: alias \"{}\" names no target", p.loc, p.name))
                })?;
                let t = *last_mod.get(target).ok_or_else(|| {
                    SceneError(format!(
                        "{}: undefined alias reference \"{}\"",
                        p.loc, target
                    ))
                })?;
                // `inherit alias` keeps the target's modifier; otherwise the alias is the
                // target with the given modifier (Radiance readobj's alias rule)
                if modifier == -2 || modifier == self.objects[t as usize].modifier {
                    last_mod.insert(p.name.clone(), t);
                    continue;
                }
                let Some(tp) = self.objects[t as usize].src.as_deref() else {
                    return Err(prim_err(p, "alias of a non-modifier"));
                };
                let mut np = tp.clone();
                np.name = p.name.clone();
                let kind = ObjKind::Modifier(
                    material::build(&np, &|n: &str| last_mod.get(n).copied(), &mut self.funcs)
                        .map_err(|e| prim_err(p, &e))?,
                );
                self.objects.push(Object {
                    name: p.name.clone(),
                    otype: type_name(&np.kind),
                    modifier,
                    loc: p.loc.clone(),
                    kind,
                    material: OVOID,
                    src: Some(Arc::new(np)),
                });
                last_mod.insert(p.name.clone(), idx);
                continue;
            }
            let shape = match p.kind.as_str() {
                "polygon" => {
                    if p.rargs.len() < 9 || !p.rargs.len().is_multiple_of(3) {
                        return Err(prim_err(p, "bad # arguments"));
                    }
                    let verts: Vec<DVec3> = p
                        .rargs
                        .chunks(3)
                        .map(|c| DVec3::new(c[0], c[1], c[2]))
                        .collect();
                    let (f, w) = Face::new(verts);
                    match w {
                        Some(FaceWarning::ZeroArea) => {
                            self.warnings
                                .push(format!("{}: polygon \"{}\": zero area", p.loc, p.name));
                            continue;
                        }
                        Some(FaceWarning::NonPlanar) => self.warnings.push(format!(
                            "{}: polygon \"{}\": non-planar vertex",
                            p.loc, p.name
                        )),
                        None => {}
                    }
                    Some(Shape::Face(f))
                }
                "sphere" | "bubble" => {
                    if p.rargs.len() != 4 {
                        return Err(prim_err(p, "bad # arguments"));
                    }
                    let mut bubble = p.kind == "bubble";
                    let mut r = p.rargs[3];
                    if r < -FTINY {
                        self.warnings.push(format!(
                            "{}: {} \"{}\": negative radius",
                            p.loc, p.kind, p.name
                        ));
                        bubble = !bubble;
                        r = -r;
                    } else if r <= FTINY {
                        return Err(prim_err(p, "zero radius"));
                    }
                    Some(Shape::Sphere(Sphere {
                        center: DVec3::new(p.rargs[0], p.rargs[1], p.rargs[2]),
                        radius: r,
                        bubble,
                    }))
                }
                "cone" | "cup" | "cylinder" | "tube" | "ring" => {
                    let k = match p.kind.as_str() {
                        "cone" => ConeKind::Cone,
                        "cup" => ConeKind::Cup,
                        "cylinder" => ConeKind::Cylinder,
                        "tube" => ConeKind::Tube,
                        _ => ConeKind::Ring,
                    };
                    match Cone::new(k, &p.rargs) {
                        Ok((c, warned)) => {
                            if warned {
                                self.warnings.push(format!(
                                    "{}: {} \"{}\": negative radii",
                                    p.loc, p.kind, p.name
                                ));
                            }
                            Some(Shape::Cone(Box::new(c)))
                        }
                        Err(ConeProblem::BadArgCount) => {
                            return Err(prim_err(p, "bad # arguments"))
                        }
                        Err(ConeProblem::IllegalRadii) => {
                            self.warnings.push(format!(
                                "{}: {} \"{}\": illegal radii",
                                p.loc, p.kind, p.name
                            ));
                            continue;
                        }
                        Err(ConeProblem::UnknownOrientation) => {
                            self.warnings.push(format!(
                                "{}: {} \"{}\": unknown orientation",
                                p.loc, p.kind, p.name
                            ));
                            continue;
                        }
                    }
                }
                "source" => {
                    if p.rargs.len() != 4 {
                        return Err(prim_err(p, "bad arguments"));
                    }
                    let d = DVec3::new(p.rargs[0], p.rargs[1], p.rargs[2]);
                    if d.length() == 0.0 {
                        return Err(prim_err(p, "zero direction"));
                    }
                    if p.rargs[3] * std::f64::consts::PI / 360.0 <= FTINY {
                        return Err(prim_err(p, "zero size"));
                    }
                    Some(Shape::Source {
                        dir: d.normalize(),
                        angle: p.rargs[3],
                    })
                }
                "mesh" | "instance" => {
                    let file = p
                        .sargs
                        .first()
                        .ok_or_else(|| prim_err(p, "bad # arguments"))?;
                    let xf = InstanceXf::from_args(&p.sargs[1..]).map_err(|e| prim_err(p, &e))?;
                    let inst = self.instances.len() as u32;
                    self.instances.push(Instance {
                        obj: idx as u32,
                        xf,
                        target: InstTarget::Mesh(u32::MAX),
                        rox_base: 0,
                    });
                    self.pending
                        .push((inst, file.clone(), p.kind == "mesh", p.loc.clone()));
                    Some(Shape::Instance { inst })
                }
                _ => None,
            };
            if !p.rargs.iter().all(|x| x.is_finite()) {
                return Err(prim_err(p, "real argument is not a number"));
            }
            match shape {
                Some(s) => {
                    let listed = !matches!(s, Shape::Source { .. })
                        && (modifier != OVOID || matches!(s, Shape::Instance { .. }));
                    if listed {
                        surfaces.push(idx as u32);
                    }
                    self.objects.push(Object {
                        name: p.name.clone(),
                        otype: type_name(&p.kind),
                        modifier,
                        loc: p.loc.clone(),
                        kind: ObjKind::Surface(s),
                        material: OVOID,
                        src: None,
                    })
                }
                None => {
                    let lookup = |n: &str| last_mod.get(n).copied();
                    let m = material::build(p, &lookup, &mut self.funcs)
                        .map_err(|e| prim_err(p, &e))?;
                    let (name, otype, loc) = (p.name.clone(), type_name(&p.kind), p.loc.clone());
                    // a name used again (every texfunc of a converted mesh is "M-nor")
                    // keeps its key
                    match last_mod.get_mut(p.name.as_str()) {
                        Some(m) => *m = idx,
                        None => {
                            last_mod.insert(p.name.clone(), idx);
                        }
                    }
                    self.objects.push(Object {
                        name,
                        otype,
                        modifier,
                        loc,
                        kind: ObjKind::Modifier(m),
                        material: OVOID,
                        src: Some(sp.into_shared()),
                    });
                }
            }
        }
        Ok(surfaces)
    }

    /// findmaterial() for objects `from..`, detecting modifier loops.
    fn resolve_materials(&mut self, from: usize) -> Result<(), SceneError> {
        let n = self.objects.len();
        for i in from..n {
            if matches!(self.objects[i].kind, ObjKind::Surface(_)) {
                let mut m = self.objects[i].modifier;
                let mut steps = 0;
                let mut mat = OVOID;
                while m != OVOID {
                    steps += 1;
                    if steps > n + 1 {
                        return Err(SceneError(format!(
                            "{}: modifier loop for \"{}\"",
                            self.objects[i].loc, self.objects[i].name
                        )));
                    }
                    let o = &self.objects[m as usize];
                    if let ObjKind::Modifier(md) = &o.kind {
                        if md.is_material() {
                            mat = m;
                            break;
                        }
                    }
                    m = o.modifier;
                }
                self.objects[i].material = mat;
            }
        }
        Ok(())
    }

    /// Load the targets of the instances queued since `from` (recursively for octrees).
    fn load_pending(&mut self, from: usize) -> Result<(), SceneError> {
        let queued: Vec<_> = self.pending.drain(from..).collect();
        for (inst, file, is_mesh, loc) in queued {
            // mesh file errors name the file (Radiance readmesh: "(file): what")
            let target = if is_mesh {
                InstTarget::Mesh(self.mesh(&file)?)
            } else {
                let id = self
                    .octree(&file)
                    .map_err(|e| SceneError(format!("{loc}: {}", e.0)))?;
                InstTarget::Octree(id)
            };
            self.instances[inst as usize].target = target;
        }
        Ok(())
    }

    /// Number the placements of the instances `insts` (those of one group, whose
    /// targets are loaded) and say whether a hit in the group may see a transform, its
    /// own objects being `objs`.
    fn place_instances(
        &mut self,
        insts: std::ops::Range<usize>,
        objs: std::ops::Range<usize>,
    ) -> Result<Placements, SceneError> {
        let mut placements = Vec::new();
        let mut next: u32 = 1;
        for i in insts {
            let ins = &self.instances[i];
            if self.objects[ins.obj as usize].modifier != OVOID {
                continue;
            }
            let run = match ins.target {
                InstTarget::Mesh(m) => self.meshes[m as usize].sees_rox.then_some(1),
                InstTarget::Octree(g) => {
                    let g = &self.groups[g as usize].rox;
                    g.sees_rox.then_some(g.count)
                }
            };
            let Some(run) = run else {
                continue;
            };
            placements.push((next, i as u32));
            self.instances[i].rox_base = next;
            next = next.checked_add(run).ok_or_else(|| {
                SceneError(format!(
                    "{}: more than {} placements of patterned objects through instances",
                    self.objects[self.instances[i].obj as usize].loc,
                    u32::MAX
                ))
            })?;
        }
        let sees_rox = !placements.is_empty()
            || self.objects[objs]
                .iter()
                .any(|o| matches!(o.kind, ObjKind::Modifier(_)) && sees_instance_xf(o.otype));
        Ok(Placements {
            table: placements,
            count: next,
            sees_rox,
        })
    }

    /// The mesh entry of a file, loaded (materials and pseudo objects appended) once.
    fn mesh(&mut self, file: &str) -> Result<u32, SceneError> {
        if let Some(&id) = self.mesh_ids.get(file) {
            return Ok(id);
        }
        let geom = (self.load_mesh)(file).map_err(SceneError)?;
        let mat0 = self.objects.len() as i32;
        let mut names = HashMap::new();
        let listed = self.add_prims(geom.materials.iter(), &mut names)?;
        if let Some(&s) = listed.first() {
            let o = &self.objects[s as usize];
            return Err(SceneError(format!(
                "{file}: non-modifier in mesh ({} \"{}\")",
                o.otype, o.name
            )));
        }
        let nmats = self.objects.len() as i32 - mat0;
        let sees_rox = self.objects[mat0 as usize..]
            .iter()
            .any(|o| sees_instance_xf(o.otype));
        let pseudo0 = self.objects.len() as i32;
        for k in 0..nmats {
            self.objects.push(Object {
                name: "M-Tri".to_string(),
                otype: "polygon",
                modifier: mat0 + k,
                loc: Location {
                    file: Arc::from(file),
                    line: 0,
                },
                kind: ObjKind::Surface(Shape::MeshTri),
                material: OVOID,
                src: None,
            });
        }
        self.resolve_materials(mat0 as usize)?;
        let id = self.meshes.len() as u32;
        self.meshes.push(MeshEntry {
            geom,
            mat0,
            pseudo0,
            sees_rox,
        });
        self.mesh_ids.insert(file.to_string(), id);
        Ok(id)
    }

    /// The group of an octree file (ours, or the reference oconv's), loaded once however
    /// often and with whatever transforms it is placed (Radiance getinstance()).
    fn octree(&mut self, file: &str) -> Result<u32, SceneError> {
        if let Some(&id) = self.group_ids.get(file) {
            return Ok(id);
        }
        if self.loading.iter().any(|f| f == file) || self.loading.len() >= MAX_OCTREE_NESTING {
            return Err(SceneError(format!("{file}: instance recursion")));
        }
        let path = find_scene_file(file)
            .ok_or_else(|| SceneError(format!("cannot find octree file \"{file}\"")))?;
        let (prims, _) =
            crate::scene_input::load_scene_arg(&path).map_err(|e| SceneError(e.to_string()))?;
        self.loading.push(file.to_string());
        let first = self.objects.len();
        let ninst = self.instances.len();
        let npend = self.pending.len();
        let mut names = HashMap::new();
        self.objects.reserve(prims.len());
        let surfaces = self.add_prims(prims, &mut names)?;
        self.resolve_materials(first)?;
        let (own_objs, own_insts) = (first..self.objects.len(), ninst..self.instances.len());
        self.load_pending(npend)?;
        self.loading.pop();
        let rox = self.place_instances(own_insts, own_objs)?;
        let mut g = build_group(
            &self.objects,
            &self.instances,
            &self.meshes,
            &self.groups,
            &surfaces,
        );
        g.rox = rox;
        let id = self.groups.len() as u32;
        self.groups.push(g);
        self.group_ids.insert(file.to_string(), id);
        Ok(id)
    }
}

/// Bounds of a surface for the BVH (None for those not in it).
fn surface_bounds(
    o: &Object,
    instances: &[Instance],
    meshes: &[MeshEntry],
    groups: &[Group],
) -> Option<(DVec3, DVec3)> {
    let ObjKind::Surface(s) = &o.kind else {
        return None;
    };
    match s {
        Shape::Face(f) => Some(f.bounds()),
        Shape::Sphere(sp) => Some((
            sp.center - DVec3::splat(sp.radius),
            sp.center + DVec3::splat(sp.radius),
        )),
        Shape::Cone(c) => Some(c.bounds()),
        Shape::Instance { inst } => {
            let i = &instances[*inst as usize];
            let (lo, hi) = match i.target {
                InstTarget::Mesh(m) => {
                    let g = &meshes[m as usize].geom;
                    if g.tri_verts.is_empty() {
                        return None;
                    }
                    (g.lo, g.hi)
                }
                InstTarget::Octree(g) => {
                    let g = &groups[g as usize];
                    if g.prims.is_empty() {
                        return None;
                    }
                    (g.lo, g.hi)
                }
            };
            Some(i.xf.bounds(lo, hi))
        }
        Shape::Source { .. } | Shape::MeshTri => None,
    }
}

/// The BVH of a set of surfaces.
fn build_group(
    objects: &[Object],
    instances: &[Instance],
    meshes: &[MeshEntry],
    groups: &[Group],
    surfaces: &[u32],
) -> Group {
    let mut codes: Vec<u32> = Vec::with_capacity(surfaces.len());
    let mut aabbs: Vec<Aabb> = Vec::with_capacity(surfaces.len());
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for &s in surfaces {
        let o = &objects[s as usize];
        let Some((a, b)) = surface_bounds(o, instances, meshes, groups) else {
            continue;
        };
        lo = lo.min(a);
        hi = hi.max(b);
        aabbs.push(padded_aabb(a, b));
        codes.push(match &o.kind {
            ObjKind::Surface(Shape::Instance { inst }) => INST_BIT | inst,
            _ => s,
        });
    }
    let bvh = if aabbs.is_empty() {
        CwBvh::default()
    } else {
        obvhs::cwbvh::builder::build_cwbvh(
            &aabbs,
            obvhs::BvhBuildParams::fast_build(),
            &mut std::time::Duration::default(),
        )
    };
    let prims = bvh
        .primitive_indices
        .iter()
        .map(|&i| codes[i as usize])
        .collect();
    Group {
        prims,
        bvh,
        lo,
        hi,
        ..Group::default()
    }
}

impl Scene {
    /// Build the scene from primitives in order. Unknown modifiers and modifier loops are
    /// errors; Radiance's warnings (zero-area polygons, negative radii) are collected in
    /// `warnings` and the object is dropped or changed as Radiance does. Mesh files are
    /// read and their BVHs built here.
    pub fn build(prims: &[Primitive]) -> Result<Scene, SceneError> {
        Scene::build_with(prims, &load_mesh_file)
    }

    /// [`Scene::build`] of primitives the caller gives up: the modifiers keep theirs
    /// without a copy (an octree of 10,000 texfuncs loads in noticeably less time).
    pub fn build_owned(prims: Vec<Primitive>) -> Result<Scene, SceneError> {
        let n = prims.len();
        Scene::build_from(prims, n, &load_mesh_file)
    }

    /// [`Scene::build`] with the mesh geometry supplied by `load_mesh` (e.g. prebuilt).
    pub fn build_with(prims: &[Primitive], load_mesh: &MeshLoader) -> Result<Scene, SceneError> {
        Scene::build_from(prims, prims.len(), load_mesh)
    }

    fn build_from<P: ScenePrimitive>(
        prims: impl IntoIterator<Item = P>,
        count: usize,
        load_mesh: &MeshLoader,
    ) -> Result<Scene, SceneError> {
        let mut b = Builder {
            objects: Vec::with_capacity(count),
            warnings: Vec::new(),
            funcs: crate::patterns::FuncEnv::new(),
            instances: Vec::new(),
            pending: Vec::new(),
            meshes: Vec::new(),
            mesh_ids: HashMap::new(),
            groups: Vec::new(),
            group_ids: HashMap::new(),
            loading: Vec::new(),
            load_mesh,
        };
        let mut names = HashMap::new();
        let surfaces = b.add_prims(prims, &mut names)?;
        b.resolve_materials(0)?;
        // Radiance preload_objs(): meshes and instanced octrees load after the scene, their
        // objects numbered after it (and never light sources: marksources() only looks at
        // the scene's own objects)
        let nscene = b.objects.len();
        let ninst = b.instances.len();
        b.load_pending(0)?;
        let rox = b.place_instances(0..ninst, 0..nscene)?;
        let mut top = build_group(&b.objects, &b.instances, &b.meshes, &b.groups, &surfaces);
        top.rox = rox;
        let bbox = if top.prims.is_empty() {
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY))
        } else {
            (top.lo, top.hi)
        };
        let mut scene = Scene {
            objects: b.objects,
            scene_objects: nscene,
            top,
            groups: b.groups,
            meshes: b.meshes,
            instances: b.instances,
            sources: Vec::new(),
            warnings: b.warnings,
            bbox,
            funcs: b.funcs,
        };
        scene.sources = source::mark_sources(&scene)?;
        Ok(scene)
    }
    /// The instance transform of a hit with placement number `rox` (Radiance's r->rox),
    /// None for none: one instance's own, or for instances inside instanced octrees the
    /// composition o_instance makes, the innermost first, in the same order of products.
    pub fn ray_xf(&self, rox: u32) -> Option<RoxXf<'_>> {
        if rox == 0 {
            return None;
        }
        let mut path = [0u32; MAX_OCTREE_NESTING + 1];
        let mut n = 0;
        let (mut g, mut k) = (&self.top, rox);
        loop {
            let table = &g.rox.table;
            let j = table.partition_point(|&(b, _)| b <= k).checked_sub(1)?;
            let (base, inst) = table[j];
            *path.get_mut(n)? = inst;
            n += 1;
            k -= base;
            if k == 0 {
                break;
            }
            match self.instances[inst as usize].target {
                InstTarget::Octree(h) => g = &self.groups[h as usize],
                InstTarget::Mesh(_) => return None,
            }
        }
        let xf = |i: u32| &self.instances[i as usize].xf;
        if n == 1 {
            return Some(RoxXf::Placed(xf(path[0])));
        }
        let inner = xf(path[n - 1]);
        let (mut fwd, mut bwd) = (inner.fwd, inner.bwd);
        for &i in path[..n - 1].iter().rev() {
            fwd = fwd.then(&xf(i).fwd);
            bwd = xf(i).bwd.then(&bwd);
        }
        Some(RoxXf::Nested { fwd, bwd })
    }

    /// The modifier of object `o` as a trait object, if it is one.
    pub fn modifier(&self, o: i32) -> Option<&dyn Modifier> {
        if o < 0 {
            return None;
        }
        match &self.objects.get(o as usize)?.kind {
            ObjKind::Modifier(m) => Some(m.as_ref()),
            _ => None,
        }
    }

    /// The material of a hit (findmaterial(r->ro)), OVOID if none.
    pub fn material_of(&self, h: HitObj) -> i32 {
        match h {
            HitObj::Obj(i) => self.objects[i as usize].material,
            _ => OVOID,
        }
    }

    /// Radiance findmaterial() as rtrace -oM names it: the material of object `o`, or,
    /// where the modifier chain ends without one, a mixture whose own modifier is void
    /// (initotypes.c: "void mixture de facto material"); OVOID if neither.
    pub fn named_material(&self, o: usize) -> i32 {
        let m = self.objects[o].material;
        if m != OVOID {
            return m;
        }
        let mut k = self.objects[o].modifier;
        for _ in 0..=self.objects.len() {
            if k == OVOID {
                break;
            }
            let ob = &self.objects[k as usize];
            if ob.modifier == OVOID {
                return if self.modifier(k).is_some_and(|x| x.is_mixture()) {
                    k
                } else {
                    OVOID
                };
            }
            k = ob.modifier;
        }
        OVOID
    }

    fn is_transparent_mat(&self, m: i32) -> bool {
        self.modifier(m).is_some_and(|x| x.is_transparent())
    }

    /// Radiance rayreject(): should a candidate hit of `obj` at `t` be refused? `rod`
    /// is the candidate's side (> 0 the front), as 6.0a passes it for the side rule.
    #[inline]
    fn reject(&self, obj: u32, r: &Ray, t: f64, rod: f64) -> bool {
        if t <= FTINY || t > r.rot + FTINY {
            return true;
        }
        if t < r.rot - FTINY {
            return false;
        }
        let HitObj::Obj(old) = r.ro else {
            return false;
        };
        if old == obj {
            return true;
        }
        let mnew = self.objects[obj as usize].material;
        let mray = self.objects[old as usize].material;
        if mnew == OVOID {
            if mray != OVOID {
                return true;
            }
        } else if mray == OVOID {
            return false;
        } else if self.is_transparent_mat(mnew) {
            if !self.is_transparent_mat(mray) {
                return true;
            }
        } else if self.is_transparent_mat(mray) {
            return false;
        }
        // 6.0a: then a hit on the front side beats one on the back (coincident surfaces
        // facing opposite ways), and only then does the later modifier win
        if rod <= 0.0 {
            if r.rod > 0.0 {
                return true;
            }
        } else if r.rod <= 0.0 {
            return false;
        }
        self.objects[old as usize].modifier >= self.objects[obj as usize].modifier
    }

    /// Test one BVH primitive against the ray, updating the hit (Radiance o_face, o_sphere,
    /// o_cone, o_mesh, o_instance). Returns true on a new best hit.
    #[inline]
    fn hit_prim(&self, code: u32, r: &mut Ray) -> bool {
        if code & INST_BIT != 0 {
            return self.hit_instance(code & !INST_BIT, r);
        }
        let o = &self.objects[code as usize];
        let ObjKind::Surface(s) = &o.kind else {
            return false;
        };
        match s {
            Shape::Face(f) => {
                let Some((t, rdot)) = f.plane_hit(r.org, r.dir) else {
                    return false;
                };
                if self.reject(code, r, t, rdot) {
                    return false;
                }
                let p = r.org + r.dir * t;
                if !f.inside(p) {
                    return false;
                }
                r.record_hit(code, t, p, f.norm, rdot);
            }
            Shape::Sphere(sp) => {
                let Some(t) = sp.hit_t(r.org, r.dir) else {
                    return false;
                };
                let hit_p = r.org + r.dir * t;
                let hit_n = sp.normal_at(hit_p);
                let rod = -r.dir.dot(hit_n);
                if self.reject(code, r, t, rod) {
                    return false;
                }
                r.record_hit(code, t, hit_p, hit_n, rod);
            }
            Shape::Cone(c) => {
                let Some((t, n)) = c.hit(r.org, r.dir, r.rot) else {
                    return false;
                };
                let rod = -r.dir.dot(n);
                if self.reject(code, r, t, rod) {
                    return false;
                }
                r.record_hit(code, t, r.org + r.dir * t, n, rod);
            }
            _ => return false,
        }
        r.pert = DVec3::ZERO;
        r.uv = [0.0; 2];
        true
    }

    /// Radiance o_mesh() / o_instance(): the ray in object space, the object's own BVH,
    /// the hit back in world space; a hit must be strictly closer than the current one.
    fn hit_instance(&self, inst: u32, r: &mut Ray) -> bool {
        let ins = &self.instances[inst as usize];
        let (lorg, ldir) = ins.xf.to_local(r.org, r.dir);
        let fsca = ins.xf.fwd.scale;
        match ins.target {
            InstTarget::Mesh(m) => {
                let me = &self.meshes[m as usize];
                let g = &me.geom;
                let best = if r.rot < FHUGE { r.rot / fsca } else { FHUGE };
                let Some(h) = g.intersect(lorg, ldir, best) else {
                    return false;
                };
                let t = h.t * fsca;
                if t >= r.rot {
                    return false;
                }
                let lrop = lorg + ldir * h.t;
                let (nrm, vn, uv) = g.hit_attributes(h.tri as usize, lrop);
                let (ron, _) = rad_normalize(ins.xf.vector(nrm));
                let tm = g.tri_mat[h.tri as usize];
                let own = self.objects[ins.obj as usize].modifier == OVOID && tm >= 0;
                let obj = if own {
                    (me.pseudo0 + tm as i32) as u32
                } else {
                    ins.obj
                };
                // o_mesh sets r->rox for a hit on the mesh's own material and otherwise
                // leaves it as an earlier hit of the same ray had set it
                let rox = if own { ins.rox_base } else { r.rox };
                r.record_hit(obj, t, ins.xf.point(lrop), ron, -r.dir.dot(ron));
                r.rox = rox;
                r.pert = match vn {
                    Some(n) => {
                        let (p, len) = rad_normalize(ins.xf.vector(n));
                        if len != 0.0 {
                            p - ron
                        } else {
                            p
                        }
                    }
                    None => DVec3::ZERO,
                };
                r.uv = uv.unwrap_or([0.0; 2]);
                true
            }
            InstTarget::Octree(gi) => {
                let mut rc = r.clone();
                rc.org = lorg;
                rc.dir = ldir;
                rc.rmax = r.rmax * ins.xf.bwd.scale;
                rc.clear();
                if !self.local_hit(&self.groups[gi as usize], &mut rc) {
                    return false;
                }
                if rc.rot * fsca >= r.rot {
                    return false;
                }
                let HitObj::Obj(inner) = rc.ro else {
                    return false;
                };
                let own = self.objects[ins.obj as usize].modifier == OVOID;
                let obj = if own { inner } else { ins.obj };
                let d = 1.0 / fsca;
                r.record_hit(
                    obj,
                    rc.rot * fsca,
                    ins.xf.point(rc.rop),
                    ins.xf.vector(rc.ron) * d,
                    rc.rod,
                );
                // o_instance: the inner hit's transform followed by this instance's (a
                // modifier of its own clears it)
                if own && ins.rox_base != 0 {
                    r.rox = ins.rox_base + rc.rox;
                }
                r.pert = ins.xf.vector(rc.pert) * d;
                r.uv = rc.uv;
                true
            }
        }
    }

    /// Radiance localhit() over one group: the closest surface hit (or the aft plane).
    fn local_hit(&self, g: &Group, r: &mut Ray) -> bool {
        if r.dir.x.abs() <= 1e-7 && r.dir.y.abs() <= 1e-7 && r.dir.z.abs() <= 1e-7 {
            return false;
        }
        if r.rmax > FTINY {
            r.ro = HitObj::Aft;
            r.rot = r.rmax;
            r.rop = r.org + r.dir * r.rot;
        }
        if g.prims.is_empty() {
            return false;
        }
        if g.prims.len() == 1 && g.prims[0] & INST_BIT != 0 {
            // a scene that is one mesh or instance: its own BVH does all the culling
            self.hit_prim(g.prims[0], r);
            return matches!(r.ro, HitObj::Obj(_));
        }
        let org = r.org.as_vec3a();
        // -0 components would give obvhs an octant that disagrees with 1/dir = -inf
        let dir = r.dir.as_vec3a() + Vec3A::ZERO;
        let tmax0 = if r.rot < FHUGE {
            (r.rot * (1.0 + 1e-6) + 1e-5) as f32
        } else {
            f32::INFINITY
        };
        let bray = BRay::new(org, dir, 0.0, tmax0);
        let mut traverse_ray = bray;
        let mut state = g.bvh.new_traversal(bray.direction);
        let mut node;
        obvhs::traverse!(
            g.bvh,
            node,
            state,
            node.intersect_ray(&traverse_ray, state.oct_inv4),
            {
                let code = g.prims[state.primitive_id as usize];
                if self.hit_prim(code, r) {
                    // keep candidates up to FTINY beyond (coincident surfaces), with
                    // margin for the f32 boxes
                    traverse_ray.tmax = (r.rot * (1.0 + 1e-6) + 1e-5) as f32;
                }
            }
        );
        matches!(r.ro, HitObj::Obj(_))
    }

    /// Radiance localhit(): the closest local surface hit (or the aft plane); true if a
    /// surface was hit. A ray with zero direction hits nothing.
    pub fn intersect(&self, r: &mut Ray) -> bool {
        self.local_hit(&self.top, r)
    }

    /// Any-hit test: is there a surface closer than `tmax` along the ray (used by the
    /// annual-study shading for opaque occlusion)?
    pub fn occluded_by_any(&self, org: DVec3, dir: DVec3) -> Option<(u32, f64)> {
        let mut r = Ray::primary(org, dir, 0.0, DVec3::ZERO, DVec3::ZERO, 0.0);
        if self.intersect(&mut r) {
            if let HitObj::Obj(o) = r.ro {
                return Some((o, r.rot));
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rad_parse::transform::FullTransform;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    /// The scene of `top` with the files `files` (name, text) in a fresh directory, whose
    /// path replaces `DIR` in all of them.
    fn scene_in_dir(tag: &str, files: &[(&str, &str)], top: &str) -> Scene {
        let dir =
            std::env::temp_dir().join(format!("rtrace-rs-scene-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let d = dir.to_str().unwrap();
        for (name, text) in files {
            std::fs::write(dir.join(name), text.replace("DIR", d)).unwrap();
        }
        let top = top.replace("DIR", d);
        let prims = rad_parse::parse_str(&top, "top.rad").unwrap();
        let scene = Scene::build(&prims).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        scene
    }

    #[test]
    fn nested_void_instances_share_objects_and_compose_their_transforms() {
        // a textured square in c.rad, placed by b.rad twice (void modifier, rotated and
        // scaled; and with a modifier of its own), b.rad placed by the scene once
        let c = "void plastic grey 0 0 5 .5 .5 .5 0 0\n\
                 grey texfunc wave 4 0 0 0 .\n0\n0\n\
                 wave polygon square 0 0 12 -1 -1 0 1 -1 0 1 1 0 -1 1 0\n";
        let b = "void instance c1 5 DIR/c.rad -rz 30 -s 2\n0\n0\n\
                 void plastic own 0 0 5 .2 .2 .2 0 0\n\
                 own instance c2 5 DIR/c.rad -t 0 0 -5\n0\n0\n";
        let top = "void instance b1 7 DIR/b.rad -t 1 0 0 -rx 10\n0\n0\n";
        let scene = scene_in_dir("nest", &[("c.rad", c), ("b.rad", b)], top);
        // one copy of c.rad's objects for both placements: the scene's instance, b's two
        // objects and two instances, c's three
        assert_eq!(scene.objects.len(), 1 + 3 + 3);
        assert_eq!(scene.groups.len(), 2);
        // a ray down onto the square through c1 inside b1
        let (inner, outer) = (words("-rz 30 -s 2"), words("-t 1 0 0 -rx 10"));
        let (fi, fo) = (
            FullTransform::from_args(&inner).unwrap(),
            FullTransform::from_args(&outer).unwrap(),
        );
        let local = DVec3::new(0.3, -0.4, 0.0);
        let world = fo.forward.point(fi.forward.point(local));
        let dir = fo.forward.vector(fi.forward.vector(-DVec3::Z)).normalize();
        let mut r = Ray::primary(world - dir, dir, 0.0, DVec3::ZERO, DVec3::ZERO, 0.0);
        assert!(scene.intersect(&mut r));
        assert_ne!(r.rox, 0);
        let xf = scene.ray_xf(r.rox).expect("a nested placement");
        assert!(matches!(xf, RoxXf::Nested { .. }));
        // o_instance's product: inner forward then outer; backward the other way round
        let (fwd, bwd) = (fi.forward.then(&fo.forward), fo.backward.then(&fi.backward));
        assert_eq!(xf.fwd().mat, fwd.mat);
        assert_eq!(xf.bwd().mat, bwd.mat);
        assert_eq!(xf.fwd().scale, 2.0);
        // the hit maps back to the square's own point (to rounding, 1e-12)
        assert!(
            (xf.bwd().point(r.rop) - local).length() < 1e-12,
            "{}",
            r.rop
        );
        // through c2, which has a modifier of its own: c2 passes no transform, so the
        // hit carries b1's alone (o_instance: rcont.rox NULL, r->rox = &ins->x)
        let below = fo.forward.point(DVec3::new(0.3, -0.4, -4.0));
        let down = fo.forward.vector(-DVec3::Z).normalize();
        let mut r2 = Ray::primary(below, down, 0.0, DVec3::ZERO, DVec3::ZERO, 0.0);
        assert!(scene.intersect(&mut r2));
        let HitObj::Obj(o) = r2.ro else {
            panic!("no hit")
        };
        assert_eq!(scene.objects[o as usize].name, "c2");
        let xf = scene.ray_xf(r2.rox).expect("b1's placement");
        assert!(matches!(xf, RoxXf::Placed(_)));
        assert_eq!(xf.fwd().mat, fo.forward.mat);
    }
}
