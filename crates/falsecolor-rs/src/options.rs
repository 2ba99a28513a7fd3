//! falsecolor's command line, read the way the Perl script reads it: each argument is
//! tested against the script's patterns in the script's order (substring matches, so
//! `-lw`, `-log` or `-pal` are told apart exactly as there), values keep the text the
//! user typed because the script pastes them into .cal files and command lines.

use crate::palette::{Channel, Palette};
use std::fmt;

/// Contour drawing of `-cl` and `-cb`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contours {
    /// `-cl`: lines where the value crosses a division (`isconta`).
    Lines,
    /// `-cb`: bands around each division (`iscontb`).
    Bands,
}

/// A number given on the command line: the text (pasted into expressions) and its value.
#[derive(Debug, Clone, PartialEq)]
pub struct Number {
    pub text: String,
    pub value: f64,
}

impl Number {
    fn new(v: f64) -> Number {
        Number {
            text: rad_cli::cfmt::perl_number(v),
            value: v,
        }
    }
}

/// The scale of `-s`: a number, or automatic from the picture's histogram.
#[derive(Debug, Clone, PartialEq)]
pub enum Scale {
    Fixed(Number),
    Auto,
}

/// Everything falsecolor's options set, with the script's defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    pub mult: Number,
    pub label: String,
    pub scale: Scale,
    pub digits: usize,
    /// `-log`: decades of a logarithmic scale, None for linear.
    pub decades: Option<Number>,
    /// Mapping expressions of `v` for red, green and blue (`def_red(v)` ...).
    pub red: String,
    pub green: String,
    pub blue: String,
    pub ndivs: Number,
    /// `-i`: the picture whose luminance is mapped ("-" for stdin).
    pub picture: String,
    /// `-p`: the background picture shown outside contours, if any.
    pub background: Option<String>,
    pub legend_width: Number,
    pub legend_height: Number,
    pub contours: Option<Contours>,
    pub posterize: bool,
    pub extrema: bool,
    pub show_palettes: bool,
    /// `--png FILE` (an addition of this implementation): also write the picture as PNG.
    pub png: Option<String>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            mult: Number::new(179.0),
            label: "cd/m2".into(),
            scale: Scale::Fixed(Number::new(1000.0)),
            digits: 3,
            decades: None,
            red: "def_red(v)".into(),
            green: "def_grn(v)".into(),
            blue: "def_blu(v)".into(),
            ndivs: Number::new(8.0),
            picture: "-".into(),
            background: None,
            legend_width: Number::new(100.0),
            legend_height: Number::new(200.0),
            contours: None,
            posterize: false,
            extrema: false,
            show_palettes: false,
            png: None,
        }
    }
}

/// A command line the script would refuse (or that would make its pipeline fail).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum OptionError {
    BadOption(String),
    InvalidPalette(String),
    Deprecated(String),
    Missing(String),
    BadNumber {
        option: String,
        value: String,
    },
    OutOfRange {
        option: String,
        value: String,
        need: &'static str,
    },
}

impl fmt::Display for OptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptionError::BadOption(o) => write!(f, "bad option \"{o}\""),
            OptionError::InvalidPalette(p) => write!(
                f,
                "invalid palette '{p}' (known: {})",
                Palette::ALL.map(|p| p.name()).join(", ")
            ),
            OptionError::Deprecated(o) => {
                write!(
                    f,
                    "depricated option '{o}'. Please use '-pal spec' instead."
                )
            }
            OptionError::Missing(o) => write!(f, "missing value after {o}"),
            OptionError::BadNumber { option, value } => {
                write!(f, "bad number \"{value}\" after {option}")
            }
            OptionError::OutOfRange {
                option,
                value,
                need,
            } => {
                write!(f, "{option} {value}: {need}")
            }
        }
    }
}

impl std::error::Error for OptionError {}

/// Largest legend side accepted, in pixels: beyond it the legend pictures would take
/// gigabytes (the script would try; refused here before anything is allocated).
const MAX_LEGEND_SIZE: f64 = 16384.0;
/// Most divisions accepted (each is a label picture).
const MAX_DIVISIONS: f64 = 1000.0;

fn legend_size(option: &str, text: String) -> Result<Number, OptionError> {
    let n = number(option, text)?;
    if n.value > MAX_LEGEND_SIZE {
        return Err(OptionError::OutOfRange {
            option: option.into(),
            value: n.text,
            need: "the legend may be at most 16384 pixels wide or high",
        });
    }
    Ok(n)
}

fn number(option: &str, text: String) -> Result<Number, OptionError> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(Number { text, value: v }),
        _ => Err(OptionError::BadNumber {
            option: option.into(),
            value: text,
        }),
    }
}

impl Options {
    /// Parse falsecolor's arguments (without the program name).
    pub fn parse(args: &[String]) -> Result<Options, OptionError> {
        let mut o = Options::default();
        let mut it = args.iter();
        let value = |opt: &str, it: &mut std::slice::Iter<'_, String>| {
            it.next()
                .cloned()
                .ok_or_else(|| OptionError::Missing(opt.to_string()))
        };
        while let Some(a) = it.next() {
            let has = |p: &str| a.contains(p);
            let ends = |p: &str| a.ends_with(p);
            // The order of these tests is the script's: "-log" must not be taken for
            // "-l", "-palettes" not for "-pal", "-spec" is caught before "-s".
            if a == "--png" {
                o.png = Some(value(a, &mut it)?);
            } else if has("-lw") {
                o.legend_width = legend_size(a, value(a, &mut it)?)?;
            } else if has("-lh") {
                o.legend_height = legend_size(a, value(a, &mut it)?)?;
            } else if has("-m") {
                o.mult = number(a, value(a, &mut it)?)?;
            } else if has("-spec") {
                return Err(OptionError::Deprecated(a.clone()));
            } else if has("-s") {
                let v = value(a, &mut it)?;
                // The script takes any value with an a or A in it as "automatic".
                o.scale = if v.contains(['a', 'A']) {
                    Scale::Auto
                } else {
                    let n = number(a, v)?;
                    if n.value <= 0.0 {
                        return Err(OptionError::OutOfRange {
                            option: a.clone(),
                            value: n.text,
                            need: "the scale must be positive",
                        });
                    }
                    Scale::Fixed(n)
                };
            } else if has("-d") {
                let v = value(a, &mut it)?;
                o.digits = v.trim().parse().map_err(|_| OptionError::BadNumber {
                    option: a.clone(),
                    value: v,
                })?;
            } else if ends("-l") {
                o.label = value(a, &mut it)?;
            } else if has("-log") {
                let n = number(a, value(a, &mut it)?)?;
                if n.value <= 0.0 {
                    // The script silently maps linearly for 0; refused here, as asked.
                    return Err(OptionError::OutOfRange {
                        option: a.clone(),
                        value: n.text,
                        need: "the number of decades must be positive",
                    });
                }
                o.decades = Some(n);
            } else if has("-r") {
                o.red = value(a, &mut it)?;
            } else if has("-g") {
                o.green = value(a, &mut it)?;
            } else if has("-b") {
                o.blue = value(a, &mut it)?;
            } else if ends("-pal") {
                let p = value(a, &mut it)?;
                let pal = Palette::from_name(&p).ok_or(OptionError::InvalidPalette(p))?;
                o.red = format!("{}_{}(v)", pal.name(), Channel::Red.suffix());
                o.green = format!("{}_{}(v)", pal.name(), Channel::Green.suffix());
                o.blue = format!("{}_{}(v)", pal.name(), Channel::Blue.suffix());
            } else if ends("-i") {
                o.picture = value(a, &mut it)?;
            } else if ends("-p") {
                o.background = Some(value(a, &mut it)?);
            } else if has("-ip") || has("-pi") {
                let v = value(a, &mut it)?;
                o.picture = v.clone();
                o.background = Some(v);
            } else if has("-n") {
                let n = number(a, value(a, &mut it)?)?;
                if n.value <= 0.0 {
                    return Err(OptionError::OutOfRange {
                        option: a.clone(),
                        value: n.text,
                        need: "the number of divisions must be positive",
                    });
                }
                if n.value > MAX_DIVISIONS {
                    return Err(OptionError::OutOfRange {
                        option: a.clone(),
                        value: n.text,
                        need: "at most 1000 divisions are drawn",
                    });
                }
                if n.value == 1.0 {
                    // The script's seg2() divides by ndivs-1, and pcomb refuses the .cal
                    // file ("divide by zero constant") whatever the other options.
                    return Err(OptionError::OutOfRange {
                        option: a.clone(),
                        value: n.text,
                        need: "falsecolor needs at least 2 divisions (its seg2 divides by ndivs-1)",
                    });
                }
                o.ndivs = n;
            } else if has("-cl") {
                o.contours = Some(Contours::Lines);
            } else if has("-cb") {
                o.contours = Some(Contours::Bands);
            } else if has("-cp") {
                o.posterize = true;
            } else if has("-palettes") {
                o.show_palettes = true;
            } else if has("-e") {
                o.extrema = true;
            } else {
                return Err(OptionError::BadOption(a.clone()));
            }
        }
        Ok(o)
    }

    /// Whether the scale shows a 0 line (falsecolor pictures without contours or
    /// posterization, the script's `$haszero`).
    pub fn has_zero(&self) -> bool {
        self.contours.is_none() && !self.posterize
    }

    /// The legend's width and height, 0 x 0 when too small to be legible (the script
    /// leaves the legend out when the width is at most 20 or the height at most 40).
    pub fn legend_size(&self) -> (Number, Number) {
        if self.legend_width.value <= 20.0 || self.legend_height.value <= 40.0 {
            (Number::new(0.0), Number::new(0.0))
        } else {
            (self.legend_width.clone(), self.legend_height.clone())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(a: &[&str]) -> Result<Options, OptionError> {
        Options::parse(&a.iter().map(|s| s.to_string()).collect::<Vec<_>>())
    }

    #[test]
    fn patterns_are_tested_in_the_scripts_order() {
        let o = parse(&["-log", "3", "-l", "lux", "-pal", "hot", "-palettes", "-cp"]).unwrap();
        assert_eq!(o.decades.map(|d| d.value), Some(3.0));
        assert_eq!(o.label, "lux");
        assert_eq!(o.red, "hot_red(v)");
        assert!(o.show_palettes && o.posterize);
        let o = parse(&["-ip", "a.hdr", "-s", "auto"]).unwrap();
        assert_eq!(o.background.as_deref(), Some("a.hdr"));
        assert_eq!(o.scale, Scale::Auto);
    }

    #[test]
    fn refusals_name_the_problem() {
        assert_eq!(
            parse(&["pic.hdr"]).unwrap_err().to_string(),
            "bad option \"pic.hdr\""
        );
        assert!(matches!(
            parse(&["-pal", "jet"]),
            Err(OptionError::InvalidPalette(_))
        ));
        assert!(matches!(
            parse(&["-s", "0"]),
            Err(OptionError::OutOfRange { .. })
        ));
        assert!(matches!(
            parse(&["-s", "-3"]),
            Err(OptionError::OutOfRange { .. })
        ));
        assert!(matches!(
            parse(&["-n", "0"]),
            Err(OptionError::OutOfRange { .. })
        ));
        assert!(matches!(
            parse(&["-log", "0"]),
            Err(OptionError::OutOfRange { .. })
        ));
        assert!(matches!(parse(&["-spec"]), Err(OptionError::Deprecated(_))));
        assert!(matches!(parse(&["-lw"]), Err(OptionError::Missing(_))));
    }
}
