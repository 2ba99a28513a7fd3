//! The renderer: scenes to an obvhs BVH, Radiance's materials and light sources, and the
//! `rtrace` and `oconv` programs (`rpict` and the ambient cache live beside it).
//!
//! # Public API for the other renderer programs
//!
//! * [`options::RenderOptions`]: every `-a* -d* -s* -l* -m* -bv -i -u` option, parsed once
//!   with [`options::RenderOptions::parse_option`] (Radiance getrenderopt), shared by rtrace
//!   and rpict.
//! * [`scene::Scene::build`] turns primitives ([`scene_input::load_scene_arg`] reads .rad
//!   files, our frozen scene files and reference-oconv octree headers) into the BVH scene.
//! * [`renderer::Renderer`] holds the scene, options and the ambient hook
//!   ([`renderer::AmbientCalc`]; [`renderer::ConstantAmbient`] is Radiance's `-ab 0`:
//!   the material's diffuse coefficient times `-av`). [`renderer::Renderer::tracer`] makes
//!   one thread's [`renderer::Tracer`] (random numbers, scratch buffers; no allocation per
//!   ray), and [`renderer::Tracer::trace_primary`] traces one ray to a colour.
//!
//! ```no_run
//! use rtrace_rs::{options::RenderOptions, renderer::Renderer, scene::Scene, scene_input};
//! let (prims, _header) = scene_input::load_scene_arg("scene.rad").unwrap();
//! let ren = Renderer::new(Scene::build(&prims).unwrap(), RenderOptions::default());
//! let mut tracer = ren.tracer(1);
//! let mut ray = ren.primary_ray(glam::DVec3::new(0., 0., 1.), glam::DVec3::NEG_Z, 0.0);
//! let rgb = tracer.trace_primary(&mut ray);
//! # let _ = rgb;
//! ```
//!
//! Materials are values behind one narrow trait, [`material::Modifier`]; the integrator
//! ([`renderer::Tracer`]) owns the recursion.

#![allow(clippy::result_large_err, clippy::needless_range_loop)]

pub mod alloc_tuning;
pub mod ambient;
pub mod annual;
pub mod brdf;
pub mod bsdf_mat;
pub mod bvh_cache;
pub mod datafile;
pub mod datapatterns;
pub mod dispersion;
pub mod geometry;
pub mod instance;
pub mod material;
pub mod mist;
pub mod oconv;
pub mod oconv_tree;
pub mod octree_file;
pub mod options;
pub mod patterns;
pub mod photon;
pub mod prism;
pub mod ray;
pub mod renderer;
pub mod rpict;
pub mod rtm;
pub mod rtrace;
pub mod scene;
pub mod scene_input;
pub mod shadow_cache;
pub mod source;
pub mod srcdraw;
pub mod text;
pub mod virtuals;
