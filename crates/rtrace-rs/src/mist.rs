//! mist (Radiance m_mist.c): a boundary of a participating medium. A ray entering it
//! adds the mist's extinction (times the pattern colour) and sets its scattering albedo
//! and eccentricity; a ray leaving it takes them off again (never below the global `-me`,
//! with `-ma`/`-mg` restored). The light sources the mist names scatter into the rays
//! inside it (Radiance srcscatter()): each ray carries the set of such sources, as
//! Radiance's RAY carries its `slights` list. The medium's effect along the ray is the
//! renderer's rayparticipate(), which calls [`Tracer::srcscatter`].

use crate::geometry::{FHUGE, FTINY};
use crate::material::{modifier_of, Modifier};
use crate::ray::{bright, intens, rtype, Color, Ray};
use crate::renderer::Tracer;
use crate::scene::Scene;
use crate::scene_input::Primitive;
use crate::source::{self, SrcIndex, SrcRec, SVIRTUAL};
use std::f64::consts::PI;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

/// Radiance's MAXSLIST: at most this many sources in one mist's list.
const MAXSLIST: usize = 32;

/// Radiance's MAXSSAMP: at most this many in-scattering samples along a ray per source.
const MAXSSAMP: i64 = 16;

/// The relay delimiter of a mist's source names ("mirror>lamp": the lamp seen in the
/// mirror).
const RELAYDELIM: char = '>';

/// mist.
pub struct Mist {
    /// Extinction (red green blue), if given.
    ext: Option<Color>,
    albedo: Option<Color>,
    gecc: Option<f64>,
}

impl Mist {
    pub fn build(p: &Primitive) -> Result<Mist, String> {
        let a = &p.rargs;
        if a.len() > 7 {
            return Err(format!(
                "bad arguments ({} real arguments, at most 7)",
                a.len()
            ));
        }
        if p.sargs.len() > MAXSLIST {
            return Err(format!(
                "too many sources in list ({}, at most {MAXSLIST})",
                p.sargs.len()
            ));
        }
        let c = |i: usize| Color::new(a[i], a[i + 1], a[i + 2]);
        Ok(Mist {
            ext: (a.len() > 2).then(|| c(0)),
            albedo: (a.len() > 5).then(|| c(3)),
            gecc: a.get(6).copied(),
        })
    }
}

/// The light sources named by the scene's mists, as ray source sets: bit `k` of a ray's
/// `slights` stands for the source in slot `k`. A mist's own list is a mask of the same
/// bits, found when a ray first meets the mist (m_mist.c looks its names up then, among
/// the sources that exist at that moment: a mist crossed by the rays of the virtual
/// source pretests, rtrace -dp, finds none of the virtual sources made after).
pub struct ScatterSources {
    /// Source index in each slot (`usize::MAX`: free), written once under `nslots`.
    slots: [AtomicUsize; MAXSLOTS],
    nslots: Mutex<usize>,
    /// (mist modifier, its source mask once looked up), sorted by modifier.
    lists: Vec<(i32, OnceLock<u64>)>,
}

/// At most this many distinct sources named by mists (the bits of a ray's set).
const MAXSLOTS: usize = 64;

impl Default for ScatterSources {
    fn default() -> Self {
        ScatterSources {
            slots: std::array::from_fn(|_| AtomicUsize::new(usize::MAX)),
            nslots: Mutex::new(0),
            lists: Vec::new(),
        }
    }
}

/// Radiance srcmatch(): does source `sn` answer to `id` ("name", or "relay>...>name"
/// for a source seen through relay surfaces)?
fn source_matches(scene: &Scene, srcs: &[SrcRec], mut sn: usize, id: &str) -> bool {
    let name = |s: &SrcRec| scene.objects[s.so as usize].name.as_str();
    let mut id = id;
    while let Some((relay, rest)) = id.split_once(RELAYDELIM) {
        let sp = &srcs[sn];
        if sp.sflags & SVIRTUAL == 0 || name(sp) != relay {
            return false;
        }
        match sp.relayed {
            Some(b) if b < srcs.len() => sn = b,
            _ => return false,
        }
        id = rest;
    }
    let sp = &srcs[sn];
    sp.sflags & SVIRTUAL == 0 && name(sp) == id
}

impl ScatterSources {
    /// The mists of `scene` that name light sources, their lists not looked up yet.
    pub fn new(scene: &Scene) -> ScatterSources {
        let lists = (scene.objects.iter().enumerate())
            .filter(|(_, o)| {
                o.src
                    .as_ref()
                    .is_some_and(|p| p.kind == "mist" && !p.sargs.is_empty())
            })
            .map(|(i, _)| (i as i32, OnceLock::new()))
            .collect();
        ScatterSources {
            lists,
            ..Default::default()
        }
    }

    /// The source mask of mist modifier `m` (None for a mist that names no sources),
    /// looked up among `srcs` on the first call, with m_mist.c's warnings for unknown and
    /// duplicate names (the last source of a name is the one used).
    fn list_of(&self, scene: &Scene, srcs: &[SrcRec], m: i32) -> Option<u64> {
        let i = self.lists.binary_search_by_key(&m, |(k, _)| *k).ok()?;
        Some(*self.lists[i].1.get_or_init(|| {
            let o = &scene.objects[m as usize];
            let names = o.src.as_ref().map(|p| p.sargs.as_slice()).unwrap_or(&[]);
            let warn = |what: &str, id: &str| {
                crate::rtrace::diagnostics::warning(format!(
                    "{what} source \"{id}\" for mist \"{}\"",
                    o.name
                ))
            };
            let mut mask = 0u64;
            let mut mine: Vec<usize> = Vec::new();
            for id in names {
                let Some(sn) = (0..srcs.len())
                    .rev()
                    .find(|&i| source_matches(scene, srcs, i, id))
                else {
                    warn("unknown", id);
                    continue;
                };
                if mine.contains(&sn) {
                    warn("duplicate", id);
                    continue;
                }
                mine.push(sn);
                match self.slot_of(sn) {
                    Some(k) => mask |= 1 << k,
                    None => warn("more than 64 mist light sources: ignored", id),
                }
            }
            mask
        }))
    }

    /// The slot of source `sn`, given one if it has none yet.
    fn slot_of(&self, sn: usize) -> Option<usize> {
        let mut n = self.nslots.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(k) = (0..*n).find(|&k| self.slots[k].load(Ordering::Relaxed) == sn) {
            return Some(k);
        }
        if *n >= MAXSLOTS {
            return None;
        }
        self.slots[*n].store(sn, Ordering::Relaxed);
        *n += 1;
        Some(*n - 1)
    }

    /// The source in slot `k`.
    fn source(&self, k: usize) -> Option<usize> {
        let sn = self.slots.get(k)?.load(Ordering::Relaxed);
        (sn != usize::MAX).then_some(sn)
    }
}

impl Modifier for Mist {
    fn shade(&self, t: &mut Tracer, this: i32, r: &mut Ray) -> bool {
        let myslist = t.ren.scatter.list_of(t.scene(), &t.srcs, this);
        let mext = match self.ext {
            Some(e) => {
                let omod = modifier_of(t, this);
                t.raytexture(r, omod);
                e * r.pcol
            }
            None => Color::ZERO,
        };
        let Ok(mut p) = t.spawn(r, rtype::TRANS, None) else {
            return true;
        };
        p.dir = r.dir;
        if r.rod > 0.0 {
            p.cext += mext;
            if let Some(al) = self.albedo {
                p.albedo = al;
            }
            if let Some(g) = self.gecc {
                p.gecc = g;
            }
            p.slights |= myslist.unwrap_or(0);
        } else {
            if let Some(mine) = myslist {
                p.slights = r.slights & !mine;
                // m_mist.c: a ray leaving a mist it never entered (it started inside)
                // takes the mist on for its own length first
                if (r.slights & mine).count_ones() < mine.count_ones() {
                    r.cext += mext;
                    if let Some(al) = self.albedo {
                        r.albedo = al;
                    }
                    if let Some(g) = self.gecc {
                        r.gecc = g;
                    }
                    r.slights |= mine;
                }
            }
            let o = t.opts();
            p.cext = (r.cext - mext).max(Color::from_array(o.cextinction));
            if self.albedo.is_some() {
                p.albedo = Color::from_array(o.salbedo);
            }
            if self.gecc.is_some() {
                p.gecc = o.seccg;
            }
        }
        t.rayvalue(&mut p);
        r.rcol = p.rcol;
        r.mcol = p.mcol;
        r.rmt = r.rot + p.rmt;
        r.rxt = r.rot + p.rxt;
        true
    }
    fn is_transparent(&self) -> bool {
        true
    }
}

impl Tracer<'_> {
    /// Radiance srcscatter(): the light of the ray's mist sources scattered into it along
    /// its length, sampled at random positions (`-ms` apart, at most 16 per source),
    /// each seen by a shadow ray traced from there (a new ray, not a child: no clipping
    /// set, weight 1) and weighed by the Henyey-Greenstein phase function.
    pub(crate) fn srcscatter(&mut self, r: &mut Ray) {
        if r.rot >= FHUGE * 0.99 || r.gecc >= 1.0 - FTINY || r.slights == 0 {
            return;
        }
        let ssampdist = self.opts().ssampdist;
        let nsamps = if ssampdist <= FTINY {
            1
        } else {
            ((r.rot / ssampdist + 0.5) as i64).clamp(1, MAXSSAMP)
        };
        let ext = |x: f64| if x > 92.0 { 0.0 } else { (-x).exp() };
        // Radiance's list runs from the last source added; the bits from the highest
        let mut bits = r.slights;
        while bits != 0 {
            let k = 63 - bits.leading_zeros() as usize;
            bits &= !(1u64 << k);
            let Some(sn) = self.ren.scatter.source(k) else {
                continue;
            };
            if sn >= self.srcs.len() {
                continue;
            }
            for j in 0..nsamps {
                let t = r.rot * (j as f64 + self.rng.next_f64()) / nsamps as f64;
                let re = r.cext * t;
                let cvext = Color::new(ext(re.x), ext(re.y), ext(re.z));
                if intens(cvext) <= FTINY * FTINY {
                    break; // too far along for anything to come back
                }
                let org = r.org + r.dir * t;
                if source::srcskip(&self.srcs[sn], org) {
                    continue;
                }
                let mut sr = self.ren.primary_ray(org, r.dir, 0.0);
                sr.rtype = rtype::SHADOW;
                sr.crtype = rtype::SHADOW;
                let mut si = SrcIndex::single(sn as i32);
                if !self.next_source_ray(&mut sr, &mut si) || sr.rsrc != sn as i32 {
                    continue;
                }
                sr.cext = r.cext;
                sr.albedo = r.albedo;
                sr.gecc = r.gecc;
                sr.slights = r.slights;
                sr.clear();
                self.nrays += 1;
                self.rayvalue(&mut sr);
                if bright(sr.rcol) <= FTINY {
                    continue;
                }
                let mut d = if r.gecc <= FTINY {
                    1.0
                } else {
                    let g = r.gecc;
                    let c = 1.0 + g * g - 2.0 * g * r.dir.dot(sr.dir);
                    (1.0 - g * g) / (c * c.sqrt())
                };
                d *= si.dom * r.rot / (4.0 * PI * nsamps as f64);
                r.rcol += sr.rcol * d * r.cext * r.albedo * cvext;
            }
        }
    }
}
