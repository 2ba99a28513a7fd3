//! Text patterns and mixtures (Radiance text.c with font.c): `brighttext`, `colortext` and
//! `mixtext` draw lines of text (the string arguments or a text file) in a polygonal font
//! such as helvet.fnt, anchored at a point and laid out along right and down motion
//! vectors, with uniform, squeezed or proportional character spacing.

use crate::material::Modifier;
use crate::ray::{Color, Ray};
use crate::renderer::Tracer;
use crate::scene_input::Primitive;
use glam::DVec3;
use rad_font::{Font, Glyph};
use std::sync::Arc;

/// Read font file `name` along RAYPATH (Radiance getfont()); errors name file and line.
fn load_font(name: &str) -> Result<Font, String> {
    let path =
        rad_expr::find_file(name).ok_or_else(|| format!("cannot find font file \"{name}\""))?;
    Font::read(&path).map_err(|e| e.to_string())
}

/// Radiance inglyph(): whether (x, y) in [0, 255) lies inside glyph `g`.
fn inglyph(x: f64, y: f64, g: Option<&Glyph>) -> bool {
    let Some(g) = g else {
        return false;
    };
    let (xlb, ylb) = (x as i32, y as i32);
    if g.left as i32 > xlb || g.right as i32 <= xlb || g.bottom as i32 > ylb || g.top as i32 <= ylb
    {
        return false;
    }
    // test points at half units so no comparison is an equality
    let (xlb, ylb) = (xlb << 1 | 1, ylb << 1 | 1);
    let n = g.vertices.len();
    let mut ncross = 0;
    for k in 0..n {
        let p0 = g.vertices[(k + n - 1) % n];
        let p1 = g.vertices[k];
        let (p0x, p0y, p1x, p1y) = (p0[0] as i32, p0[1] as i32, p1[0] as i32, p1[1] as i32);
        if ((p0y << 1) > ylb) ^ ((p1y << 1) > ylb) {
            let tv = ((p0x << 1) > xlb) as i32 | ((((p1x << 1) > xlb) as i32) << 1);
            if tv == 3 {
                ncross += 1;
            } else if tv != 0 {
                ncross += ((p1y > p0y)
                    ^ ((p0y as f64 - y) * (p1x as f64 - x) > (p0x as f64 - x) * (p1y as f64 - y)))
                    as i32;
            }
        }
    }
    ncross & 1 == 1
}

/// One laid-out line: its bytes, character spacing and width.
struct TextLine {
    text: Vec<u8>,
    spc: Vec<i32>,
    width: i32,
}

#[derive(Debug, Clone, Copy)]
enum TextKind {
    Bright { fore: f64, back: f64 },
    Color { fore: Color, back: Color },
    Mix { fore: i32, back: i32 },
}

/// brighttext, colortext, mixtext.
pub struct Text {
    kind: TextKind,
    anchor: DVec3,
    right: DVec3,
    down: DVec3,
    /// The spacing argument, if given.
    spacing: Option<f64>,
    font: Arc<Font>,
    lines: Vec<TextLine>,
}

/// Build a text modifier, or None if `p` is not one.
pub fn build(
    p: &Primitive,
    lookup: &dyn Fn(&str) -> Option<i32>,
) -> Option<Result<Box<dyn Modifier>, String>> {
    build_with(p, lookup)
}

fn build_with(
    p: &Primitive,
    lookup: &dyn Fn(&str) -> Option<i32>,
) -> Option<Result<Box<dyn Modifier>, String>> {
    let (fndx, tndx, sndx) = match p.kind.as_str() {
        "brighttext" => (0, 1, 11),
        "colortext" => (0, 1, 15),
        "mixtext" => (2, 3, 9),
        _ => return None,
    };
    Some((|| -> Result<Box<dyn Modifier>, String> {
        if p.sargs.len() < tndx + 1 || p.rargs.len() < sndx {
            return Err(format!(
                "bad # arguments ({} string and {} real given, at least {} and {sndx} expected)",
                p.sargs.len(),
                p.rargs.len(),
                tndx + 1
            ));
        }
        let a = &p.rargs;
        let v = |i: usize| DVec3::new(a[i], a[i + 1], a[i + 2]);
        let (rv, dv) = (v(3), v(6));
        let dxr = dv.cross(rv);
        let mut right = dxr.cross(dv);
        let d = right.dot(right);
        if d <= crate::geometry::FTINY.powi(4) {
            return Err("illegal motion vector".into());
        }
        right *= dv.dot(dv) / d;
        let mut down = rv.cross(dxr);
        down *= rv.dot(rv) / down.dot(down);
        let texts: Vec<Vec<u8>> = if p.sargs.len() - tndx > 1 {
            vec![p.sargs[tndx + 1..].join(" ").into_bytes()]
        } else {
            let name = &p.sargs[tndx];
            let path = rad_expr::find_file(name)
                .ok_or_else(|| format!("cannot find text file \"{name}\""))?;
            let body = std::fs::read(&path)
                .map_err(|e| format!("cannot open text file \"{}\": {e}", path.display()))?;
            // fgets lines, newlines removed; no line after a final newline
            let mut ls: Vec<Vec<u8>> = body.split(|&c| c == b'\n').map(<[u8]>::to_vec).collect();
            if body.is_empty() || body.ends_with(b"\n") {
                ls.pop();
            }
            ls
        };
        let font =
            Arc::new(load_font(&p.sargs[fndx]).map_err(|e| format!("font load error: {e}"))?);
        let spacing = a.get(sndx).copied();
        // text.c: i = d * 255.0 into an int, which on x86 makes every value out of range
        // (and NaN) INT_MIN, then squeeztext(-i) with -INT_MIN wrapping back to INT_MIN
        let d = spacing.unwrap_or(0.0) * 255.0;
        let isp = if d > -2_147_483_649.0 && d < 2_147_483_648.0 {
            d as i32
        } else {
            i32::MIN
        };
        let lines = texts
            .into_iter()
            .map(|text| {
                let (spc, width) = if isp < 0 {
                    font.squeezed_spacing(&text, isp.wrapping_neg())
                } else if isp > 0 {
                    font.proportional_spacing(&text, isp, 3)
                } else {
                    font.uniform_spacing(&text)
                };
                TextLine { text, spc, width }
            })
            .collect();
        let modifier = |s: &str| -> Result<i32, String> {
            if s == "void" {
                Ok(crate::scene::OVOID)
            } else {
                lookup(s).ok_or_else(|| format!("undefined modifier \"{s}\""))
            }
        };
        let kind = match p.kind.as_str() {
            "brighttext" => TextKind::Bright {
                fore: a[9],
                back: a[10],
            },
            "colortext" => TextKind::Color {
                fore: v(9),
                back: v(12),
            },
            _ => TextKind::Mix {
                fore: modifier(&p.sargs[0])?,
                back: modifier(&p.sargs[1])?,
            },
        };
        Ok(Box::new(Text {
            kind,
            anchor: v(0),
            right,
            down,
            spacing,
            font,
            lines,
        }))
    })())
}

impl Text {
    /// Radiance intext(): whether point `p` falls in a glyph of the text.
    fn in_text(&self, p: DVec3) -> bool {
        let v = p - self.anchor;
        let mut x = v.dot(self.right);
        x *= match self.spacing {
            Some(s) => self.font.mwidth as f64 + 255.0 * s.abs(),
            None => 255.0,
        };
        let mut h = x as i64;
        let y = v.dot(self.down);
        let i = y as i64;
        if x < 0.0 || y < 0.0 {
            return false;
        }
        x -= h as f64;
        let y = ((i + 1) as f64 - y) * 255.0;
        let Some(line) = self.lines.get(i as usize) else {
            return false;
        };
        if h >= line.width as i64 {
            return false;
        }
        for (k, &s) in line.spc.iter().enumerate() {
            h -= s as i64;
            if h < 0 {
                break;
            }
            let c = line.text.get(k).copied().unwrap_or(0);
            if h < 255 && inglyph(h as f64 + x, y, self.font.glyph(c)) {
                return true;
            }
        }
        false
    }
}

impl Modifier for Text {
    fn shade(&self, t: &mut Tracer, _this: i32, r: &mut Ray) -> bool {
        // do_text(): the hit point through the instance's backward transform (r->rox)
        let p = match crate::patterns::hit_xf(t, r) {
            Some(x) => x.bwd().point(r.rop),
            None => r.rop,
        };
        let fg = self.in_text(p);
        match self.kind {
            TextKind::Bright { fore, back } => r.pcol *= if fg { fore } else { back },
            TextKind::Color { fore, back } => r.pcol *= if fg { fore } else { back },
            TextKind::Mix { fore, back } => {
                return t.rayshade(r, if fg { fore } else { back });
            }
        }
        false
    }
    fn is_material(&self) -> bool {
        false
    }
    fn is_mixture(&self) -> bool {
        matches!(self.kind, TextKind::Mix { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_glyph_contains_its_centre_only() {
        let f = Font::parse("65 4 10 10 200 10 200 200 10 200\n", "t.fnt").unwrap();
        let g = f.glyph(65);
        // hand-checked: the square spans 10..200 in x and y
        assert!(inglyph(100.0, 100.0, g));
        assert!(!inglyph(5.0, 100.0, g));
        assert!(!inglyph(100.0, 220.0, g));
        assert_eq!(f.mwidth, 190);
    }
}
