//! The study itself: trace a view's primary rays once per scene variant, then for every
//! daylight step of the year compute gensky's sun and sky, re-shade the stored hits and
//! record the pixels brighter than the threshold — the seed paper's per-step rpict run,
//! without re-tracing the view or re-building the scene each step.

use crate::accumulate::GlareMaps;
use crate::schedule::{Schedule, TimeStep};
use gensky_rs::{Site, Sky, SkyParams, SkyType, SunPosition};
use glam::DVec3;
use rayon::prelude::*;
use rtrace_rs::annual::{self, SunSky, ViewRecords};
use rtrace_rs::options::RenderOptions;
use rtrace_rs::renderer::Renderer;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum StudyError {
    #[error("{0}")]
    Scene(String),
    #[error("view: {0}")]
    View(String),
    #[error("mask picture {file}: {what}")]
    Mask { file: String, what: String },
    #[error("checkpoint {file}: {what}")]
    Checkpoint { file: String, what: String },
    #[error("cannot write {file}: {what}")]
    Write { file: String, what: String },
    #[error("resolution {0} x {1} out of range (1..=8192)")]
    Resolution(usize, usize),
    #[error("-ab {0}: the annual study is -ab 0 only: its renderer re-shades stored hits with the sun, the sky and the constant -av, and computes no interreflection, so -ab above 0 would be -ab 0 under another name; render chosen moments with rpict -ab {0} (e.g. the steps of the temporal map) or give -av for the indirect light")]
    Ambient(i32),
    #[error("{width} x {height} pixels x {samples} samples need {need_mb} MB for the stored hits and the index, over the {limit_mb} MB limit (-maxmem MB to raise it, or a lower resolution)")]
    Memory {
        width: usize,
        height: usize,
        samples: usize,
        need_mb: u64,
        limit_mb: u64,
    },
}

/// The colours of gensky's usual companion glows (Radiance tutorial form; the scene file
/// fixtures/scenes-rpict/skyenv.rad): `skyfunc glow sky_glow 0 0 4 .9 .9 1.15 0` seen
/// upwards, `skyfunc glow ground_glow 0 0 4 1.4 .9 .6 0` downwards.
pub const SKY_GLOW: [f64; 3] = [0.9, 0.9, 1.15];
pub const GROUND_GLOW: [f64; 3] = [1.4, 0.9, 0.6];

/// Everything a study depends on except the scene.
#[derive(Clone)]
pub struct StudyConfig {
    pub view: rad_picture::View,
    pub width: usize,
    pub height: usize,
    /// gensky's site (-a -o -m).
    pub site: Site,
    pub schedule: Schedule,
    /// gensky's sky type; the paper's is the CIE clear sky with sun (`+s`).
    pub sky_type: SkyType,
    pub sun: bool,
    /// Luminance threshold, cd/m2 (the paper's 30,000).
    pub threshold: f64,
    /// Pixels that count (row-major from the top); None: all.
    pub mask: Option<Vec<bool>>,
    /// Count the sky and sun seen directly (pixels whose primary ray leaves the scene);
    /// false (the default): reflections only, the paper's measure.
    pub direct: bool,
    pub sky_glow: [f64; 3],
    pub ground_glow: [f64; 3],
    /// Renderer options (rpict's defaults; the study uses -ab 0 as the paper's tower view).
    pub render: RenderOptions,
    /// Weather-driven skies (gendaylit's Perez sky from a weather file) instead of
    /// gensky's; the daylight steps stay those of gensky's sun above the horizon.
    pub weather: Option<Arc<crate::weather::WeatherSky>>,
    /// Refuse a study whose traced view would take more than this (MB); a view whose
    /// stored hits would take more is run compact ([`Variant::compact`]) when that fits.
    pub max_memory_mb: u64,
    /// Keep no hits (trace a pixel again when a step shades it) even when they would fit
    /// (-compact).
    pub compact: bool,
}

impl StudyConfig {
    /// The paper's defaults for a view (already set up) at a resolution: 10-minute steps,
    /// CIE clear sky with sun, 30,000 cd/m2, rpict's rendering defaults.
    pub fn new(view: rad_picture::View, width: usize, height: usize) -> StudyConfig {
        StudyConfig {
            view,
            width,
            height,
            site: Site::default(),
            schedule: Schedule::TEN_MINUTES,
            sky_type: SkyType::Clear,
            sun: true,
            threshold: crate::DISABILITY_GLARE_THRESHOLD,
            mask: None,
            direct: false,
            sky_glow: SKY_GLOW,
            ground_glow: GROUND_GLOW,
            render: rtrace_rs::rpict::rpict_render_defaults(),
            weather: None,
            max_memory_mb: available_memory_mb(),
            compact: false,
        }
    }

    /// A text fingerprint of the settings that change the results (the checkpoint must
    /// belong to the same study to be resumed).
    pub fn fingerprint(&self, scenes: &[Vec<String>]) -> String {
        format!(
            "view={} res={}x{} site={:.9},{:.9},{:.9} step={} sky={} sun={} t={} mask={} direct={} scenes={:?}{}",
            self.view.to_options(),
            self.width,
            self.height,
            self.site.latitude,
            self.site.longitude,
            self.site.meridian,
            self.schedule.step_minutes(),
            self.sky_type.code(),
            self.sun,
            self.threshold,
            self.mask.as_ref().map_or(0, |m| m.iter().filter(|&&b| b).count()),
            self.direct,
            scenes,
            self.weather
                .as_ref()
                .map_or(String::new(), |w| format!(" weather={}", w.file))
        )
    }

    /// The renderer's sun and sky at a daylight step (None when gensky's sun is down, or
    /// with weather when the file has no data for the step): gensky's sky, or the weather
    /// file's gendaylit sky.
    /// With it, the bound of the sky's radiance (per channel) the fast path needs.
    pub fn step_sun_sky(&self, step: &TimeStep) -> Option<(SunSky, [f64; 3])> {
        let sky = self.sky_at(step)?;
        match &self.weather {
            None => Some((
                self.sun_sky(&sky),
                crate::fastpath::sky_radiance_bound(self, &sky),
            )),
            Some(w) => w.sun_sky(step).map(|(ss, _, bound)| (ss, bound)),
        }
    }

    /// gensky's sky at a step (None when the sun is below the horizon: no daylight step).
    pub fn sky_at(&self, step: &TimeStep) -> Option<Sky> {
        let params = SkyParams {
            sun_position: SunPosition::Time {
                month: step.month as i32,
                day: step.day as i32,
                hour: step.hour,
                solar_time: false,
            },
            site: self.site,
            sky_type: self.sky_type,
            sun: self.sun,
            ..SkyParams::default()
        };
        let sky = params.compute().ok()?;
        (sky.altitude > 0.0).then_some(sky)
    }

    /// The renderer's sun and sky for a gensky sky: the `solar` source (if any) and the
    /// sky/ground glows times `skybr`, as the gensky + skyenv scene gives them to rpict.
    pub fn sun_sky(&self, sky: &Sky) -> SunSky {
        let f = sky.sky_function();
        let (sg, gg) = (
            DVec3::from_array(self.sky_glow),
            DVec3::from_array(self.ground_glow),
        );
        let skyfn = Arc::new(move |d: DVec3| {
            // the sky glow source covers the upper hemisphere, the ground glow the lower
            let b = f.brightness(d);
            if d.z > 0.0 {
                sg * b
            } else {
                gg * b
            }
        });
        let (dir, rad, ang) = match sky.sun_source() {
            Some(s) => (s.direction, s.radiance, s.angle_degrees),
            // no sun (-s, overcast): a black sun below the horizon never lights anything
            None => (DVec3::NEG_Z, 0.0, 0.5),
        };
        SunSky {
            sun_dir: dir,
            sun_radiance: DVec3::splat(rad),
            sun_angle: ang,
            sky: Some(skyfn),
            ambient: None,
        }
    }
}

/// The pixels over threshold of one step, with their solid angles (sr), and the corneal
/// irradiance they cause (W/m2, eye facing them: sum of luminance x solid angle / 179).
#[derive(Debug, Clone, Default)]
pub struct StepGlare {
    pub pixels: Vec<(usize, f64)>,
    pub corneal_irradiance: f64,
    /// The luminance (cd/m2) of each pixel of `pixels`, in the same order.
    pub luminances: Vec<f64>,
}

impl StepGlare {
    /// Solid angle over threshold (sr).
    pub fn solid_angle(&self) -> f64 {
        // a fold from +0.0: an empty sum() is -0.0
        self.pixels.iter().fold(0.0, |a, p| a + p.1)
    }

    /// Largest luminance over threshold (cd/m2; 0 when no pixel is over).
    pub fn max_luminance(&self) -> f64 {
        self.luminances.iter().copied().fold(0.0, f64::max)
    }
}

/// What a run tells a caller besides the maps (the per-step files of the study file's
/// outputs): every daylight step's glare, the resumption point, each checkpoint.
pub trait StepSink {
    /// The run resumes at step index `next` (what the sink holds from later steps is void).
    fn resume(&mut self, next: usize) -> Result<(), StudyError>;
    /// One daylight step of one variant, in step order per variant.
    fn step(&mut self, variant: usize, step: &TimeStep, glare: &StepGlare);
    /// The run writes a checkpoint up to (not including) step index `next`: keep what
    /// was reported durable first.
    fn checkpoint(&mut self, next: usize) -> Result<(), StudyError>;
}

/// A sink that keeps nothing ([`Study::run`]).
pub struct NoSink;

impl StepSink for NoSink {
    fn resume(&mut self, _: usize) -> Result<(), StudyError> {
        Ok(())
    }
    fn step(&mut self, _: usize, _: &TimeStep, _: &StepGlare) {}
    fn checkpoint(&mut self, _: usize) -> Result<(), StudyError> {
        Ok(())
    }
}

/// One scene variant (the design, or a remediation option) with its traced view.
pub struct Variant {
    pub name: String,
    pub files: Vec<String>,
    /// The scene, shared by every view of a study of several views.
    pub renderer: Arc<Renderer>,
    pub records: ViewRecords,
    /// Pixels that count: inside the mask and (unless `direct`) seeing a surface.
    pub counted: Vec<bool>,
    /// Which pixels to shade at a step (the fast path's index).
    pub fast: crate::fastpath::FastIndex,
    /// Compact: `records` holds no hits and no solid angles (only the view's size); a
    /// pixel that a step shades is traced again from this view (the same ray and the same
    /// hit: tracing a primary ray is deterministic), its solid angle computed again, and
    /// only the hits of the pixels shaded at every step are kept.
    pub compact: Option<CompactHits>,
}

/// The view of a compact variant and the hits it keeps.
pub struct CompactHits {
    pub view: rad_picture::View,
    /// The pixels whose hits are kept (sorted), and their hits.
    kept_pixels: Vec<u32>,
    kept: Vec<annual::HitRecord>,
}

impl Variant {
    /// The records (sub-samples) of pixel `p`, into `out`.
    pub fn records_of(&self, p: usize, out: &mut Vec<annual::HitRecord>) {
        out.clear();
        let r = &self.records;
        match &self.compact {
            None => out.extend_from_slice(&r.records[p * r.samples..(p + 1) * r.samples]),
            Some(c) => match c.kept_pixels.binary_search(&(p as u32)) {
                Ok(i) => out.push(c.kept[i]),
                Err(_) => out.push(annual::trace_record(
                    &self.renderer,
                    &c.view,
                    r.width,
                    r.height,
                    1,
                    p % r.width,
                    p / r.width,
                    0,
                )),
            },
        }
    }

    /// The solid angle (sr) of pixel `p`.
    pub fn solid_angle(&self, p: usize) -> f64 {
        let r = &self.records;
        match &self.compact {
            None => r.solid_angle[p],
            Some(c) => {
                rad_picture::pixel_solid_angle(&c.view, r.width, r.height, p % r.width, p / r.width)
            }
        }
    }

    /// Shade pixel `p` with a prepared tracer (`buf` for its records).
    pub fn shade_pixel(
        &self,
        tr: &mut rtrace_rs::renderer::Tracer,
        p: usize,
        buf: &mut Vec<annual::HitRecord>,
    ) -> DVec3 {
        if self.compact.is_none() {
            return annual::shade_pixel(tr, &self.records, p);
        }
        self.records_of(p, buf);
        annual::shade_pixel_records(tr, buf, p)
    }

    /// Every pixel shaded for one sun and sky ([`annual::shade`]), mapped by `f` (rows
    /// from the top).
    pub fn shade_all_map<T: Send>(&self, ss: &SunSky, f: impl Fn(DVec3) -> T + Sync) -> Vec<T> {
        let w = self.records.width;
        let sun = annual::sun_sources(&self.renderer, ss);
        (0..self.records.height)
            .into_par_iter()
            .flat_map_iter(|row| {
                let mut t = self.renderer.tracer(row as u64 + 1);
                annual::apply_sun(&mut t, &sun, ss);
                let mut buf = Vec::new();
                (row * w..(row + 1) * w)
                    .map(|p| f(self.shade_pixel(&mut t, p, &mut buf)))
                    .collect::<Vec<T>>()
            })
            .collect()
    }

    /// Every pixel shaded for one sun and sky (rows from the top).
    pub fn shade_all(&self, ss: &SunSky) -> Vec<DVec3> {
        self.shade_all_map(ss, |c| c)
    }
}

/// The machine's available memory (MemAvailable of /proc/meminfo) in MB, 16 GB where it
/// cannot be read: the default limit of a study's traced view.
pub fn available_memory_mb() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find_map(|l| l.strip_prefix("MemAvailable:"))
                .and_then(|v| v.split_whitespace().next()?.parse::<u64>().ok())
        })
        .map_or(16 * 1024, |kb| kb / 1024)
}

/// Bytes a variant holds per pixel with `samples` records per pixel: the records, the
/// fast path's index entry, solid angle, mask, and the maps' per-pixel counts.
pub fn memory_per_pixel(samples: usize) -> u64 {
    let rec = std::mem::size_of::<annual::HitRecord>() as u64;
    samples as u64 * (rec + crate::fastpath::BYTES_PER_RECORD) + 8 + 1 + 4
}

/// [`memory_per_pixel`] of a compact variant: the index entry, mask, the maps.
pub fn memory_per_pixel_compact(samples: usize) -> u64 {
    samples as u64 * crate::fastpath::BYTES_PER_RECORD + 1 + 4
}

/// The bytes of the views' merged indexes (none for one view).
fn merged_bytes(views: usize, pixels: u64) -> u64 {
    if views > 1 {
        crate::fastpath::BYTES_PER_RECORD * pixels
    } else {
        0
    }
}

/// Load each variant's scene (with the annual sun) into a renderer of `config`'s options.
pub fn load_scenes(
    config: &StudyConfig,
    scenes: &[Vec<String>],
) -> Result<Vec<Arc<Renderer>>, StudyError> {
    scenes
        .iter()
        .map(|files| {
            let prims = rtrace_rs::scene_input::load_files(files)
                .map_err(|e| StudyError::Scene(e.to_string()))?;
            let scene =
                annual::scene_with_sun(&prims).map_err(|e| StudyError::Scene(e.to_string()))?;
            Ok(Arc::new(Renderer::new(scene, config.render.clone())))
        })
        .collect()
}

/// A study of one or more scene variants seen from the same view.
pub struct Study {
    pub config: StudyConfig,
    pub variants: Vec<Variant>,
}

/// How to run: progress bar, checkpointing.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub progress: bool,
    pub checkpoint: Option<PathBuf>,
    /// Write the checkpoint every this many daylight steps (0: 500).
    pub checkpoint_every: usize,
    pub resume: bool,
    /// Only the steps with index in this range (tests and benchmarks); None: the year.
    pub steps: Option<std::ops::Range<usize>>,
    /// Shade every pixel at every step (no skipping of pixels that cannot glare; for
    /// measuring what the skipping saves; the results are the same).
    pub shade_all: bool,
}

/// The outcome: one set of maps per variant, and the bookkeeping of the run.
pub struct StudyResult {
    pub maps: Vec<GlareMaps>,
    pub daylight_steps: usize,
    pub resumed_from: usize,
}

impl Study {
    /// Load and trace each variant (each a list of scene files, as rpict's oconv input).
    pub fn new(config: StudyConfig, scenes: &[Vec<String>]) -> Result<Study, StudyError> {
        Self::check(&config, scenes.len())?;
        let renderers = load_scenes(&config, scenes)?;
        Study::with_renderers(config, scenes, &renderers)
    }

    /// The checks made before anything is loaded: resolution, -ab, the memory the traced
    /// view would take (`variants` of them), the mask's size.
    pub fn check(config: &StudyConfig, variants: usize) -> Result<(), StudyError> {
        Self::storage(config, variants).map(|_| ())
    }

    /// [`Study::check`], and whether the hits are kept (false) or the view runs compact
    /// (true: -compact, or the stored hits would not fit in the memory limit and the
    /// compact index does).
    pub fn storage(config: &StudyConfig, variants: usize) -> Result<bool, StudyError> {
        Self::storage_views(config, variants, 1)
    }

    /// [`Study::storage`] of a study of `views` views of `variants` variants each: with
    /// more than one view, the run holds the views' indexes merged as well
    /// ([`FastIndex::merge`](crate::fastpath::FastIndex::merge)).
    pub fn storage_views(
        config: &StudyConfig,
        variants: usize,
        views: usize,
    ) -> Result<bool, StudyError> {
        let variants = variants.max(1) * views.max(1);
        let (w, h) = (config.width, config.height);
        if w == 0 || h == 0 || w > 8192 || h > 8192 {
            return Err(StudyError::Resolution(w, h));
        }
        if config.render.ambounce != 0 {
            return Err(StudyError::Ambient(config.render.ambounce));
        }
        // what the traced view and its index take per pixel, checked before allocating
        let pixels = (w * h) as u64 * variants.max(1) as u64;
        let limit = config.max_memory_mb.saturating_mul(1 << 20);
        let full = memory_per_pixel(1) * pixels;
        let compact = config.compact || full + merged_bytes(views, pixels) > limit;
        let need = merged_bytes(views, pixels)
            + if compact {
                memory_per_pixel_compact(1) * pixels
            } else {
                full
            };
        if need > limit {
            return Err(StudyError::Memory {
                width: w,
                height: h,
                samples: 1,
                need_mb: need.div_ceil(1 << 20),
                limit_mb: config.max_memory_mb,
            });
        }
        if let Some(m) = &config.mask {
            if m.len() != w * h {
                return Err(StudyError::Mask {
                    file: "(mask)".into(),
                    what: format!("{} pixels, the view has {}", m.len(), w * h),
                });
            }
        }
        Ok(compact)
    }

    /// Trace the view of `config` in scenes already loaded ([`load_scenes`], one renderer
    /// per variant): the views of a study of several views share the renderers.
    pub fn with_renderers(
        config: StudyConfig,
        scenes: &[Vec<String>],
        renderers: &[Arc<Renderer>],
    ) -> Result<Study, StudyError> {
        let compact = Self::storage(&config, scenes.len())?;
        let (w, h) = (config.width, config.height);
        let mut variants = Vec::new();
        for (i, (files, renderer)) in scenes.iter().zip(renderers).enumerate() {
            let renderer = Arc::clone(renderer);
            let in_mask = |p: usize| {
                config
                    .mask
                    .as_ref()
                    .is_none_or(|m| m.get(p).copied().unwrap_or(false))
            };
            // obj < u32::MAX - 1: the primary ray hit a surface of the scene
            let surface = |r: &annual::HitRecord| r.obj < u32::MAX - 1;
            let (records, counted, fast, compact) = if compact {
                let view = &config.view;
                let trace =
                    |p: usize| annual::trace_record(&renderer, view, w, h, 1, p % w, p / w, 0);
                let counted: Vec<bool> = (0..w * h)
                    .into_par_iter()
                    .map(|p| in_mask(p) && (config.direct || surface(&trace(p))))
                    .collect();
                let records_of = |p: usize, out: &mut Vec<annual::HitRecord>| {
                    out.clear();
                    out.push(trace(p));
                };
                let fast =
                    crate::fastpath::FastIndex::build_from(&renderer, w, h, &records_of, &counted);
                let kept_pixels = fast.always.clone();
                let kept = kept_pixels.par_iter().map(|&p| trace(p as usize)).collect();
                let records = ViewRecords {
                    width: w,
                    height: h,
                    samples: 1,
                    records: Vec::new(),
                    solid_angle: Vec::new(),
                };
                let c = CompactHits {
                    view: view.clone(),
                    kept_pixels,
                    kept,
                };
                (records, counted, fast, Some(c))
            } else {
                let records = annual::trace_view(&renderer, &config.view, w, h, 1);
                let counted = (0..w * h)
                    .map(|p| {
                        let rs = &records.records[p * records.samples..(p + 1) * records.samples];
                        in_mask(p) && (config.direct || rs.iter().any(surface))
                    })
                    .collect::<Vec<bool>>();
                let fast = crate::fastpath::FastIndex::build(&renderer, &records, &counted);
                (records, counted, fast, None)
            };
            variants.push(Variant {
                name: if i == 0 {
                    "design".into()
                } else {
                    format!("option {i}")
                },
                files: files.clone(),
                renderer,
                records,
                counted,
                fast,
                compact,
            });
        }
        Ok(Study { config, variants })
    }

    /// The shaded pixels of a variant at one step (None at night), and the solid angle
    /// over threshold of the unmasked pixels.
    pub fn shade_step(&self, variant: usize, step: &TimeStep) -> Option<(Vec<DVec3>, f64)> {
        let (ss, _) = self.config.step_sun_sky(step)?;
        let v = self.variants.get(variant)?;
        let rgb = v.shade_all(&ss);
        let sr = self.over_threshold(v, &rgb).map(|(_, s)| s).sum::<f64>();
        Some((rgb, sr))
    }

    /// The luminance (cd/m2) of every pixel of a variant at one step (None at night).
    pub fn luminance_step(&self, variant: usize, step: &TimeStep) -> Option<Vec<f64>> {
        let (ss, _) = self.config.step_sun_sky(step)?;
        let v = self.variants.get(variant)?;
        Some(v.shade_all_map(&ss, |c| {
            rad_picture::luminance([c.x as f32, c.y as f32, c.z as f32])
        }))
    }

    /// The counted pixels over threshold at one sun and sky, shading only the pixels that
    /// can reach the threshold (the study's fast path; [`Study::shade_step`] shades all).
    pub fn step_over(&self, v: &Variant, ss: &SunSky, sky: &Sky) -> StepGlare {
        self.step_over_bounded(
            v,
            ss,
            crate::fastpath::sky_radiance_bound(&self.config, sky),
        )
    }

    /// [`Study::step_over`] with the bound of the sky's radiance given (a weather step's
    /// Perez sky has its own, [`crate::weather::perez_radiance_bound`]).
    pub fn step_over_bounded(&self, v: &Variant, ss: &SunSky, skymax: [f64; 3]) -> StepGlare {
        // the sun's sources (and virtual sources) once for all pixels
        let sun = annual::sun_sources(&v.renderer, ss);
        self.step_over_sun(v, ss, skymax, &sun)
    }

    /// [`Study::step_over_bounded`] with the sun's sources made ([`annual::sun_sources`]
    /// of the variant's renderer): the views of a study share them at a step.
    pub fn step_over_sun(
        &self,
        v: &Variant,
        ss: &SunSky,
        skymax: [f64; 3],
        sun: &annual::SunSources,
    ) -> StepGlare {
        let t = self.config.threshold;
        if !v.fast.eligible || sun.sources().len() != 1 {
            return self.step_all(v, ss);
        }
        let cands = v.fast.candidates(ss, skymax, t);
        let mut over: Vec<(usize, f64, f64)> = cands
            .par_chunks(256)
            .flat_map_iter(|chunk| {
                let mut tr = v.renderer.tracer(1);
                annual::apply_sun(&mut tr, sun, ss);
                let mut out = Vec::new();
                let mut buf = Vec::new();
                for &p in chunk {
                    let p = p as usize;
                    let c = v.shade_pixel(&mut tr, p, &mut buf);
                    let l = rad_picture::luminance([c.x as f32, c.y as f32, c.z as f32]);
                    if l > t {
                        out.push((p, v.solid_angle(p), l));
                    }
                }
                out
            })
            .collect();
        over.sort_unstable_by_key(|&(p, _, _)| p);
        StepGlare {
            corneal_irradiance: over.iter().map(|&(_, o, l)| o * l).sum::<f64>()
                / rad_picture::WHITE_EFFICACY,
            pixels: over.iter().map(|&(p, o, _)| (p, o)).collect(),
            luminances: over.iter().map(|&(_, _, l)| l).collect(),
        }
    }

    /// [`Study::step_over`] shading every pixel of the view.
    pub fn step_all(&self, v: &Variant, ss: &SunSky) -> StepGlare {
        let rgb = v.shade_all(ss);
        let pixels: Vec<(usize, f64)> = self.over_threshold(v, &rgb).collect();
        let luminances: Vec<f64> = pixels
            .iter()
            .map(|&(p, _)| {
                let c = rgb[p];
                rad_picture::luminance([c.x as f32, c.y as f32, c.z as f32])
            })
            .collect();
        let corneal = pixels
            .iter()
            .zip(&luminances)
            .map(|(&(_, o), &l)| o * l)
            .sum::<f64>()
            / rad_picture::WHITE_EFFICACY;
        StepGlare {
            pixels,
            corneal_irradiance: corneal,
            luminances,
        }
    }

    /// The counted pixels over threshold with their solid angles.
    pub fn over_threshold<'a>(
        &'a self,
        v: &'a Variant,
        rgb: &'a [DVec3],
    ) -> impl Iterator<Item = (usize, f64)> + 'a {
        let t = self.config.threshold;
        rgb.iter().enumerate().filter_map(move |(i, c)| {
            let keep = v.counted.get(i).copied().unwrap_or(false);
            let l = rad_picture::luminance([c.x as f32, c.y as f32, c.z as f32]);
            (keep && l > t).then(|| (i, v.solid_angle(i)))
        })
    }

    /// Run the year (or `opts.steps`): every daylight step shaded for every variant.
    pub fn run(&self, opts: &RunOptions) -> Result<StudyResult, StudyError> {
        self.run_with(opts, &mut NoSink)
    }

    /// [`Study::run`], telling `sink` every daylight step's glare.
    pub fn run_with(
        &self,
        opts: &RunOptions,
        sink: &mut dyn StepSink,
    ) -> Result<StudyResult, StudyError> {
        let mut runs = [ViewRun {
            study: self,
            checkpoint: opts.checkpoint.clone(),
            sink,
        }];
        let mut res = run_views(&mut runs, opts)?;
        Ok(res.remove(0))
    }
}

/// One view of a run of several ([`run_views`]): its study, its checkpoint file, and
/// what hears its steps.
pub struct ViewRun<'a> {
    pub study: &'a Study,
    pub checkpoint: Option<PathBuf>,
    pub sink: &'a mut dyn StepSink,
}

/// Run the year (or `opts.steps`) for several views of the same study (the same site,
/// sky, schedule, threshold and scenes; each view's study made by
/// [`Study::with_renderers`] from the same renderers): each daylight step's sun and sky
/// (gensky, the sky's bound) and the sun's light sources of each variant are made once
/// for all the views. `opts.checkpoint` is not used: each view has its own
/// ([`ViewRun::checkpoint`]), and with `opts.resume` each view resumes from its own.
pub fn run_views(runs: &mut [ViewRun], opts: &RunOptions) -> Result<Vec<StudyResult>, StudyError> {
    let Some(first) = runs.first() else {
        return Ok(Vec::new());
    };
    let base = first.study;
    let sched = base.config.schedule;
    let range = opts.steps.clone().unwrap_or(0..sched.len());
    let scenes: Vec<Vec<String>> = base.variants.iter().map(|v| v.files.clone()).collect();
    let fps: Vec<String> = runs
        .iter()
        .map(|r| r.study.config.fingerprint(&scenes))
        .collect();
    let mut maps: Vec<Vec<GlareMaps>> = runs
        .iter()
        .map(|r| {
            r.study
                .variants
                .iter()
                .map(|_| GlareMaps::new(&sched, r.study.config.width, r.study.config.height))
                .collect()
        })
        .collect();
    // where each view starts: the range's start, or its checkpoint's next step
    let mut starts = vec![range.start; runs.len()];
    if opts.resume {
        for (i, r) in runs.iter_mut().enumerate() {
            let Some(cp) = &r.checkpoint else { continue };
            if !cp.exists() {
                continue;
            }
            let (n, m) = crate::checkpoint::read(cp, &fps[i], &sched, &r.study.config)?;
            if m.len() == maps[i].len() {
                starts[i] = n.max(range.start);
                maps[i] = m;
                r.sink.resume(starts[i])?;
            }
        }
    }
    let next0 = starts.iter().copied().min().unwrap_or(range.start);
    // the daylight steps still to do (cheap: gensky arithmetic)
    let todo: Vec<TimeStep> = (next0..range.end).filter_map(|i| sched.step(i)).collect();
    let bar = progress_bar(opts.progress, todo.len() as u64);
    let every = if opts.checkpoint_every == 0 {
        500
    } else {
        opts.checkpoint_every
    };
    let mut daylight = vec![0usize; runs.len()];
    let mut since = 0usize;
    let mut next = next0;
    let studies: Vec<&Study> = runs.iter().map(|r| r.study).collect();
    let shared = SharedIndexes::new(&studies);
    // Steps in batches: within a batch, steps run in parallel (each shading in
    // parallel over rows as well; rayon balances the two levels on both cores).
    let batch = 64usize;
    for chunk in todo.chunks(batch) {
        type PerView = Vec<Option<Vec<StepGlare>>>;
        let results: Vec<(TimeStep, PerView)> = chunk
            .par_iter()
            .filter_map(|step| {
                // one sky and one set of sun sources per variant for all the views
                let (ss, skymax) = base.config.step_sun_sky(step)?;
                let suns: Vec<annual::SunSources> = base
                    .variants
                    .iter()
                    .map(|v| annual::sun_sources(&v.renderer, &ss))
                    .collect();
                let need: Vec<bool> = starts.iter().map(|&start| step.index >= start).collect();
                // per variant, the glare of every view that needs the step: the views that
                // share the variant's renderer at once (one query of the shared index, one
                // parallel pass over all their candidates), the others each alone
                let per_variant: Vec<Vec<Option<StepGlare>>> = (0..base.variants.len())
                    .map(|k| match shared.of(k) {
                        Some(index) if !opts.shade_all => {
                            shared.step_over(&studies, k, index, &need, &ss, skymax, &suns[k])
                        }
                        _ => studies
                            .iter()
                            .zip(&need)
                            .map(|(study, &n)| {
                                n.then(|| {
                                    let v = &study.variants[k];
                                    if opts.shade_all {
                                        study.step_all(v, &ss)
                                    } else if Arc::ptr_eq(&v.renderer, &base.variants[k].renderer) {
                                        study.step_over_sun(v, &ss, skymax, &suns[k])
                                    } else {
                                        study.step_over_bounded(v, &ss, skymax)
                                    }
                                })
                            })
                            .collect(),
                    })
                    .collect();
                let per_view = need
                    .iter()
                    .enumerate()
                    .map(|(i, &n)| {
                        n.then(|| {
                            per_variant
                                .iter()
                                .map(|g| g[i].clone().unwrap_or_default())
                                .collect()
                        })
                    })
                    .collect();
                Some((*step, per_view))
            })
            .collect();
        for (step, per_view) in results {
            since += 1;
            for (i, per_variant) in per_view.into_iter().enumerate() {
                let Some(per_variant) = per_variant else {
                    continue;
                };
                daylight[i] += 1;
                for (k, (m, over)) in maps[i].iter_mut().zip(per_variant).enumerate() {
                    runs[i].sink.step(k, &step, &over);
                    m.mark_daylight(&step);
                    let sr: f64 = over.pixels.iter().map(|p| p.1).sum();
                    m.record_hazard(&step, sr, over.corneal_irradiance);
                    m.record(&step, over.pixels);
                }
            }
        }
        if let Some(last) = chunk.last() {
            next = last.index + 1;
        }
        bar.inc(chunk.len() as u64);
        if since >= every {
            since = 0;
            write_checkpoints(runs, &fps, next, &maps)?;
        }
    }
    bar.finish_and_clear();
    write_checkpoints(runs, &fps, next, &maps)?;
    Ok(maps
        .into_iter()
        .zip(daylight)
        .zip(starts)
        .map(|((maps, daylight_steps), resumed_from)| StudyResult {
            maps,
            daylight_steps,
            resumed_from,
        })
        .collect())
}

/// The fast-path indexes of a study's views merged, one per scene variant, where every
/// view shares the variant's renderer ([`FastIndex::merge`]): view `i`'s pixel `p` is
/// `bases[i] + p`. With one view, its own index.
struct SharedIndexes<'a> {
    bases: Vec<usize>,
    /// Per variant: the merged index (None: the views run one by one).
    merged: Vec<Option<IndexOf<'a>>>,
}

/// The index a step's query uses: the one view's own, or the views' merged.
enum IndexOf<'a> {
    Own(&'a crate::fastpath::FastIndex),
    Merged(Box<crate::fastpath::FastIndex>),
}

impl<'a> SharedIndexes<'a> {
    fn new(studies: &[&'a Study]) -> SharedIndexes<'a> {
        let mut bases = Vec::with_capacity(studies.len());
        let mut n = 0usize;
        for s in studies {
            bases.push(n);
            n += s.config.width * s.config.height;
        }
        let Some(first) = studies.first() else {
            return SharedIndexes {
                bases,
                merged: Vec::new(),
            };
        };
        let merged = (0..first.variants.len())
            .map(|k| {
                let ren = &first.variants[k].renderer;
                let same = studies.iter().all(|s| {
                    s.variants
                        .get(k)
                        .is_some_and(|v| Arc::ptr_eq(&v.renderer, ren) && v.fast.eligible)
                });
                if !same {
                    return None;
                }
                if studies.len() == 1 {
                    return Some(IndexOf::Own(&first.variants[k].fast));
                }
                let parts: Vec<&crate::fastpath::FastIndex> =
                    studies.iter().map(|s| &s.variants[k].fast).collect();
                crate::fastpath::FastIndex::merge(&parts, &bases)
                    .map(|m| IndexOf::Merged(Box::new(m)))
            })
            .collect();
        SharedIndexes { bases, merged }
    }

    fn of(&self, variant: usize) -> Option<&crate::fastpath::FastIndex> {
        match self.merged.get(variant)?.as_ref()? {
            IndexOf::Own(i) => Some(i),
            IndexOf::Merged(i) => Some(i),
        }
    }

    /// [`Study::step_over_sun`] of variant `k` for every view that `need`s the step, all
    /// at once: the candidates of all the views from one query, shaded in one parallel
    /// pass (each with its own view's records and solid angles, the same tracer set-up),
    /// then each view's pixels over its threshold in pixel order.
    #[allow(clippy::too_many_arguments)]
    fn step_over(
        &self,
        studies: &[&Study],
        k: usize,
        index: &crate::fastpath::FastIndex,
        need: &[bool],
        ss: &SunSky,
        skymax: [f64; 3],
        sun: &annual::SunSources,
    ) -> Vec<Option<StepGlare>> {
        if sun.sources().len() != 1 {
            return studies
                .iter()
                .zip(need)
                .map(|(s, &n)| n.then(|| s.step_all(&s.variants[k], ss)))
                .collect();
        }
        let threshold = |i: usize| studies[i].config.threshold;
        let lowest = (0..studies.len())
            .map(threshold)
            .fold(f64::INFINITY, f64::min);
        let view_of = |g: u32| self.bases.partition_point(|&b| b <= g as usize) - 1;
        let mut cands = index.candidates(ss, skymax, lowest);
        if need.iter().any(|&n| !n) {
            cands.retain(|&g| need[view_of(g)]);
        }
        let renderer = &studies[0].variants[k].renderer;
        let mut over: Vec<(u32, f64, f64)> = cands
            .par_chunks(256)
            .flat_map_iter(|chunk| {
                let mut tr = renderer.tracer(1);
                annual::apply_sun(&mut tr, sun, ss);
                let mut out = Vec::new();
                let mut buf = Vec::new();
                for &g in chunk {
                    let i = view_of(g);
                    let p = g as usize - self.bases[i];
                    let v = &studies[i].variants[k];
                    let c = v.shade_pixel(&mut tr, p, &mut buf);
                    let l = rad_picture::luminance([c.x as f32, c.y as f32, c.z as f32]);
                    if l > threshold(i) {
                        out.push((g, v.solid_angle(p), l));
                    }
                }
                out
            })
            .collect();
        over.sort_unstable_by_key(|&(g, _, _)| g);
        let mut per_view: Vec<Option<StepGlare>> =
            need.iter().map(|&n| n.then(StepGlare::default)).collect();
        for (g, o, l) in over {
            let i = view_of(g);
            if let Some(glare) = per_view[i].as_mut() {
                glare.pixels.push((g as usize - self.bases[i], o));
                glare.luminances.push(l);
            }
        }
        for glare in per_view.iter_mut().flatten() {
            glare.corneal_irradiance = glare
                .pixels
                .iter()
                .zip(&glare.luminances)
                .map(|(&(_, o), &l)| o * l)
                .sum::<f64>()
                / rad_picture::WHITE_EFFICACY;
        }
        per_view
    }
}

/// Each view's checkpoint up to (not including) step index `next`, its sink told first.
fn write_checkpoints(
    runs: &mut [ViewRun],
    fps: &[String],
    next: usize,
    maps: &[Vec<GlareMaps>],
) -> Result<(), StudyError> {
    for (i, r) in runs.iter_mut().enumerate() {
        if let Some(cp) = &r.checkpoint {
            r.sink.checkpoint(next)?;
            crate::checkpoint::write(cp, &fps[i], next, &maps[i])?;
        }
    }
    Ok(())
}

fn progress_bar(show: bool, len: u64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !show || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{prefix}[{elapsed_precise}] {bar:40} {pos}/{len} steps (eta {eta})",
    ) {
        bar.set_style(style);
    }
    bar.set_prefix("annual-glare ");
    bar
}

/// Read a mask picture: pixels with a non-zero value count (it must match the study's
/// resolution).
pub fn read_mask(path: &Path, width: usize, height: usize) -> Result<Vec<bool>, StudyError> {
    let file = path.display().to_string();
    let pic = rad_picture::Picture::read(path).map_err(|e| StudyError::Mask {
        file: file.clone(),
        what: e.to_string(),
    })?;
    if pic.width != width || pic.height != height {
        return Err(StudyError::Mask {
            file,
            what: format!(
                "is {} x {}, the study is {width} x {height}",
                pic.width, pic.height
            ),
        });
    }
    let mut m = Vec::with_capacity(width * height);
    for y in 0..height {
        for x in 0..width {
            let c = pic.get(x, y);
            m.push(c[0] > 0.0 || c[1] > 0.0 || c[2] > 0.0);
        }
    }
    Ok(m)
}
