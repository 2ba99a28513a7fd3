//! rpict's command line: its own options and the rendering options with rpict's
//! defaults, parsed as rpmain.c parses them, and the -defaults listing.

use super::*;

/// rpict's own options and the rendering options, with rpict's defaults.
#[derive(Debug, Clone)]
pub struct RpictOptions {
    pub render: RenderOptions,
    pub view: View,
    /// -x -y: maximum resolution.
    pub hresolu: i64,
    pub vresolu: i64,
    /// -pa: pixel aspect ratio (0: whatever the view gives).
    pub pixaspect: f64,
    /// -ps: pixel sample spacing.
    pub psample: i64,
    /// -pt: interpolation threshold.
    pub maxdiff: f64,
    /// -pj: pixel jitter.
    pub dstrpix: f64,
    /// -pm: motion blur (sequences only).
    pub mblur: f64,
    /// -pd: depth-of-field aperture.
    pub dblur: f64,
    /// -t: seconds between progress reports.
    pub ralrm: u64,
    /// -o: output file (a %d pattern with -S).
    pub outfile: Option<String>,
    /// -r / -ro: recover file.
    pub recover: Option<String>,
    /// -z: distance file.
    pub zfile: Option<String>,
    /// -S: first frame number of a view sequence read from stdin (0: no sequence).
    pub seqstart: i64,
    /// -e: error file (takes over the standard error).
    pub errfile: Option<String>,
    /// -w: warnings on.
    pub warnings: bool,
    pub octree: Option<String>,
    /// The command line as rpict records it in the header (printargs up to the octree).
    pub command_line: String,
}

/// The rendering options with rpict's defaults (rpict.c, and the -defaults list of the
/// reference rpict 6.0a: -lw 1e-4).
pub fn rpict_render_defaults() -> RenderOptions {
    RenderOptions {
        rand_samp: false,
        dstrsrc: 0.0,
        shadthresh: 0.05,
        shadcert: 0.5,
        directrelay: 1,
        vspretest: 512,
        directvis: true,
        srcsizerat: 0.25,
        specthresh: 0.15,
        specjitter: 1.0,
        maxdepth: 7,
        minweight: 1e-4,
        ambacc: 0.2,
        ambres: 64,
        ambdiv: 512,
        ambssamp: 128,
        ambounce: 0,
        ..RenderOptions::default()
    }
}

impl Default for RpictOptions {
    fn default() -> Self {
        RpictOptions {
            render: rpict_render_defaults(),
            view: View::default(),
            hresolu: 512,
            vresolu: 512,
            pixaspect: 1.0,
            psample: 4,
            maxdiff: 0.05,
            dstrpix: 0.67,
            mblur: 0.0,
            dblur: 0.0,
            ralrm: 0,
            outfile: None,
            recover: None,
            zfile: None,
            seqstart: 0,
            errfile: None,
            warnings: true,
            octree: None,
            command_line: String::new(),
        }
    }
}

/// What the command line asks for.
#[derive(Debug)]
pub enum Command {
    Render(Box<RpictOptions>),
    /// -defaults / -help: the text to print.
    Defaults(String),
    Version,
}

pub(super) fn badopt(a: &str) -> RpictError {
    err(format!("command line error at '{a}'"))
}

pub(super) fn need<'a>(argv: &'a [String], i: usize, a: &str) -> Result<&'a str, RpictError> {
    argv.get(i).map(String::as_str).ok_or_else(|| badopt(a))
}

pub(super) fn need_int(argv: &[String], i: usize, a: &str) -> Result<i64, RpictError> {
    need(argv, i, a)?.parse::<i64>().map_err(|_| badopt(a))
}

pub(super) fn need_real(argv: &[String], i: usize, a: &str) -> Result<f64, RpictError> {
    need(argv, i, a)?
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| badopt(a))
}

/// Parse rpict's command line (without the program name), in rpmain.c's order: the
/// rendering options, then the view options, then rpict's own.
/// `@file` and `$VARIABLE` arguments are expanded where rpmain.c expands them (each
/// option position and the octree's); a failed expansion is a system error (exit 2).
pub fn parse_args(argv: &[String]) -> Result<Command, RpictError> {
    let mut o = RpictOptions::default();
    let mut i = 0;
    let mut expanded = argv.to_vec();
    let mut expander = rad_cli::expandarg::Expander::new(expanded.len());
    loop {
        if let Err(e) = expander.expand_at(&mut expanded, i) {
            rad_cli::expandarg::exit_system(e);
        }
        if i >= expanded.len() {
            break;
        }
        let argv: &[String] = &expanded;
        let a = argv[i].as_str();
        if !a.starts_with('-') || a == "-" {
            break;
        }
        if a == "-version" {
            return Ok(Command::Version);
        }
        if a == "-defaults" || a == "-help" {
            return Ok(Command::Defaults(defaults_text(&o)));
        }
        match o.render.parse_option(&argv[i..]) {
            Ok(Some(n)) => {
                i += n + 1;
                continue;
            }
            Ok(None) => {}
            Err(e) => return Err(err(e.to_string())),
        }
        if a.starts_with("-v") && a != "-vf" {
            match o.view.parse_option(&argv[i..]) {
                Ok(Some(n)) => {
                    i += n;
                    continue;
                }
                Ok(None) => {}
                Err(_) => return Err(badopt(a)),
            }
        }
        let b = a.as_bytes();
        let exact = |len: usize| {
            if a.len() == len {
                Ok(())
            } else {
                Err(badopt(a))
            }
        };
        match b.get(1).copied() {
            Some(b'v') if a == "-vf" => {
                let f = need(argv, i + 1, a)?;
                let data =
                    std::fs::read(f).map_err(|_| err(format!("cannot open view file \"{f}\"")))?;
                // A picture's header holds its view (Radiance viewfile): stop at its end.
                let end = if data.starts_with(b"#?") {
                    data.windows(2)
                        .position(|w| w == b"\n\n")
                        .unwrap_or(data.len())
                } else {
                    data.len()
                };
                let text = String::from_utf8_lossy(&data[..end]);
                let mut v = o.view.clone();
                if v.scan_view_lenient(&text) == 0 {
                    return Err(err(format!("bad view file \"{f}\"")));
                }
                o.view = v;
                i += 2;
            }
            Some(b'p') => {
                exact(3)?;
                match b[2] {
                    b's' => o.psample = need_int(argv, i + 1, a)?,
                    b't' => o.maxdiff = need_real(argv, i + 1, a)?,
                    b'j' => o.dstrpix = need_real(argv, i + 1, a)?,
                    b'a' => o.pixaspect = need_real(argv, i + 1, a)?,
                    b'm' => o.mblur = need_real(argv, i + 1, a)?,
                    b'd' => o.dblur = need_real(argv, i + 1, a)?,
                    _ => return Err(badopt(a)),
                }
                i += 2;
            }
            Some(b'x') => {
                exact(2)?;
                o.hresolu = need_int(argv, i + 1, a)?;
                i += 2;
            }
            Some(b'y') => {
                exact(2)?;
                o.vresolu = need_int(argv, i + 1, a)?;
                i += 2;
            }
            Some(b'S') => {
                exact(2)?;
                o.seqstart = need_int(argv, i + 1, a)?;
                i += 2;
            }
            Some(b'o') => {
                exact(2)?;
                o.outfile = Some(need(argv, i + 1, a)?.to_string());
                i += 2;
            }
            Some(b'z') => {
                exact(2)?;
                o.zfile = Some(need(argv, i + 1, a)?.to_string());
                i += 2;
            }
            Some(b'r') => {
                let f = need(argv, i + 1, a)?.to_string();
                if a == "-ro" {
                    o.outfile = Some(f.clone());
                } else {
                    exact(2)?;
                }
                o.recover = Some(f);
                i += 2;
            }
            Some(b't') => {
                exact(2)?;
                o.ralrm = need_int(argv, i + 1, a)?.max(0) as u64;
                i += 2;
            }
            Some(b'w') => {
                // rpict -w: warnings on/off (a bare -w toggles them).
                o.warnings = rad_cli::bool_switch(a, 2, o.warnings).ok_or_else(|| badopt(a))?;
                i += 1;
            }
            Some(b'P') if a == "-P" || a == "-PP" => {
                return Err(err(format!(
                    "persist mode ({a}) is not supported: run one rpict per rendering"
                )));
            }
            Some(b'e') => {
                exact(2)?;
                o.errfile = Some(need(argv, i + 1, a)?.to_string());
                i += 2;
            }
            _ => return Err(badopt(a)),
        }
    }
    let argv: &[String] = &expanded;
    let mut words = vec![rad_cli::progname()];
    words.extend(argv[..i].iter().cloned());
    o.command_line = words.join(" ");
    match argv.len() - i {
        0 => o.octree = None,
        1 => o.octree = Some(argv[i].clone()),
        _ => return Err(badopt(&argv[i + 1])),
    }
    if o.seqstart > 0 && o.octree.is_none() {
        return Err(err("missing octree argument"));
    }
    Ok(Command::Render(Box::new(o)))
}

/// rpict -defaults (rpmain.c printdefaults, then the rendering options).
pub fn defaults_text(o: &RpictOptions) -> String {
    let v = &o.view;
    let vname = match v.vtype {
        ViewType::Perspective => "perspective",
        ViewType::Parallel => "parallel",
        ViewType::Hemispherical => "hemispherical",
        ViewType::Angular => "angular",
        ViewType::Cylindrical => "cylindrical",
        ViewType::Planisphere => "planisphere",
    };
    let mut s = String::new();
    s += &format!("-vt{}\t\t\t\t# view type {}\n", v.vtype.letter(), vname);
    s += &format!(
        "-vp {:.6} {:.6} {:.6}\t# view point\n",
        v.vp.x, v.vp.y, v.vp.z
    );
    s += &format!(
        "-vd {:.6} {:.6} {:.6}\t# view direction\n",
        v.vd.x, v.vd.y, v.vd.z
    );
    s += &format!("-vu {:.6} {:.6} {:.6}\t# view up\n", v.vu.x, v.vu.y, v.vu.z);
    s += &format!("-vh {:.6}\t\t\t# view horizontal size\n", v.horiz);
    s += &format!("-vv {:.6}\t\t\t# view vertical size\n", v.vert);
    s += &format!("-vo {:.6}\t\t\t# view fore clipping plane\n", v.fore);
    s += &format!("-va {:.6}\t\t\t# view aft clipping plane\n", v.aft);
    s += &format!("-vs {:.6}\t\t\t# view shift\n", v.hoff);
    s += &format!("-vl {:.6}\t\t\t# view lift\n", v.voff);
    s += &format!("-x  {:<9}\t\t\t# x resolution\n", o.hresolu);
    s += &format!("-y  {:<9}\t\t\t# y resolution\n", o.vresolu);
    s += "-pRGB\t\t\t\t# standard RGB color output\n";
    s += &format!("-pa {:.6}\t\t\t# pixel aspect ratio\n", o.pixaspect);
    s += &format!("-pj {:.6}\t\t\t# pixel jitter\n", o.dstrpix);
    s += &format!("-pm {:.6}\t\t\t# pixel motion\n", o.mblur);
    s += &format!("-pd {:.6}\t\t\t# pixel depth-of-field\n", o.dblur);
    s += &format!("-ps {:<9}\t\t\t# pixel sample\n", o.psample);
    s += &format!("-pt {:.6}\t\t\t# pixel threshold\n", o.maxdiff);
    s += &format!("-t  {:<9}\t\t\t# time between reports\n", o.ralrm);
    s += if o.warnings {
        "-w+\t\t\t\t# warning messages on\n"
    } else {
        "-w-\t\t\t\t# warning messages off\n"
    };
    s += &o.render.defaults_text();
    s
}
