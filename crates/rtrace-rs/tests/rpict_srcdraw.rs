//! rpict's drawsources pass: at the default adaptive sampling (-ps 4) the 0.5-degree sun
//! falls between base samples and only drawsources puts it into the picture. Compared
//! with the reference rpict golden made by scripts/golden-rpict-srcdraw.sh.

mod rpict_support;

use rad_picture::{luminance, Picture};
use rpict_support::{golden_dir, render_with, scene_files, solid_angle_over};
use rtrace_rs::rpict::{parse_args, Command};

fn golden_and_ours(name: &str, extra: &[&str]) -> (Picture, Picture) {
    let dir = golden_dir();
    let cmd = std::fs::read_to_string(dir.join(format!("{name}.cmd"))).expect("golden .cmd");
    let field = |k: &str| {
        cmd.lines()
            .find_map(|l| l.strip_prefix(k))
            .unwrap_or_else(|| panic!("{name}.cmd lacks {k}"))
            .trim()
            .to_string()
    };
    let reference = Picture::read(&dir.join(format!("{name}.hdr"))).expect("golden picture");
    let mut argv: Vec<String> = field("options:")
        .split_whitespace()
        .map(String::from)
        .collect();
    argv.extend(extra.iter().map(|s| s.to_string()));
    argv.push("scene.oct".into());
    let Command::Render(o) = parse_args(&argv).expect("options parse") else {
        panic!("not a render command")
    };
    let ours = render_with(&o, &scene_files(&field("scene:")));
    (reference, ours)
}

/// Issue 8's criterion: solid angles of the pixels over 1e6 cd/m2 (the sun) and over
/// 30,000 cd/m2 within 3 % of the reference's.
#[test]
fn small_sun_is_drawn_at_default_pixel_sampling() {
    let (reference, ours) = golden_and_ours("pv_sun_vta_ps4", &[]);
    for threshold in [1e6, 3e4] {
        let a = solid_angle_over(&reference, threshold);
        let b = solid_angle_over(&ours, threshold);
        eprintln!("over {threshold:e} cd/m2: reference {a:.4e} sr, ours {b:.4e} sr");
        // The sun's disk (0.5 degrees, 6.0e-5 sr) must be there at all.
        assert!(a > 3e-5, "reference golden lacks the sun: {a:e} sr");
        // 3 %: issue 8's tolerance for the glare-source solid angle.
        assert!(
            (b - a).abs() <= 0.03 * a,
            "solid angle over {threshold:e}: ours {b:e}, reference {a:e}"
        );
    }
}

/// Without direct source visibility (-dv-) rpict neither shows nor draws sources: no
/// pixel reaches the sun's luminance (the sky peaks far below 1e6 cd/m2).
#[test]
fn no_sun_is_drawn_without_direct_visibility() {
    let (_, ours) = golden_and_ours("pv_sun_vta_ps4", &["-dv-"]);
    assert_eq!(solid_angle_over(&ours, 1e6), 0.0);
}

/// Issue 17's held-out difference: a sun whose outline pokes into the row above its
/// pixels. 6.0a's drawsources() skips that row where `y*(1/vres)` is below `y/vres` (its
/// build's reciprocal math, see scripts/golden-rpict-srcdraw.sh) and ours brightened it.
/// Every pixel of the three 384 x 384 fisheyes is compared; the tolerance, 0.5 % in
/// luminance, is below the RGBE mantissa step (0.4 % to 0.8 %), so only a pixel computed
/// otherwise can exceed it. Before the fix 147,455 and 147,454 of the 147,456 pixels of
/// sun_edge0 and sun_edge3 were identical: ours had 4.5e7, and 9.1e7 and 6.4e6 cd/m2 in
/// row 174 where 6.0a has the sky (2,009).
#[test]
fn sun_outline_at_pixel_row_edges_is_drawn_as_6_0a_draws_it() {
    for name in ["pv_sun_edge0", "pv_sun_edge3", "pv_sun_edge6"] {
        let (reference, ours) = golden_and_ours(name, &[]);
        assert_eq!(
            (ours.width, ours.height),
            (reference.width, reference.height)
        );
        let mut differ = Vec::new();
        for y in 0..reference.height {
            for x in 0..reference.width {
                let (a, b) = (luminance(reference.get(x, y)), luminance(ours.get(x, y)));
                if (a - b).abs() > 0.005 * a.max(b) {
                    differ.push((x, y, a, b));
                }
            }
        }
        let n = reference.width * reference.height;
        eprintln!("{name}: {} of {n} pixels identical", n - differ.len());
        assert!(differ.is_empty(), "{name}: (x, row, 6.0a, ours) {differ:?}");
    }
}
