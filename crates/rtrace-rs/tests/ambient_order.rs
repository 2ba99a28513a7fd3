//! The ambient cache follows 6.0a's order of filling (issue 17, item 4): on the PV
//! fisheye of fixtures/ambient-error (view pv_fisheye) a value our seeding grid made on
//! the ground in front of a row's support beam was used behind the beam, on shadowed
//! ground, 2.5 times too bright (a flat patch of 382 cd/m2 where the converged render
//! has 80 to 240), because it was made before the pixels there in scan order. The
//! picture is judged against the reference's converged render as
//! scripts/rpict-ambient-error.sh judges it.

#[path = "rpict_support.rs"]
mod support;

use rad_picture::{luminance, Picture};
use rtrace_rs::rpict::{parse_args, Command};
use support::*;

#[test]
fn pv_fisheye_ambient_error_within_the_issue_goal_of_the_reference() {
    let dir = repo().join("fixtures/ambient-error");
    let argv: Vec<String> = "-vta -vp -7.8 -0.1 6.6 -vd 0.6527 0.5944 -0.4696 -vu 0 0 1 \
         -vh 180 -vv 180 -x 256 -y 256 -ab 1 -ad 1024 -as 256 -aa .1 -ar 128 -ds .2 \
         -ps 1 -pj 0 scene.oct"
        .split_whitespace()
        .map(String::from)
        .collect();
    let Command::Render(o) = parse_args(&argv).expect("options parse") else {
        panic!("not a render command")
    };
    let files: Vec<String> = [
        "../scenes-rpict/sky_jun21_10h.rad",
        "skyenv.rad",
        "../scenes-rpict/pv_array.rad",
        "building_box.rad",
    ]
    .iter()
    .map(|f| dir.join(f).to_string_lossy().into_owned())
    .collect();
    let ours = render_with(&o, &files);
    // The reference rpict at -aa 0 -ad 512 -as 0, the other options the same, reduced
    // by the reference pfilt -1 -r 1 -x 128 -y 128 -pa 1 (its header says so).
    let conv = Picture::read(&dir.join("pv_fisheye_converged_128.hdr")).expect("converged");
    let reduced = pfilt_gauss(&ours, conv.width, conv.height);
    let (mut s2, mut n) = (0.0, 0usize);
    for (c, p) in conv.pixels.iter().zip(&reduced) {
        let (lc, lp) = (luminance(*c), luminance(*p));
        if lc <= 0.0 || lc > 30000.0 {
            continue;
        }
        s2 += ((lp - lc) / lc).powi(2);
        n += 1;
    }
    let rms = (s2 / n as f64).sqrt();
    // Bound: the issue's goal, 1.25 times the reference rpict's own error on this
    // picture, 0.49 % (scripts/rpict-ambient-error.sh, 2026-12-25). Ours: 0.19 % with
    // the scan-order rule, 1.56 % before it (the patch behind the beam).
    println!(
        "pv_fisheye: rms luminance error {:.3} % against the converged render",
        100.0 * rms
    );
    assert!(rms < 1.25 * 0.0049, "rms error {:.3} %", 100.0 * rms);
}
