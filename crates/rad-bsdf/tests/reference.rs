//! rad-bsdf against the reference Radiance 6.0a: checkBSDF's summary of every fixture file
//! (Lambertian parts, largest directional hemispherical value, smallest resolution angle)
//! and 6.0a's message for every bad file of fixtures/bsdf/bad (goldens of
//! scripts/golden-bsdf.sh).

use rad_bsdf::{Bsdf, Df};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn load(rel: &str) -> Result<Bsdf, rad_bsdf::BsdfError> {
    let name = Path::new(rel)
        .file_name()
        .unwrap()
        .to_str()
        .unwrap()
        .to_string();
    Bsdf::load(&repo().join(rel), &name)
}

/// One component row of checkBSDF: Lambertian X Y Z %, max. total directional %, min.
/// angle.
struct Row {
    lamb: [f64; 3],
    total: f64,
    angle: f64,
}

fn parse_checkbsdf(text: &str) -> Vec<(String, Vec<Row>)> {
    let mut out: Vec<(String, Vec<Row>)> = Vec::new();
    let mut in_table = false;
    for line in text.lines() {
        if line.starts_with("Component\t") {
            // the component table, not the reciprocity table after it
            in_table = line.contains("Lambertian");
            continue;
        }
        if let Some(f) = line.strip_prefix("File: '") {
            out.push((f.trim_end_matches('\'').to_string(), Vec::new()));
            continue;
        }
        let names = [
            "Interior Refl\t",
            "Exterior Refl\t",
            "Int->Ext Trans\t",
            "Ext->Int Trans\t",
        ];
        if !in_table || !names.iter().any(|n| line.starts_with(n)) {
            continue;
        }
        let cols: Vec<&str> = line.split('\t').filter(|c| !c.is_empty()).collect();
        let xyz: Vec<f64> = cols[1]
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        let total: f64 = cols[2].trim().trim_end_matches('%').parse().unwrap();
        let angle: f64 = cols[3].trim().trim_end_matches(" deg").parse().unwrap();
        out.last_mut().unwrap().1.push(Row {
            lamb: [xyz[0], xyz[1], xyz[2]],
            total,
            angle,
        });
    }
    out
}

#[test]
fn components_match_checkbsdf_of_radiance_60a() {
    let text = std::fs::read_to_string(repo().join("fixtures/golden/bsdf/checkBSDF.txt")).unwrap();
    let files = parse_checkbsdf(&text);
    assert_eq!(files.len(), 12);
    for (file, rows) in files {
        let b = load(&file).unwrap_or_else(|e| panic!("{file}: {e}"));
        let ours: [((f64, rad_bsdf::Xy), &Option<Df>); 4] = [
            (b.lamb(true, true), &b.rf),
            (b.lamb(true, false), &b.rb),
            (b.lamb(false, true), &b.tf),
            (b.lamb(false, false), &b.tb),
        ];
        assert_eq!(rows.len(), 4, "{file}");
        for (k, (row, ((lamb, xy), df))) in rows.iter().zip(ours).enumerate() {
            // checkBSDF prints one decimal of a percentage: half a unit of it (the
            // coloured files' X and Z too: their Lambertian Z of 8.9 % is 6.0a's minimum
            // over randomly rounded chromaticities, 9.0 % unrounded)
            let xyz = rad_bsdf::color::xyz(xy, 100.0 * lamb);
            for (ch, (ours, theirs)) in xyz.iter().zip(row.lamb).enumerate() {
                assert!(
                    (ours - theirs).abs() <= 0.05 + 1e-9,
                    "{file} row {k} lamb channel {ch}: {ours} vs {theirs}"
                );
            }
            match df {
                Some(d) => {
                    // 6.0a's "Max. Tot. Dir" is the Lambertian part plus the largest
                    // directional hemispherical value of the rest, to 0.1 %
                    let tot = 100.0 * (lamb + d.max_hemi);
                    assert!(
                        (tot - row.total).abs() <= 0.05 + 1e-6,
                        "{file} row {k}: {tot} vs {}",
                        row.total
                    );
                    // two decimals of a degree
                    let ang = (d.min_proj_sa / PI).sqrt() * (360.0 / PI);
                    assert!(
                        (ang - row.angle).abs() <= 0.005 + 1e-9,
                        "{file} row {k}: {ang} vs {}",
                        row.angle
                    );
                }
                None => assert_eq!(row.angle, 180.0, "{file} row {k}: 6.0a has a component"),
            }
        }
    }
}

#[test]
fn bad_files_give_the_messages_of_radiance_60a() {
    let text = std::fs::read_to_string(repo().join("fixtures/golden/bsdf/bad.err")).unwrap();
    let mut n = 0;
    for line in text.lines() {
        let (file, msg) = line.split_once(": rtrace: ").unwrap();
        let rel = format!("fixtures/bsdf/bad/{file}");
        let res = load(&rel);
        if let Some(m) = msg.strip_prefix("fatal - ") {
            let e = res
                .err()
                .unwrap_or_else(|| panic!("{file}: loads, 6.0a says {m}"))
                .to_string();
            if let Some((head, _)) = m.split_once(" [error near line") {
                // an XML syntax error: 6.0a's words are ezxml's; the class, the file and
                // where the error was are the same
                let head = head.replace(&format!("\"./{file}\""), "");
                let ours = e.replace(&format!("\"{}\"", repo().join(&rel).display()), "");
                assert!(
                    ours.starts_with(&head) && ours.contains("[error near line"),
                    "{file}: {ours}"
                );
            } else {
                assert_eq!(e, m, "{file}");
            }
        } else {
            let w = msg.strip_prefix("warning - ").unwrap();
            let b = res.unwrap();
            assert_eq!(b.over_unity_warnings(), vec![w.to_string()], "{file}");
            assert!(b.warnings.iter().any(|w| w.contains("negative")), "{file}");
        }
        n += 1;
    }
    assert_eq!(n, 13);
}

#[test]
fn template_files_of_the_library_have_no_data() {
    for f in ["WINDOW6BSDFt.xml", "minimalBSDFt.xml"] {
        let e = load(&format!("fixtures/bsdf/{f}")).unwrap_err().to_string();
        let name = f.trim_end_matches(".xml");
        // 6.0a: rtrace: fatal - File format error: BSDF "WINDOW6BSDFt": missing IncidentDataStructure
        assert_eq!(
            e,
            format!("File format error: BSDF \"{name}\": missing IncidentDataStructure")
        );
    }
}
