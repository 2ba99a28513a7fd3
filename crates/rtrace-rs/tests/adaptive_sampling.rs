//! rpict's adaptive sampling at coarse -ps settings: Radiance's `rad` asks for -ps 8 at
//! QUALITY=low, where rpict's sample-density bookkeeping reads one entry past its row
//! (it panicked here once); every pixel must come out.

use rad_picture::Picture;
use std::path::PathBuf;
use std::process::Command;

#[test]
fn coarse_pixel_sampling_renders_every_width() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    for (ps, x) in [(8, 128), (8, 333), (12, 128), (16, 200), (30, 64)] {
        let out = Command::new(env!("CARGO_BIN_EXE_rpict"))
            .current_dir(&root)
            .args([
                "-vp", "0", "-8", "6", "-vd", "0", "1", "-0.7", "-vh", "70", "-vv", "60",
            ])
            .args([
                "-ps",
                &ps.to_string(),
                "-x",
                &x.to_string(),
                "-y",
                &x.to_string(),
            ])
            .arg("fixtures/scenes/mirrors.rad")
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "-ps {ps} -x {x}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let p = Picture::read_from(&out.stdout[..], "rpict output").unwrap();
        // -vh 70 -vv 60 in an x by x box: the width is x (the height follows the aspect)
        assert_eq!(p.width, x, "-ps {ps}");
        assert!(p.pixels.iter().all(|c| c.iter().all(|v| v.is_finite())));
    }
}
