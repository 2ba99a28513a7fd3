//! This project's ashik2 addition: four variables of the function file
//! (`ashik2_lobe_theta1 n1 theta2 n2`) make the lobe exponents follow the angle of
//! incidence (the seed paper's Table 1: 3500 at 12 degrees, 175 at 76). Checked against
//! plain ashik2 materials given the exponent the formula says at each angle; Radiance's
//! own ashik2 loads the file and ignores the variables (live check).

use std::path::Path;
use std::process::{Command, Stdio};

use rtrace_rs::material::LobeByIncidence;

#[test]
fn table_one_lobe_exponent_by_hand() {
    // p = ln(175/3500) / ln(cos 76 / cos 12) = -2.995732 / ln(0.241922 / 0.978148)
    //   = -2.995732 / -1.397046 = 2.144334 (by hand, 7 digits).
    let lobe = LobeByIncidence::new(12.0, 3500.0, 76.0, 175.0).unwrap();
    assert!((lobe.cos_exponent - 2.144334).abs() < 2e-6, "{lobe:?}");
    let c = |deg: f64| deg.to_radians().cos();
    assert!((3500.0 * lobe.scale(c(12.0)) - 3500.0).abs() < 1e-9);
    assert!((3500.0 * lobe.scale(c(76.0)) - 175.0).abs() < 1e-9);
    // Angles that define no lobe are refused.
    assert!(LobeByIncidence::new(12.0, 3500.0, 12.0, 175.0).is_err());
    assert!(LobeByIncidence::new(12.0, 3500.0, 95.0, 175.0).is_err());
    assert!(LobeByIncidence::new(12.0, -1.0, 76.0, 175.0).is_err());
}

const SCENE_HEAD: &str = "void light bright 0 0 3 1e5 1e5 1e5\n";

fn scene(material: &str, theta: f64) -> String {
    // A 1 degree distant source 0.3 degrees off the mirror direction of the ray, so the
    // lobe's value (not its singular peak) is what the exponent sets.
    let t = (theta + 0.3).to_radians();
    format!(
        "{SCENE_HEAD}bright source sun 0 0 4 {} 0 {} 1\n{material}\
         panel polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n",
        t.sin(),
        t.cos()
    )
}

fn value(bin_dir: Option<&Path>, dir: &Path, scene_text: &str, theta: f64) -> f64 {
    let prog = |name: &str| match bin_dir {
        Some(d) => d.join(name).display().to_string(),
        None => match name {
            "oconv" => env!("CARGO_BIN_EXE_oconv").to_string(),
            _ => env!("CARGO_BIN_EXE_rtrace").to_string(),
        },
    };
    let rad = dir.join("s.rad");
    std::fs::write(&rad, scene_text).unwrap();
    // The function file is found in the scene's directory; the reference also needs its
    // own library (rayinit.cal) on RAYPATH.
    let raypath = match (bin_dir, std::env::var("RADIANCE_REF_LIB")) {
        (Some(_), Ok(lib)) => format!(".:{lib}"),
        _ => ".".to_string(),
    };
    let oct = Command::new(prog("oconv"))
        .current_dir(dir)
        .env("RAYPATH", &raypath)
        .arg(&rad)
        .output()
        .unwrap();
    assert!(
        oct.status.success(),
        "{}",
        String::from_utf8_lossy(&oct.stderr)
    );
    let octree = dir.join("s.oct");
    std::fs::write(&octree, &oct.stdout).unwrap();
    let t = theta.to_radians();
    let ray = format!(
        "{:.17} 0 {:.17} {:.17} 0 {:.17}\n",
        -5.0 * t.sin(),
        5.0 * t.cos(),
        t.sin(),
        -t.cos()
    );
    let mut child = Command::new(prog("rtrace"))
        .current_dir(dir)
        .env("RAYPATH", &raypath)
        .args([
            "-h", "-ov", "-ab", "0", "-dj", "0", "-ds", "0", "-st", "1", "-ld-",
        ])
        .arg(&octree)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(ray.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

const LOBE_CAL: &str = "{ the seed paper's Table 1 }\nashik2_lobe_theta1 = 12;\n\
    ashik2_lobe_n1 = 3500;\nashik2_lobe_theta2 = 76;\nashik2_lobe_n2 = 175;\n";

fn ashik2(funcfile: &str, exponent: f64) -> String {
    format!(
        "void ashik2 panel 4 1 0 0 {funcfile} 0 8 .0867 .0867 .0867 .0558 .0558 .0558 \
         {exponent:.17} {exponent:.17}\n"
    )
}

#[test]
fn lobe_argument_gives_the_plain_ashik2_of_its_exponent_at_each_angle() {
    let dir = tempfile::tempdir().unwrap();
    let lobe = LobeByIncidence::new(12.0, 3500.0, 76.0, 175.0).unwrap();
    std::fs::write(dir.path().join("pvlobe.cal"), LOBE_CAL).unwrap();
    for theta in [12.0, 45.0, 76.0] {
        let exponent = 3500.0 * lobe.scale(f64::to_radians(theta).cos());
        let with_lobe = value(
            None,
            dir.path(),
            &scene(&ashik2("pvlobe.cal", 3500.0), theta),
            theta,
        );
        let plain = value(
            None,
            dir.path(),
            &scene(&ashik2(".", exponent), theta),
            theta,
        );
        // rtrace prints 6 significant digits: equal to 1e-5 relative.
        assert!(
            (with_lobe / plain - 1.0).abs() < 1e-5,
            "{theta} deg: {with_lobe} against {plain} (exponent {exponent})"
        );
        // and the lobe changes something away from 12 degrees (the test can fail).
        if theta > 12.0 {
            let fixed = value(None, dir.path(), &scene(&ashik2(".", 3500.0), theta), theta);
            assert!(
                (with_lobe / fixed - 1.0).abs() > 0.01,
                "{theta}: {with_lobe} {fixed}"
            );
        }
    }
}

#[test]
fn reference_ashik2_ignores_the_lobe_arguments() {
    let Some(bin) = rad_testkit::reference_bin("reference_ashik2_ignores_the_lobe_arguments")
    else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pvlobe.cal"), LOBE_CAL).unwrap();
    let bin = bin.as_path();
    let theta = 76.0;
    let with_ints = value(
        Some(bin),
        dir.path(),
        &scene(&ashik2("pvlobe.cal", 3500.0), theta),
        theta,
    );
    let plain = value(
        Some(bin),
        dir.path(),
        &scene(&ashik2(".", 3500.0), theta),
        theta,
    );
    assert_eq!(with_ints, plain);
    // and ours, without the lobe arguments, agrees with the reference to its 6 digits
    let ours = value(None, dir.path(), &scene(&ashik2(".", 3500.0), theta), theta);
    assert!((ours / plain - 1.0).abs() < 1e-5, "{ours} {plain}");
}
