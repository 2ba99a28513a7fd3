//! Agreement with the reference evalglare 3.06 on the committed goldens
//! (fixtures/golden/evalglare-rs, made by scripts/golden-evalglare-rs.sh): every printed
//! number within 0.1 % relative or 1e-4 absolute (the acceptance tolerance; the
//! reference prints 6 decimals, so 1e-4 covers its last-digit rounding), every word and the
//! number of lines and glare sources identical, and checkfiles identical pixel for pixel.

use evalglare_rs::io::{picture_bytes, read_input};
use evalglare_rs::{evaluate, parse, Command};
use std::path::{Path, PathBuf};

mod common;
use common::{compare_output, split_picture};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn golden_dir() -> PathBuf {
    root().join("fixtures/golden/evalglare-rs")
}

fn run_case(name: &str) -> Result<(), String> {
    let dir = golden_dir();
    let cmd =
        std::fs::read_to_string(dir.join(format!("{name}.cmd"))).map_err(|e| e.to_string())?;
    let reference =
        std::fs::read_to_string(dir.join(format!("{name}.txt"))).map_err(|e| e.to_string())?;
    let words: Vec<&str> = cmd.split_whitespace().collect();
    let mut args: Vec<String> = Vec::new();
    let mut check: Option<String> = None;
    let mut i = 1;
    while i < words.len() {
        let w = words[i];
        if w == "-c" && i + 1 < words.len() {
            check = Some(words[i + 1].to_string());
            args.push(w.to_string());
            args.push("unused-checkfile.hdr".to_string());
            i += 2;
            continue;
        }
        let p = root().join(w);
        if w.ends_with(".out.hdr") {
            // An output picture of -m/-M/-N/-O: evaluate() returns it, nothing is written.
            args.push(w.to_string());
        } else if !w.starts_with('-') && (w.contains('/') || w.ends_with(".hdr")) {
            if !p.exists() {
                eprintln!("skipping {name}: {} is not here", p.display());
                return Ok(());
            }
            args.push(p.to_string_lossy().into_owned());
        } else {
            args.push(w.to_string());
        }
        i += 1;
    }
    let opts = match parse(&args).map_err(|e| e.to_string())? {
        Command::Evaluate(o) => o,
        _ => return Err("not an evaluation".into()),
    };
    let pic = opts.picture.clone().ok_or("no picture")?;
    let input = read_input(&pic).map_err(|e| e.to_string())?;
    let mask = match &opts.mask {
        Some(m) => Some(read_input(m).map_err(|e| e.to_string())?),
        None => None,
    };
    let cline = "evalglare\nevalglare 3.06 release 01.10.2025 by J.Wienold, EPFL\n";
    let report = evaluate(input, mask.as_ref(), &opts, cline).map_err(|e| e.to_string())?;
    compare_output(&report.stdout, &reference).map_err(|e| format!("{name}: {e}"))?;
    if let Some(check) = check {
        let golden = std::fs::read(root().join(&check)).map_err(|e| e.to_string())?;
        let (gh, gp) = split_picture(&golden);
        let ours = report
            .files
            .iter()
            .find(|(f, _)| f == "unused-checkfile.hdr")
            .ok_or("no checkfile")?;
        let bytes = picture_bytes(&ours.1, "CAPDATE= x\nGMT= x\n");
        let (oh, op) = split_picture(&bytes);
        // Header: the date lines and the command line differ by nature; the release name,
        // VIEW= and FORMAT= lines must agree.
        let keep = |h: &[String]| -> Vec<String> {
            h.iter()
                .filter(|l| {
                    l.starts_with("VIEW=")
                        || l.starts_with("FORMAT=")
                        || l.starts_with("evalglare 3")
                })
                .cloned()
                .collect()
        };
        if keep(&gh) != keep(&oh) {
            return Err(format!(
                "{name}: checkfile header {:?} vs {:?}",
                keep(&oh),
                keep(&gh)
            ));
        }
        if gp != op {
            return Err(format!(
                "{name}: checkfile pixels differ ({} vs {} bytes)",
                op.len(),
                gp.len()
            ));
        }
    }
    Ok(())
}

macro_rules! golden {
    ($($test:ident => $name:expr),* $(,)?) => {
        $(
            #[test]
            fn $test() {
                if let Err(e) = run_case($name) {
                    panic!("{e}");
                }
            }
        )*
    };
}

golden! {
    measured_radiance_test_command_matches_reference => "measured-radiance-test",
    measured_default_output_matches_reference => "measured-default",
    measured_detail_matches_reference => "measured-detail",
    measured_threshold_factor_matches_reference => "measured-factor5",
    measured_task_and_smoothing_match_reference => "measured-task-smooth",
    measured_without_peak_extraction_matches_reference => "measured-nopeak",
    measured_peak_limit_and_radius_match_reference => "measured-peak20k",
    measured_detail2_external_ev_matches_reference => "measured-detail2-extev",
    measured_background_mode1_kim_matches_reference => "measured-q1",
    measured_background_mode2_lowlight_matches_reference => "measured-q2-lowlight",
    measured_single_zone_matches_reference => "measured-zone1",
    measured_vertical_illuminance_only_matches_reference => "measured-vill",
    measured_fast_mode1_matches_reference => "measured-fast1",
    measured_fast_mode2_matches_reference => "measured-fast2",
    measured_command_line_view_matches_reference => "measured-userview",
    measured_guth_cut_matches_reference => "measured-guth",
    room_fisheye_matches_reference => "room-vta",
    room_hemispherical_matches_reference => "room-vth",
    room_perspective_matches_reference => "room-vtv",
    facade_sun_reflection_perspective_matches_reference => "facade-vtv",
    facade_sun_reflection_fisheye_band_smoothing_matches_reference => "facade-vta",
    synthetic_mask_and_task_match_reference => "synthetic-mask",
    synthetic_uniform_colour_checkfile_matches_reference => "synthetic-uniform",
    synthetic_dgp_coefficients_match_reference => "synthetic-dgpcoef",
    synthetic_luminance_clipping_matches_reference => "synthetic-clip",
    synthetic_scaling_to_ev_matches_reference => "synthetic-scale-to-ev",
    synthetic_disk_scaling_to_ev_matches_reference => "synthetic-disk-to-ev",
    synthetic_disk_luminance_matches_reference => "synthetic-disk-luminance",
    synthetic_guth_cut_two_eyes_matches_reference => "synthetic-guth1",
    synthetic_guth_cut_weighted_matches_reference => "synthetic-guth3",
    synthetic_posindex_picture_matches_reference => "synthetic-posindex-picture",
    synthetic_guth_cut_picture_matches_reference => "synthetic-guth-cut-picture",
    measured_fill_matches_reference => "measured-fill",
    measured_lveil_threshold_matches_reference => "measured-lveil-threshold",
    measured_patch_mode_matches_reference => "measured-patches",
    synthetic_patch_mode_matches_reference => "synthetic-patches",
}

#[test]
fn comparison_rejects_a_changed_number() {
    // The comparator itself must fail on a 0.2 % change and on a changed line count.
    assert!(compare_output("dgp: 0.5010", "dgp: 0.5000").is_err());
    assert!(compare_output("1 2\n", "1 2\n3\n").is_err());
    assert!(compare_output("dgp: 0.50004", "dgp: 0.5000").is_ok());
    // A changed direction of a source whose centre is not on a pixel edge is an error.
    let head = "1 No pixels x-pos y-pos L_s Omega_s Posindx L_b L_t E_v Edir Max_Lum Sigma xdir ydir zdir Eglare Lveil_cie teta glare_zone r_contrast r_dgp\n";
    let row = |z: &str, y: &str| {
        format!("{head}1 2 3.5 {y} 5 6 7 8 9 10 11 12 13 14 15 {z} 17 18 19 0 1 1\n")
    };
    assert!(compare_output(&row("0.5", "4.5"), &row("-0.5", "4.5")).is_err());
    assert!(compare_output(&row("0.5", "4.000000"), &row("-0.5", "4.000000")).is_ok());
}
