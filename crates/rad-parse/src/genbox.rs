//! genbox: a box (parallelepiped) as Radiance scene text, as Radiance's src/gen/genbox.c
//! writes it: six polygons, or with -b bevelled edges and corners (polygons), or with -r
//! rounded edges and corners (cylinders and spheres); -i turns the normals inward.
//! Vertices are printed with `\t%18.12g`. The polygon-mesh forms of a rounded box (-r with
//! -i, -n or -o, which genbox builds through its .OBJ scene library) are not made.

use std::fmt::Write as _;

use rad_cli::cfmt::Spec;

/// The characters genbox names faces with (vertex numbers in octal, one letter each).
const LETTERS: &[u8] = b"0123456789._ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";

/// Why genbox cannot make the box: its usage line, or a form it leaves to .OBJ code.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum GenboxError {
    /// genbox's own usage message (printed as is, exit status 1).
    Usage(String),
    /// A rounded box as polygons (-r with -i, -n or -o): not made by this genbox.
    Unsupported(String),
}

impl std::fmt::Display for GenboxError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GenboxError::Usage(u) => f.write_str(u),
            GenboxError::Unsupported(w) => write!(f, "{w}"),
        }
    }
}

struct Genbox<'a> {
    material: &'a str,
    name: &'a str,
    size: [f64; 3],
    bevel: f64,
    reverse: bool,
    out: String,
    number: Spec,
}

/// Run genbox with its command line (`argv[0]` first); the scene text on success.
pub fn genbox(argv: &[String]) -> Result<String, GenboxError> {
    let argv0 = argv.first().map(String::as_str).unwrap_or("genbox");
    let usage = || {
        GenboxError::Usage(format!(
            "Usage: {argv0} material name xsize ysize zsize [-i] [-b bevel | -r round [-n nsegs][-s]] [-o]"
        ))
    };
    if argv.len() < 6 {
        return Err(usage());
    }
    let size = [3, 4, 5].map(|i| rad_cli::cnum::atof(&argv[i]));
    // genbox tests `<= 0`, so a NaN size passes as it does there
    if size.iter().any(|&s| s <= 0.0) {
        return Err(usage());
    }
    let (mut objout, mut reverse, mut rounded, mut bevel, mut nsegs) =
        (false, false, false, 0.0, 1);
    let mut i = 6;
    while i < argv.len() {
        let w = argv[i].as_bytes();
        if w.first() != Some(&b'-') {
            return Err(usage());
        }
        match w.get(1) {
            Some(b'o') => objout = true,
            Some(b'i') => reverse = true,
            Some(b's') => {}
            Some(b'r' | b'b') => {
                rounded |= w[1] == b'r';
                i += 1;
                bevel = rad_cli::cnum::atof(argv.get(i).ok_or_else(usage)?);
                if bevel <= 0.0 {
                    return Err(usage());
                }
            }
            Some(b'n') => {
                i += 1;
                nsegs = rad_cli::cnum::atoi(argv.get(i).ok_or_else(usage)?);
                if nsegs <= 0 {
                    return Err(usage());
                }
            }
            _ => return Err(usage()),
        }
        i += 1;
    }
    // genbox: -o and -i default to 32 segments an edge, and a rounded box with more than
    // one segment is built as polygons through its .OBJ scene code
    if (objout || reverse) && nsegs == 1 {
        nsegs = 32;
    }
    if objout || (rounded && nsegs > 1) {
        return Err(GenboxError::Unsupported(format!(
            "{argv0}: polygon (-o, or -r with -i or -n) boxes are not supported by this genbox"
        )));
    }
    let mut g = Genbox {
        material: &argv[1],
        name: &argv[2],
        size,
        bevel,
        reverse,
        out: String::with_capacity(4096),
        number: Spec::parse("%18.12g").unwrap_or_else(|| Spec::g(12)),
    };
    g.out.push_str("# ");
    let words: Vec<String> = argv.iter().map(|a| crate::quote::scene_word(a)).collect();
    g.out.push_str(&words.join(" "));
    g.out.push('\n');
    g.faces(rounded);
    Ok(g.out)
}

impl Genbox<'_> {
    /// genbox's faces in its order (vertex numbers in octal: bits 0-2 select the far
    /// side in x, y, z; bits 3-5 pull that coordinate in by the bevel).
    fn faces(&mut self, rounded: bool) {
        if self.bevel > 0.0 {
            for f in [
                [0o51, 0o55, 0o54, 0o50],
                [0o64, 0o66, 0o62, 0o60],
                [0o32, 0o33, 0o31, 0o30],
                [0o53, 0o52, 0o56, 0o57],
                [0o65, 0o61, 0o63, 0o67],
                [0o36, 0o34, 0o35, 0o37],
            ] {
                self.side(f);
            }
        }
        if self.bevel > 0.0 && !rounded {
            for f in [
                [0o31, 0o51, 0o50, 0o30],
                [0o60, 0o62, 0o32, 0o30],
                [0o50, 0o54, 0o64, 0o60],
                [0o34, 0o36, 0o66, 0o64],
                [0o37, 0o57, 0o56, 0o36],
                [0o52, 0o62, 0o66, 0o56],
                [0o52, 0o53, 0o33, 0o32],
                [0o57, 0o67, 0o63, 0o53],
                [0o61, 0o31, 0o33, 0o63],
                [0o65, 0o67, 0o37, 0o35],
                [0o55, 0o51, 0o61, 0o65],
                [0o34, 0o54, 0o55, 0o35],
            ] {
                self.side(f);
            }
            for c in [
                [0o30, 0o50, 0o60],
                [0o51, 0o31, 0o61],
                [0o32, 0o62, 0o52],
                [0o64, 0o54, 0o34],
                [0o36, 0o56, 0o66],
                [0o65, 0o35, 0o55],
                [0o53, 0o63, 0o33],
                [0o37, 0o67, 0o57],
            ] {
                self.polygon(&c);
            }
        }
        if self.bevel > 0.0 && rounded {
            for (a, b) in [
                (0o70, 0o71),
                (0o70, 0o74),
                (0o70, 0o72),
                (0o73, 0o71),
                (0o73, 0o72),
                (0o73, 0o77),
                (0o75, 0o71),
                (0o75, 0o74),
                (0o75, 0o77),
                (0o76, 0o72),
                (0o76, 0o74),
                (0o76, 0o77),
            ] {
                self.cylinder(a, b);
            }
            for v in 0o70..=0o77 {
                self.sphere(v);
            }
        }
        if self.bevel == 0.0 {
            for f in [
                [1, 5, 4, 0],
                [4, 6, 2, 0],
                [2, 3, 1, 0],
                [3, 2, 6, 7],
                [5, 1, 3, 7],
                [6, 4, 5, 7],
            ] {
                self.side(f);
            }
        }
    }

    fn number(&mut self, x: f64) {
        self.out.push('\t');
        self.number.write(&mut self.out, x);
    }

    fn vertex(&mut self, v: usize) {
        let mut v = v;
        for i in 0..3 {
            let far = (v & 1 == 1) ^ self.reverse;
            let x = if v & 0o10 != 0 {
                if far {
                    self.size[i] - self.bevel
                } else {
                    self.bevel
                }
            } else if far {
                self.size[i]
            } else {
                0.0
            };
            self.number(x);
            v >>= 1;
        }
        self.out.push('\n');
    }

    fn header(&mut self, kind: &str, vertices: &[usize], nreal: usize) {
        let _ = write!(self.out, "\n{} {kind} {}.", self.material, self.name);
        for &v in vertices {
            self.out.push(LETTERS[v] as char);
        }
        let _ = write!(self.out, "\n0\n0\n{nreal}\n");
    }

    fn side(&mut self, f: [usize; 4]) {
        self.polygon(&f);
    }

    fn polygon(&mut self, f: &[usize]) {
        self.header("polygon", f, 3 * f.len());
        for &v in f {
            self.vertex(v);
        }
    }

    fn cylinder(&mut self, a: usize, b: usize) {
        self.header("cylinder", &[a, b], 7);
        self.vertex(a);
        self.vertex(b);
        self.number(self.bevel);
        self.out.push('\n');
    }

    fn sphere(&mut self, v: usize) {
        self.header("sphere", &[v], 4);
        self.vertex(v);
        self.number(self.bevel);
        self.out.push('\n');
    }
}
