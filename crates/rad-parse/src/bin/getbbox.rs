//! getbbox: bounding box of Radiance scene files (drop-in for Radiance's `getbbox -h -w`).

use std::io::Write;
use std::process::ExitCode;

use rad_cli::cfmt::Spec;
use rad_parse::bbox::{BoundingBox, BoxContext};
use rad_parse::load::{read_inputs, ReadOptions};

fn main() -> ExitCode {
    rad_cli::run(|| -> Result<(), String> {
        let argv: Vec<String> = std::env::args_os()
            .skip(1)
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        let (mut nowarn, mut nohead) = (false, false);
        let mut i = 0;
        // Radiance getbbox looks only at the second character of each leading option
        // and stops at the first it does not know (which is then read as a file).
        while i < argv.len() && argv[i].starts_with('-') {
            match argv[i].as_bytes().get(1) {
                Some(b'w') => nowarn = true,
                Some(b'h') => nohead = true,
                _ => break,
            }
            i += 1;
        }
        let mut inputs: Vec<String> = argv[i..].to_vec();
        if inputs.is_empty() {
            inputs.push("-".into());
        }
        let prog = rad_cli::progname();
        let mut ctx = BoxContext::from_env(Box::new(move |msg: &str| {
            if !nowarn {
                eprintln!("{prog}: warning - {msg}");
            }
        }));
        let mut bb = BoundingBox::default();
        // Radiance getbbox reads alias targets with fscanf("%*s") (readobj2).
        let opts = ReadOptions {
            getbbox_alias_targets: true,
            ..ReadOptions::default()
        };
        read_inputs(&inputs, &opts, &mut |p| bb.add(p, &mut ctx)).map_err(|e| e.to_string())?;
        let mut out = String::new();
        if !nohead {
            out.push_str("     xmin      xmax      ymin      ymax      zmin      zmax\n");
        }
        let vals = [bb.min.x, bb.max.x, bb.min.y, bb.max.y, bb.min.z, bb.max.z];
        // getbbox prints each bound with %9g.
        for (k, &v) in vals.iter().enumerate() {
            if k > 0 {
                out.push(' ');
            }
            Spec::g(6).width(9).write(&mut out, v);
        }
        out.push('\n');
        std::io::stdout()
            .write_all(out.as_bytes())
            .map_err(|e| format!("write error: {e}"))
    })
}
