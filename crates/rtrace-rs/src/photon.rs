//! Photon maps in the renderer (`-ap`): the ambient hook that takes the indirect
//! irradiance from the global map and adds caustics at the first diffuse hit (6.0a's
//! pmapamb.c in multambient), and the rules by which photon maps change tracing
//! (raytrace.c's rayorigin, source.c's badcomponent and markvirtuals, the materials'
//! ambRayInPmap).

use crate::ray::{rtype, Color, Ray};
use crate::renderer::{AmbientCalc, Tracer};
use glam::DVec3;
use rad_pmap::{Lookup, PhotonMaps, PmapType};
use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// What the loaded photon maps change in tracing; all off without photon maps.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PhotonRules {
    /// 6.0a's photonMapping: a global, precomputed, caustic or contribution map.
    pub mapping: bool,
    /// A caustic map (causticPhotonMapping).
    pub caustic: bool,
    pub global: bool,
    pub contrib: bool,
    /// `-ab` as given (negative: the photon map is looked up at the first hit).
    pub ambounce: i32,
}

impl PhotonRules {
    /// The rules of `maps` at `-ab ambounce`.
    pub fn of(maps: &PhotonMaps, ambounce: i32) -> PhotonRules {
        PhotonRules {
            mapping: maps.photon_mapping(),
            caustic: maps.get(PmapType::Caustic).is_some(),
            global: maps.get(PmapType::Global).is_some(),
            contrib: maps.get(PmapType::Contrib).is_some(),
            ambounce,
        }
    }

    /// raytrace.c rayorigin: below an ambient ray, no ray but a transmission is traced
    /// (and none at all with a caustic map), the photons having carried those paths.
    /// Shadow rays are not concerned.
    #[inline]
    pub fn refuses_child(&self, parent: &Ray, child: &Ray) -> bool {
        self.mapping
            && parent.crtype & rtype::AMBIENT != 0
            && child.crtype & rtype::SHADOW == 0
            && (self.caustic || child.rtype != rtype::TRANS)
    }

    /// pmapmat.h ambRayInPmap: an ambient ray's descendant past its first bounce, whose
    /// specular part the photons hold.
    #[inline]
    pub fn amb_ray_in_pmap(&self, r: &Ray) -> bool {
        r.crtype & rtype::AMBIENT != 0 && self.mapping && (self.ambounce < 0 || r.rlvl > 1)
    }

    /// pmapmat.h srcRayInPmap: a shadow or ambient ray that passed through glass does not
    /// count a light source when caustic photons (or a global map looked up directly)
    /// carry that light.
    #[inline]
    pub fn src_ray_in_pmap(&self, r: &Ray) -> bool {
        ((self.global && self.ambounce < 0) || self.caustic || self.contrib)
            && r.crtype & (rtype::AMBIENT | rtype::SHADOW) != 0
            && r.rtype & (rtype::TRANS | rtype::REFRACTED) != 0
    }
}

/// The ambient calculation with photon maps: 6.0a's ambPmap and ambPmapCaustic around the
/// ambient calculation they complete.
pub struct PhotonAmbient {
    pub maps: Arc<PhotonMaps>,
    pub inner: Box<dyn AmbientCalc>,
    ambounce: i32,
    /// Tells this rendering's per-thread lookup state from another's.
    serial: u64,
}

static SERIAL: AtomicU64 = AtomicU64::new(1);

/// One thread's lookup state: per photon map slot, made on first use.
struct ThreadLookups {
    serial: u64,
    slots: [Option<Lookup>; 6],
}

thread_local! {
    static LOOKUPS: RefCell<ThreadLookups> = const {
        RefCell::new(ThreadLookups { serial: 0, slots: [None, None, None, None, None, None] })
    };
}

impl PhotonAmbient {
    pub fn new(maps: Arc<PhotonMaps>, inner: Box<dyn AmbientCalc>, ambounce: i32) -> Self {
        PhotonAmbient {
            maps,
            inner,
            ambounce,
            serial: SERIAL.fetch_add(1, Ordering::Relaxed),
        }
    }

    /// The irradiance over pi from map `kind` at the hit of `r` (zero on a light
    /// source, as 6.0a's photonDensity).
    fn irradiance(&self, t: &mut Tracer, kind: PmapType, r: &Ray, caustic: bool) -> Color {
        let Some((map, params)) = self.maps.get(kind) else {
            return Color::ZERO;
        };
        let scene = t.scene();
        let m = scene.material_of(r.ro);
        if scene
            .modifier(m)
            .is_some_and(|md| md.light_info().is_some())
        {
            return Color::ZERO;
        }
        let pos = r.rop.to_array();
        let norm = Some(r.ron.to_array());
        let rng = &mut t.rng;
        let mut rand = || rng.next_f64();
        let e = LOOKUPS.with(|cell| {
            let mut l = cell.borrow_mut();
            if l.serial != self.serial {
                *l = ThreadLookups {
                    serial: self.serial,
                    slots: Default::default(),
                };
            }
            let slot = l.slots[kind.index()].get_or_insert_with(|| Lookup::new(map, params));
            if kind == PmapType::PreComp {
                slot.precomputed(map, pos, norm, &mut rand)
            } else {
                slot.density(map, pos, norm, caustic, &mut rand)
            }
        });
        DVec3::new(e[0] as f64, e[1] as f64, e[2] as f64)
    }
}

/// Single-precision product, as 6.0a's COLOR multiplies.
fn mult_f32(a: Color, b: Color) -> Color {
    let m = |x: f64, y: f64| ((x as f32) * (y as f32)) as f64;
    DVec3::new(m(a.x, b.x), m(a.y, b.y), m(a.z, b.z))
}

impl AmbientCalc for PhotonAmbient {
    fn mult_ambient(&self, t: &mut Tracer, aval: &mut Color, r: &Ray, nrm: DVec3) {
        // 6.0a's static rdepth is nonzero exactly below an ambient ray
        let in_ambient = r.crtype & rtype::AMBIENT != 0;
        let indirect = [PmapType::Contrib, PmapType::PreComp, PmapType::Global]
            .into_iter()
            .find(|&k| self.maps.get(k).is_some());
        if let Some(kind) = indirect {
            if in_ambient || self.ambounce < 0 {
                let e = self.irradiance(t, kind, r, false);
                *aval = mult_f32(*aval, e);
                return;
            }
        }
        let caustic_kind = [PmapType::Contrib, PmapType::Caustic]
            .into_iter()
            .find(|&k| self.maps.get(k).is_some());
        let caustic = match caustic_kind {
            Some(kind) if !in_ambient || indirect.is_none() => {
                mult_f32(*aval, self.irradiance(t, kind, r, true))
            }
            _ => Color::ZERO,
        };
        self.inner.mult_ambient(t, aval, r, nrm);
        *aval += caustic;
    }

    fn keeps_path_state(&self) -> bool {
        self.inner.keeps_path_state()
    }
}

/// Load the photon maps of `specs` for a rendering of `octree` (6.0a's loadPmaps:
/// warnings through `warn`), or None without `-ap`.
pub fn load_maps(
    opts: &crate::options::RenderOptions,
    octree: Option<&str>,
    warn: &mut dyn FnMut(String),
) -> Result<Option<Arc<PhotonMaps>>, rad_pmap::LoadError> {
    if opts.pmaps.is_empty() {
        return Ok(None);
    }
    let maps = PhotonMaps::load(&opts.pmaps, opts.pmap_maxdist as f32, octree, warn)?;
    Ok(Some(Arc::new(maps)))
}

/// Whether the scene argument names a Radiance octree (its header's format), the file
/// whose age 6.0a compares the photon maps' with; scene files and commands given instead
/// (an extension of ours) are not compared.
pub fn is_octree(name: &str) -> bool {
    use std::io::Read;
    if name.contains('\u{1}') || name.starts_with('!') {
        return false;
    }
    let mut head = [0u8; 4096];
    let n = std::fs::File::open(name)
        .and_then(|mut f| f.read(&mut head))
        .unwrap_or(0);
    head[..n]
        .windows(23)
        .any(|w| w == b"FORMAT=Radiance_octree\n")
}
