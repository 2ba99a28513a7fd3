//! The floor for mesh ray casting: a bare obvhs CWBVH traversal (f32 triangles, closest
//! hit, no shading, no output) of the same rays through the same mesh as
//! scripts/bench-rtrace-rs.sh, so the benchmark can report how close our rtrace gets.
//! Ignored by default; the script runs it with
//! `RTRACE_BENCH_RTM=mesh.rtm RTRACE_BENCH_RAYS=rays.f cargo test --release -p rtrace-rs
//! --test rtrace_mesh_bench -- --ignored --nocapture`.

use glam::Vec3A;
use obvhs::ray::{Ray, RayHit};
use obvhs::triangle::Triangle;
use rayon::prelude::*;
use std::time::Instant;

#[test]
#[ignore]
fn bare_obvhs_traversal_of_bench_rays() {
    let (Ok(rtm), Ok(rays)) = (
        std::env::var("RTRACE_BENCH_RTM"),
        std::env::var("RTRACE_BENCH_RAYS"),
    ) else {
        eprintln!("set RTRACE_BENCH_RTM and RTRACE_BENCH_RAYS (a -ff ray file) to run");
        return;
    };
    let m = rtrace_rs::rtm::read_rtm(&rtm).unwrap();
    let tris: Vec<Triangle> = m
        .tris
        .iter()
        .map(|t| {
            let v = t.map(|i| m.verts[i as usize].as_vec3a());
            Triangle {
                v0: v[0],
                v1: v[1],
                v2: v[2],
            }
        })
        .collect();
    let bvh = obvhs::cwbvh::builder::build_cwbvh_from_tris(
        &tris,
        obvhs::BvhBuildParams::medium_build(),
        &mut std::time::Duration::default(),
    );
    let data = std::fs::read(&rays).unwrap();
    let f: Vec<f32> = data
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    let rays: Vec<Ray> = f
        .chunks_exact(6)
        .map(|r| {
            Ray::new(
                Vec3A::new(r[0], r[1], r[2]),
                Vec3A::new(r[3], r[4], r[5]) + Vec3A::ZERO,
                0.0,
                f32::INFINITY,
            )
        })
        .collect();
    let t0 = Instant::now();
    let hits: usize = rays
        .par_chunks(4096)
        .map(|chunk| {
            let mut n = 0;
            for r in chunk {
                let mut hit = RayHit::none();
                if bvh.ray_traverse(*r, &mut hit, |ray, id| {
                    tris[bvh.primitive_indices[id] as usize].intersect(ray)
                }) {
                    n += 1;
                }
            }
            n
        })
        .sum();
    let secs = t0.elapsed().as_secs_f64();
    // sanity: the bench camera looks down on the terrain, so most rays hit it
    assert!(hits * 2 > rays.len(), "{hits} of {} rays hit", rays.len());
    println!(
        "bare obvhs traversal: {} rays, {hits} hits, {secs:.3} s wall on {} threads",
        rays.len(),
        rayon::current_num_threads()
    );
    // our Scene::intersect on the same rays, on the scene our oconv compiled
    let Ok(oct) = std::env::var("RTRACE_BENCH_OCT") else {
        return;
    };
    let (prims, _) = rtrace_rs::scene_input::load_scene_arg(&oct).unwrap();
    let scene = rtrace_rs::scene::Scene::build(&prims).unwrap();
    let t0 = Instant::now();
    let ours: usize = f
        .par_chunks(6 * 4096)
        .map(|chunk| {
            let mut n = 0;
            for r in chunk.chunks_exact(6) {
                let org = glam::DVec3::new(r[0] as f64, r[1] as f64, r[2] as f64);
                let dir = glam::DVec3::new(r[3] as f64, r[4] as f64, r[5] as f64).normalize();
                let z = glam::DVec3::ZERO;
                let mut ray = rtrace_rs::ray::Ray::primary(org, dir, 0.0, z, z, 0.0);
                n += scene.intersect(&mut ray) as usize;
            }
            n
        })
        .sum();
    let secs2 = t0.elapsed().as_secs_f64();
    // the same rays hit the same mesh (f32 vs f64 tests may differ on a few edge rays)
    assert!(
        ours.abs_diff(hits) * 1000 < hits,
        "ours {ours} vs bare {hits} hits"
    );
    println!("scene intersect: {ours} hits, {secs2:.3} s wall (bare {secs:.3} s)");
}
