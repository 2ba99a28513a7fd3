//! Our oconv's octrees against the reference 6.0a's, byte for byte: every case of
//! fixtures/golden/oconv/cases.txt (the NREL test suite's octrees and variants with -f -n -r
//! -b -i, and our fixtures), made by scripts/golden-oconv.sh.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

#[test]
fn octrees_are_the_reference_ones_byte_for_byte() {
    let root = root();
    let g = root.join("fixtures/golden/oconv");
    let cases = std::fs::read_to_string(g.join("cases.txt")).unwrap();
    let tmp = std::env::temp_dir().join(format!("oconv-golden-{}", std::process::id()));
    let mut differ = Vec::new();
    let mut n = 0;
    for line in cases.lines().filter(|l| !l.trim().is_empty()) {
        let w: Vec<&str> = line.split_whitespace().collect();
        let (dir, out, args) = (w[0], w[1], &w[2..]);
        // the folder the case runs in, prepared as the script prepared it
        let cwd = if dir == "." {
            root.clone()
        } else {
            let d = tmp.join(dir);
            if !d.exists() {
                if dir == "renders" {
                    copy_dir(&root.join("fixtures/radiance-test/renders"), &d);
                    copy_dir(&g.join("renders-extra"), &d);
                } else {
                    copy_dir(&root.join("fixtures").join(dir), &d);
                }
            }
            d
        };
        let o = Command::new(env!("CARGO_BIN_EXE_oconv"))
            .args(args)
            .current_dir(&cwd)
            .env("RAYPATH", ".")
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "oconv {}: {}",
            args.join(" "),
            String::from_utf8_lossy(&o.stderr)
        );
        if dir != "." {
            // a later case may add to this octree with -i
            std::fs::write(cwd.join(out), &o.stdout).unwrap();
        }
        let want = std::fs::read(g.join(out)).unwrap();
        if o.stdout != want {
            differ.push(format!(
                "{out} ({} bytes, the reference's {})",
                o.stdout.len(),
                want.len()
            ));
        }
        n += 1;
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(n >= 29, "only {n} cases");
    assert!(differ.is_empty(), "differ from 6.0a: {differ:?}");
}

#[test]
fn bad_input_octree_is_refused() {
    let tmp = std::env::temp_dir().join(format!("oconv-bad-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::write(
        tmp.join("a.rad"),
        "void plastic m 0 0 5 .5 .5 .5 0 0\nm sphere s 0 0 4 0 0 0 1\n",
    )
    .unwrap();
    // a damaged tree after a valid prefix: readoct's message and a failure, no panic
    let good = Command::new(env!("CARGO_BIN_EXE_oconv"))
        .arg("-f")
        .arg("a.rad")
        .current_dir(&tmp)
        .output()
        .unwrap();
    assert!(good.status.success());
    let mut bad = good.stdout.clone();
    let pre = rtrace_rs::octree_file::read_prefix(&bad).unwrap();
    bad[pre.body] = 7;
    std::fs::write(tmp.join("bad.oct"), &bad).unwrap();
    bad.truncate(pre.body + 3);
    std::fs::write(tmp.join("short.oct"), &bad).unwrap();
    for f in ["bad.oct", "short.oct"] {
        let o = Command::new(env!("CARGO_BIN_EXE_oconv"))
            .args(["-i", f, "a.rad"])
            .current_dir(&tmp)
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && e.contains("oconv: fatal"),
            "{f}: {e}"
        );
    }
    // undefined modifier: readobj's message
    std::fs::write(tmp.join("u.rad"), "nomat sphere s 0 0 4 0 0 0 1\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_oconv"))
        .arg("u.rad")
        .current_dir(&tmp)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && e.contains("(u.rad): undefined modifier \"nomat\""),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}
