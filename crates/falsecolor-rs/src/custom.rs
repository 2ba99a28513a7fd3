//! Custom -r/-g/-b mapping expressions, evaluated through rad-expr with the script's
//! own pc0.cal definitions (palettes, `clip`, `isconta`, `seg2` ...), so an expression
//! like `-r "def_red(v)*.5"` means what it means to falsecolor. pcomb's per-pixel
//! variables that the script's expressions use (`v`, `vleft`, `vright`, `vabove`,
//! `vbelow`, the background `ra` `ga` `ba`, and `x`, `y`) are set by the host, and
//! pcomb's picture functions (`li(1)`, `ri(1,dx,dy)`, `ri(nfiles)`, `S(1)`, `Dx(1)` ...)
//! come from rad-picexpr over the script's pcomb inputs (the picture, and the -p
//! background picture as input 2; none for the legend's colour scale).

use crate::mapping::Neighbourhood;
use crate::options::{Contours, Options};
use crate::FalsecolorError;
use rad_expr::{Evaluator, Program, Slot, VarId, Warnings};
use rad_picexpr::{InputPicture, PictureFunctions, PixelContext};

/// The definitions falsecolor writes to pc0.cal, with its three placeholders.
const PC0_CAL: &str = include_str!("../data/falsecolor-pc0.cal");

/// The host-set variables, in `Slots::ALL_NAMES` order.
#[derive(Debug, Clone, Copy)]
struct Slots {
    v: Slot,
    vleft: Slot,
    vright: Slot,
    vabove: Slot,
    vbelow: Slot,
    ra: Slot,
    ga: Slot,
    ba: Slot,
    x: Slot,
    y: Slot,
}

/// The three channel expressions compiled with falsecolor's .cal definitions, for one
/// pcomb run (the picture, or the legend's colour scale: their `xres`/`yres` differ).
pub struct CustomProgram {
    prog: Program,
    slots: Slots,
    out: [VarId; 3],
    inputs: Vec<InputPicture>,
    funcs: PictureFunctions,
}

impl CustomProgram {
    /// Compile pc0.cal with the scale, multiplier and divisions as the script pastes
    /// them, `in` for the contour mode, and `ro`/`go`/`bo` of the given (already
    /// rewritten) expressions. `constants` are pcomb's own (`xres`, `yres`, `nfiles` ...).
    pub fn new(
        opts: &Options,
        scale_text: &str,
        exprs: [&str; 3],
        constants: &[(&str, f64)],
        inputs: Vec<InputPicture>,
    ) -> Result<CustomProgram, FalsecolorError> {
        let mut prog = Program::new();
        // pcomb compiles with calcomp's constant reduction (E_RCONST).
        prog.set_fold_constants(true);
        prog.set_parse_warnings(Warnings::Count);
        let funcs = PictureFunctions::install(&mut prog, &inputs, false);
        for (name, value) in constants {
            prog.define_constant(name, *value);
        }
        let slots = Slots {
            v: prog.define_external("v"),
            vleft: prog.define_external("vleft"),
            vright: prog.define_external("vright"),
            vabove: prog.define_external("vabove"),
            vbelow: prog.define_external("vbelow"),
            ra: prog.define_external("ra"),
            ga: prog.define_external("ga"),
            ba: prog.define_external("ba"),
            x: prog.define_external("x"),
            y: prog.define_external("y"),
        };
        let pc0 = PC0_CAL
            .replace("@SCALE@", scale_text)
            .replace("@MULT@", &opts.mult.text)
            .replace("@NDIVS@", &opts.ndivs.text);
        let expr_err = |e: rad_expr::ExprError| FalsecolorError::Expression(e.to_string());
        prog.load_str(&pc0, "pc0.cal").map_err(expr_err)?;
        let inside = match opts.contours {
            None => "1",
            Some(Contours::Lines) => "isconta",
            Some(Contours::Bands) => "iscontb",
        };
        let tail = format!(
            "in = {inside};\nro = if(in,clip({}),ra);\ngo = if(in,clip({}),ga);\nbo = if(in,clip({}),ba);\n",
            exprs[0], exprs[1], exprs[2]
        );
        prog.load_str(&tail, "falsecolor -r/-g/-b")
            .map_err(expr_err)?;
        let var = |n: &str| {
            prog.var_slot(n)
                .ok_or_else(|| FalsecolorError::Expression(format!("{n} is not defined")))
        };
        let out = [var("ro")?, var("go")?, var("bo")?];
        Ok(CustomProgram {
            prog,
            slots,
            out,
            inputs,
            funcs,
        })
    }

    /// The picture functions' per-thread state (give it to [`CustomProgram::evaluator`]).
    pub fn context(&self) -> PixelContext<'_> {
        PixelContext::new(&self.inputs, false)
    }

    /// A per-thread evaluator.
    pub fn evaluator<'p>(&'p self, ctx: &'p PixelContext<'p>) -> CustomEvaluator<'p> {
        let mut ev = Evaluator::with_host(&self.prog, ctx);
        ev.set_warnings(Warnings::Count);
        CustomEvaluator {
            ev,
            prog: self,
            ctx,
        }
    }
}

/// Evaluation state of a [`CustomProgram`] for one thread.
pub struct CustomEvaluator<'p> {
    ev: Evaluator<'p>,
    prog: &'p CustomProgram,
    ctx: &'p PixelContext<'p>,
}

impl CustomEvaluator<'_> {
    /// `ro`, `go`, `bo` of one pixel (pcomb's values before its clamp of negatives).
    pub fn pixel(
        &mut self,
        nb: &Neighbourhood,
        background: [f32; 3],
        x: f64,
        y: f64,
    ) -> Result<[f64; 3], String> {
        let s = self.prog.slots;
        let ev = &mut self.ev;
        // the output is the input's size: pcomb reads input pixel (x, y)
        let (xi, yi) = (x as i64, y as i64);
        self.prog.funcs.move_to(ev, self.ctx, xi, yi, xi, yi);
        ev.set(s.v, nb.v);
        ev.set(s.vleft, nb.left);
        ev.set(s.vright, nb.right);
        ev.set(s.vabove, nb.above);
        ev.set(s.vbelow, nb.below);
        ev.set(s.ra, background[0] as f64);
        ev.set(s.ga, background[1] as f64);
        ev.set(s.ba, background[2] as f64);
        ev.set(s.x, x);
        ev.set(s.y, y);
        let mut out = [0.0; 3];
        for (o, id) in out.iter_mut().zip(self.prog.out) {
            *o = ev.var(id).map_err(|e| e.to_string())?;
        }
        Ok(out)
    }
}

/// A falsecolor input as pcomb reads it for the picture functions: the pixels (times no
/// coefficient), the header's exposure, colour correction, pixel aspect and view.
pub fn input_picture(name: &str, pic: &crate::colr::Source) -> InputPicture {
    let h = &pic.header;
    let exposure = crate::header_exposure(&h.lines);
    let mut input = InputPicture::from_rows(
        name,
        pic.width,
        pic.height,
        pic.colrs
            .iter()
            .map(|&c| crate::colr::colr_color(c))
            .collect(),
    );
    input.exposure = exposure;
    input.pixel_aspect = h.pixaspect as f32;
    input.view = h.view.clone();
    input
}
