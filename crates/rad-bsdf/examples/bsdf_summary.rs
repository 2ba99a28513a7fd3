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
            ("Interior Refl", b.r_lamb_front, &b.rf),
            ("Exterior Refl", b.r_lamb_back, &b.rb),
            ("Int->Ext Trans", b.t_lamb_front, &b.tf),
            ("Ext->Int Trans", b.t_lamb_back, &b.tb),
        ];
        for (name, lamb, df) in rows {
            match df {
                Some(d) => println!(
                    "{name}\t{:4.1}\t{:5.1}%\t{:.2} deg",
                    100.0 * lamb,
                    100.0 * d.max_hemi,
                    (d.min_proj_sa / PI).sqrt() * (360.0 / PI)
                ),
                None => println!("{name}\t{:4.1}\t0.0%\t180 deg", 100.0 * lamb),
            }
        }
    }
}
