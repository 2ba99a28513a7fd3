//! Radiance's photon maps, as 6.0a's rtrace and rpict use them (`-ap file [bwidth]`):
//! the files mkpmap writes (the kd-tree format, version `3.1k`) read into flat arrays
//! ([`file`]), k-nearest photon lookups in the stored kd-tree and the density estimates of
//! global, caustic, contribution and precomputed maps ([`lookup`]), and the loading policy
//! of 6.0a's loadPmaps (one map per type, stale maps, bandwidth clamping: [`PhotonMaps`]).
//!
//! The renderer owns one [`PhotonMaps`]; each thread keeps one [`lookup::Lookup`] per
//! map and asks it for the irradiance at a hit:
//!
//! ```no_run
//! use rad_pmap::{PhotonMaps, PmapSpec, PmapType};
//! let specs = [PmapSpec { file: "scene.gpm".into(), bandwidth: 50, max_bandwidth: None }];
//! let maps = PhotonMaps::load(&specs, 0.0, Some("scene.oct"), &mut |w| eprintln!("{w}")).unwrap();
//! let (map, params) = maps.get(PmapType::Global).unwrap();
//! let mut lookup = rad_pmap::lookup::Lookup::new(map, params);
//! let mut rng = || 0.5;
//! let irrad = lookup.density(map, [1.0, 1.0, 0.0], Some([0.0, 0.0, 1.0]), false, &mut rng);
//! # let _ = irrad;
//! ```

pub mod file;
pub mod lookup;

pub use file::{load, parse, PhotonMap, PmapError, PmapType};
pub use lookup::{Lookup, LookupParams};

/// One `-ap` option: the file, the bandwidth, and the upper bandwidth of 6.0a's bias
/// compensation (`-ap file min max`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PmapSpec {
    pub file: String,
    pub bandwidth: u32,
    pub max_bandwidth: Option<u32>,
}

/// 6.0a's default bandwidth (pmapparm.c defaultGather), taken when `-ap` has none.
pub const DEFAULT_BANDWIDTH: u32 = 40;

/// The photon maps of a rendering, one slot per type (a later map of a type replaces an
/// earlier one, as 6.0a does).
#[derive(Debug, Default)]
pub struct PhotonMaps {
    maps: [Option<(PhotonMap, LookupParams)>; 6],
}

impl PhotonMaps {
    /// Load the maps of `specs` in order with 6.0a's checks: a map older than the
    /// `octree` is refused as stale; a second map of a type replaces the first (warned);
    /// a bandwidth above the photon count is clamped to one less (warned); a precomputed
    /// map's bandwidth is 1 (warned). Refused with a message: volume and direct maps
    /// (their rendering paths are not implemented) and bias compensation.
    pub fn load(
        specs: &[PmapSpec],
        max_dist_fix: f32,
        octree: Option<&str>,
        warn: &mut dyn FnMut(String),
    ) -> Result<PhotonMaps, LoadError> {
        let mut maps = PhotonMaps::default();
        for spec in specs {
            if let Some(oct) = octree {
                if is_older(&spec.file, oct) {
                    return Err(LoadError::Stale(spec.file.clone()));
                }
            }
            let map = load(&spec.file).map_err(LoadError::File)?;
            let kind = map.kind;
            if matches!(kind, PmapType::Volume | PmapType::Direct) {
                return Err(LoadError::Unsupported(format!(
                    "{}: {} photon maps are not supported by this rtrace/rpict",
                    spec.file,
                    kind.name()
                )));
            }
            if maps.maps[kind.index()].is_some() {
                warn(format!(
                    "multiple {} photon maps, dropping previous",
                    kind.name()
                ));
            }
            let mut bandwidth = spec.bandwidth;
            let mut max_bw = spec.max_bandwidth.unwrap_or(bandwidth);
            if kind == PmapType::PreComp && (bandwidth > 1 || max_bw > 1) {
                warn("ignoring bandwidth for precomp photon map".into());
                bandwidth = 1;
                max_bw = 1;
            }
            if max_bw as usize > map.num_photons() {
                warn(format!(
                    "clamping density estimate bandwidth to {}",
                    map.num_photons()
                ));
                bandwidth = (map.num_photons() - 1) as u32;
                max_bw = bandwidth;
            }
            if max_bw > bandwidth {
                return Err(LoadError::Unsupported(format!(
                    "{}: bias compensation (-ap file {} {}) is not supported by this rtrace/rpict",
                    spec.file, bandwidth, max_bw
                )));
            }
            let params = LookupParams {
                bandwidth,
                max_dist_fix,
            };
            maps.maps[kind.index()] = Some((map, params));
        }
        Ok(maps)
    }

    /// The map of a type and its lookup parameters.
    pub fn get(&self, kind: PmapType) -> Option<(&PhotonMap, LookupParams)> {
        self.maps[kind.index()].as_ref().map(|(m, p)| (m, *p))
    }

    /// Whether any map is loaded.
    pub fn is_empty(&self) -> bool {
        self.maps.iter().all(Option::is_none)
    }

    /// 6.0a's `photonMapping`: a global, precomputed, caustic or contribution map.
    pub fn photon_mapping(&self) -> bool {
        [
            PmapType::Global,
            PmapType::PreComp,
            PmapType::Caustic,
            PmapType::Contrib,
        ]
        .iter()
        .any(|&t| self.get(t).is_some())
    }

    /// The map 6.0a's ambPmap uses for indirect irradiance: contribution over
    /// precomputed over global.
    pub fn indirect(&self) -> Option<(&PhotonMap, LookupParams)> {
        self.get(PmapType::Contrib)
            .or_else(|| self.get(PmapType::PreComp))
            .or_else(|| self.get(PmapType::Global))
    }

    /// The map 6.0a's ambPmapCaustic uses: contribution over caustic.
    pub fn caustic(&self) -> Option<(&PhotonMap, LookupParams)> {
        self.get(PmapType::Contrib)
            .or_else(|| self.get(PmapType::Caustic))
    }
}

/// Whether `file`'s modification time is before `octree`'s (6.0a compares whole seconds,
/// st_mtime); false if either cannot be read.
fn is_older(file: &str, octree: &str) -> bool {
    let secs = |p: &str| {
        std::fs::metadata(p)
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
            .map(|d| d.as_secs())
    };
    matches!((secs(file), secs(octree)), (Some(f), Some(o)) if o > f)
}

/// Why the photon maps of a rendering could not be loaded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LoadError {
    File(PmapError),
    /// 6.0a: "photon map in file X may be stale" (the octree is newer).
    Stale(String),
    Unsupported(String),
}

impl LoadError {
    /// Whether 6.0a reports it as a system error (exit status 2).
    pub fn is_system(&self) -> bool {
        matches!(self, LoadError::File(e) if e.is_system())
    }
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::File(e) => e.fmt(f),
            LoadError::Stale(file) => write!(f, "photon map in file {file} may be stale"),
            LoadError::Unsupported(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for LoadError {}
