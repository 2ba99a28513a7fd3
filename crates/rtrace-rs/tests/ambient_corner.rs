//! Cache values made at concave corners against the reference Radiance 6.0a's (issue 17,
//! item 4: shadowed ground beside a PV row's support wall and at the foot of a small
//! building; goldens from scripts/golden-ambient-corner.sh): independent values
//! (-aa 0.005) at 300 ground points within 0.6 m of the walls, in three groups (the
//! building's sunlit west face, its shaded east face, the row's support wall). Per group:
//! the mean irradiance, the mean positional gradient in world axes (its direction tells
//! whether extrapolation toward a wall brightens or darkens), the mean radii.

use rtrace_rs::ambient::{decodedir, parse_ambient_file, AmbientValue};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn golden(name: &str) -> PathBuf {
    root().join("fixtures/golden/ambient-corner").join(name)
}

fn values(path: &Path) -> Vec<AmbientValue> {
    let data = std::fs::read(path).unwrap();
    let (vals, len) = parse_ambient_file(&data).unwrap();
    assert_eq!(len, data.len(), "{} has a bad tail", path.display());
    vals
}

const GROUPS: [&str; 3] = ["sunlit wall", "shaded wall", "support wall"];

/// The point's group (the layout of scripts/golden-ambient-corner.sh's points).
fn group(a: &AmbientValue) -> usize {
    if a.pos.y < -13.0 {
        2
    } else if a.pos.x < 19.0 {
        0
    } else {
        1
    }
}

/// Per group: mean green irradiance, mean positional gradient (world x, y), mean radii.
fn stats(vals: &[AmbientValue]) -> [[f64; 5]; 3] {
    let mut s = [[0.0; 5]; 3];
    let mut n = [0usize; 3];
    for a in vals {
        let k = group(a);
        let (w, u) = (decodedir(a.ndir), decodedir(a.udir));
        let g = u * a.gpos[0] + w.cross(u) * a.gpos[1];
        for (i, v) in [a.val[1], g.x, g.y, a.rad[0], a.rad[1]].iter().enumerate() {
            s[k][i] += v;
        }
        n[k] += 1;
    }
    for k in 0..3 {
        assert!(n[k] >= 90, "{}: only {} values", GROUPS[k], n[k]);
        for v in s[k].iter_mut() {
            *v /= n[k] as f64;
        }
    }
    s
}

#[test]
fn ambient_values_at_concave_corners_match_reference() {
    let dir = tempfile::tempdir().unwrap();
    let amb = dir.path().join("o.amb");
    let fx = root().join("fixtures/ambient-error");
    let mut child = Command::new(env!("CARGO_BIN_EXE_rtrace"))
        .args("-h -I -ab 1 -aa 0.005 -ad 1024 -as 256 -ar 128 -af".split(' '))
        .arg(&amb)
        .arg(fx.join("sky_jun21_15h.rad"))
        .arg(fx.join("skyenv.rad"))
        .arg(golden("corner.rad"))
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let pts = std::fs::read(golden("corner.pts")).unwrap();
    child.stdin.take().unwrap().write_all(&pts).unwrap();
    assert!(child.wait().unwrap().success());
    let ours = stats(&values(&amb));
    let refs: Vec<[[f64; 5]; 3]> = (1..=6)
        .map(|k| stats(&values(&golden(&format!("corner_{k}.amb")))))
        .collect();
    // Tolerances: the six reference runs (-u+) spread by standard deviations of 0.02 %
    // (irradiance), 0.002-0.009 /m (gradient components: -0.06 to 0.70 /m), 0.4-2 %
    // (radii), and our runs with other seeds by as much (measured 2026-12-25, also with
    // 6.0a's MINSDIST of 0.25 instead of our 0.2: no difference beyond that noise).
    // Limits of about 4 such deviations of a difference, with floors: irradiance 0.3 %,
    // gradients 0.03 /m (a wrong sign or a 5 % error at the shaded wall exceeds it),
    // radii 5 %.
    let names = [
        "irradiance",
        "gradient x",
        "gradient y",
        "radius 0",
        "radius 1",
    ];
    for k in 0..3 {
        for i in 0..5 {
            let r = refs.iter().map(|s| s[k][i]).sum::<f64>() / refs.len() as f64;
            let o = ours[k][i];
            let (d, tol) = match i {
                1 | 2 => ((o - r).abs(), 0.03),
                0 => ((o / r - 1.0).abs(), 0.003),
                _ => ((o / r - 1.0).abs(), 0.05),
            };
            assert!(
                d <= tol,
                "{} {}: ours {o:.4} reference {r:.4} (difference {d:.4}, limit {tol})",
                GROUPS[k],
                names[i]
            );
        }
    }
}
