//! The light-redirecting materials prism1 and prism2 (Radiance's m_direct.c): a surface
//! that sends light arriving from a source on along one (prism1) or two (prism2)
//! directions computed by expressions, and the shear projections that make the virtual
//! sources of those redirections (`-dr`).

use crate::geometry::FTINY;
use crate::material::{is_flat_hit, Modifier};
use crate::patterns::{build_ctx, FuncCtx, FuncEnv};
use crate::ray::{rtype, Color, HitObj, Ray};
use crate::renderer::Tracer;
use crate::scene::{ObjKind, Shape};
use crate::scene_input::Primitive;
use crate::source::{SrcRec, SDISTANT};
use crate::virtuals::{max_disk, plane_of, Affine};
use glam::DVec3;
use rad_expr::Slot;

/// prism1 (one redirection) or prism2 (two): per redirection a coefficient and a
/// direction, four expressions in the material's function context.
pub struct Director {
    /// Redirections: 1 for prism1, 2 for prism2 (the VSMATERIAL's nproj).
    pub nproj: usize,
    ctx: FuncCtx,
    /// The variables DxA DyA DzA: the direction to the source the ray is relaying.
    dslots: [Slot; 3],
}

impl Director {
    /// prism1: `coef dx dy dz funcfile [transform]`; prism2: `coef1 dx1 dy1 dz1 coef2 dx2
    /// dy2 dz2 funcfile [transform]`; any real arguments.
    pub fn build(p: &Primitive, env: &mut FuncEnv) -> Result<Director, String> {
        let nproj = if p.kind == "prism2" { 2 } else { 1 };
        let nexpr = 4 * nproj;
        if p.sargs.len() <= nexpr {
            return Err(format!(
                "bad # arguments ({} string arguments given, at least {} expected)",
                p.sargs.len(),
                nexpr + 1
            ));
        }
        // Radiance sets these with varset() in the global context before evaluating
        let dslots = [
            env.prog.define_external("DxA"),
            env.prog.define_external("DyA"),
            env.prog.define_external("DzA"),
        ];
        let exprs: Vec<usize> = (0..nexpr).collect();
        let ctx = build_ctx(p, env, nexpr, &exprs, &[])?;
        Ok(Director { nproj, ctx, dslots })
    }

    /// Redirection `n` at the hit of `r` with DxA DyA DzA = `da` (function space):
    /// coefficient and world direction (not normalised); None after an evaluation error.
    fn eval(&self, t: &mut Tracer, r: &Ray, da: DVec3, n: usize) -> Option<(f64, DVec3)> {
        let ids = &self.ctx.exprs[4 * n..4 * n + 4];
        let out = self.ctx.with_context(t, r, None, |ev| {
            for (s, v) in self.dslots.iter().zip(da.to_array()) {
                ev.set(*s, v);
            }
            let mut v = [0.0; 4];
            for (o, &e) in v.iter_mut().zip(ids) {
                *o = ev.eval_expr(e).ok()?;
            }
            Some(v)
        })??;
        // m_direct.c: the modifier's forward transform, then the instance's
        let mut dir = DVec3::new(out[1], out[2], out[3]);
        if self.ctx.own_xf {
            dir = self.ctx.fwd.vector(dir);
        }
        if let Some(x) = crate::patterns::hit_xf(t, r) {
            dir = x.fwd().vector(dir);
        }
        Some((out[0], dir))
    }

    /// Radiance redirect(): the `n`th redirection of `r` as a transmitted child ray.
    fn redirect(&self, t: &mut Tracer, r: &mut Ray, n: usize) {
        let da = if r.rsrc >= 0 {
            let Some(sn) = t.srcs[r.rsrc as usize].relayed else {
                return;
            };
            let sp = &t.srcs[sn];
            let d = if sp.sflags & SDISTANT != 0 {
                sp.sloc
            } else {
                (sp.sloc - r.rop).normalize_or_zero()
            };
            self.ctx.func_xf_at(t, r).dir(d)
        } else {
            DVec3::ZERO
        };
        // an evaluation error is Radiance's "compute error": no redirection
        let Some((coef, dir)) = self.eval(t, r, da, n) else {
            return;
        };
        let Ok(mut nr) = t.spawn(r, rtype::TRANS, Some(Color::splat(coef))) else {
            return;
        };
        let len = dir.length();
        if len == 0.0 || !len.is_finite() {
            return;
        }
        nr.dir = dir / len;
        if r.rsrc >= 0 {
            nr.rsrc = t.srcs[r.rsrc as usize].relayed.map_or(-1, |s| s as i32);
        }
        t.rayvalue(&mut nr);
        r.rcol += nr.rcol * nr.rcoef;
        if is_flat_hit(t, r) || is_mesh_triangle(t, r) {
            r.rxt = r.rot + nr.distance();
        }
    }

    /// Radiance dir_proj(): the shear projection of source `s` through relay surface
    /// `relay` by redirection `n`, found with a test ray from the source to the centre of
    /// the relay's bounding disk; None where Radiance makes no virtual source.
    pub fn projection(&self, t: &mut Tracer, relay: u32, s: &SrcRec, n: usize) -> Option<Affine> {
        let scene = t.scene();
        let (cent, _) = max_disk(scene, relay);
        let (dir, org) = if s.sflags & SDISTANT != 0 {
            (-s.sloc, cent + s.sloc)
        } else {
            let d = cent - s.sloc;
            let l = d.length();
            if l == 0.0 {
                return None; // at the source
            }
            (d / l, s.sloc)
        };
        let (nv, od) = plane_of(scene, relay)?;
        let olddot = dir.dot(nv);
        if (-FTINY..=FTINY).contains(&olddot) {
            return None;
        }
        let mut tr = t.ren.primary_ray(org, dir, 0.0);
        if !t.hit_source_object(relay, &mut tr) {
            return None;
        }
        // an evaluation error is Radiance's "projection compute error": no source
        let (coef, newdir) = self.eval(t, &tr, DVec3::ZERO, n)?;
        if coef <= FTINY {
            return None;
        }
        let newdot = newdir.dot(nv);
        if (-FTINY..=FTINY).contains(&newdot) {
            return None;
        }
        let h = newdir / newdot - dir / olddot;
        let mut pm = Affine::IDENTITY;
        for j in 0..3 {
            for i in 0..3 {
                pm.m[i][j] += nv[i] * h[j];
            }
            pm.t[j] = -od * h[j];
        }
        if (newdot > 0.0) ^ (olddot > 0.0) {
            for j in 0..3 {
                for i in 0..3 {
                    pm.m[i][j] -= 2.0 * nv[i] * nv[j];
                }
                pm.t[j] += 2.0 * od * nv[j];
            }
        }
        Some(pm)
    }
}

/// Whether `r` hit a triangle of a void mesh with its own material: Radiance's mesh pseudo
/// object has the face type, so m_direct.c's isflat() test holds for it (rtrace -ol of
/// a prism1 mesh triangle), where the other materials' flatness tests also ask for an
/// unperturbed normal, which [`crate::scene::Shape::MeshTri`] does not count as flat.
fn is_mesh_triangle(t: &Tracer, r: &Ray) -> bool {
    matches!(r.ro, HitObj::Obj(o) if matches!(
        t.scene().objects[o as usize].kind,
        ObjKind::Surface(Shape::MeshTri)
    ))
}

impl Modifier for Director {
    /// Radiance m_direct(): a shadow ray aimed at another surface's virtual source does
    /// nothing here; otherwise the redirection(s) its source's projection asks for.
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        let pn = if r.rsrc >= 0 {
            let s = &t.srcs[r.rsrc as usize];
            if HitObj::Obj(s.so) != r.ro {
                return true;
            }
            Some(s.relay_proj)
        } else {
            None
        };
        if self.nproj == 1 || pn.is_none_or(|p| p == 0) {
            self.redirect(t, r, 0);
        }
        if self.nproj == 2 && pn.is_none_or(|p| p == 1) {
            self.redirect(t, r, 1);
        }
        true
    }

    fn director(&self) -> Option<&Director> {
        Some(self)
    }
}
