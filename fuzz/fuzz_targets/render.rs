//! Fuzz target: any bytes as a .rad scene, built into the renderer's scene (modifier
//! chains, light sources and their virtual relays, mist source lists, patterns through
//! rad-expr) and traced with a few fixed rays at -ab 0: an error or colours, never a
//! panic or a hang.
#![no_main]

use glam::DVec3;
use libfuzzer_sys::fuzz_target;
use rad_parse::load::{read_text, Commands, ReadOptions};
use rad_parse::ObjType;
use rtrace_rs::{options::RenderOptions, renderer::Renderer, scene::Scene};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    // Never run shell commands from fuzz input.
    let opts = ReadOptions {
        commands: Commands::Skip,
        ..ReadOptions::default()
    };
    let mut prims = Vec::new();
    // Instances and meshes would read files named by the input: left out.
    if read_text(&text, "fuzz", &opts, &mut |p| {
        if !matches!(p.kind, ObjType::Instance | ObjType::Mesh) {
            prims.push(p.to_owned_primitive());
        }
        Ok(())
    })
    .is_err()
    {
        return;
    }
    let Ok(scene) = Scene::build(&prims) else {
        return;
    };
    let ren = Renderer::new(scene, RenderOptions::default());
    let mut t = ren.tracer(1);
    for (org, dir) in [
        (DVec3::new(0.0, 0.0, 10.0), DVec3::NEG_Z),
        (DVec3::new(0.3, -0.2, 0.5), DVec3::new(1.0, 0.5, -0.25)),
        (DVec3::ZERO, DVec3::new(-0.2, 1.0, 0.1)),
        (DVec3::new(5.0, 5.0, 5.0), DVec3::new(-1.0, -1.0, -1.0)),
    ] {
        let mut r = ren.primary_ray(org, dir.normalize(), 0.0);
        let _ = t.trace_primary(&mut r);
    }
});
