//! plastic, metal and trans (Radiance normal.c): Ward's isotropic Gaussian model, and the
//! Gaussian lobe sampling (gaussamp) the anisotropic and Ashikhmin materials share.

use super::*;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalKind {
    Plastic,
    Metal,
    Trans,
}

/// plastic, metal and trans: Ward's isotropic Gaussian model as in Radiance normal.c.
#[derive(Debug, Clone)]
pub struct NormalMat {
    pub kind: NormalKind,
    pub color: Color,
    pub spec: f64,
    pub rough: f64,
    pub trans: f64,
    pub tspec: f64,
}

pub(super) const SP_REFL: u32 = 0o1;
pub(super) const SP_TRAN: u32 = 0o2;
pub(super) const SP_PURE: u32 = 0o4;
pub(super) const SP_FLAT: u32 = 0o10;
pub(super) const SP_RBLT: u32 = 0o20;
pub(super) const SP_TBLT: u32 = 0o40;

/// Radiance's Fresnel estimate FRESNE.
#[inline]
pub(super) fn fresne(ci: f64) -> f64 {
    (-5.85 * ci).exp() - 0.00202943064
}
pub(super) const FRESTHRESH: f64 = 0.017999;
/// Whether dirnorm() reduces the diffuse part by the Fresnel estimate per source.
pub(super) const FRESNEL_PER_SOURCE: bool = true;

/// The state of one normal-material shading (NORMDAT).
pub(super) struct NormDat {
    pub(super) specfl: u32,
    pub(super) mcolor: Color,
    pub(super) scolor: Color,
    pub(super) prdir: DVec3,
    pub(super) alpha2: f64,
    pub(super) rdiff: f64,
    pub(super) rspec: f64,
    pub(super) trans: f64,
    pub(super) tdiff: f64,
    pub(super) tspec: f64,
    pub(super) pnorm: DVec3,
    pub(super) pdot: f64,
    pub(super) rdir: DVec3,
    /// 1 - -dj: the share of a source's solid angle that widens the highlight on flat
    /// surfaces (6.0a's normal.c; jittered shadow rays already spread the rest).
    pub(super) srcblur: f64,
    /// 6.0a's ambRayInPmap: the specular part of this hit is in the photon map.
    pub(super) spec_in_pmap: bool,
}

impl NormDat {
    /// Radiance dirnorm().
    pub(super) fn dir(&self, ldir: DVec3, omega: f64) -> Color {
        let mut cval = Color::ZERO;
        let ldot = self.pnorm.dot(ldir);
        if if ldot < 0.0 {
            self.trans <= FTINY
        } else {
            self.trans >= 1.0 - FTINY
        } {
            return cval;
        }
        let mut lrdiff = self.rdiff;
        let mut ltdiff = self.tdiff;
        if FRESNEL_PER_SOURCE
            && self.specfl & SP_PURE != 0
            && self.rspec >= FRESTHRESH
            && (lrdiff > FTINY || ltdiff > FTINY)
        {
            let d = 1.0 - fresne(ldot.abs());
            lrdiff *= d;
            ltdiff *= d;
        }
        if ldot > FTINY && lrdiff > FTINY {
            cval += self.mcolor * (ldot * omega * lrdiff * (1.0 / PI));
        }
        if ldot < -FTINY && ltdiff > FTINY {
            cval += self.mcolor * (-ldot * omega * ltdiff * (1.0 / PI));
        }
        if self.spec_in_pmap {
            return cval;
        }
        if ldot > FTINY && self.specfl & (SP_REFL | SP_PURE) == SP_REFL {
            let mut dtmp = self.alpha2;
            if self.specfl & SP_FLAT != 0 {
                dtmp += self.srcblur * omega * (0.25 / PI);
            }
            let vtmp = ldir - self.rdir;
            let mut d2 = vtmp.dot(self.pnorm);
            d2 *= d2;
            let d3 = vtmp.dot(vtmp);
            let d4 = (d3 - d2) / d2;
            let dtmp = (-d4 / dtmp).exp() * d3 / (PI * d2 * d2 * dtmp);
            if dtmp > FTINY {
                cval += self.scolor * (dtmp * ldot * omega);
            }
        }
        if ldot < -FTINY && self.specfl & (SP_TRAN | SP_PURE) == SP_TRAN {
            let dtmp = self.alpha2 + omega * (1.0 / PI);
            let dtmp = ((2.0 * self.prdir.dot(ldir) - 2.0) / dtmp).exp() / (PI * dtmp);
            if dtmp > FTINY {
                cval += self.mcolor * (dtmp * self.tspec * omega * (-ldot / self.pdot).sqrt());
            }
        }
        cval
    }
}

impl NormalMat {
    /// Radiance's `Lamb` (plastic with colour pi, no specular) used for irradiance.
    pub fn lambertian() -> NormalMat {
        NormalMat {
            kind: NormalKind::Plastic,
            color: Color::splat(PI),
            spec: 0.0,
            rough: 0.0,
            trans: 0.0,
            tspec: 0.0,
        }
    }

    /// Radiance m_normal().
    pub fn shade_normal(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        if r.crtype & rtype::SHADOW != 0 && self.kind != NormalKind::Trans {
            return true;
        }
        let opts = t.opts();
        if !texture_facing(t, this, r) {
            return true;
        }
        let mut nd = NormDat {
            specfl: 0,
            mcolor: self.color,
            scolor: Color::ZERO,
            prdir: DVec3::ZERO,
            alpha2: self.rough * self.rough,
            rdiff: 0.0,
            rspec: self.spec,
            trans: 0.0,
            tdiff: 0.0,
            tspec: 0.0,
            pnorm: r.ron,
            pdot: r.rod,
            rdir: r.dir,
            srcblur: 1.0 - opts.dstrsrc,
            spec_in_pmap: t.ren.photon.amb_ray_in_pmap(r),
        };
        if nd.alpha2 <= FTINY {
            nd.specfl |= SP_PURE;
        }
        let hastexture = r.pert.dot(r.pert) > FTINY * FTINY;
        if hastexture {
            let (n, d) = r.perturbed_normal();
            nd.pnorm = n;
            nd.pdot = d;
        }
        // 6.0a's normal.c: a perturbed flat surface is not flat for the highlight
        if !hastexture && is_flat_hit(t, r) {
            nd.specfl |= SP_FLAT;
        }
        if nd.pdot < 0.001 {
            nd.pdot = 0.001;
        }
        nd.mcolor *= r.pcol;
        let fest;
        if nd.specfl & SP_PURE != 0 && nd.rspec >= FRESTHRESH {
            fest = fresne(nd.pdot);
            nd.rspec += fest * (1.0 - nd.rspec);
        } else {
            fest = 0.0;
        }
        if self.kind == NormalKind::Trans {
            nd.trans = self.trans * (1.0 - nd.rspec);
            nd.tspec = nd.trans * self.tspec;
            nd.tdiff = nd.trans - nd.tspec;
            if nd.tspec > FTINY {
                nd.specfl |= SP_TRAN;
                if nd.specfl & SP_PURE == 0 && opts.specthresh >= nd.tspec - FTINY {
                    nd.specfl |= SP_TBLT;
                }
                if !hastexture
                    || r.crtype & (rtype::SHADOW | rtype::AMBIENT) != 0
                    || uses_phong_smoothing(t, r)
                {
                    nd.prdir = r.dir;
                } else {
                    let pr = r.dir - r.pert;
                    nd.prdir = if pr.dot(r.ron) < -FTINY {
                        pr.normalize()
                    } else {
                        r.dir
                    };
                }
            }
        }
        nd.rdiff = 1.0 - nd.trans - nd.rspec;
        if nd.specfl & (SP_TRAN | SP_PURE | SP_TBLT) == (SP_TRAN | SP_PURE) {
            let coef = nd.mcolor * nd.tspec;
            if let Ok(mut lr) = t.spawn(r, rtype::TRANS, Some(coef)) {
                lr.dir = nd.prdir;
                t.rayvalue(&mut lr);
                lr.rcol *= lr.rcoef;
                r.rcol += lr.rcol;
                if nd.tspec >= 1.0 - FTINY {
                    r.mcol = lr.mcol * lr.rcoef;
                    r.rmt = r.rot + lr.rmt;
                    r.rxt = r.rot + lr.rxt;
                } else if nd.tspec > nd.tdiff + nd.rdiff {
                    r.rxt = r.rot + lr.distance();
                }
            }
        }
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        let mut vrefl = DVec3::ZERO;
        if nd.rspec > FTINY {
            nd.specfl |= SP_REFL;
            if self.kind != NormalKind::Metal {
                nd.scolor = Color::splat(nd.rspec);
            } else if fest > FTINY {
                let d = self.spec * (1.0 - fest);
                nd.scolor = Color::splat(fest) + nd.mcolor * d;
            } else {
                nd.scolor = nd.mcolor * nd.rspec;
            }
            if nd.specfl & SP_PURE == 0 && opts.specthresh >= nd.rspec - FTINY {
                nd.specfl |= SP_RBLT;
            }
            vrefl = r.dir + nd.pnorm * (2.0 * nd.pdot);
            if hastexture && vrefl.dot(r.ron) <= FTINY {
                vrefl = r.dir + r.ron * (2.0 * r.rod);
            }
        }
        if nd.specfl & (SP_REFL | SP_PURE | SP_RBLT) == (SP_REFL | SP_PURE) {
            if let Ok(mut lr) = t.spawn(r, rtype::REFLECTED, Some(nd.scolor)) {
                lr.dir = vrefl;
                t.rayvalue(&mut lr);
                lr.rcol *= lr.rcoef;
                r.mcol = lr.rcol;
                r.rcol += lr.rcol;
                r.rmt = r.rot;
                // 6.0a adds the mirror distance only for ambient rays on flat surfaces
                if nd.specfl & SP_FLAT != 0 && r.crtype & rtype::AMBIENT != 0 {
                    r.rmt += lr.distance();
                }
            }
        }
        if nd.specfl & SP_PURE != 0 && nd.rdiff <= FTINY && nd.tdiff <= FTINY {
            return true;
        }
        if nd.specfl & SP_PURE == 0 {
            gaussamp(t, r, &nd);
        }
        if nd.rdiff > FTINY {
            let mut ctmp = nd.mcolor * nd.rdiff;
            if nd.specfl & SP_RBLT != 0 {
                ctmp += nd.scolor;
            }
            let n = if hastexture { nd.pnorm } else { r.ron };
            t.mult_ambient(&mut ctmp, r, n);
            r.rcol += ctmp;
        }
        if nd.tdiff > FTINY {
            let mut ctmp = nd.mcolor
                * if nd.specfl & SP_TBLT != 0 {
                    nd.trans
                } else {
                    nd.tdiff
                };
            // (6.0a's normal.c: the hemisphere behind, by the reversed normal; the
            // ambient code sends transmitted ambient rays there)
            t.mult_ambient(&mut ctmp, r, -nd.pnorm);
            r.rcol += ctmp;
        }
        t.direct(r, &|l, om| nd.dir(l, om));
        true
    }
}

/// Ward's Gaussian lobe as gaussamp() (isotropic) and agaussamp() (anisotropic) sample
/// it: the perturbed normal, the tangent frame and the two roughnesses.
pub(super) struct GaussLobe {
    pub(super) pnorm: DVec3,
    pub(super) u: DVec3,
    pub(super) v: DVec3,
    pub(super) ualpha: f64,
    pub(super) valpha: f64,
    /// gaussamp's isotropic formulas with the squared roughness `alpha2` (no renormalised
    /// angle), instead of agaussamp's with `ualpha` and `valpha`.
    pub(super) iso: Option<f64>,
}

impl GaussLobe {
    /// The offset of a sampled half vector from the normal, `d * (cos u + sin v)`, and `d`,
    /// for uniform numbers `rv0` and (after -ss jitter) `rv1`.
    pub(super) fn offset(&self, rv0: f64, rv1: f64) -> (DVec3, f64) {
        let phi = 2.0 * PI * rv0;
        let (cosp, sinp, d) = if let Some(alpha2) = self.iso {
            let d = if rv1 <= FTINY {
                1.0
            } else {
                (alpha2 * -rv1.ln()).sqrt()
            };
            (phi.cos(), phi.sin(), d)
        } else {
            let cosp = phi.cos() * self.ualpha;
            let sinp = phi.sin() * self.valpha;
            let dn = 1.0 / (cosp * cosp + sinp * sinp).sqrt();
            let (cosp, sinp) = (cosp * dn, sinp * dn);
            let d = if rv1 <= FTINY {
                1.0
            } else {
                (-rv1.ln()
                    / (cosp * cosp / (self.ualpha * self.ualpha)
                        + sinp * sinp / (self.valpha * self.valpha)))
                    .sqrt()
            };
            (cosp, sinp, d)
        };
        (d * (cosp * self.u + sinp * self.v), d)
    }
}

/// Radiance gaussamp()/agaussamp(): one (or -ss many) sampled specular rays for rough
/// surfaces, reflected with coefficient `refl` and transmitted around `prdir` with `trans`.
pub(super) fn gauss_sample(
    t: &mut Tracer,
    r: &mut Ray,
    lobe: &GaussLobe,
    refl: Option<Color>,
    trans: Option<(Color, DVec3)>,
) {
    let specjitter = t.opts().specjitter;
    if let Some(scolor) = refl {
        if let Ok(mut sr) = t.spawn(r, rtype::RSPECULAR, Some(scolor)) {
            let (nstarget, mut scol) = multi_target(t, r, &mut sr, specjitter);
            let mut nstaken = 0;
            let mut ntrials = 0;
            while nstaken < nstarget && ntrials < 10 * nstarget {
                ntrials += 1;
                let rv0 = t.rng.next_f64();
                let rv1 = specjitter_rv1(specjitter, t.rng.next_f64());
                let (off, d) = lobe.offset(rv0, rv1);
                let h = lobe.pnorm + off;
                let dd = -2.0 * h.dot(r.dir) / (1.0 + d * d);
                sr.dir = r.dir + h * dd;
                let dn = sr.dir.dot(r.ron);
                if dn <= FTINY {
                    continue;
                }
                if nstarget > 1 {
                    if nstaken > 0 {
                        sr.clear();
                    }
                    t.rayvalue(&mut sr);
                    scol += sr.rcol * (2.0 / (1.0 + r.rod / dn));
                } else {
                    t.rayvalue(&mut sr);
                    r.rcol += sr.rcol * sr.rcoef;
                }
                nstaken += 1;
            }
            if nstarget > 1 {
                r.rcol += scol * sr.rcoef * (nstarget as f64 / ntrials.max(1) as f64);
            }
        }
    }
    if let Some((coef, prdir)) = trans {
        if let Ok(mut sr) = t.spawn(r, rtype::TSPECULAR, Some(coef)) {
            let (nstarget, _) = multi_target(t, r, &mut sr, specjitter);
            let mut nstaken = 0;
            let mut ntrials = 0;
            while nstaken < nstarget && ntrials < 10 * nstarget {
                ntrials += 1;
                let rv0 = t.rng.next_f64();
                let rv1 = specjitter_rv1(specjitter, t.rng.next_f64());
                sr.dir = prdir + lobe.offset(rv0, rv1).0;
                if sr.dir.dot(r.ron) >= -FTINY {
                    continue;
                }
                sr.dir = sr.dir.normalize();
                if nstaken > 0 {
                    sr.clear();
                }
                t.rayvalue(&mut sr);
                r.rcol += sr.rcol * sr.rcoef;
                nstaken += 1;
            }
        }
    }
}

/// Radiance gaussamp(): the isotropic lobe of plastic, metal and trans.
pub(super) fn gaussamp(t: &mut Tracer, r: &mut Ray, nd: &NormDat) {
    let refl = nd.specfl & (SP_REFL | SP_RBLT) == SP_REFL;
    let tran = nd.specfl & (SP_TRAN | SP_TBLT) == SP_TRAN;
    if !refl && !tran {
        return;
    }
    let u = crate::source::perpendicular(nd.pnorm);
    let lobe = GaussLobe {
        pnorm: nd.pnorm,
        u,
        v: nd.pnorm.cross(u),
        ualpha: 0.0,
        valpha: 0.0,
        iso: Some(nd.alpha2),
    };
    gauss_sample(
        t,
        r,
        &lobe,
        refl.then_some(nd.scolor),
        tran.then_some((nd.mcolor * nd.tspec, nd.prdir)),
    );
}

/// -ss > 1.5: number of specular samples and their weight split (gaussamp's nstarget).
pub(super) fn multi_target(t: &Tracer, r: &Ray, sr: &mut Ray, specjitter: f64) -> (usize, Color) {
    let mut nstarget = 1usize;
    if specjitter > 1.5 {
        let mut n = (specjitter * r.rweight + 0.5) as i64;
        let minweight = t.opts().minweight;
        if sr.rweight <= minweight * n as f64 {
            n = (sr.rweight / minweight) as i64;
        }
        if n > 1 {
            let d = 1.0 / n as f64;
            sr.rcoef *= d;
            sr.rweight *= d;
            nstarget = n as usize;
        }
    }
    (nstarget, Color::ZERO)
}

impl Modifier for NormalMat {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        self.shade_normal(t, this, r)
    }
    fn is_transparent(&self) -> bool {
        self.kind == NormalKind::Trans
    }
    fn diffuse_reflectance(&self) -> Color {
        self.color * (1.0 - self.spec) * (1.0 - self.trans)
    }
}
