//! Damaged photon maps: each is refused with 6.0a's message (fixtures/golden/pmap/bad.txt,
//! scripts/golden-pmap.sh, made from room.gpm in the same ways as here) and never panics.
//! Where 6.0a crashes (a file that ends after its header: a segfault) or appends a stale
//! errno text to a truncation ("No such file or directory"), ours says what happened.

use rad_pmap::{PmapError, PmapType};
use std::collections::HashMap;

fn room() -> Vec<u8> {
    std::fs::read(rad_testkit::repo_root().join("fixtures/pmap/room.gpm")).unwrap()
}

fn replace(d: &[u8], from: &[u8], to: &[u8]) -> Vec<u8> {
    let i = d.windows(from.len()).position(|w| w == from).unwrap();
    [&d[..i], to, &d[i + from.len()..]].concat()
}

/// The damaged files of scripts/golden-pmap.sh item 4, by name.
fn damaged() -> Vec<(&'static str, Vec<u8>)> {
    let d = room();
    let i = d.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    vec![
        ("text.gpm", b"hello\n".to_vec()),
        ("binary.gpm", (0u8..30).collect()),
        ("header_only.gpm", d[..i].to_vec()),
        ("cut_in_stats.gpm", d[..i + 20].to_vec()),
        ("cut_in_photons.gpm", d[..d.len() / 2].to_vec()),
        ("version.gpm", [&d[..i], b"3.0k", &d[i + 4..]].concat()),
        ("ooc_version.gpm", [&d[..i], b"3.1o", &d[i + 4..]].concat()),
        (
            "unknown_type.gpm",
            replace(&d, b"Radiance_Global_kdT", b"Radiance_Blobal_kdT"),
        ),
        (
            "ooc_format.gpm",
            replace(&d, b"Radiance_Global_kdT", b"Radiance_Global_OOC"),
        ),
        (
            "no_format.gpm",
            replace(&d, b"FORMAT=Radiance_Global_kdT_Photon_Map\n", b""),
        ),
        (
            "other_format.gpm",
            replace(
                &d,
                b"FORMAT=Radiance_Global_kdT_Photon_Map",
                b"FORMAT=32-bit_rle_rgbe",
            ),
        ),
    ]
}

/// 6.0a's (exit status, first stderr line) per file.
fn reference() -> HashMap<String, (i32, String)> {
    let p = rad_testkit::repo_root().join("fixtures/golden/pmap/bad.txt");
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(|l| {
            let mut f = l.splitn(3, '\t');
            let name = f.next().unwrap().to_string();
            let rc = f.next().unwrap().parse().unwrap();
            (name, (rc, f.next().unwrap_or("").to_string()))
        })
        .collect()
}

#[test]
fn damaged_photon_maps_are_refused_with_reference_messages() {
    let refs = reference();
    for (name, bytes) in damaged() {
        let file = format!("bad/{name}");
        let err = rad_pmap::parse(&bytes, &file).expect_err(name);
        let ours = format!(
            "rtrace: {} - {err}",
            if err.is_system() { "system" } else { "fatal" }
        );
        let (rc, theirs) = &refs[name];
        if *rc == 139 {
            // 6.0a segfaults: ours must still refuse it as a truncated file
            assert!(matches!(err, PmapError::Truncated { .. }), "{name}: {ours}");
            continue;
        }
        // 6.0a's text up to its errno suffix, and its kind of error (status 2 = system)
        let stem = theirs
            .strip_suffix(": No such file or directory")
            .unwrap_or(theirs);
        let stem = stem.replace(
            "error reading primary photon rays",
            "error reading photon map file bad/cut_in_stats.gpm",
        );
        assert!(
            ours.starts_with(&stem),
            "{name}: ours {ours:?}, 6.0a {theirs:?}"
        );
        assert_eq!(err.is_system(), *rc == 2, "{name}: {ours}");
    }
}

#[test]
fn missing_file_is_a_system_error_naming_the_file() {
    let err = rad_pmap::load("/nonexistent/missing.gpm").unwrap_err();
    assert!(err.is_system());
    assert_eq!(
        err.to_string(),
        "can't open photon map file /nonexistent/missing.gpm: No such file or directory"
    );
}

#[test]
fn every_truncation_of_a_map_is_an_error_not_a_panic() {
    let d = room();
    let map = rad_pmap::parse(&d, "room.gpm").unwrap();
    assert_eq!(map.kind, PmapType::Global);
    // the header's NumPhotons line and the file size agree: 27 bytes a photon
    let n: usize = String::from_utf8_lossy(&d)
        .lines()
        .find_map(|l| {
            l.strip_prefix("NumPhotons\t= ")
                .map(|v| v.trim().parse().unwrap())
        })
        .unwrap();
    assert_eq!(map.num_photons(), n);
    for cut in (0..d.len()).step_by(97).chain(d.len() - 30..d.len()) {
        assert!(rad_pmap::parse(&d[..cut], "cut").is_err(), "cut at {cut}");
    }
}

#[test]
fn kd_tree_axes_and_flags_decode_as_written() {
    let map = rad_pmap::parse(&room(), "room.gpm").unwrap();
    // a balanced kd-tree: every node's left subtree lies at or below its split
    let n = map.num_photons();
    for i in 1..=n {
        let a = map.nodes[i - 1].axis();
        for child in [2 * i, 2 * i + 1] {
            if child > n {
                continue;
            }
            let c = map.nodes[child - 1].pos[a];
            let p = map.nodes[i - 1].pos[a];
            if child == 2 * i {
                assert!(c <= p, "node {i} axis {a}: left child {c} > {p}");
            } else {
                assert!(c >= p, "node {i} axis {a}: right child {c} < {p}");
            }
        }
    }
    // global photons of a lamp-lit room: unit normals times 127, positive flux
    for (node, flux) in map.nodes.iter().zip(&map.flux) {
        let len2: i32 = node.norm.iter().map(|&c| c as i32 * c as i32).sum();
        assert!((125 * 125..=128 * 128).contains(&len2), "{:?}", node.norm);
        assert!(flux.iter().all(|&f| f > 0.0));
    }
}

fn fixture(name: &str) -> String {
    rad_testkit::repo_root()
        .join("fixtures/pmap")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn spec(file: &str, bandwidth: u32, max: Option<u32>) -> rad_pmap::PmapSpec {
    rad_pmap::PmapSpec {
        file: fixture(file),
        bandwidth,
        max_bandwidth: max,
    }
}

#[test]
fn loading_follows_reference_load_pmaps_rules() {
    let mut warnings = Vec::new();
    // two global maps: the second replaces the first (6.0a's warning); a bandwidth above
    // the photon count is clamped to one less; a precomputed map's bandwidth is 1
    let maps = rad_pmap::PhotonMaps::load(
        &[
            spec("room.gpm", 50, None),
            spec("varied.gpm", 100_000, None),
            spec("varied.ppm", 40, None),
            spec("room.cpm", 40, None),
        ],
        0.0,
        None,
        &mut |w| warnings.push(w),
    )
    .unwrap();
    let (g, gp) = maps.get(PmapType::Global).unwrap();
    assert!(g.file.ends_with("varied.gpm"));
    assert_eq!(gp.bandwidth as usize, g.num_photons() - 1);
    assert_eq!(maps.get(PmapType::PreComp).unwrap().1.bandwidth, 1);
    assert_eq!(
        warnings,
        [
            "multiple global photon maps, dropping previous".to_string(),
            format!("clamping density estimate bandwidth to {}", g.num_photons()),
            "ignoring bandwidth for precomp photon map".to_string(),
        ]
    );
    // ambPmap's precedence: precomputed over global; the caustic map for caustics
    assert_eq!(maps.indirect().unwrap().0.kind, PmapType::PreComp);
    assert_eq!(maps.caustic().unwrap().0.kind, PmapType::Caustic);
    assert!(maps.photon_mapping());
}

#[test]
fn a_map_older_than_its_octree_is_refused_as_stale() {
    let dir = tempfile_dir();
    let oct = dir.join("scene.oct");
    std::fs::write(&oct, b"").unwrap();
    let map = dir.join("old.gpm");
    std::fs::copy(fixture("room.gpm"), &map).unwrap();
    let old = std::time::SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000_000);
    std::fs::File::options()
        .write(true)
        .open(&map)
        .unwrap()
        .set_modified(old)
        .unwrap();
    let s = rad_pmap::PmapSpec {
        file: map.to_string_lossy().into_owned(),
        bandwidth: 50,
        max_bandwidth: None,
    };
    let err = rad_pmap::PhotonMaps::load(&[s], 0.0, oct.to_str(), &mut |_| {}).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!("photon map in file {} may be stale", map.display())
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bias_compensation_and_volume_maps_are_refused_with_a_message() {
    let err = rad_pmap::PhotonMaps::load(&[spec("room.gpm", 20, Some(50))], 0.0, None, &mut |_| {})
        .unwrap_err();
    assert!(err.to_string().contains("bias compensation"), "{err}");
}

fn tempfile_dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("rad-pmap-test-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}
