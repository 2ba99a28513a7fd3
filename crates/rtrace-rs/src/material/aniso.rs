//! plastic2, metal2 and trans2 (Radiance aniso.c): Ward's anisotropic Gaussian model, its
//! orientation vector and sampling (agaussamp).

use super::normal::{gauss_sample, GaussLobe, SP_FLAT, SP_RBLT, SP_REFL, SP_TBLT, SP_TRAN};
use super::*;

/// plastic2, metal2, trans2: Ward's anisotropic Gaussian model (aniso.c).
pub struct AnisoMat {
    pub kind: NormalKind,
    pub orient: Orientation,
    pub color: Color,
    pub spec: f64,
    pub ualpha: f64,
    pub valpha: f64,
    pub trans: f64,
    pub tspec: f64,
}

pub(super) struct AnisoDat {
    pub(super) specfl: u32,
    pub(super) mcolor: Color,
    pub(super) scolor: Color,
    pub(super) u: DVec3,
    pub(super) v: DVec3,
    pub(super) prdir: DVec3,
    pub(super) ualpha: f64,
    pub(super) valpha: f64,
    pub(super) rdiff: f64,
    pub(super) trans: f64,
    pub(super) tdiff: f64,
    pub(super) tspec: f64,
    pub(super) pnorm: DVec3,
    pub(super) pdot: f64,
    pub(super) rdir: DVec3,
    /// 1 - -dj, as in [`NormDat`] (6.0a's aniso.c).
    pub(super) srcblur: f64,
}

impl AnisoDat {
    /// Radiance diraniso().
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
        if ldot > FTINY && self.rdiff > FTINY {
            cval += self.mcolor * (ldot * omega * self.rdiff / PI);
        }
        if ldot < -FTINY && self.tdiff > FTINY {
            cval += self.mcolor * (-ldot * omega * self.tdiff / PI);
        }
        if ldot > FTINY && self.specfl & SP_REFL != 0 {
            let (mut au2, mut av2) = if self.specfl & SP_FLAT != 0 {
                let a = self.srcblur * omega * 0.25 / PI;
                (a, a)
            } else {
                (0.0, 0.0)
            };
            au2 += self.ualpha * self.ualpha;
            av2 += self.valpha * self.valpha;
            let h = ldir - self.rdir;
            let mut d1 = self.u.dot(h);
            d1 *= d1 / au2;
            let mut d2 = self.v.dot(h);
            d2 *= d2 / av2;
            let mut d = self.pnorm.dot(h);
            d *= d;
            let d1 = (d1 + d2) / d;
            let d = (-d1).exp() * h.dot(h) / (PI * d * d * (au2 * av2).sqrt());
            if d > FTINY {
                cval += self.scolor * (d * ldot * omega);
            }
        }
        if ldot < -FTINY && self.specfl & SP_TRAN != 0 {
            let au2 = omega / PI + self.ualpha * self.ualpha;
            let av2 = omega / PI + self.valpha * self.valpha;
            let h = ldir - self.prdir;
            let mut d = h.dot(h);
            if d > FTINY * FTINY {
                let d1 = h.dot(self.pnorm);
                d = 1.0 - d1 * d1 / d;
                if d > FTINY * FTINY {
                    let mut e1 = h.dot(self.u);
                    e1 *= e1 / au2;
                    let mut e2 = h.dot(self.v);
                    e2 *= e2 / av2;
                    d = (e1 + e2) / d;
                }
            } else {
                d = 0.0;
            }
            let d = (-d).exp() / PI * (-ldot / (self.pdot * au2 * av2)).sqrt();
            if d > FTINY {
                cval += self.mcolor * (d * self.tspec * omega);
            }
        }
        cval
    }
}

impl Modifier for AnisoMat {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        if r.crtype & rtype::SHADOW != 0 {
            return true;
        }
        let opts = t.opts();
        if !texture_facing(t, this, r) {
            return true;
        }
        let (pnorm, mut pdot) = r.perturbed_normal();
        if pdot < 0.001 {
            pdot = 0.001;
        }
        let mcolor = self.color * r.pcol;
        let mut nd = AnisoDat {
            specfl: 0,
            mcolor,
            scolor: Color::ZERO,
            u: DVec3::ZERO,
            v: DVec3::ZERO,
            prdir: DVec3::ZERO,
            ualpha: self.ualpha,
            valpha: self.valpha,
            rdiff: 0.0,
            trans: 0.0,
            tdiff: 0.0,
            tspec: 0.0,
            pnorm,
            pdot,
            rdir: r.dir,
            srcblur: 1.0 - opts.dstrsrc,
        };
        let rspec = self.spec;
        if rspec > FTINY {
            nd.specfl |= SP_REFL;
            nd.scolor = if self.kind == NormalKind::Metal {
                mcolor
            } else {
                Color::ONE
            } * rspec;
            if opts.specthresh >= rspec - FTINY {
                nd.specfl |= SP_RBLT;
            }
        }
        if self.kind == NormalKind::Trans {
            nd.trans = self.trans * (1.0 - rspec);
            nd.tspec = nd.trans * self.tspec;
            nd.tdiff = nd.trans - nd.tspec;
            if nd.tspec > FTINY {
                nd.specfl |= SP_TRAN;
                if opts.specthresh >= nd.tspec - FTINY {
                    nd.specfl |= SP_TBLT;
                }
                if r.pert.dot(r.pert) <= FTINY * FTINY || uses_phong_smoothing(t, r) {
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
        nd.rdiff = 1.0 - nd.trans - rspec;
        // 6.0a's aniso.c: a perturbed flat surface is not flat for the highlight
        if is_flat_hit(t, r) && r.pert.dot(r.pert) <= FTINY * FTINY {
            nd.specfl |= SP_FLAT;
        }
        // getacoords()
        let vv = nd.pnorm.cross(self.orient.at(t, r));
        if vv.length() == 0.0 {
            nd.u = crate::source::perpendicular(nd.pnorm);
            nd.v = nd.pnorm.cross(nd.u);
            let a = (0.5 * (nd.ualpha * nd.ualpha + nd.valpha * nd.valpha)).sqrt();
            nd.ualpha = a;
            nd.valpha = a;
        } else {
            nd.v = vv.normalize();
            nd.u = nd.v.cross(nd.pnorm);
        }
        if nd.specfl & (SP_REFL | SP_TRAN) != 0 {
            agaussamp(t, r, &nd);
        }
        if nd.rdiff > FTINY {
            let mut ctmp = nd.mcolor * nd.rdiff;
            if nd.specfl & SP_RBLT != 0 {
                ctmp += nd.scolor;
            }
            t.mult_ambient(&mut ctmp, r, nd.pnorm);
            r.rcol += ctmp;
        }
        if nd.tdiff > FTINY {
            let mut ctmp = nd.mcolor
                * if nd.specfl & SP_TBLT != 0 {
                    nd.trans
                } else {
                    nd.tdiff
                };
            t.mult_ambient(&mut ctmp, r, -nd.pnorm);
            r.rcol += ctmp;
        }
        t.direct(r, &|l, om| nd.dir(l, om));
        true
    }
    fn is_transparent(&self) -> bool {
        self.kind == NormalKind::Trans
    }
    fn diffuse_reflectance(&self) -> Color {
        self.color * (1.0 - self.spec) * (1.0 - self.trans)
    }
}

/// Radiance agaussamp(): the anisotropic lobe of plastic2, metal2 and trans2.
pub(super) fn agaussamp(t: &mut Tracer, r: &mut Ray, nd: &AnisoDat) {
    let lobe = GaussLobe {
        pnorm: nd.pnorm,
        u: nd.u,
        v: nd.v,
        ualpha: nd.ualpha,
        valpha: nd.valpha,
        iso: None,
    };
    let refl = nd.specfl & (SP_REFL | SP_RBLT) == SP_REFL;
    let tran = nd.specfl & (SP_TRAN | SP_TBLT) == SP_TRAN;
    gauss_sample(
        t,
        r,
        &lobe,
        refl.then_some(nd.scolor),
        tran.then_some((nd.mcolor * nd.tspec, nd.prdir)),
    );
}
