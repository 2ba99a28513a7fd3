//! Radiance transform arguments (`-t x y z -rx a -ry a -rz a -s f -mx -my -mz -i n`)
//! turned into a 4x4 matrix and scale exactly as Radiance's `xf.c` computes them
//! (`xf` forward, `invxf` backward), in Radiance's row-vector convention: a point `p`
//! maps to `p * M`, so `mat[3]` holds the translation.

use glam::DVec3;

use rad_cli::cnum;

/// A 4x4 homogeneous matrix (row vectors, as Radiance's `MAT4`) and the scale factor it
/// applies to lengths (negative when it mirrors, as `xf` keeps it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    pub mat: [[f64; 4]; 4],
    pub scale: f64,
}

const IDENT: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// Radiance's `multmat4(a, b, c)`: `b * c`, summed in the same order.
pub fn mult_mat4(b: &[[f64; 4]; 4], c: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut a = [[0.0; 4]; 4];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = b[i][0] * c[0][j] + b[i][1] * c[1][j] + b[i][2] * c[2][j] + b[i][3] * c[3][j];
        }
    }
    a
}

/// The largest `-i` count accepted (Radiance takes any `int`).
pub const MAX_ITERATIONS: i64 = 1_000_000;

/// Radiance's PI (rtmath.h) and `d2r`.
const PI: f64 = std::f64::consts::PI;
fn d2r(a: f64) -> f64 {
    (PI / 180.0) * a
}

/// The delimiters of Radiance's `badarg` number checks.
const BADARG_DELIMS: &[u8] = b" \t\r\n";

/// Radiance's `badarg` check `isfltd(s, " \t\r\n")` (a number, then the word's end or a
/// white-space delimiter, only reachable in quoted words), then `atof`.
fn float_arg(s: &str) -> Option<f64> {
    cnum::isfltd(s, BADARG_DELIMS).then(|| cnum::atof(s))
}

/// Radiance's `badarg` check `isintd(s, " \t\r\n")`, then xform's `atoi` (an `int`).
fn int_arg(s: &str) -> Option<i64> {
    cnum::isintd(s, BADARG_DELIMS).then(|| i64::from(cnum::atoi(s)))
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

impl Transform {
    pub const IDENTITY: Transform = Transform {
        mat: IDENT,
        scale: 1.0,
    };

    /// Radiance's `xf()`: read transform options from the start of `args`; returns the
    /// transform and how many arguments it used (fewer than `args.len()` means the rest
    /// is not a transform, which callers that need all of it report as a bad transform).
    pub fn from_args<S: AsRef<str>>(args: &[S]) -> (Transform, usize) {
        build(args, false)
    }

    /// Radiance's `invxf()`: the inverse of the transform `args` describe, computed from
    /// the inverted steps rather than by inverting the matrix, as Radiance does.
    pub fn inverse_from_args<S: AsRef<str>>(args: &[S]) -> (Transform, usize) {
        build(args, true)
    }

    /// Transform a point (Radiance `multp3`).
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.vector(p) + DVec3::new(self.mat[3][0], self.mat[3][1], self.mat[3][2])
    }

    /// Transform a direction, without translation (Radiance `multv3`).
    pub fn vector(&self, v: DVec3) -> DVec3 {
        let m = &self.mat;
        DVec3::new(
            v.x * m[0][0] + v.y * m[1][0] + v.z * m[2][0],
            v.x * m[0][1] + v.y * m[1][1] + v.z * m[2][1],
            v.x * m[0][2] + v.y * m[1][2] + v.z * m[2][2],
        )
    }

    /// `self` followed by `then` (Radiance `multmat4(r, self, then)`).
    pub fn then(&self, then: &Transform) -> Transform {
        Transform {
            mat: mult_mat4(&self.mat, &then.mat),
            scale: self.scale * then.scale,
        }
    }

    pub fn is_identity(&self) -> bool {
        self.mat == IDENT && self.scale == 1.0
    }
}

/// Forward and backward transforms of one argument list (Radiance's `FULLXF`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FullTransform {
    pub forward: Transform,
    pub backward: Transform,
    /// The transform arguments as written.
    pub args: Vec<String>,
}

impl FullTransform {
    /// Radiance's `fullxf`: both directions, or `Err(i)` when argument `i` is not part
    /// of a transform.
    pub fn from_args<S: AsRef<str>>(args: &[S]) -> Result<FullTransform, usize> {
        let (forward, n) = Transform::from_args(args);
        let (backward, m) = Transform::inverse_from_args(args);
        if n != args.len() || m != args.len() {
            return Err(n.min(m));
        }
        Ok(FullTransform {
            forward,
            backward,
            args: args.iter().map(|a| a.as_ref().to_string()).collect(),
        })
    }
}

fn build<S: AsRef<str>>(args: &[S], inverse: bool) -> (Transform, usize) {
    let mut ret = Transform::IDENTITY;
    let mut icnt: i64 = 1;
    let mut xfmat = IDENT;
    let mut xfsca = 1.0;
    let n = args.len();
    let arg = |k: usize| args[k].as_ref();
    let mut i = 0;
    let apply = |ret: &mut Transform, xfmat: &[[f64; 4]; 4], xfsca: f64, icnt: &mut i64| {
        while *icnt > 0 {
            *icnt -= 1;
            ret.mat = if inverse {
                mult_mat4(xfmat, &ret.mat)
            } else {
                mult_mat4(&ret.mat, xfmat)
            };
            ret.scale *= xfsca;
        }
    };
    // Each option must be exactly its name (Radiance `checkarg(a, l)` tests av[i][a] == 0)
    // and be followed by arguments of the right syntax (Radiance `badarg`).
    let floats = |i: usize, k: usize| -> Option<Vec<f64>> {
        (1..=k)
            .map(|d| {
                if i + d < n {
                    float_arg(arg(i + d))
                } else {
                    None
                }
            })
            .collect()
    };
    let sgn = if inverse { -1.0 } else { 1.0 };
    while i < n && arg(i).starts_with('-') {
        let a = arg(i);
        let mut m4 = IDENT;
        match a {
            "-t" => {
                let Some(v) = floats(i, 3) else { break };
                m4[3][0] = sgn * v[0];
                m4[3][1] = sgn * v[1];
                m4[3][2] = sgn * v[2];
                i += 3;
            }
            "-rx" | "-ry" | "-rz" => {
                let Some(v) = floats(i, 1) else { break };
                let t = sgn * d2r(v[0]);
                let (s, c) = (t.sin(), t.cos());
                match a {
                    "-rx" => {
                        m4[1][1] = c;
                        m4[2][2] = c;
                        m4[1][2] = s;
                        m4[2][1] = -s;
                    }
                    "-ry" => {
                        m4[0][0] = c;
                        m4[2][2] = c;
                        m4[2][0] = s;
                        m4[0][2] = -s;
                    }
                    _ => {
                        m4[0][0] = c;
                        m4[1][1] = c;
                        m4[0][1] = s;
                        m4[1][0] = -s;
                    }
                }
                i += 1;
            }
            "-s" => {
                let Some(v) = floats(i, 1) else { break };
                if v[0] == 0.0 {
                    break;
                }
                let f = if inverse { 1.0 / v[0] } else { v[0] };
                xfsca *= f;
                m4[0][0] = f;
                m4[1][1] = f;
                m4[2][2] = f;
                i += 1;
            }
            "-mx" | "-my" | "-mz" => {
                let k = match a {
                    "-mx" => 0,
                    "-my" => 1,
                    _ => 2,
                };
                xfsca *= -1.0;
                m4[k][k] = -1.0;
            }
            "-i" => {
                let Some(c) = (if i + 1 < n { int_arg(arg(i + 1)) } else { None }) else {
                    break;
                };
                // Radiance repeats the matrix product -i times; a count beyond any real
                // array would only stall, so it ends the transform (a bad transform).
                if c > MAX_ITERATIONS {
                    break;
                }
                apply(&mut ret, &xfmat, xfsca, &mut icnt);
                icnt = c;
                xfmat = IDENT;
                xfsca = 1.0;
                i += 2;
                continue;
            }
            _ => break,
        }
        xfmat = if inverse {
            mult_mat4(&m4, &xfmat)
        } else {
            mult_mat4(&xfmat, &m4)
        };
        i += 1;
    }
    apply(&mut ret, &xfmat, xfsca, &mut icnt);
    (ret, i)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: DVec3) -> bool {
        // 1e-12: a few ulps of unit-sized double arithmetic.
        (a - b).length() < 1e-12
    }

    #[test]
    fn translate_then_rotate_applies_in_order() {
        let (t, n) = Transform::from_args(&["-t", "1", "0", "0", "-rz", "90"]);
        assert_eq!(n, 6);
        // (0,0,0) -> (1,0,0) -> rotated 90 degrees about z -> (0,1,0)
        assert!(close(t.point(DVec3::ZERO), DVec3::new(0.0, 1.0, 0.0)));
        let (b, _) = Transform::inverse_from_args(&["-t", "1", "0", "0", "-rz", "90"]);
        assert!(close(b.point(DVec3::new(0.0, 1.0, 0.0)), DVec3::ZERO));
    }

    #[test]
    fn scale_mirror_and_iteration() {
        let (t, n) = Transform::from_args(&["-s", "2", "-mx"]);
        assert_eq!((n, t.scale), (3, -2.0));
        assert!(close(
            t.point(DVec3::new(1.0, 1.0, 1.0)),
            DVec3::new(-2.0, 2.0, 2.0)
        ));
        // -i 3 repeats the steps after it three times: three translations of 1.
        let (t, n) = Transform::from_args(&["-i", "3", "-t", "1", "0", "0"]);
        assert_eq!(n, 6);
        // -i first applies the (identity) steps before it once, then -t three times.
        assert!(close(t.point(DVec3::ZERO), DVec3::new(3.0, 0.0, 0.0)));
    }

    #[test]
    fn stops_at_first_non_transform_argument() {
        assert_eq!(Transform::from_args(&["-t", "1", "2"]).1, 0);
        assert_eq!(Transform::from_args(&["-s", "0"]).1, 0);
        assert_eq!(Transform::from_args(&["-rx", "90", "-q"]).1, 2);
        assert_eq!(Transform::from_args(&["-tx", "1", "2", "3"]).1, 0);
        assert!(FullTransform::from_args(&["-rx", "a"]).is_err());
        assert_eq!(
            Transform::from_args(&["-i", "99999999999", "-t", "1", "0", "0"]).1,
            0
        );
    }
}
