//! The rendering options shared by rtrace and rpict (Radiance's `getrenderopt`): every
//! `-a* -d* -s* -l* -m* -b* -i -u` option, parsed once into [`RenderOptions`].

use std::fmt;

/// Radiance's rendering parameters (ray.h `RAYPARAMS`), with Radiance 6.0a's defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderOptions {
    /// -i: irradiance instead of radiance at the first surface.
    pub do_irrad: bool,
    /// -u: uncorrelated (pure Monte Carlo) sampling.
    pub rand_samp: bool,
    /// -dj: source jitter.
    pub dstrsrc: f64,
    /// -dt: shadow threshold.
    pub shadthresh: f64,
    /// -dc: shadow certainty.
    pub shadcert: f64,
    /// -dr: virtual source relays.
    pub directrelay: i32,
    /// -dp: virtual source pretest density.
    pub vspretest: i32,
    /// -dv: light sources visible.
    pub directvis: bool,
    /// -ds: source subdivision size ratio.
    pub srcsizerat: f64,
    /// -dH: disperse light sources seen through a `dielectric` with a Hartmann constant
    /// (an option of this project, off by default: the reference 6.0a binaries are built
    /// without Radiance's DISPERSE; see [`crate::dispersion`]).
    pub disperse: bool,
    /// -dS: 6.0a's shadow cache (srcobstr.c), an option of this project, off by default:
    /// with it results at -dc below 1 follow 6.0a's but depend on the order rays are
    /// traced in (see [`crate::shadow_cache`]).
    pub shadow_cache: bool,
    /// -me: medium extinction.
    pub cextinction: [f64; 3],
    /// -ma: medium albedo.
    pub salbedo: [f64; 3],
    /// -mg: medium eccentricity.
    pub seccg: f64,
    /// -ms: medium sampling distance.
    pub ssampdist: f64,
    /// -st: specular threshold.
    pub specthresh: f64,
    /// -ss: specular sampling (jitter).
    pub specjitter: f64,
    /// -bv: back face visibility.
    pub backvis: bool,
    /// -lr: maximum reflections (negative: Russian roulette limit).
    pub maxdepth: i32,
    /// -lw: minimum ray weight.
    pub minweight: f64,
    /// -af: ambient file.
    pub ambfile: Option<String>,
    /// -av: ambient value.
    pub ambval: [f64; 3],
    /// -aw: ambient value weight.
    pub ambvwt: i32,
    /// -aa: ambient accuracy.
    pub ambacc: f64,
    /// -ar: ambient resolution.
    pub ambres: i32,
    /// -ad: ambient divisions.
    pub ambdiv: i32,
    /// -as: ambient super-samples.
    pub ambssamp: i32,
    /// -ab: ambient bounces.
    pub ambounce: i32,
    /// -ai/-ae (-aI/-aE): `Some(true)` include list, `Some(false)` exclude list.
    pub ambincl: Option<bool>,
    /// Modifier names of the ambient include/exclude list.
    pub amblist: Vec<String>,
    /// -am: fixed photon search radius (0: adaptive).
    pub pmap_maxdist: f64,
    /// -ap: the photon maps, in command-line order (their types come from the files).
    pub pmaps: Vec<rad_pmap::PmapSpec>,
    /// Warnings of the -ap options, for the program to print (6.0a prints them while it
    /// parses its command line).
    pub pmap_warnings: Vec<String>,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            do_irrad: false,
            rand_samp: true,
            dstrsrc: 0.0,
            shadthresh: 0.03,
            shadcert: 0.75,
            directrelay: 2,
            vspretest: 512,
            directvis: true,
            srcsizerat: 0.2,
            disperse: false,
            shadow_cache: false,
            cextinction: [0.0; 3],
            salbedo: [0.0; 3],
            seccg: 0.0,
            ssampdist: 0.0,
            specthresh: 0.15,
            specjitter: 1.0,
            backvis: true,
            maxdepth: -10,
            minweight: 1e-4,
            ambfile: None,
            ambval: [0.0; 3],
            ambvwt: 0,
            ambacc: 0.1,
            ambres: 256,
            ambdiv: 1024,
            ambssamp: 512,
            ambounce: 0,
            ambincl: None,
            amblist: Vec::new(),
            pmap_maxdist: 0.0,
            pmaps: Vec::new(),
            pmap_warnings: Vec::new(),
        }
    }
}

/// A bad rendering option, worded as Radiance's tools word it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OptionError(pub String);

/// Marks an [`OptionError`] whose text is a message of its own, not an option word.
const OWN_MESSAGE: char = '\u{1}';

impl OptionError {
    /// An option error that 6.0a reports with a message of its own (pmapopt.c's "invalid
    /// max photon search radius") instead of "command line error at ...".
    pub fn fatal(message: &str) -> OptionError {
        OptionError(format!("{OWN_MESSAGE}{message}"))
    }
}

impl fmt::Display for OptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0.strip_prefix(OWN_MESSAGE) {
            Some(m) => f.write_str(m),
            None => write!(f, "command line error at '{}'", self.0),
        }
    }
}

impl std::error::Error for OptionError {}

fn bool_opt(arg: &str, len: usize, cur: bool) -> Result<bool, OptionError> {
    rad_cli::bool_switch(arg, len, cur).ok_or_else(|| OptionError(arg.to_string()))
}

/// An option's number as getrenderopt reads it: `badarg` checks the word is a number
/// (isfltd: no `inf`, `nan` or junk), then atof.
fn num(args: &[String], i: usize) -> Result<f64, OptionError> {
    let opt = &args[0];
    let v = args.get(i).ok_or_else(|| OptionError(opt.clone()))?;
    // badarg's check (isfltd), then atof
    // (an overflow to infinity, which atof would give for 1e400, is refused too)
    let x = rad_cli::cnum::atof(v);
    if !rad_cli::cnum::isfltd(v, b" \t\r\n") || !x.is_finite() {
        return Err(OptionError(opt.clone()));
    }
    Ok(x)
}

fn int(args: &[String], i: usize) -> Result<i32, OptionError> {
    let opt = &args[0];
    let v = args.get(i).ok_or_else(|| OptionError(opt.clone()))?;
    // badarg's check (isintd), then atoi
    if !rad_cli::cnum::isintd(v, b" \t\r\n") {
        return Err(OptionError(opt.clone()));
    }
    Ok(rad_cli::cnum::atoi(v))
}

impl RenderOptions {
    /// `-ap file [bwidth [maxbwidth]]` as 6.0a's getPmapRenderOpt reads it: asking for a
    /// photon map turns `-ab 0` into `-ab 1`; without a bandwidth, 40 with a warning
    /// (returned in `pmap_warnings`); a zero bandwidth, or a maximum not above the
    /// minimum, is a command line error; at most one map per type.
    fn parse_photon_map(&mut self, args: &[String]) -> Result<usize, OptionError> {
        let a = &args[0];
        let is_int = |i: usize| {
            args.get(i)
                .is_some_and(|w| rad_cli::cnum::isintd(w, b" \t\r\n"))
        };
        let Some(file) = args.get(1).filter(|_| a.len() == 3) else {
            return Err(OptionError(a.clone()));
        };
        self.ambounce += i32::from(self.ambounce == 0);
        if self.pmaps.len() >= rad_pmap::PmapType::ALL.len() {
            return Err(OptionError::fatal("too many photon maps"));
        }
        let mut spec = rad_pmap::PmapSpec {
            file: file.clone(),
            bandwidth: rad_pmap::DEFAULT_BANDWIDTH,
            max_bandwidth: None,
        };
        // C's unsigned from atoi: a negative bandwidth wraps (and is clamped on loading)
        let atou = |i: usize| rad_cli::cnum::atoi(&args[i]) as u32;
        let used = if !is_int(2) {
            self.pmap_warnings.push(format!(
                "missing photon lookup bandwidth, defaulting to {}",
                rad_pmap::DEFAULT_BANDWIDTH
            ));
            1
        } else {
            spec.bandwidth = atou(2);
            if spec.bandwidth == 0 {
                return Err(OptionError(a.clone()));
            }
            if is_int(3) {
                let max = atou(3);
                if spec.bandwidth >= max {
                    return Err(OptionError(a.clone()));
                }
                spec.max_bandwidth = Some(max);
                3
            } else {
                2
            }
        };
        self.pmaps.push(spec);
        Ok(used)
    }

    /// If `args[0]` is a rendering option, apply it and return `Some(n)`, the number of
    /// values it consumed after the option word (Radiance getrenderopt's return); `None`
    /// if it is not one of these options (the caller tries its own).
    pub fn parse_option(&mut self, args: &[String]) -> Result<Option<usize>, OptionError> {
        let Some(a) = args.first() else {
            return Ok(None);
        };
        let b = a.as_bytes();
        if b.len() < 2 || b[0] != b'-' {
            return Ok(None);
        }
        let exact = |len: usize| -> Result<(), OptionError> {
            if a.len() != len {
                Err(OptionError(a.clone()))
            } else {
                Ok(())
            }
        };
        let c2 = b.get(2).copied().unwrap_or(0);
        match b[1] {
            b'u' => {
                self.rand_samp = bool_opt(a, 2, self.rand_samp)?;
                Ok(Some(0))
            }
            b'b' if c2 == b'v' => {
                self.backvis = bool_opt(a, 3, self.backvis)?;
                Ok(Some(0))
            }
            b'i' => {
                self.do_irrad = bool_opt(a, 2, self.do_irrad)?;
                Ok(Some(0))
            }
            b'd' => match c2 {
                b't' => {
                    exact(3)?;
                    self.shadthresh = num(args, 1)?;
                    Ok(Some(1))
                }
                b'c' => {
                    exact(3)?;
                    self.shadcert = num(args, 1)?;
                    Ok(Some(1))
                }
                b'j' => {
                    exact(3)?;
                    self.dstrsrc = num(args, 1)?;
                    Ok(Some(1))
                }
                b'r' => {
                    exact(3)?;
                    self.directrelay = int(args, 1)?;
                    Ok(Some(1))
                }
                b'p' => {
                    exact(3)?;
                    self.vspretest = int(args, 1)?;
                    Ok(Some(1))
                }
                b'v' => {
                    self.directvis = bool_opt(a, 3, self.directvis)?;
                    Ok(Some(0))
                }
                b'H' => {
                    self.disperse = bool_opt(a, 3, self.disperse)?;
                    Ok(Some(0))
                }
                b'S' => {
                    self.shadow_cache = bool_opt(a, 3, self.shadow_cache)?;
                    Ok(Some(0))
                }
                b's' => {
                    exact(3)?;
                    self.srcsizerat = num(args, 1)?;
                    Ok(Some(1))
                }
                _ => Ok(None),
            },
            b's' => match c2 {
                b't' => {
                    exact(3)?;
                    self.specthresh = num(args, 1)?;
                    Ok(Some(1))
                }
                b's' => {
                    exact(3)?;
                    self.specjitter = num(args, 1)?;
                    Ok(Some(1))
                }
                _ => Ok(None),
            },
            b'l' => match c2 {
                b'r' => {
                    exact(3)?;
                    self.maxdepth = int(args, 1)?;
                    Ok(Some(1))
                }
                b'w' => {
                    exact(3)?;
                    self.minweight = num(args, 1)?;
                    Ok(Some(1))
                }
                _ => Ok(None),
            },
            b'a' => match c2 {
                b'v' => {
                    exact(3)?;
                    self.ambval = [num(args, 1)?, num(args, 2)?, num(args, 3)?];
                    Ok(Some(3))
                }
                b'w' => {
                    exact(3)?;
                    self.ambvwt = int(args, 1)?;
                    Ok(Some(1))
                }
                b'a' => {
                    exact(3)?;
                    self.ambacc = num(args, 1)?;
                    Ok(Some(1))
                }
                b'r' => {
                    exact(3)?;
                    self.ambres = int(args, 1)?;
                    Ok(Some(1))
                }
                b'd' => {
                    exact(3)?;
                    self.ambdiv = int(args, 1)?;
                    Ok(Some(1))
                }
                b's' => {
                    exact(3)?;
                    self.ambssamp = int(args, 1)?;
                    Ok(Some(1))
                }
                b'b' => {
                    exact(3)?;
                    self.ambounce = int(args, 1)?;
                    Ok(Some(1))
                }
                b'i' | b'I' | b'e' | b'E' => {
                    exact(3)?;
                    let incl = c2 == b'i' || c2 == b'I';
                    if self.ambincl != Some(incl) {
                        self.ambincl = Some(incl);
                        self.amblist.clear();
                    }
                    let v = args.get(1).ok_or_else(|| OptionError(a.clone()))?;
                    if c2 == b'I' || c2 == b'E' {
                        // Radiance's renderopts looks the word file up on RAYPATH (getpath).
                        let path = rad_expr::find_file(v).unwrap_or_else(|| v.into());
                        let text = std::fs::read_to_string(path).map_err(|_| {
                            OptionError(format!(
                                "{a} {v}: cannot open ambient {} file",
                                if incl { "include" } else { "exclude" }
                            ))
                        })?;
                        self.amblist
                            .extend(text.split_whitespace().map(str::to_string));
                    } else {
                        self.amblist.push(v.clone());
                    }
                    Ok(Some(1))
                }
                b'f' => {
                    exact(3)?;
                    let v = args.get(1).ok_or_else(|| OptionError(a.clone()))?;
                    self.ambfile = Some(v.clone());
                    Ok(Some(1))
                }
                b'm' => {
                    // pmapopt.c: a missing or non-positive radius is a user error
                    let r = (a.len() == 3).then(|| num(args, 1).ok()).flatten();
                    match r {
                        Some(r) if r > 0.0 => {
                            self.pmap_maxdist = r;
                            Ok(Some(1))
                        }
                        _ => Err(OptionError::fatal("invalid max photon search radius")),
                    }
                }
                b'p' => self.parse_photon_map(args).map(Some),
                _ => Ok(None),
            },
            b'm' => match c2 {
                b'e' => {
                    exact(3)?;
                    self.cextinction = [num(args, 1)?, num(args, 2)?, num(args, 3)?];
                    Ok(Some(3))
                }
                b'a' => {
                    exact(3)?;
                    self.salbedo = [num(args, 1)?, num(args, 2)?, num(args, 3)?];
                    Ok(Some(3))
                }
                b'g' => {
                    exact(3)?;
                    self.seccg = num(args, 1)?;
                    Ok(Some(1))
                }
                b's' => {
                    exact(3)?;
                    self.ssampdist = num(args, 1)?;
                    Ok(Some(1))
                }
                _ => Ok(None),
            },
            _ => Ok(None),
        }
    }

    /// The option lines `-defaults` prints (Radiance print_rdefaults), in its order.
    pub fn defaults_text(&self) -> String {
        let pm = |b: bool| if b { '+' } else { '-' };
        let mut s = String::new();
        s += &format!(
            "{}\t\t\t\t# irradiance calculation {}\n",
            if self.do_irrad { "-i+" } else { "-i-" },
            if self.do_irrad { "on" } else { "off" }
        );
        // renderopts.c print_rdefaults wording
        s += if self.rand_samp {
            "-u+\t\t\t\t# uncorrelated Monte Carlo sampling\n"
        } else {
            "-u-\t\t\t\t# correlated quasi-Monte Carlo sampling\n"
        };
        s += &format!(
            "-bv{}\t\t\t\t# back face visibility {}\n",
            pm(self.backvis),
            if self.backvis { "on" } else { "off" }
        );
        s += &format!("-dt {:.6}\t\t\t# direct threshold\n", self.shadthresh);
        s += &format!("-dc {:.6}\t\t\t# direct certainty\n", self.shadcert);
        s += &format!("-dj {:.6}\t\t\t# direct jitter\n", self.dstrsrc);
        s += &format!("-ds {:.6}\t\t\t# direct sampling\n", self.srcsizerat);
        s += &format!("-dr {:<9}\t\t\t# direct relays\n", self.directrelay);
        s += &format!("-dp {:<9}\t\t\t# direct pretest density\n", self.vspretest);
        s += &format!(
            "-dv{}\t\t\t\t# direct visibility {}\n",
            pm(self.directvis),
            if self.directvis { "on" } else { "off" }
        );
        s += &format!("-ss {:.6}\t\t\t# specular sampling\n", self.specjitter);
        s += &format!("-st {:.6}\t\t\t# specular threshold\n", self.specthresh);
        s += &format!(
            "-av {:.6} {:.6} {:.6}\t# ambient value\n",
            self.ambval[0], self.ambval[1], self.ambval[2]
        );
        s += &format!("-aw {:<9}\t\t\t# ambient value weight\n", self.ambvwt);
        s += &format!("-ab {:<9}\t\t\t# ambient bounces\n", self.ambounce);
        s += &format!("-aa {:.6}\t\t\t# ambient accuracy\n", self.ambacc);
        s += &format!("-ar {:<9}\t\t\t# ambient resolution\n", self.ambres);
        s += &format!("-ad {:<9}\t\t\t# ambient divisions\n", self.ambdiv);
        s += &format!("-as {:<9}\t\t\t# ambient super-samples\n", self.ambssamp);
        s += &format!(
            "-me {} {} {}\t# mist extinction coefficient\n",
            c_e2(self.cextinction[0]),
            c_e2(self.cextinction[1]),
            c_e2(self.cextinction[2])
        );
        s += &format!(
            "-ma {:.6} {:.6} {:.6}\t# mist scattering albedo\n",
            self.salbedo[0], self.salbedo[1], self.salbedo[2]
        );
        s += &format!(
            "-mg {:.6}\t\t\t# mist scattering eccentricity\n",
            self.seccg
        );
        s += &format!("-ms {:.6}\t\t\t# mist sampling distance\n", self.ssampdist);
        s += &format!(
            "-lr {:<9}\t\t\t# limit reflection{}\n",
            self.maxdepth,
            if self.maxdepth <= 0 {
                " (Russian roulette)"
            } else {
                ""
            }
        );
        s += &format!("-lw {}\t\t\t# limit weight\n", c_e2(self.minweight));
        s += &format!(
            "-am {:.1}\t\t\t\t# max photon search radius\n",
            self.pmap_maxdist
        );
        s
    }
}

/// C's `%.2e` (two-digit exponent with sign), which Rust's `{:e}` does not produce.
pub fn c_e2(x: f64) -> String {
    c_exp(x, 2)
}

/// C's `%.{prec}e` formatting: mantissa, `e`, sign, at least two exponent digits.
pub fn c_exp(x: f64, prec: usize) -> String {
    rad_cli::cfmt::fmt_e(x, prec)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn parses_direct_and_ambient_options() {
        let mut o = RenderOptions::default();
        assert_eq!(o.parse_option(&v("-ab 2")).unwrap(), Some(1));
        assert_eq!(o.ambounce, 2);
        assert_eq!(o.parse_option(&v("-av 1 2 3")).unwrap(), Some(3));
        assert_eq!(o.ambval, [1.0, 2.0, 3.0]);
        assert_eq!(o.parse_option(&v("-dv-")).unwrap(), Some(0));
        assert!(!o.directvis);
        assert_eq!(o.parse_option(&v("-x 3")).unwrap(), None);
        assert!(o.parse_option(&v("-ab")).is_err());
    }

    #[test]
    fn photon_map_options_parse_as_reference_getpmaprenderopt() {
        let mut o = RenderOptions::default();
        // -ap turns -ab 0 into -ab 1; a bandwidth; bandwidth and maximum
        assert_eq!(o.parse_option(&v("-ap a.gpm 50 x.oct")).unwrap(), Some(2));
        assert_eq!(o.ambounce, 1);
        assert_eq!(o.parse_option(&v("-ap b.cpm 20 80")).unwrap(), Some(3));
        assert_eq!(o.pmaps[1].max_bandwidth, Some(80));
        // no bandwidth: 40, with 6.0a's warning
        assert_eq!(o.parse_option(&v("-ap c.gpm -ab 2")).unwrap(), Some(1));
        assert_eq!(o.pmaps[2].bandwidth, 40);
        assert_eq!(
            o.pmap_warnings,
            ["missing photon lookup bandwidth, defaulting to 40"]
        );
        for bad in ["-ap", "-apx f 5", "-ap f 0", "-ap f 50 50", "-ap f 50 10"] {
            let e = RenderOptions::default().parse_option(&v(bad)).unwrap_err();
            assert_eq!(
                e.to_string(),
                format!("command line error at '{}'", v(bad)[0])
            );
        }
        for bad in ["-am 0", "-am -1", "-am", "-am x"] {
            let e = RenderOptions::default().parse_option(&v(bad)).unwrap_err();
            assert_eq!(e.to_string(), "invalid max photon search radius");
        }
        let mut o = RenderOptions::default();
        for _ in 0..6 {
            o.parse_option(&v("-ap f 5")).unwrap();
        }
        let e = o.parse_option(&v("-ap f 5")).unwrap_err();
        assert_eq!(e.to_string(), "too many photon maps");
    }

    #[test]
    fn c_exponent_format_matches_printf() {
        // printf("%e", 1.665) in C prints 1.665000e+00.
        assert_eq!(c_exp(1.665, 6), "1.665000e+00");
        assert_eq!(c_exp(-2.5e-12, 6), "-2.500000e-12");
        assert_eq!(c_exp(1e100, 2), "1.00e+100");
    }
}
