//! Patterns, textures and mixtures interpolated from data files and pictures (Radiance
//! p_data.c, t_data.c, mx_data.c): `brightdata`, `colordata`, `colorpict`, `texdata`,
//! `mixdata` and `mixpict`. The coordinates come
//! from expressions in the modifier's function context, the interpolated values pass
//! through the named functions (rayinit.cal's `noop`, `red`, `clip` ...).

use crate::datafile::DataArray;
use crate::material::Modifier;
use crate::patterns::{build_ctx, parameter_count, FuncCtx, FuncEnv};
use crate::ray::{Color, Ray};
use crate::renderer::Tracer;
use crate::scene_input::Primitive;
use glam::DVec3;
use rad_expr::Evaluator;
use std::sync::Arc;

/// brightdata: scales the pattern colour by a function of one interpolated value.
struct BrightData {
    ctx: FuncCtx,
    data: Arc<DataArray>,
}

/// colordata and colorpict: multiply the pattern colour by three functions of
/// interpolated values (one file per channel, or a picture's three channels).
struct ColorData {
    ctx: FuncCtx,
    data: [DataArray; 3],
    /// Whether each channel's function takes all three values (fundefined() >= 3) or
    /// only its own.
    three: [bool; 3],
    /// colorpict: the two expressions are (x, y), the picture's arrays are over (y, x).
    picture: bool,
}

/// texdata: perturbs the normal by three functions of three interpolated values.
struct TexData {
    ctx: FuncCtx,
    data: [DataArray; 3],
}

/// mixdata and mixpict: mix two modifiers by a function of interpolated data (one array)
/// or of a picture's three channels.
struct MixData {
    ctx: FuncCtx,
    data: Vec<DataArray>,
    fore: i32,
    back: i32,
}

/// The coordinates of a data lookup: the modifier's expressions in the ray context.
fn coordinates(ctx: &FuncCtx, ev: &mut Evaluator, pt: &mut [f64]) -> bool {
    for (o, &e) in pt.iter_mut().zip(&ctx.exprs) {
        match ev.eval_expr(e) {
            Ok(v) => *o = v,
            Err(_) => return false,
        }
    }
    true
}

fn three_data(env: &mut FuncEnv, p: &Primitive, first: usize) -> Result<[DataArray; 3], String> {
    let d0 = env.data_array(&p.sargs[first])?;
    let d1 = env.data_array(&p.sargs[first + 1])?;
    let d2 = env.data_array(&p.sargs[first + 2])?;
    if d1.dimensions() != d0.dimensions() || d2.dimensions() != d0.dimensions() {
        return Err("dimension error (the data files differ in dimensions)".into());
    }
    Ok([(*d0).clone(), (*d1).clone(), (*d2).clone()])
}

/// Build a data pattern or texture, or None if `p` is not one.
pub fn build(
    p: &Primitive,
    env: &mut FuncEnv,
    lookup: &dyn Fn(&str) -> Option<i32>,
) -> Option<Result<Box<dyn Modifier>, String>> {
    let min = match p.kind.as_str() {
        "brightdata" => 4,
        "colordata" | "texdata" => 8,
        "colorpict" | "mixpict" => 7,
        "mixdata" => 6,
        _ => return None,
    };
    Some((|| -> Result<Box<dyn Modifier>, String> {
        if p.sargs.len() < min {
            return Err(format!(
                "bad # arguments ({} string arguments given, at least {min} expected)",
                p.sargs.len()
            ));
        }
        Ok(match p.kind.as_str() {
            "brightdata" => {
                let data = env.data_array(&p.sargs[1])?;
                let nd = data.dimensions();
                let exprs: Vec<usize> = (3..3 + nd).collect();
                let ctx = build_ctx(p, env, 2, &exprs, &[0])?;
                Box::new(BrightData { ctx, data })
            }
            "colordata" => {
                let data = three_data(env, p, 3)?;
                let nd = data[0].dimensions();
                let exprs: Vec<usize> = (7..7 + nd).collect();
                let ctx = build_ctx(p, env, 6, &exprs, &[0, 1, 2])?;
                let three = [0, 1, 2].map(|i| parameter_count(p, 6, i) >= 3);
                Box::new(ColorData {
                    ctx,
                    data,
                    three,
                    picture: false,
                })
            }
            "colorpict" => {
                let ctx = build_ctx(p, env, 4, &[5, 6], &[0, 1, 2])?;
                let pict = env.picture(&p.sargs[3])?;
                let three = [0, 1, 2].map(|i| parameter_count(p, 4, i) >= 3);
                Box::new(ColorData {
                    ctx,
                    data: (*pict).clone(),
                    three,
                    picture: true,
                })
            }
            "mixdata" | "mixpict" => {
                let m = |s: &str| -> Result<i32, String> {
                    if s == "void" {
                        Ok(crate::scene::OVOID)
                    } else {
                        lookup(s).ok_or_else(|| format!("undefined modifier \"{s}\""))
                    }
                };
                let (fore, back) = (m(&p.sargs[0])?, m(&p.sargs[1])?);
                let (data, exprs) = if p.kind == "mixpict" {
                    (env.picture(&p.sargs[3])?.to_vec(), vec![5, 6])
                } else {
                    let d = env.data_array(&p.sargs[3])?;
                    let nd = d.dimensions();
                    (vec![(*d).clone()], (5..5 + nd).collect())
                };
                let ctx = build_ctx(p, env, 4, &exprs, &[2])?;
                Box::new(MixData {
                    ctx,
                    data,
                    fore,
                    back,
                })
            }
            _ => {
                let data = three_data(env, p, 3)?;
                let nd = data[0].dimensions();
                let exprs: Vec<usize> = (7..7 + nd).collect();
                let ctx = build_ctx(p, env, 6, &exprs, &[0, 1, 2])?;
                Box::new(TexData { ctx, data })
            }
        })
    })())
}

impl Modifier for BrightData {
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        let v = self.ctx.with_context(t, r, None, |ev| {
            let mut pt = [0.0; crate::datafile::MAX_DIMENSIONS];
            if !coordinates(&self.ctx, ev, &mut pt) {
                return None;
            }
            let v = self.data.value(&pt);
            ev.call(self.ctx.funcs[0], &[v]).ok()
        });
        if let Some(Some(v)) = v {
            r.pcol *= v;
        }
        false
    }
    fn is_material(&self) -> bool {
        false
    }
}

impl Modifier for ColorData {
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        let c = self.ctx.with_context(t, r, None, |ev| {
            let mut pt = [0.0; crate::datafile::MAX_DIMENSIONS];
            if !coordinates(&self.ctx, ev, &mut pt) {
                return None;
            }
            if self.picture {
                // p_pdata: "y major ordering", the first expression is x
                pt.swap(0, 1);
            }
            let col = [0, 1, 2].map(|i| self.data[i].value(&pt));
            let mut c = [0.0; 3];
            for i in 0..3 {
                let args: &[f64] = if self.three[i] { &col } else { &col[i..i + 1] };
                c[i] = ev.call(self.ctx.funcs[i], args).ok()?;
            }
            Some(c)
        });
        if let Some(Some(c)) = c {
            r.pcol *= Color::from_array(c);
        }
        false
    }
    fn is_material(&self) -> bool {
        false
    }
}

impl Modifier for TexData {
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        let d = self.ctx.with_context(t, r, None, |ev| {
            let mut pt = [0.0; crate::datafile::MAX_DIMENSIONS];
            if !coordinates(&self.ctx, ev, &mut pt) {
                return None;
            }
            let dval = [0, 1, 2].map(|i| self.data[i].value(&pt));
            let mut disp = [0.0; 3];
            for i in 0..3 {
                disp[i] = ev.call(self.ctx.funcs[i], &dval).ok()?;
            }
            Some(disp)
        });
        if let Some(Some(disp)) = d {
            let rox = crate::patterns::hit_xf(t, r);
            r.pert += self.ctx.displacement(DVec3::from_array(disp), rox.as_ref());
        }
        false
    }
    fn is_material(&self) -> bool {
        false
    }
}

impl Modifier for MixData {
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        let coef = self.ctx.with_context(t, r, None, |ev| {
            let mut pt = [0.0; crate::datafile::MAX_DIMENSIONS];
            if !coordinates(&self.ctx, ev, &mut pt) {
                return None;
            }
            if self.data.len() == 3 {
                // mx_pdata: the function of the pixel's three channels, (x, y) swapped
                pt.swap(0, 1);
                let col = [0, 1, 2].map(|i| self.data[i].value(&pt));
                ev.call(self.ctx.funcs[0], &col).ok()
            } else {
                let v = self.data[0].value(&pt);
                ev.call(self.ctx.funcs[0], &[v]).ok()
            }
        });
        match coef {
            Some(Some(c)) => t.raymixture(r, self.fore, self.back, c),
            _ => false,
        }
    }
    fn is_material(&self) -> bool {
        false
    }
    fn is_mixture(&self) -> bool {
        true
    }
}
