//! Print what checkBSDF prints of a BSDF file's components (Lambertian part, largest
//! directional hemispherical value, smallest angle of its resolution), to compare.
//!
//!   cargo run --release -p rad-bsdf --example bsdf_summary -- file.xml ...

use std::f64::consts::PI;

fn main() {
    for f in std::env::args().skip(1) {
        let b = match rad_bsdf::Bsdf::load(std::path::Path::new(&f), &f) {
            Ok(b) => b,
            Err(e) => {
                eprintln!("bsdf_summary: fatal - {e}");
                std::process::exit(1);
            }
        };
        println!("File: '{f}'");
        for w in &b.warnings {
            println!("warning: {w}");
        }
        let rows = [
            ("Interior Refl", b.lamb(true, true), &b.rf),
            ("Exterior Refl", b.lamb(true, false), &b.rb),
            ("Int->Ext Trans", b.lamb(false, true), &b.tf),
            ("Ext->Int Trans", b.lamb(false, false), &b.tb),
        ];
        for (name, (y, xy), df) in rows {
            let [lx, ly, lz] = rad_bsdf::color::xyz(xy, 100.0 * y);
            let lamb = format!("{lx:4.1} {ly:4.1} {lz:4.1}");
            match df {
                Some(d) => println!(
                    "{name}\t{lamb}\t{:5.1}%\t{:.2} deg",
                    100.0 * (y + d.max_hemi),
                    (d.min_proj_sa / PI).sqrt() * (360.0 / PI)
                ),
                None => println!("{name}\t{lamb}\t0.0%\t180 deg"),
            }
        }
    }
}
