//! Patterns, textures and mixtures computed by function files (Radiance func.c, p_func.c,
//! t_func.c, mx_func.c): `brightfunc`, `colorfunc`, `texfunc`, `mixfunc`, evaluated with
//! rad-expr in the ray context (Dx Dy Dz, Nx Ny Nz, Px Py Pz, T, Rdot, S, Tx.., Ix..Kz,
//! Ts, Lu Lv) after the modifier's transform. gensky's `brightfunc skyfunc` (`skybr
//! skybright.cal`) is evaluated natively with gensky-rs's [`SkyFunction`] instead, since
//! sky rays are a large share of an ambient render; [`set_native_sky`] or the environment
//! variable `RTRACE_RS_NO_NATIVE_SKY=1` turns that off (for comparisons).

use crate::datafile::DataArray;
use crate::instance::RoxXf;
use crate::material::Modifier;
use crate::ray::{Color, Ray};
use crate::renderer::Tracer;
use crate::scene_input::Primitive;
use gensky_rs::SkyFunction;
use glam::DVec3;
use rad_expr::{Evaluator, ExprId, FuncId, Program, Slot, RAY_CONTEXT_VARIABLES};
use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Whether scenes built from now on evaluate `skybr skybright.cal` natively.
static NATIVE_SKY: AtomicBool = AtomicBool::new(true);

/// Choose for scenes built after this call whether `brightfunc` modifiers naming `skybr
/// skybright.cal` use the native [`SkyFunction`] (the default) or rad-expr like every
/// other function file. The environment variable `RTRACE_RS_NO_NATIVE_SKY=1` forces
/// rad-expr regardless.
pub fn set_native_sky(on: bool) {
    NATIVE_SKY.store(on, Ordering::Relaxed);
}

fn native_sky_enabled() -> bool {
    NATIVE_SKY.load(Ordering::Relaxed)
        && std::env::var_os("RTRACE_RS_NO_NATIVE_SKY").is_none_or(|v| v != "1")
}

/// The variables m_brdf.c's setbrdfunc() adds for the *func and *data materials (set in
/// the global context, as rtrace does).
const BRDF_VARIABLES: [&str; 7] = ["NxP", "NyP", "NzP", "RdotP", "CrP", "CgP", "CbP"];

/// The scene's compiled function files and expressions, and the data files and pictures
/// the *data and *pict modifiers read (each loaded once, Radiance getdata()/getpict()).
pub struct FuncEnv {
    pub prog: Program,
    slots: Vec<Slot>,
    brdf_slots: Vec<Slot>,
    loaded: HashSet<String>,
    data: HashMap<String, Arc<DataArray>>,
    pictures: HashMap<String, Arc<[DataArray; 3]>>,
    /// BSDF files, read once (Radiance's loadBSDF cache).
    pub(crate) bsdfs: HashMap<String, Arc<rad_bsdf::Bsdf>>,
    /// Expressions compiled since the last function file was loaded, by context and text
    /// (`context NUL text`): a scene of many texfuncs of one file (a smoothed mesh
    /// converted to polygons has one per triangle) compiles each distinct one once. A
    /// file loaded may change what a name resolves to, so loading one clears this.
    compiled: HashMap<String, ExprId>,
    /// Transform arguments of modifiers parsed so far: (inverse, forward).
    transforms: HashMap<Vec<String>, (FuncXf, FuncXf)>,
    key: String,
    /// Function contexts built since the last function file was loaded, by the argument
    /// positions and string arguments they were built from (cleared with `compiled`):
    /// the texfuncs of a smoothed mesh converted to polygons differ in their real
    /// arguments only.
    shapes: HashMap<String, Arc<FuncShape>>,
    shape_key: String,
}

impl FuncEnv {
    /// A program with the ray-context externals and rayinit.cal (if found on RAYPATH).
    pub fn new() -> FuncEnv {
        let mut prog = Program::new();
        prog.add_ray_library();
        let slots = RAY_CONTEXT_VARIABLES
            .iter()
            .map(|n| prog.define_external(n))
            .collect();
        let brdf_slots = BRDF_VARIABLES
            .iter()
            .map(|n| prog.define_external(n))
            .collect();
        // rtrace loads rayinit.cal before any function file (func.c initfunc); without it
        // on RAYPATH, define the argument shorthands function files rely on most
        let have =
            rad_expr::find_file("rayinit.cal").is_some() && prog.load_file("rayinit.cal").is_ok();
        // func.c initfunc sets E_REDEFW: a function file redefining a name warns (-w off)
        prog.set_redefine_warnings(crate::rtrace::diagnostics::warnings());
        if !have {
            let mut s = String::from("AC = arg(0); PI : 3.14159265358979323846; DEGREE : PI/180;");
            for i in 1..=10 {
                s += &format!(" A{i} = arg({i});");
            }
            s += " noop(v) : v; bound(a,x,b) : if(a-x, a, if(x-b, b, x)); clip(v) : bound(0,v,1);";
            s += " noneg(v) : if(v, v, 0); red(r,g,b) : if(r,r,0); green(r,g,b) : if(g,g,0);";
            s += " blue(r,g,b) : if(b,b,0);";
            s += " grey(r,g,b) : noneg(.265074126*r + .670114631*g + .064811243*b);";
            let _ = prog.load_str(&s, "rayinit (built in)");
        }
        FuncEnv {
            prog,
            slots,
            brdf_slots,
            loaded: HashSet::new(),
            data: HashMap::new(),
            pictures: HashMap::new(),
            bsdfs: HashMap::new(),
            compiled: HashMap::new(),
            transforms: HashMap::new(),
            key: String::new(),
            shapes: HashMap::new(),
            shape_key: String::new(),
        }
    }

    /// The context name of a function file argument (`.` is none; Radiance getfunc()).
    fn context_of(file: &str) -> String {
        if file == "." {
            String::new()
        } else {
            match file.strip_suffix(".cal") {
                Some(s) if !s.is_empty() => s.to_string(),
                _ => file.to_string(),
            }
        }
    }

    /// Load a modifier's function file once (`.` is none).
    fn load(&mut self, file: &str) -> Result<(), String> {
        if file != "." && !self.loaded.contains(file) {
            if rad_expr::find_file(file).is_none() {
                return Err(format!("cannot find function file \"{file}\""));
            }
            self.prog.set_context(&Self::context_of(file));
            let r = self.prog.load_file(file).map_err(|e| e.to_string());
            self.prog.set_context("");
            r?;
            self.loaded.insert(file.to_string());
            self.compiled.clear();
            self.shapes.clear();
        }
        Ok(())
    }

    /// Set up the context for a modifier's function file (`.` is none) and compile its
    /// expressions (Radiance getfunc()).
    fn compile(
        &mut self,
        file: &str,
        exprs: &[&str],
        origin: &dyn Fn() -> String,
    ) -> Result<(Vec<ExprId>, String), String> {
        self.load(file)?;
        let ctx = Self::context_of(file);
        self.prog.set_context(&ctx);
        let mut ids = Vec::new();
        for e in exprs {
            self.key.clear();
            self.key.push_str(&ctx);
            self.key.push('\0');
            self.key.push_str(e);
            if let Some(&id) = self.compiled.get(&self.key) {
                ids.push(id);
                continue;
            }
            match self.prog.compile_expr(e, &origin()) {
                Ok(id) => {
                    self.compiled.insert(self.key.clone(), id);
                    ids.push(id)
                }
                Err(err) => {
                    self.prog.set_context("");
                    return Err(err.to_string());
                }
            }
        }
        self.prog.set_context("");
        Ok((ids, ctx))
    }

    /// The functions `names` resolve to in the context of `file` (Radiance funvalue() looks
    /// them up by name when called; an undefined one is an error here, before rendering).
    fn functions(&mut self, file: &str, names: &[&str]) -> Result<Vec<FuncId>, String> {
        self.prog.set_context(&Self::context_of(file));
        let r = names
            .iter()
            .map(|n| {
                self.prog
                    .func_id(n)
                    .ok_or_else(|| format!("undefined function \"{n}\""))
            })
            .collect();
        self.prog.set_context("");
        r
    }

    /// The number of parameters function `name` is defined with in the function file (or
    /// rayinit.cal), Radiance's fundefined(); 1 when no definition is found (a library
    /// function). p_cdata/p_pdata pass one channel to functions of fewer than 3 parameters.
    fn parameter_count(file: &str, name: &str) -> usize {
        let mut n = None;
        for f in ["rayinit.cal", file] {
            if f == "." {
                continue;
            }
            let Some(path) = rad_expr::find_file(f) else {
                continue;
            };
            let Ok(text) = std::fs::read_to_string(path) else {
                continue;
            };
            if let Some(c) = last_definition_arity(&text, name) {
                n = Some(c);
            }
        }
        n.unwrap_or(1)
    }

    /// The inverse and forward transforms of a modifier's transform arguments, each
    /// distinct list parsed once.
    fn transform_pair(&mut self, args: &[String]) -> Result<(FuncXf, FuncXf), String> {
        if let Some(&t) = self.transforms.get(args) {
            return Ok(t);
        }
        let t = (
            FuncXf::inverse_of_args(args)?,
            FuncXf::forward_of_args(args)?,
        );
        self.transforms.insert(args.to_vec(), t);
        Ok(t)
    }

    /// A data file, read once (Radiance getdata()).
    pub fn data_array(&mut self, name: &str) -> Result<Arc<DataArray>, String> {
        if let Some(d) = self.data.get(name) {
            return Ok(d.clone());
        }
        let d = Arc::new(DataArray::load(name)?);
        self.data.insert(name.to_string(), d.clone());
        Ok(d)
    }

    /// A picture as three data arrays (red, green, blue), read once (Radiance getpict()).
    pub fn picture(&mut self, name: &str) -> Result<Arc<[DataArray; 3]>, String> {
        if let Some(d) = self.pictures.get(name) {
            return Ok(d.clone());
        }
        let d = Arc::new(DataArray::load_picture(name)?);
        self.pictures.insert(name.to_string(), d.clone());
        Ok(d)
    }
}

/// The number of parameters of the last definition `name(a, b, ..) =` or `:` in `text`.
fn last_definition_arity(text: &str, name: &str) -> Option<usize> {
    let b = text.as_bytes();
    let is_id = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'.';
    let mut found = None;
    let mut start = 0;
    while let Some(off) = text[start..].find(name) {
        let i = start + off;
        start = i + name.len();
        if i > 0 && is_id(b[i - 1]) {
            continue;
        }
        let rest = text[start..].trim_start();
        let Some(args) = rest.strip_prefix('(') else {
            continue;
        };
        let Some(close) = args.find(')') else {
            continue;
        };
        let after = args[close + 1..].trim_start();
        if after.starts_with('=') || after.starts_with(':') {
            let inner = &args[..close];
            found = Some(if inner.trim().is_empty() {
                0
            } else {
                inner.split(',').count()
            });
        }
    }
    found
}

impl Default for FuncEnv {
    fn default() -> Self {
        Self::new()
    }
}

/// Per-thread evaluation state: the evaluator patterns and materials use, and a spare one
/// for material functions evaluated inside the direct calculation (m_brdf.c's dirbrdf),
/// while the first may be busy with the source rays' own patterns.
pub struct ExprState<'p> {
    ev: Option<Evaluator<'p>>,
    spare: Option<Evaluator<'p>>,
    env: Option<&'p FuncEnv>,
}

impl<'p> ExprState<'p> {
    pub fn new(env: Option<&'p FuncEnv>) -> ExprState<'p> {
        ExprState {
            ev: env.map(|e| Evaluator::new(&e.prog)),
            // made on first use: most scenes have no m_brdf.c materials
            spare: None,
            env,
        }
    }

    /// The spare evaluator (a new one if it is in use); give it back with
    /// [`ExprState::put_spare`].
    pub(crate) fn take_spare(&mut self) -> Option<Evaluator<'p>> {
        self.spare
            .take()
            .or_else(|| self.env.map(|e| Evaluator::new(&e.prog)))
    }

    pub(crate) fn put_spare(&mut self, ev: Evaluator<'p>) {
        self.spare = Some(ev);
    }

    fn slots(&self) -> (&'p [Slot], &'p [Slot]) {
        match self.env {
            Some(e) => (&e.slots, &e.brdf_slots),
            None => (&[], &[]),
        }
    }
}

/// A function-space transform (Radiance's funcxf): the inverse of the modifier's transform
/// arguments, as a 4x4 matrix in Radiance's row-vector convention and its scale (made
/// positive, as getfunc() does).
#[derive(Debug, Clone, Copy)]
pub struct FuncXf {
    pub mat: [[f64; 4]; 4],
    pub sca: f64,
}

impl FuncXf {
    pub const IDENTITY: FuncXf = FuncXf {
        mat: rad_parse::Transform::IDENTITY.mat,
        sca: 1.0,
    };

    fn from_transform(t: rad_parse::Transform) -> FuncXf {
        FuncXf {
            mat: t.mat,
            sca: t.scale.abs(),
        }
    }

    /// The inverse of a full transform argument list (`-t -rx -ry -rz -s -mx -my -mz -i`,
    /// Radiance invxf()).
    pub fn inverse_of_args(args: &[String]) -> Result<FuncXf, String> {
        let (t, n) = rad_parse::Transform::inverse_from_args(args);
        if n != args.len() {
            return Err(bad_transform(args, n));
        }
        Ok(Self::from_transform(t))
    }

    /// The transform itself (Radiance xf()), for texture perturbations.
    pub fn forward_of_args(args: &[String]) -> Result<FuncXf, String> {
        let (t, n) = rad_parse::Transform::from_args(args);
        if n != args.len() {
            return Err(bad_transform(args, n));
        }
        Ok(Self::from_transform(t))
    }

    /// Radiance multv3.
    #[inline]
    pub fn vector(&self, v: DVec3) -> DVec3 {
        let m = &self.mat;
        DVec3::new(
            v.x * m[0][0] + v.y * m[1][0] + v.z * m[2][0],
            v.x * m[0][1] + v.y * m[1][1] + v.z * m[2][1],
            v.x * m[0][2] + v.y * m[1][2] + v.z * m[2][2],
        )
    }

    /// A direction in function space (chanvalue's Dx Dy Dz: multv3, then / scale).
    #[inline]
    pub fn dir(&self, v: DVec3) -> DVec3 {
        self.vector(v) / self.sca
    }

    /// A point in function space (multp3).
    #[inline]
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.vector(p) + DVec3::new(self.mat[3][0], self.mat[3][1], self.mat[3][2])
    }
}

fn bad_transform(args: &[String], n: usize) -> String {
    format!(
        "bad transform (argument \"{}\")",
        args.get(n).map(String::as_str).unwrap_or("")
    )
}

/// A modifier's compiled expressions and functions and its transform (Radiance MFUNC),
/// shared by the modifiers written with the same string arguments.
pub struct FuncShape {
    pub exprs: Vec<ExprId>,
    pub funcs: Vec<FuncId>,
    /// To function space (Radiance's bxp).
    pub xf: FuncXf,
    /// From function space (Radiance's fxp), for texture displacements.
    pub fwd: FuncXf,
    /// Whether the modifier has transform arguments (getfunc()'s bxp != &unitxf).
    pub own_xf: bool,
}

/// A modifier's function context: its [`FuncShape`] and real arguments.
pub struct FuncCtx {
    shape: Arc<FuncShape>,
    pub rargs: Vec<f64>,
}

impl std::ops::Deref for FuncCtx {
    type Target = FuncShape;
    #[inline]
    fn deref(&self) -> &FuncShape {
        &self.shape
    }
}

/// The instance transform of the hit of `r` (Radiance's r->rox), if any.
#[inline]
pub fn hit_xf<'r>(t: &Tracer<'r>, r: &Ray) -> Option<RoxXf<'r>> {
    if r.rox == 0 {
        return None;
    }
    t.ren.scene.ray_xf(r.rox)
}

impl FuncCtx {
    /// Radiance setfunc()'s funcxf for a hit placed with instance transform `rox`: the
    /// instance's backward transform, then the modifier's own.
    #[inline]
    pub fn func_xf(&self, rox: Option<&RoxXf>) -> FuncXf {
        let Some(x) = rox else {
            return self.xf;
        };
        let b = x.bwd();
        if self.own_xf {
            FuncXf {
                mat: rad_parse::transform::mult_mat4(&b.mat, &self.xf.mat),
                sca: b.scale * self.xf.sca,
            }
        } else {
            FuncXf {
                mat: b.mat,
                sca: b.scale,
            }
        }
    }

    /// [`FuncCtx::func_xf`] for the hit of `r`.
    #[inline]
    pub fn func_xf_at(&self, t: &Tracer, r: &Ray) -> FuncXf {
        self.func_xf(hit_xf(t, r).as_ref())
    }

    /// Set the ray context of `r` (func.c setfunc/chanvalue) in `ev`, in the function
    /// space of `xf` (from [`FuncCtx::func_xf`]).
    pub fn set_ray(&self, ev: &mut Evaluator, slots: &[Slot], r: &Ray, xf: &FuncXf) {
        let d = xf.dir(r.dir);
        let n = xf.dir(r.ron);
        let p = if r.rot >= crate::geometry::FHUGE * 0.99 {
            DVec3::ZERO
        } else {
            xf.point(r.rop)
        };
        let m = &xf.mat;
        let s = xf.sca;
        let vals = [
            d.x,
            d.y,
            d.z,
            n.x,
            n.y,
            n.z,
            p.x,
            p.y,
            p.z,
            r.primary_dist() * s,
            r.rod.clamp(-1.0, 1.0),
            s,
            m[3][0],
            m[3][1],
            m[3][2],
            m[0][0] / s,
            m[0][1] / s,
            m[0][2] / s,
            m[1][0] / s,
            m[1][1] / s,
            m[1][2] / s,
            m[2][0] / s,
            m[2][1] / s,
            m[2][2] / s,
            r.rot * s,
            r.uv[0],
            r.uv[1],
        ];
        for (sl, v) in slots.iter().zip(vals) {
            ev.set(*sl, v);
        }
        ev.set_real_args(&self.rargs);
    }

    /// Set m_brdf.c's setbrdfunc() variables: the perturbed normal, its dot product and
    /// the material colour.
    pub fn set_brdf_vars(
        ev: &mut Evaluator,
        slots: &[Slot],
        xf: &FuncXf,
        (pnorm, pdot, mcolor): (DVec3, f64, Color),
    ) {
        let n = xf.dir(pnorm);
        let vals = [
            n.x,
            n.y,
            n.z,
            pdot.clamp(-1.0, 1.0),
            mcolor.x,
            mcolor.y,
            mcolor.z,
        ];
        for (sl, v) in slots.iter().zip(vals) {
            ev.set(*sl, v);
        }
    }

    /// Evaluate every expression with the ray context of `r` into `out`; false on an
    /// evaluation error (Radiance's "compute error" warning: the modifier does nothing).
    pub fn eval_all(&self, t: &mut Tracer, r: &Ray, out: &mut [f64]) -> bool {
        let (slots, _) = t.expr.slots();
        let xf = self.func_xf_at(t, r);
        let Some(ev) = t.expr.ev.as_mut() else {
            return false;
        };
        self.set_ray(ev, slots, r, &xf);
        for (o, &e) in out.iter_mut().zip(&self.exprs) {
            match ev.eval_expr(e) {
                Ok(v) => *o = v,
                Err(_) => return false,
            }
        }
        true
    }

    /// Run `f` with the main evaluator set to the ray context of `r` (and, with `brdf`,
    /// the perturbed normal, its dot product and the colour); None without function files.
    pub fn with_context<R>(
        &self,
        t: &mut Tracer,
        r: &Ray,
        brdf: Option<(DVec3, f64, Color)>,
        f: impl FnOnce(&mut Evaluator) -> R,
    ) -> Option<R> {
        let (slots, bslots) = t.expr.slots();
        let xf = self.func_xf_at(t, r);
        let ev = t.expr.ev.as_mut()?;
        self.set_ray(ev, slots, r, &xf);
        if let Some(b) = brdf {
            Self::set_brdf_vars(ev, bslots, &xf, b);
        }
        Some(f(ev))
    }

    /// Like [`FuncCtx::with_context`] on the spare evaluator, which `f` may keep using
    /// while the tracer traces rays (the direct calculation).
    pub fn with_spare_context<'r, R>(
        &self,
        t: &mut Tracer<'r>,
        r: &mut Ray,
        brdf: Option<(DVec3, f64, Color)>,
        f: impl FnOnce(&mut Tracer<'r>, &mut Ray, &std::cell::RefCell<Evaluator<'r>>) -> R,
    ) -> Option<R> {
        let (slots, bslots) = t.expr.slots();
        let xf = self.func_xf_at(t, r);
        let mut ev = t.expr.take_spare()?;
        self.set_ray(&mut ev, slots, r, &xf);
        if let Some(b) = brdf {
            Self::set_brdf_vars(&mut ev, bslots, &xf, b);
        }
        let cell = std::cell::RefCell::new(ev);
        let out = f(t, r, &cell);
        t.expr.put_spare(cell.into_inner());
        Some(out)
    }

    /// The displacement `disp` (function space) as a world-space normal perturbation
    /// (t_func.c, t_data.c: the modifier's forward transform, then the instance's, times
    /// the inverse of their scales).
    pub fn displacement(&self, disp: DVec3, rox: Option<&RoxXf>) -> DVec3 {
        let d = if self.own_xf {
            self.fwd.vector(disp)
        } else {
            disp
        };
        match rox {
            Some(x) => {
                let f = x.fwd();
                f.vector(d) * (1.0 / (self.fwd.sca * f.scale))
            }
            None => d * (1.0 / self.fwd.sca),
        }
    }
}

/// The transform arguments of a function-file modifier: from the first argument at or
/// after `from` (past the file and the expressions) that starts with '-' (Radiance
/// getfunc()).
fn transform_args(sargs: &[String], from: usize) -> &[String] {
    let mut i = from;
    while i < sargs.len() && !sargs[i].starts_with('-') {
        i += 1;
    }
    &sargs[i.min(sargs.len())..]
}

/// Compile a function-file modifier's context: file at string argument `file`, the
/// expressions at string arguments `exprs`, the functions named at `funcs`.
pub fn build_ctx(
    p: &Primitive,
    env: &mut FuncEnv,
    file: usize,
    exprs: &[usize],
    funcs: &[usize],
) -> Result<FuncCtx, String> {
    let need = exprs
        .iter()
        .chain(funcs)
        .copied()
        .max()
        .unwrap_or(0)
        .max(file);
    if p.sargs.len() <= need {
        return Err(format!(
            "too few string arguments ({} given, at least {} expected)",
            p.sargs.len(),
            need + 1
        ));
    }
    use std::fmt::Write as _;
    let mut key = std::mem::take(&mut env.shape_key);
    key.clear();
    for &i in std::iter::once(&file).chain(exprs).chain(funcs) {
        let _ = write!(key, "{i},");
    }
    for s in &p.sargs {
        key.push('\0');
        key.push_str(s);
    }
    let shape = match env.shapes.get(&key) {
        Some(s) => s.clone(),
        None => {
            let s = Arc::new(build_shape(p, env, file, exprs, funcs)?);
            env.shapes.insert(key.clone(), s.clone());
            s
        }
    };
    env.shape_key = key;
    Ok(FuncCtx {
        shape,
        rargs: p.rargs.clone(),
    })
}

/// Compile the [`FuncShape`] of [`build_ctx`].
fn build_shape(
    p: &Primitive,
    env: &mut FuncEnv,
    file: usize,
    exprs: &[usize],
    funcs: &[usize],
) -> Result<FuncShape, String> {
    let fname = p.sargs[file].as_str();
    let texts: Vec<&str> = exprs.iter().map(|&i| p.sargs[i].as_str()).collect();
    let origin = || format!("{} \"{}\"", p.kind, p.name);
    let (ids, _ctx) = env.compile(fname, &texts, &origin)?;
    let names: Vec<&str> = funcs.iter().map(|&i| p.sargs[i].as_str()).collect();
    let fids = env.functions(fname, &names)?;
    let xargs = transform_args(
        &p.sargs,
        exprs.iter().copied().max().unwrap_or(0).max(file) + 1,
    );
    let (xf, fwd) = env.transform_pair(xargs)?;
    Ok(FuncShape {
        exprs: ids,
        funcs: fids,
        xf,
        fwd,
        own_xf: !xargs.is_empty(),
    })
}

/// The parameter count of the function named by string argument `i` (see
/// `FuncEnv::parameter_count`).
pub fn parameter_count(p: &Primitive, file: usize, i: usize) -> usize {
    FuncEnv::parameter_count(&p.sargs[file], &p.sargs[i])
}

/// Whether the skybright.cal found on the search path is one whose `skybr` the native
/// evaluation reproduces: this project's lib/skybright.cal or Radiance 6.0a's (compared with
/// white space removed). A user's own skybright.cal is evaluated by rad-expr, never replaced.
fn skybright_is_standard() -> bool {
    const OURS: &str = include_str!("../../../lib/skybright.cal");
    const RADIANCE_60A: &str = include_str!("../../../fixtures/cal/skybright.cal");
    let squeeze = |t: &str| t.split_whitespace().collect::<String>();
    let Some(path) = rad_expr::find_file("skybright.cal") else {
        return false;
    };
    match std::fs::read_to_string(path) {
        Ok(text) => {
            let t = squeeze(&text);
            t == squeeze(OURS) || t == squeeze(RADIANCE_60A)
        }
        Err(_) => false,
    }
}

/// brightfunc: scales the pattern colour by one expression.
struct BrightFunc(FuncCtx);
/// brightfunc `skybr skybright.cal`: the same value as [`BrightFunc`] through gensky-rs.
/// The function file is still compiled by rad-expr when the modifier is built, so a
/// missing or broken skybright.cal fails as in Radiance.
struct NativeSkyFunc {
    sky: SkyFunction,
    /// The modifier's context, for its transform (Dx Dy Dz of the .cal path).
    ctx: FuncCtx,
}
/// colorfunc: multiplies the pattern colour by three expressions.
struct ColorFunc(FuncCtx);
/// texfunc: adds three expressions to the normal perturbation.
struct TexFunc(FuncCtx);
/// mixfunc: mixes two modifiers by one expression.
struct MixFunc {
    f: FuncCtx,
    fore: i32,
    back: i32,
}

/// Build a function-file modifier, or None if `p` is not one.
pub fn build(
    p: &Primitive,
    env: &mut FuncEnv,
    lookup: &dyn Fn(&str) -> Option<i32>,
) -> Option<Result<Box<dyn Modifier>, String>> {
    let r: Result<Box<dyn Modifier>, String> = match p.kind.as_str() {
        "brightfunc" => build_ctx(p, env, 1, &[0], &[]).map(|f| {
            // skybr reads only Dx Dy Dz and A1..A7, so a transform enters only through the
            // rotation of the direction; arguments SkyFunction rejects stay with rad-expr
            let native = p
                .sargs
                .get(..2)
                .filter(|_| native_sky_enabled() && skybright_is_standard())
                .and_then(|s| SkyFunction::for_brightfunc(s, &p.rargs))
                .and_then(Result::ok);
            match native {
                Some(sky) => Box::new(NativeSkyFunc { sky, ctx: f }) as Box<dyn Modifier>,
                None => Box::new(BrightFunc(f)) as Box<dyn Modifier>,
            }
        }),
        "colorfunc" => build_ctx(p, env, 3, &[0, 1, 2], &[])
            .map(|f| Box::new(ColorFunc(f)) as Box<dyn Modifier>),
        "texfunc" => {
            build_ctx(p, env, 3, &[0, 1, 2], &[]).map(|f| Box::new(TexFunc(f)) as Box<dyn Modifier>)
        }
        "mixfunc" => {
            let m = |s: &str| -> Result<i32, String> {
                if s == "void" {
                    Ok(crate::scene::OVOID)
                } else {
                    lookup(s).ok_or_else(|| format!("undefined modifier \"{s}\""))
                }
            };
            if p.sargs.len() < 4 {
                return Some(Err("bad # arguments".into()));
            }
            match (m(&p.sargs[0]), m(&p.sargs[1])) {
                (Ok(fore), Ok(back)) => build_ctx(p, env, 3, &[2], &[])
                    .map(|f| Box::new(MixFunc { f, fore, back }) as Box<dyn Modifier>),
                (Err(e), _) | (_, Err(e)) => Err(e),
            }
        }
        _ => return crate::datapatterns::build(p, env, lookup),
    };
    Some(r)
}

impl Modifier for BrightFunc {
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        let mut v = [0.0];
        if self.0.eval_all(t, r, &mut v) {
            r.pcol *= v[0];
        }
        false
    }
    fn is_material(&self) -> bool {
        false
    }
}

impl Modifier for NativeSkyFunc {
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        r.pcol *= self.sky.brightness(self.ctx.func_xf_at(t, r).dir(r.dir));
        false
    }
    fn is_material(&self) -> bool {
        false
    }
}

impl Modifier for ColorFunc {
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        let mut c = [0.0; 3];
        if self.0.eval_all(t, r, &mut c) {
            r.pcol *= Color::from_array(c);
        }
        false
    }
    fn is_material(&self) -> bool {
        false
    }
}

impl Modifier for TexFunc {
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        let mut c = [0.0; 3];
        if self.0.eval_all(t, r, &mut c) {
            r.pert += self
                .0
                .displacement(DVec3::from_array(c), hit_xf(t, r).as_ref());
        }
        false
    }
    fn is_material(&self) -> bool {
        false
    }
}

impl Modifier for MixFunc {
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        let mut c = [0.0];
        if !self.f.eval_all(t, r, &mut c) {
            return false;
        }
        t.raymixture(r, self.fore, self.back, c[0])
    }
    fn is_material(&self) -> bool {
        false
    }
    fn is_mixture(&self) -> bool {
        true
    }
}
