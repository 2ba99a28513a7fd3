//! Radiance's XML BSDF files: read them, look values up, integrate and sample them, the way
//! Radiance 6.0a's BSDF library (src/common/bsdf*.c) does for its BSDF and aBSDF materials.
//!
//! A file holds up to four components, front and back reflection and transmission, each a
//! Klems matrix ([`klems`]: LBNL/Klems Full, Half, Quarter or a basis the file defines) or
//! a tensor tree ([`tree`]: isotropic 3D or anisotropic 4D, Shirley-Chiu coordinates). On
//! loading, the smallest value of each component is taken out as its Lambertian part, as
//! 6.0a does. Directions are in the BSDF's own frame (Z the surface normal, the front
//! side; both vectors point away from the surface). Values are photopic (CIE Y); a Klems
//! file's CIE-X and CIE-Z matrices give each value a chromaticity ([`color`]), used as
//! 6.0a uses them for coloured scattering, and so do a tensor tree's CIE-u and CIE-v trees
//! ([`tree_colour`]).
//!
//! Every lookup and sample works on flat arrays made at load time; a tensor tree's
//! sampling distribution for an input cell is built on its first use and kept, so a
//! lookup or a sample allocates nothing after the first use of its cell.
//!
//! ```
//! let xml = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"),
//!     "/../../fixtures/bsdf/testBSDF.xml")).unwrap();
//! let b = rad_bsdf::Bsdf::parse(&xml, "testBSDF.xml").unwrap();
//! let up = glam::DVec3::new(0.0, 0.0, -1.0);
//! assert!(b.eval(up, up) >= 0.0);
//! ```

pub mod color;
pub mod error;
pub mod geom;
pub mod hilbert;
pub mod klems;
pub mod tree;
pub mod tree_colour;
mod xml;

pub use color::Xy;
pub use error::{BsdfError, ErrorKind};
use glam::DVec3;
use std::f64::consts::PI;
pub use xml::clip_name;

/// Which parts a hemispherical value or a sample covers (bsdf.h's SDsamp* flags).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Parts {
    pub reflection: bool,
    pub transmission: bool,
    pub specular: bool,
    pub diffuse: bool,
}

impl Parts {
    /// Non-diffuse reflection (SDsampSpR).
    pub const SPEC_R: Parts = Parts {
        reflection: true,
        transmission: false,
        specular: true,
        diffuse: false,
    };
    /// Non-diffuse transmission (SDsampSpT).
    pub const SPEC_T: Parts = Parts {
        reflection: false,
        transmission: true,
        specular: true,
        diffuse: false,
    };
    /// Everything (SDsampAll).
    pub const ALL: Parts = Parts {
        reflection: true,
        transmission: true,
        specular: true,
        diffuse: true,
    };
}

/// Which projected solid angle a size query asks for (SDqueryMin, SDqueryMax, both).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Query {
    Min,
    Max,
    MinMax,
}

/// One non-diffuse component (SDSpectralDF with its single SDComponent).
#[derive(Debug)]
pub struct Df {
    /// Smallest projected solid angle of its resolution.
    pub min_proj_sa: f64,
    /// Largest directional hemispherical value, the diffuse part taken out.
    pub max_hemi: f64,
    pub comp: Component,
}

/// The data of a component.
#[derive(Debug)]
pub enum Component {
    Matrix(Box<klems::Matrix>),
    Tree(Box<tree::TreeBsdf>),
}

/// A component's distribution of exiting directions for one incident direction.
#[derive(Debug, Clone, Copy)]
pub enum Cdist<'a> {
    Matrix(&'a klems::Matrix, klems::MatrixCdf, f64),
    Tree(&'a tree::TreeCdf),
    /// 6.0a's empty distribution (reciprocity an isotropic tree does not handle).
    Empty,
}

impl Cdist<'_> {
    /// The directional hemispherical value of the component.
    pub fn total(&self) -> f64 {
        match self {
            Cdist::Matrix(_, _, t) => *t,
            Cdist::Tree(c) => c.total,
            Cdist::Empty => 0.0,
        }
    }
}

impl Df {
    /// The non-diffuse value for a pair of directions; None where it has none.
    pub fn value(&self, inv: DVec3, outv: DVec3) -> Option<f64> {
        match &self.comp {
            Component::Matrix(m) => m.lookup(inv, outv).map(f64::from),
            Component::Tree(t) => t.lookup(inv, outv).map(|v| v.0 as f64),
        }
    }

    /// The non-diffuse value for a pair of directions as CIE XYZ; None where it has none.
    pub fn value_xyz(&self, inv: DVec3, outv: DVec3) -> Option<[f64; 3]> {
        match &self.comp {
            Component::Matrix(m) => m.lookup_xyz(inv, outv),
            Component::Tree(t) => t
                .lookup(inv, outv)
                .map(|v| match t.lookup_chroma(inv, outv) {
                    Some(xy) => color::xyz(xy, v.0 as f64),
                    None => [v.0 as f64; 3],
                }),
        }
    }

    /// The chromaticity of the value for a pair of directions (the colour of a sample
    /// drawn there, SDsampComponent); None where it is grey.
    pub fn chroma(&self, inv: DVec3, outv: DVec3) -> Option<Xy> {
        match &self.comp {
            Component::Matrix(m) => m.lookup_chroma(inv, outv),
            Component::Tree(t) => t.lookup_chroma(inv, outv),
        }
    }

    /// The distribution for incident direction `inv` (getCDist); None off its side.
    pub fn cdist(&self, inv: DVec3) -> Option<Cdist<'_>> {
        match &self.comp {
            Component::Matrix(m) => m.cdist(inv).map(|(c, t)| Cdist::Matrix(m, c, t)),
            Component::Tree(t) => t.cdist(inv).map(|c| c.map_or(Cdist::Empty, Cdist::Tree)),
        }
    }

    /// A direction for incident `inv` drawn by `randx` in [0,1), with the component's
    /// directional hemispherical value (SDsampComponent); a zero vector and 0 where it
    /// has nothing to sample. `jitter` gives the uniform numbers placing it in its cell.
    pub fn sample(
        &self,
        inv: DVec3,
        randx: f64,
        jitter: &mut dyn FnMut() -> f64,
    ) -> Result<(f64, DVec3), BsdfError> {
        let Some(cd) = self.cdist(inv) else {
            return Ok((0.0, DVec3::ZERO));
        };
        let total = cd.total();
        if total <= 1e-6 {
            return Ok((0.0, DVec3::ZERO));
        }
        let v = sample_cdist(cd, inv, randx, jitter)?;
        Ok((total, v))
    }

    /// Fold this component's projected solid angles for `v1` (and `v2`) into `psa`
    /// (queryProjSA).
    fn query_proj_sa(
        &self,
        psa: &mut [f64; 2],
        v1: DVec3,
        v2: Option<DVec3>,
        q: Query,
    ) -> Result<(), BsdfError> {
        let (lo, hi) = match &self.comp {
            Component::Matrix(m) => {
                let (inc, out) = m.proj_sa(v1, v2);
                match q {
                    Query::Max => {
                        psa[0] = psa[0].max(inc).max(out);
                    }
                    Query::MinMax | Query::Min => {
                        if q == Query::MinMax {
                            psa[1] = psa[1].max(inc).max(out);
                        }
                        for x in [inc, out] {
                            if x > 0.0 && x < psa[0] {
                                psa[0] = x;
                            }
                        }
                    }
                }
                if psa[0] <= 0.0 {
                    return Err(BsdfError::new(
                        ErrorKind::Internal,
                        "no projected solid angle",
                    ));
                }
                return Ok(());
            }
            Component::Tree(t) => match v2 {
                Some(w) => {
                    let Some((_, p)) = t.lookup(v1, w) else {
                        return Err(BsdfError::new(
                            ErrorKind::Internal,
                            "Bad call to SDqueryTreProjSA",
                        ));
                    };
                    (p, p)
                }
                None => match t.cdist(v1) {
                    Some(Some(c)) => (c.psa_min, c.psa_max),
                    _ => (0.0, 0.0),
                },
            },
        };
        match q {
            Query::Max => {
                if hi > psa[0] {
                    psa[0] = hi;
                }
            }
            Query::MinMax | Query::Min => {
                if q == Query::MinMax && hi > psa[1] {
                    psa[1] = hi;
                }
                if lo > 0.0 && lo < psa[0] {
                    psa[0] = lo;
                }
            }
        }
        Ok(())
    }
}

fn sample_cdist(
    cd: Cdist,
    inv: DVec3,
    randx: f64,
    jitter: &mut dyn FnMut() -> f64,
) -> Result<DVec3, BsdfError> {
    match cd {
        Cdist::Matrix(m, c, _) => m
            .sample(c, randx, jitter)
            .ok_or_else(|| BsdfError::new(ErrorKind::Internal, "Matrix BSDF sampling fault")),
        Cdist::Tree(c) => c.sample(inv, randx, jitter),
        Cdist::Empty => Ok(DVec3::ZERO),
    }
}

/// A loaded BSDF (SDData).
#[derive(Debug)]
pub struct Bsdf {
    /// The name 6.0a uses in messages: the file name without its extension.
    pub name: String,
    /// Width, height and thickness in metres (0 where the file gives none).
    pub dim: [f64; 3],
    /// Lambertian parts (hemispherical, CIE Y).
    pub r_lamb_front: f64,
    pub r_lamb_back: f64,
    pub t_lamb_front: f64,
    pub t_lamb_back: f64,
    /// The chromaticities of the Lambertian parts in the order of the four fields above
    /// (white for a grey file).
    pub lamb_chroma: [Xy; 4],
    /// Non-diffuse components: front and back reflection, transmission.
    pub rf: Option<Df>,
    pub rb: Option<Df>,
    pub tf: Option<Df>,
    pub tb: Option<Df>,
    /// What loading noticed that 6.0a passes over in silence (negative values taken as 0,
    /// colour channels not used), for the caller to print.
    pub warnings: Vec<String>,
}

impl Bsdf {
    fn empty(name: &str) -> Bsdf {
        Bsdf {
            name: name.to_string(),
            dim: [0.0; 3],
            r_lamb_front: 0.0,
            r_lamb_back: 0.0,
            t_lamb_front: 0.0,
            t_lamb_back: 0.0,
            lamb_chroma: [color::WHITE; 4],
            rf: None,
            rb: None,
            tf: None,
            tb: None,
            warnings: Vec::new(),
        }
    }

    /// Parse the XML text of a file; `file` is the file's name as given (its name without
    /// the extension names the BSDF in messages).
    pub fn parse(xml: &str, file: &str) -> Result<Bsdf, BsdfError> {
        xml::parse(xml, file, &clip_name(file))
    }

    /// Read the file at `path`; `name` is the file as the scene names it.
    pub fn load(path: &std::path::Path, name: &str) -> Result<Bsdf, BsdfError> {
        let bytes = std::fs::read(path).map_err(|e| {
            BsdfError::new(
                ErrorKind::File,
                format!("Cannot open BSDF \"{}\": {e}", path.display()),
            )
        })?;
        let text = String::from_utf8(bytes).map_err(|_| {
            BsdfError::format(format!("BSDF \"{}\" is not UTF-8 text", path.display()))
        })?;
        xml::parse(&text, &path.display().to_string(), &clip_name(name))
    }

    /// 6.0a's warnings for components that scatter more than 101 % (loadbsdf.c checkDF):
    /// `BSDF "name" has 8117.8% front reflection`.
    pub fn over_unity_warnings(&self) -> Vec<String> {
        let parts = [
            (self.r_lamb_front, &self.rf, "front reflection"),
            (self.r_lamb_back, &self.rb, "rear reflection"),
            (self.t_lamb_front, &self.tf, "front transmission"),
            (self.t_lamb_back, &self.tb, "back transmission"),
        ];
        let mut w = Vec::new();
        for (lamb, df, what) in parts {
            let amt = lamb + df.as_ref().map_or(0.0, |d| d.max_hemi);
            if amt > 1.01 {
                w.push(format!(
                    "BSDF \"{}\" has {:.1}% {what}",
                    self.name,
                    amt * 100.0
                ));
            }
        }
        w
    }

    /// The transmission component seen from the front (or the back): the one for that
    /// side, else the other (bsdf.c's choice everywhere).
    pub fn transmission(&self, front: bool) -> Option<&Df> {
        if front {
            self.tf.as_ref().or(self.tb.as_ref())
        } else {
            self.tb.as_ref().or(self.tf.as_ref())
        }
    }

    /// The Lambertian part of reflection (`refl`) or transmission seen from the front (or
    /// the back): its hemispherical CIE Y and its chromaticity.
    pub fn lamb(&self, refl: bool, front: bool) -> (f64, Xy) {
        let k = usize::from(!refl) * 2 + usize::from(!front);
        let y = [
            self.r_lamb_front,
            self.r_lamb_back,
            self.t_lamb_front,
            self.t_lamb_back,
        ][k];
        (y, self.lamb_chroma[k])
    }

    /// The value for incident `inv` and exiting `outv` as CIE XYZ (SDevalBSDF with its
    /// colours): the Lambertian part over pi plus the non-diffuse component.
    pub fn eval_xyz(&self, inv: DVec3, outv: DVec3) -> [f64; 3] {
        let (fin, fout) = (inv.z > 0.0, outv.z > 0.0);
        let (refl, front) = (fin == fout, fin);
        let df = match (fin, fout) {
            (true, true) => self.rf.as_ref(),
            (false, false) => self.rb.as_ref(),
            (true, false) => self.transmission(true),
            (false, true) => self.transmission(false),
        };
        let (ly, lxy) = self.lamb(refl, front);
        let mut v = color::xyz(lxy, ly / PI);
        if let Some(d) = df.and_then(|d| d.value_xyz(inv, outv)) {
            for (a, b) in v.iter_mut().zip(d) {
                *a += b;
            }
        }
        v
    }

    /// The value for incident `inv` and exiting `outv` (SDevalBSDF): the Lambertian part
    /// over pi plus the non-diffuse component of that pair of sides.
    pub fn eval(&self, inv: DVec3, outv: DVec3) -> f64 {
        let (fin, fout) = (inv.z > 0.0, outv.z > 0.0);
        let (lamb, df) = match (fin, fout) {
            (true, true) => (self.r_lamb_front, self.rf.as_ref()),
            (false, false) => (self.r_lamb_back, self.rb.as_ref()),
            (true, false) => (self.t_lamb_front, self.transmission(true)),
            (false, true) => (self.t_lamb_back, self.transmission(false)),
        };
        lamb / PI + df.and_then(|d| d.value(inv, outv)).unwrap_or(0.0)
    }

    /// The non-diffuse components a direction query looks at: reflection and
    /// transmission of `v1`'s side, only the one that `v2` (if given) makes.
    fn query_components(&self, v1: DVec3, v2: Option<DVec3>) -> [Option<&Df>; 2] {
        let front = v1.z > 0.0;
        let mut r = if front {
            self.rf.as_ref()
        } else {
            self.rb.as_ref()
        };
        let mut t = self.transmission(front);
        if let Some(w) = v2 {
            if front != (w.z > 0.0) {
                r = None;
            } else {
                t = None;
            }
        }
        [r, t]
    }

    /// The projected solid angle of the data's resolution at `v1` (and `v2`)
    /// (SDsizeBSDF): `[min, max]` for [`Query::MinMax`], else the one asked for in the
    /// first entry; pi where everything is diffuse.
    pub fn size(&self, v1: DVec3, v2: Option<DVec3>, q: Query) -> Result<[f64; 2], BsdfError> {
        let mut psa = match q {
            Query::Max => [0.0, 0.0],
            Query::MinMax | Query::Min => [10.0, 0.0],
        };
        let mut any = false;
        for df in self.query_components(v1, v2).into_iter().flatten() {
            df.query_proj_sa(&mut psa, v1, v2, q)?;
            any = true;
        }
        if !any {
            psa = [PI, if q == Query::MinMax { PI } else { 0.0 }];
        } else if q == Query::MinMax && psa[0] > psa[1] {
            psa[0] = psa[1];
        }
        Ok(psa)
    }

    /// The directional hemispherical value for incident `inv` of the parts asked for
    /// (SDdirectHemi).
    pub fn direct_hemi(&self, inv: DVec3, parts: Parts) -> f64 {
        let front = inv.z > 0.0;
        let mut hsum = 0.0;
        if parts.diffuse && parts.reflection {
            hsum += if front {
                self.r_lamb_front
            } else {
                self.r_lamb_back
            };
        }
        if parts.diffuse && parts.transmission {
            hsum += if front {
                self.t_lamb_front
            } else {
                self.t_lamb_back
            };
        }
        if parts.specular {
            let r = if front {
                self.rf.as_ref()
            } else {
                self.rb.as_ref()
            };
            if parts.reflection {
                if let Some(c) = r.and_then(|d| d.cdist(inv)) {
                    hsum += c.total();
                }
            }
            if parts.transmission {
                if let Some(c) = self.transmission(front).and_then(|d| d.cdist(inv)) {
                    hsum += c.total();
                }
            }
        }
        hsum
    }

    /// Sample an exiting direction for incident `inv` by `randx` in [0,1) among the parts
    /// asked for, in proportion to their hemispherical values (SDsampBSDF): the direction
    /// and the total hemispherical value of those parts (a zero vector and 0 when there
    /// is nothing to sample).
    pub fn sample(
        &self,
        inv: DVec3,
        randx: f64,
        parts: Parts,
        jitter: &mut dyn FnMut() -> f64,
    ) -> Result<(f64, DVec3), BsdfError> {
        if !(0.0..1.0).contains(&randx) {
            return Err(BsdfError::new(
                ErrorKind::Argument,
                "random variable not in [0,1)",
            ));
        }
        let front = inv.z > 0.0;
        let rdiff = if parts.diffuse && parts.reflection {
            if front {
                self.r_lamb_front
            } else {
                self.r_lamb_back
            }
        } else {
            0.0
        };
        let tdiff = if parts.diffuse && parts.transmission {
            if front {
                self.t_lamb_front
            } else {
                self.t_lamb_back
            }
        } else {
            0.0
        };
        let r = if front {
            self.rf.as_ref()
        } else {
            self.rb.as_ref()
        };
        let t = self.transmission(front);
        let none = || None;
        let rc = if parts.specular && parts.reflection {
            r.and_then(|d| d.cdist(inv))
        } else {
            none()
        };
        let tc = if parts.specular && parts.transmission {
            t.and_then(|d| d.cdist(inv))
        } else {
            none()
        };
        let (rt, tt) = (rc.map_or(0.0, |c| c.total()), tc.map_or(0.0, |c| c.total()));
        let total = rdiff + tdiff + rt + tt;
        if total <= 1e-6 {
            return Ok((0.0, DVec3::ZERO));
        }
        let mut x = randx * total;
        if x < rdiff {
            let sq = geom::multi_sample(x / rdiff, jitter);
            return Ok((total, geom::square_to_hemisphere(sq, front)));
        }
        x -= rdiff;
        if x < tdiff {
            let sq = geom::multi_sample(x / tdiff, jitter);
            return Ok((total, geom::square_to_hemisphere(sq, !front)));
        }
        x -= tdiff;
        // the reflection's distribution first, then the transmission's (bsdf.c's order)
        for (c, tot) in [(rc, rt), (tc, tt)] {
            if let Some(c) = c {
                if x < tot {
                    return Ok((total, sample_cdist(c, inv, x / tot, jitter)?));
                }
                x -= tot;
            }
        }
        Err(BsdfError::new(
            ErrorKind::Internal,
            "BSDF sampling fell off the end",
        ))
    }
}
