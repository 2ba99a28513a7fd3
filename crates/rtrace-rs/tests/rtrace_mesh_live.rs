//! Live cross-check of meshes and instances against the reference rtrace on random rays
//! (runs only when RADIANCE_REF_BIN is set, see ../shared/tools/radiance-ref; otherwise it
//! prints a notice and returns): the mesh fixtures, transformed, with per-triangle
//! materials and as octree instances.

mod common;
use common::repo;

use std::path::Path;

/// Run `prog` from the repository root with RAYPATH `.` and `lib` (its .cal library).
fn pipe(prog: &Path, lib: &str, args: &[&str], input: &[u8]) -> Vec<u8> {
    common::pipe_in(&repo(), Some(&format!(".:{lib}")), prog, args, input)
}

#[test]
fn random_rays_through_meshes_and_instances_match_reference_live() {
    let Some(bin) =
        rad_testkit::reference_bin("random_rays_through_meshes_and_instances_match_reference_live")
    else {
        return;
    };
    let ref_lib = std::env::var("RADIANCE_REF_LIB").unwrap_or_default();
    let our_lib = repo().join("lib").to_string_lossy().into_owned();
    let dir = tempfile::tempdir().unwrap();
    let rad = dir.path().join("all.rad");
    // all mesh fixtures in one scene, with rotations about every axis, mirror and scale
    std::fs::write(
        &rad,
        "void light lamp 0 0 3 40 40 40\n\
         lamp sphere bulb 0 0 4 1 1 6 0.4\n\
         void plastic grey 0 0 5 .5 .5 .5 .02 .05\n\
         void brightfunc uvb 2 uvpat fixtures/scenes-mesh/uv.cal 0 0\n\
         uvb plastic uvgrey 0 0 5 .6 .6 .6 .04 .08\n\
         uvgrey mesh s1 1 fixtures/scenes-mesh/smooth.rtm 0 0\n\
         uvgrey mesh s2 10 fixtures/scenes-mesh/smooth.rtm -rx 20 -ry -15 -mx -t 5 0 0.3 0 0\n\
         grey mesh f1 9 fixtures/scenes-mesh/flat.rtm -rz 60 -s 1.3 -t 0 4 0 0 0\n\
         void mesh t1 5 fixtures/scenes-mesh/twomat.rtm -t -3 0 0 0 0\n\
         void instance i1 9 fixtures/scenes-mesh/sub.oct -ry 10 -s 0.8 -t 3 4 0.2 0 0\n\
         grey instance i2 5 fixtures/scenes-mesh/subf.oct -t -3 4 0 0 0\n",
    )
    .unwrap();
    let rads = rad.to_string_lossy().into_owned();
    let oct = dir.path().join("all.oct");
    std::fs::write(&oct, pipe(&bin.join("oconv"), &ref_lib, &[&rads], b"")).unwrap();
    let mut lcg = rad_testkit::Lcg(977u64);
    let mut rnd = || lcg.unit();
    let mut rays = String::new();
    for _ in 0..3000 {
        let o = [rnd() * 12.0 - 5.0, rnd() * 9.0 - 2.5, rnd() * 3.0 + 1.5];
        let d = [rnd() * 1.2 - 0.6, rnd() * 1.2 - 0.6, -1.0];
        rays += &format!("{} {} {} {} {} {}\n", o[0], o[1], o[2], d[0], d[1], d[2]);
    }
    let opts = [
        "-h-",
        "-ab",
        "0",
        "-dj",
        "0",
        "-ds",
        "0",
        "-dt",
        "0",
        "-dc",
        "1",
        "-ss",
        "0",
        "-lr",
        "8",
        "-ovnNcLsmM",
    ];
    let octs = oct.to_string_lossy().into_owned();
    let (hits, bad) = differing_records(&bin, &ref_lib, &our_lib, (&rads, &octs), &opts, &rays);
    // the objects cover about a fifth of the area the rays start over
    assert!(hits > 500, "only {hits} rays hit something");
    assert_eq!(bad, 0, "{bad} of 3000 records differ");
}

/// `n` random rays from above over the box `x0..x1`, `y0..y1` (LCG seeded with `seed`).
fn random_rays_from_above(n: usize, seed: u64, x: (f64, f64), y: (f64, f64)) -> String {
    let mut lcg = rad_testkit::Lcg(seed);
    let mut rnd = || lcg.unit();
    let mut rays = String::new();
    for _ in 0..n {
        let o = [
            x.0 + rnd() * (x.1 - x.0),
            y.0 + rnd() * (y.1 - y.0),
            rnd() * 3.0 + 1.5,
        ];
        let d = [rnd() * 1.2 - 0.6, rnd() * 1.2 - 0.6, -1.0];
        rays += &format!("{} {} {} {} {} {}\n", o[0], o[1], o[2], d[0], d[1], d[2]);
    }
    rays
}

#[test]
fn random_rays_through_nested_instances_and_instanced_text_match_reference_live() {
    let Some(bin) = rad_testkit::reference_bin(
        "random_rays_through_nested_instances_and_instanced_text_match_reference_live",
    ) else {
        return;
    };
    // lib/ for helvet.fnt (the reference install has no fonts)
    let ref_lib = format!(
        "{}:lib",
        std::env::var("RADIANCE_REF_LIB").unwrap_or_default()
    );
    let our_lib = repo().join("lib").to_string_lossy().into_owned();
    let dir = tempfile::tempdir().unwrap();
    // the two golden scenes (their sub-octrees made by the reference oconv, see
    // scripts/golden-rtrace-mesh.sh): patterns and text through two and three levels
    for (k, (scene, x, y)) in [
        ("instance_nested", (-5.0, 6.5), (-1.5, 6.0)),
        ("instance_text", (-4.5, 5.0), (-3.5, 4.7)),
    ]
    .into_iter()
    .enumerate()
    {
        let rad = format!("fixtures/scenes-mesh/{scene}.rad");
        let oct = dir.path().join(format!("{scene}.oct"));
        std::fs::write(&oct, pipe(&bin.join("oconv"), &ref_lib, &[&rad], b"")).unwrap();
        let rays = random_rays_from_above(2000, 31 + k as u64, x, y);
        let opts = [
            "-h-",
            "-ab",
            "0",
            "-dj",
            "0",
            "-ds",
            "0",
            "-dt",
            "0",
            "-dc",
            "1",
            "-ss",
            "0",
            "-lr",
            "8",
            "-ovnNcLsmM",
        ];
        let octs = oct.to_string_lossy().into_owned();
        let (hits, bad) = differing_records(&bin, &ref_lib, &our_lib, (&rad, &octs), &opts, &rays);
        assert!(hits > 150, "{scene}: only {hits} rays hit something");
        assert_eq!(bad, 0, "{scene}: {bad} of 2000 records differ");
    }
}

/// Records of the reference (on `oct`) and ours (on `rad`) that differ by more than the
/// issue's 0.5 % or 1e-6 absolute at deterministic settings; also how many rays hit.
fn differing_records(
    bin: &Path,
    ref_lib: &str,
    our_lib: &str,
    (rad, oct): (&str, &str),
    opts: &[&str],
    rays: &str,
) -> (usize, usize) {
    let run = |prog: &Path, lib: &str, scene: &str| {
        let mut args = opts.to_vec();
        args.push(scene);
        String::from_utf8(pipe(prog, lib, &args, rays.as_bytes())).unwrap()
    };
    let reference = run(&bin.join("rtrace"), ref_lib, oct);
    let ours = run(Path::new(env!("CARGO_BIN_EXE_rtrace")), our_lib, rad);
    let (a, b): (Vec<&str>, Vec<&str>) = (reference.lines().collect(), ours.lines().collect());
    let n = rays.lines().count();
    assert_eq!(a.len(), n, "{rad}: reference records");
    assert_eq!(b.len(), n, "{rad}: our records");
    let mut bad = 0;
    let mut hits = 0;
    for (x, y) in a.iter().zip(&b) {
        hits += !x.contains('*') as usize;
        let ok = x.split('\t').zip(y.split('\t')).all(|(u, v)| {
            match (u.parse::<f64>(), v.parse::<f64>()) {
                (Ok(p), Ok(q)) => (p - q).abs() <= 1e-6 || (p - q).abs() <= 0.005 * p.abs(),
                _ => u == v,
            }
        });
        if !ok {
            bad += 1;
            if bad <= 5 {
                eprintln!("{rad} {opts:?}: reference {x}\nours      {y}");
            }
        }
    }
    (hits, bad)
}

#[test]
fn random_rays_past_relays_and_lights_inside_instances_match_reference_live() {
    let Some(bin) = rad_testkit::reference_bin(
        "random_rays_past_relays_and_lights_inside_instances_match_reference_live",
    ) else {
        return;
    };
    let ref_lib = std::env::var("RADIANCE_REF_LIB").unwrap_or_default();
    let our_lib = repo().join("lib").to_string_lossy().into_owned();
    let dir = tempfile::tempdir().unwrap();
    // -dp 0: no virtual-source pretest, so every shadow ray through a relay is followed
    // (the exact answer). 6.0a's pretest (virtuals.c vstestvis) samples a relay at points
    // drawn from its process-wide random() stream, so whether it judges a relay that is
    // only partly shadowed "clear" (and then stops shadow rays at it) hangs on every earlier
    // draw. Here the canopy shades about 3 % of the top mirror's area as the sun sees it:
    // on the project's CI machine 6.0a judged that mirror clear and gave 4.94 at a floor
    // point in the canopy's shadow (the -I ray 347; 6.0a gives the same at -dp 16-64 here),
    // where on this machine it finds the shadow and gives 0, as ours does. Pretests at the
    // default -dp are checked against the reference's committed output (tests/rtrace_mesh.rs).
    let det = [
        "-h-", "-ab", "0", "-dj", "0", "-ds", "0", "-dt", "0", "-dc", "1", "-ss", "0", "-lr", "8",
        "-dr", "2", "-dp", "0",
    ];
    // -I points on the floor (normal up, from a ray grid's random origins dropped to it)
    let floor: String = random_rays_from_above(400, 71, (-9.5, 9.5), (-9.5, 6.0))
        .lines()
        .map(|l| {
            let v: Vec<&str> = l.split(' ').collect();
            format!("{} {} 0.01 0 0 1\n", v[0], v[1])
        })
        .collect();
    for (k, scene) in ["instance_relays", "instance_lights"]
        .into_iter()
        .enumerate()
    {
        let rad = format!("fixtures/scenes-mesh/{scene}.rad");
        let oct = dir.path().join(format!("{scene}.oct"));
        std::fs::write(&oct, pipe(&bin.join("oconv"), &ref_lib, &[&rad], b"")).unwrap();
        let octs = oct.to_string_lossy().into_owned();
        let rays = random_rays_from_above(1500, 53 + k as u64, (-9.5, 9.5), (-9.5, 6.0));
        let mut opts = det.to_vec();
        opts.push("-ovnNcLlpsmM");
        let (hits, bad) = differing_records(&bin, &ref_lib, &our_lib, (&rad, &octs), &opts, &rays);
        eprintln!("{scene}: {hits} of 1500 rays hit, {bad} records differ");
        // the floor is under nearly every ray (a few slanted ones from its edges miss it)
        assert!(hits > 1400, "{scene}: only {hits} rays hit something");
        assert_eq!(bad, 0, "{scene}: {bad} of 1500 records differ");
        let mut opts = det.to_vec();
        opts.extend(["-I", "-ov"]);
        let (_, bad) = differing_records(&bin, &ref_lib, &our_lib, (&rad, &octs), &opts, &floor);
        eprintln!("{scene} -I: {bad} of 400 records differ");
        assert_eq!(bad, 0, "{scene} -I: {bad} of 400 records differ");
    }
}
