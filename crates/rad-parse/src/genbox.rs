//! genbox: a box (parallelepiped) as Radiance scene text, as Radiance's src/gen/genbox.c
//! writes it: six polygons, or with -b bevelled edges and corners (polygons), or with -r
//! rounded edges and corners (cylinders and spheres); -i turns the normals inward.
//! Vertices are printed with `\t%18.12g`. A rounded box of more than one segment an edge
//! (-r with -i, which defaults to 32, or -n) is polygons, as genbox builds it through its
//! .OBJ scene library (objutil, convertobj): quadrilaterals around the edges, the corners'
//! octants subdivided into triangles, written last face first. -o writes that scene (or
//! the box's flat faces) as Wavefront .OBJ ([`objscene`]: vertices joined across the
//! rounded edges and corners, normals kept with -s); without -o, -s writes the rounded
//! faces as triangles under a `Phong` texfunc of their normals.

mod objscene;

use std::fmt::Write as _;

use objscene::ObjScene;
use rad_cli::cfmt::Spec;

/// The characters genbox names faces with (vertex numbers in octal, one letter each).
const LETTERS: &[u8] = b"0123456789._ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";

/// The six faces of a bevelled or rounded box, pulled in by the bevel (genbox's minor
/// faces), in its order.
const MINOR_FACES: [[usize; 4]; 6] = [
    [0o51, 0o55, 0o54, 0o50],
    [0o64, 0o66, 0o62, 0o60],
    [0o32, 0o33, 0o31, 0o30],
    [0o53, 0o52, 0o56, 0o57],
    [0o65, 0o61, 0o63, 0o67],
    [0o36, 0o34, 0o35, 0o37],
];

/// The twelve rounded edges, from box vertex to box vertex, in genbox's order.
const ROUND_EDGES: [(usize, usize); 12] = [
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
];

/// genbox's bevel faces (a bevelled box), in its order.
const BEVEL_FACES: [[usize; 4]; 12] = [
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
];

/// genbox's bevel corners (triangles), in its order.
const BEVEL_CORNERS: [[usize; 3]; 8] = [
    [0o30, 0o50, 0o60],
    [0o51, 0o31, 0o61],
    [0o32, 0o62, 0o52],
    [0o64, 0o54, 0o34],
    [0o36, 0o56, 0o66],
    [0o65, 0o35, 0o55],
    [0o53, 0o63, 0o33],
    [0o37, 0o67, 0o57],
];

/// The six faces of a box without bevel, in genbox's order.
const MAJOR_FACES: [[usize; 4]; 6] = [
    [1, 5, 4, 0],
    [4, 6, 2, 0],
    [2, 3, 1, 0],
    [3, 2, 6, 7],
    [5, 1, 3, 7],
    [6, 4, 5, 7],
];

/// Why genbox cannot make the box: its usage line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum GenboxError {
    /// genbox's own usage message (printed as is, exit status 1).
    Usage(String),
}

impl std::fmt::Display for GenboxError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GenboxError::Usage(u) => f.write_str(u),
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
    let mut smooth = false;
    let mut i = 6;
    while i < argv.len() {
        let w = argv[i].as_bytes();
        if w.first() != Some(&b'-') {
            return Err(usage());
        }
        match w.get(1) {
            Some(b'o') => objout = true,
            Some(b'i') => reverse = true,
            Some(b's') => smooth = true,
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
    // genbox: the number of segments is rounded down to a power of two, 2^(levels)
    let mut levels = 0u32;
    if rounded {
        levels = 1;
        let mut n = nsegs - 1;
        loop {
            n >>= 1;
            if n == 0 {
                break;
            }
            levels += 1;
        }
    }
    let polygons = levels > 1;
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
    if polygons || objout {
        let mut mesh = Mesh {
            scene: ObjScene::default(),
            corner: [None; 64],
        };
        g.build(&mut mesh, rounded, levels);
        if !smooth {
            mesh.scene.remove_normals();
        }
        if objout {
            if rounded {
                // genbox joins the corners' vertices to the edges' (2*FTINY)
                mesh.scene.coalesce(2e-6);
            }
            mesh.scene.write_obj(&mut g.out, g.name, g.material);
        } else {
            let number = g.number;
            let write = move |out: &mut String, x: f64| number.write(out, x);
            mesh.scene
                .write_radiance(&mut g.out, g.material, g.name, &write);
        }
    } else {
        g.faces(rounded);
    }
    Ok(g.out)
}

/// genbox's .OBJ scene and the scene vertex of each box vertex number, once made
/// (genbox's vid[]).
struct Mesh {
    scene: ObjScene,
    corner: [Option<usize>; 64],
}

impl Genbox<'_> {
    /// genbox's faces in its order (vertex numbers in octal: bits 0-2 select the far
    /// side in x, y, z; bits 3-5 pull that coordinate in by the bevel).
    fn faces(&mut self, rounded: bool) {
        if self.bevel > 0.0 {
            for f in MINOR_FACES {
                self.side(f);
            }
        }
        if self.bevel > 0.0 && !rounded {
            for f in BEVEL_FACES {
                self.side(f);
            }
            for c in BEVEL_CORNERS {
                self.polygon(&c);
            }
        }
        if self.bevel > 0.0 && rounded {
            for (a, b) in ROUND_EDGES {
                self.cylinder(a, b);
            }
            for v in 0o70..=0o77 {
                self.sphere(v);
            }
        }
        if self.bevel == 0.0 {
            for f in MAJOR_FACES {
                self.side(f);
            }
        }
    }

    /// The position of box vertex number `v` (genbox's vertex() and overtex()).
    fn position(&self, v: usize) -> [f64; 3] {
        let mut p = [0.0; 3];
        for (i, x) in p.iter_mut().enumerate() {
            let far = ((v >> i) & 1 == 1) ^ self.reverse;
            *x = if (v >> i) & 0o10 != 0 {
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
        }
        p
    }

    /// genbox's overtex: the mesh vertex of box vertex number `v`.
    fn box_vertex(&self, mesh: &mut Mesh, v: usize) -> usize {
        if let Some(id) = mesh.corner[v] {
            return id;
        }
        let id = mesh.scene.vertex(self.position(v));
        mesh.corner[v] = Some(id);
        id
    }

    /// genbox's faces in its .OBJ scene (its side(), corner(), cylinder() and sphere()
    /// when obj is set), in its order; a rounded box's sides get their face normal.
    fn build(&self, mesh: &mut Mesh, rounded: bool, levels: u32) {
        let side = |g: &Self, mesh: &mut Mesh, f: [usize; 4]| {
            let ids = f.map(|v| g.box_vertex(mesh, v));
            let nid = if rounded {
                // onormal: (p2 - p1) x (p3 - p2)
                let [p1, p2, p3] = [0, 1, 2].map(|k| mesh.scene.position(ids[k]));
                let a = [p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2]];
                let b = [p3[0] - p2[0], p3[1] - p2[1], p3[2] - p2[2]];
                mesh.scene.normal([
                    a[1] * b[2] - a[2] * b[1],
                    a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0],
                ])
            } else {
                -1
            };
            mesh.scene.face(&ids.map(|v| (v, nid)));
        };
        if self.bevel > 0.0 {
            for f in MINOR_FACES {
                side(self, mesh, f);
            }
        }
        if self.bevel > 0.0 && !rounded {
            for f in BEVEL_FACES {
                side(self, mesh, f);
            }
            for c in BEVEL_CORNERS {
                let ids = c.map(|v| (self.box_vertex(mesh, v), -1));
                mesh.scene.face(&ids);
            }
        }
        if self.bevel > 0.0 && rounded {
            for (a, b) in ROUND_EDGES {
                self.edge_quads(mesh, a, b, levels);
            }
            for v in 0o70..=0o77 {
                self.corner_triangles(mesh, v, levels);
            }
        }
        if self.bevel == 0.0 {
            for f in MAJOR_FACES {
                side(self, mesh, f);
            }
        }
    }

    /// genbox's cylinder() for .OBJ: the rounded edge from box vertex a to b as quads.
    fn edge_quads(&self, mesh: &mut Mesh, a: usize, b: usize, levels: u32) {
        let nseg = 1u32 << levels;
        let astep = 0.5 * std::f64::consts::PI / f64::from(nseg);
        let (a_id, b_id) = (self.box_vertex(mesh, a), self.box_vertex(mesh, b));
        let (p0, p1) = (mesh.scene.position(a_id), mesh.scene.position(b_id));
        let nsgn = if self.reverse { -1.0 } else { 1.0 };
        let flip = |v: [f64; 3]| v.map(|x| x * nsgn);
        let side = |k: usize| {
            let near = p1[k] < 0.5 * self.size[k];
            self.bevel * (1.0 - 2.0 * f64::from(u8::from(near)))
        };
        let mut axis = [[0.0; 3]; 2];
        match (a ^ b) & 0o7 {
            0o1 => {
                axis[1][1] = side(1);
                axis[0][2] = side(2);
            }
            0o2 => {
                axis[0][0] = side(0);
                axis[1][2] = side(2);
            }
            0o4 => {
                axis[0][1] = side(1);
                axis[1][0] = side(0);
            }
            _ => {}
        }
        let add = |p: [f64; 3], o: [f64; 3]| [p[0] + o[0], p[1] + o[1], p[2] + o[2]];
        let mut prev = [
            mesh.scene.vertex(add(p0, axis[0])),
            mesh.scene.vertex(add(p1, axis[0])),
        ];
        let mut prev_normal = mesh.scene.normal(flip(axis[0]));
        for i in 1..=nseg {
            let angle = astep * f64::from(i);
            let (c, s) = (angle.cos(), angle.sin());
            let off: [f64; 3] = std::array::from_fn(|j| c * axis[0][j] + s * axis[1][j]);
            let n0 = mesh.scene.vertex(add(p0, off));
            let n1 = mesh.scene.vertex(add(p1, off));
            let normal = mesh.scene.normal(flip(off));
            mesh.scene.face(&[
                (prev[0], prev_normal),
                (prev[1], prev_normal),
                (n1, normal),
                (n0, normal),
            ]);
            prev = [n0, n1];
            prev_normal = normal;
        }
    }

    /// genbox's sphere() for .OBJ: the rounded corner at box vertex v, its octant
    /// subdivided `levels` times into four triangles each (osubcorner).
    fn corner_triangles(&self, mesh: &mut Mesh, v: usize, levels: u32) {
        let mut dirs = [[0.0; 3]; 3];
        for (i, d) in dirs.iter_mut().enumerate() {
            let far = ((v >> i) & 1 == 1) ^ self.reverse;
            d[i] = if far { 1.0 } else { -1.0 };
        }
        // genbox swaps the first two so that every corner's triangles face outward
        if matches!(v & 0o7, 0 | 3 | 5 | 6) {
            dirs.swap(0, 1);
        }
        let id = self.box_vertex(mesh, v);
        let orig = mesh.scene.position(id);
        self.subcorner(mesh, orig, dirs[0], dirs[1], dirs[2], levels);
    }

    fn subcorner(
        &self,
        mesh: &mut Mesh,
        orig: [f64; 3],
        c0: [f64; 3],
        c1: [f64; 3],
        c2: [f64; 3],
        levels: u32,
    ) {
        if levels == 0 {
            let nsgn = if self.reverse { -1.0 } else { 1.0 };
            let mut corner = |c: [f64; 3]| {
                let v = mesh
                    .scene
                    .vertex(std::array::from_fn(|k| orig[k] + self.bevel * c[k]));
                (v, mesh.scene.normal(c.map(|x| x * nsgn)))
            };
            let ids = [corner(c0), corner(c1), corner(c2)];
            mesh.scene.face(&ids);
            return;
        }
        let mid = |a: [f64; 3], b: [f64; 3]| {
            let mut m = [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
            objscene::normalize(&mut m);
            m
        };
        let (m01, m12, m20) = (mid(c0, c1), mid(c1, c2), mid(c2, c0));
        self.subcorner(mesh, orig, c0, m01, m20, levels - 1);
        self.subcorner(mesh, orig, c1, m12, m01, levels - 1);
        self.subcorner(mesh, orig, c2, m20, m12, levels - 1);
        self.subcorner(mesh, orig, m01, m12, m20, levels - 1);
    }

    fn number(&mut self, x: f64) {
        self.out.push('\t');
        self.number.write(&mut self.out, x);
    }

    fn vertex(&mut self, v: usize) {
        for x in self.position(v) {
            self.number(x);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn inward_rounded_box_is_made_of_the_faces_genbox_counts() {
        // 6 sides, 12 edges of 32 quads, 8 corners of 4^5 triangles (genbox -o reports
        // "8582 final faces" for the same box)
        let text = genbox(&args("genbox m b 1 2 3 -r .2 -i")).unwrap();
        assert_eq!(text.matches(" polygon b.").count(), 6 + 12 * 32 + 8 * 1024);
        assert!(text.contains("\nm polygon b.8582\n"));
    }

    #[test]
    fn smoothed_polygons_are_phong_triangles_and_flat_sides() {
        // -n 4: 12 edges of 4 quads, 2 triangles each, and 8 corners of 4^2 triangles
        // smoothed; the 6 sides flat (6.0a writes 224 texfuncs and 230 polygons)
        let text = genbox(&args("genbox m b 1 2 3 -r .2 -n 4 -s")).unwrap();
        assert_eq!(
            text.matches("\nm texfunc Phong\n").count(),
            12 * 4 * 2 + 8 * 16
        );
        assert_eq!(text.matches("\nm polygon b.").count(), 6);
        assert!(text.contains("\nm polygon b.230\n"));
        // one segment: cylinders and spheres, smoothing is no matter
        assert!(genbox(&args("genbox m b 1 2 3 -r .2 -s")).is_ok());
    }

    #[test]
    fn obj_output_counts_the_faces_genbox_reports() {
        // 6.0a: "# 8582 final faces" and 8 x 1024 corner triangles joined to the edges
        let text = genbox(&args("genbox m b 1 2 3 -r .2 -o")).unwrap();
        assert!(text.contains("\n# 8582 final faces\n"));
        assert_eq!(text.lines().filter(|l| l.starts_with("f ")).count(), 8582);
    }
}
