//! The study file (`annual-glare study.toml`): site, views (named views, lists of points
//! with directions, rings of directions around an eye point), resolution, step, sky,
//! threshold, scene files, named variants, reflector groups and the viewpoints of the
//! visibility study, read with serde + toml. Unknown keys and wrong types are refused with the file and
//! line; scene files are resolved against the study file's directory and must exist.

use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A study file as written (relative paths are relative to the file's directory).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// The study's name (summary and report title).
    pub name: Option<String>,
    pub site: Option<SiteSpec>,
    /// Named views (in the order of their names); a study runs every view of the file:
    /// these, then `view_points`, then `view_rings`.
    #[serde(default)]
    pub views: toml::Table,
    /// Views given as a point and a direction each (`[[view_points]]`).
    pub view_points: Option<Spanned<Vec<ViewPointSpec>>>,
    /// Views around an eye point (`[[view_rings]]`): N directions each.
    pub view_rings: Option<Spanned<Vec<ViewRingSpec>>>,
    /// Resolution [x, y].
    pub resolution: Option<[usize; 2]>,
    pub step_minutes: Option<u32>,
    /// gensky's sky option: "+s", "-s", "+i", "-i", "-c" or "-u".
    pub sky: Option<String>,
    pub threshold: Option<f64>,
    /// Rendering options, as for rpict ("-ab 0 -dj 0").
    pub render: Option<String>,
    /// Output directory.
    pub out: Option<String>,
    /// Scene files every variant shares.
    #[serde(default)]
    pub scene: Vec<Spanned<String>>,
    #[serde(default)]
    pub variants: Vec<VariantSpec>,
    #[serde(default)]
    pub groups: Vec<GroupSpec>,
    #[serde(default)]
    pub landing_paths: Vec<LandingPathSpec>,
    /// Extra viewpoints for the visibility study: a file of `name x y z` lines.
    pub viewpoints: Option<Spanned<String>>,
    /// A weather file (EPW, TMY3 or .wea) for a weather-driven year beside the clear-sky
    /// year (the command line's -weather).
    pub weather: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SiteSpec {
    /// gensky -a, -o (degrees west positive), -m.
    pub latitude: f64,
    pub longitude: f64,
    pub meridian: f64,
}

/// One view: Radiance view options, or a view file, or both (the options after the file).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewSpec {
    pub options: Option<String>,
    pub file: Option<String>,
}

/// A view at a point looking along a direction; `options` gives the rest (view type,
/// angles, up vector) as rpict's options, "-vtv -vh 40 -vv 30" (rpict's defaults without).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewPointSpec {
    pub name: Spanned<String>,
    pub point: Spanned<[f64; 3]>,
    pub direction: Spanned<[f64; 3]>,
    pub options: Option<String>,
}

/// `count` views from one eye point, their directions `360 / count` degrees apart in
/// azimuth from `azimuth` (degrees from north, clockwise: the x axis is east, y north), at
/// `elevation` degrees above the horizon; the views are named `NAME_AZIMUTH` (degrees).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewRingSpec {
    pub name: Spanned<String>,
    pub point: Spanned<[f64; 3]>,
    pub count: Spanned<i64>,
    #[serde(default)]
    pub azimuth: Option<Spanned<f64>>,
    #[serde(default)]
    pub elevation: Option<Spanned<f64>>,
    pub options: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantSpec {
    pub name: Spanned<String>,
    /// Files added to the shared scene for this variant.
    #[serde(default)]
    pub files: Vec<Spanned<String>>,
}

/// A reflector group: the surfaces whose identifier matches `pattern` (a glob with `*` and
/// `?`), or whose modifier is `modifier`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupSpec {
    pub name: String,
    pub pattern: Option<String>,
    pub modifier: Option<String>,
}

/// A landing path: the runway threshold (m), the landing heading (degrees from north,
/// clockwise, the direction the aircraft flies), the glide slope (degrees), and the height
/// of the highest point (ft above the threshold; a point every 100 ft of descent).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LandingPathSpec {
    pub name: String,
    pub threshold: [f64; 3],
    pub heading: f64,
    #[serde(default = "default_glide")]
    pub glide_slope: f64,
    #[serde(default = "default_top")]
    pub top_ft: f64,
}

fn default_glide() -> f64 {
    3.0
}
fn default_top() -> f64 {
    1000.0
}

/// A study file read and checked: paths resolved, views parsed.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub file: StudyFile,
    pub dir: PathBuf,
    /// (name, view) in the file's order: the named views, then the lists' views (whose
    /// options end with their -vp and -vd).
    pub views: Vec<(String, ViewSpec)>,
    /// Where each view of `views` is given (`file:line`, or the file for a named view),
    /// for messages about it.
    pub view_places: Vec<String>,
    /// (name, scene files) per variant, shared files first; at least one ("design").
    pub variants: Vec<(String, Vec<String>)>,
    pub viewpoints: Option<PathBuf>,
}

/// 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// Read and check a study file. Errors are `file:line: what`.
pub fn load(path: &Path) -> Result<Loaded, String> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: {e}"))?;
    parse(&text, &name, path.parent().unwrap_or(Path::new(".")))
}

/// [`load`] on text (`name` for messages, `dir` to resolve relative paths).
pub fn parse(text: &str, name: &str, dir: &Path) -> Result<Loaded, String> {
    let file: StudyFile = toml::from_str(text).map_err(|e| {
        let line = e.span().map_or(1, |s| line_of(text, s.start));
        format!("{name}:{line}: {}", e.message())
    })?;
    let at = |s: &std::ops::Range<usize>| format!("{name}:{}", line_of(text, s.start));
    let resolve = |f: &Spanned<String>| -> Result<String, String> {
        let p = dir.join(f.get_ref());
        if !p.is_file() {
            return Err(format!(
                "{}: scene file {} not found ({})",
                at(&f.span()),
                f.get_ref(),
                p.display()
            ));
        }
        Ok(p.display().to_string())
    };
    if let Some(s) = &file.site {
        if !(-90.0..=90.0).contains(&s.latitude) {
            return Err(format!(
                "{name}: site latitude {} outside -90..90",
                s.latitude
            ));
        }
        if !(-360.0..=360.0).contains(&s.longitude) || !(-360.0..=360.0).contains(&s.meridian) {
            return Err(format!(
                "{name}: site longitude or meridian outside -360..360"
            ));
        }
    }
    let (views, view_places) = views_of(&file, text, name)?;
    let shared = file
        .scene
        .iter()
        .map(resolve)
        .collect::<Result<Vec<_>, _>>()?;
    let mut variants: Vec<(String, Vec<String>)> = Vec::new();
    for v in &file.variants {
        let vname = v.name.get_ref();
        if vname.is_empty()
            || !vname
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(format!(
                "{}: variant name '{vname}': letters, digits, '_' and '-' only (it names files)",
                at(&v.name.span())
            ));
        }
        if variants.iter().any(|(n, _)| n == vname) {
            return Err(format!(
                "{}: two variants named '{vname}'",
                at(&v.name.span())
            ));
        }
        let mut files = shared.clone();
        for f in &v.files {
            files.push(resolve(f)?);
        }
        variants.push((vname.clone(), files));
    }
    if variants.is_empty() {
        if shared.is_empty() {
            return Err(format!(
                "{name}: no scene files (scene = [...] or [[variants]])"
            ));
        }
        variants.push(("design".into(), shared));
    }
    for g in &file.groups {
        if g.pattern.is_some() == g.modifier.is_some() {
            return Err(format!(
                "{name}: group '{}' needs exactly one of pattern and modifier",
                g.name
            ));
        }
    }
    let viewpoints = match &file.viewpoints {
        None => None,
        Some(f) => {
            let p = dir.join(f.get_ref());
            if !p.is_file() {
                return Err(format!(
                    "{}: viewpoint file {} not found",
                    at(&f.span()),
                    f.get_ref()
                ));
            }
            Some(p)
        }
    };
    Ok(Loaded {
        dir: dir.to_path_buf(),
        views,
        view_places,
        variants,
        viewpoints,
        file,
    })
}

/// A name that names files: letters, digits, '_' and '-'.
fn file_name_ok(n: &str) -> bool {
    !n.is_empty()
        && n.len() <= 100
        && n.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// A view at `vp` looking along `vd`: the entry's other options, then -vp and -vd (the
/// numbers as short as they are exact: Rust's shortest round trip).
fn point_view(options: &Option<String>, vp: [f64; 3], vd: [f64; 3]) -> ViewSpec {
    let mut o = options
        .as_deref()
        .map_or(String::new(), |o| format!("{o} "));
    o.push_str(&format!(
        "-vp {:?} {:?} {:?} -vd {:?} {:?} {:?}",
        vp[0], vp[1], vp[2], vd[0], vd[1], vd[2]
    ));
    ViewSpec {
        options: Some(o),
        file: None,
    }
}

/// Every view of the study file, checked: names (unique, usable as folder names), points
/// and directions (finite, a direction not zero), ring counts (at least 1). Returns the
/// views and where each is given.
type Views = (Vec<(String, ViewSpec)>, Vec<String>);
fn views_of(file: &StudyFile, text: &str, name: &str) -> Result<Views, String> {
    let at = |s: &std::ops::Range<usize>| format!("{name}:{}", line_of(text, s.start));
    let mut views: Vec<(String, ViewSpec)> = Vec::new();
    let mut places: Vec<String> = Vec::new();
    let add = |views: &mut Vec<(String, ViewSpec)>,
               places: &mut Vec<String>,
               vname: String,
               spec: ViewSpec,
               place: String|
     -> Result<(), String> {
        if !file_name_ok(&vname) {
            return Err(format!(
                "{place}: view name '{vname}': letters, digits, '_' and '-' only (it names the view's folder)"
            ));
        }
        if let Some(i) = views.iter().position(|(n, _)| *n == vname) {
            return Err(format!(
                "{place}: two views named '{vname}' (the other at {})",
                places[i]
            ));
        }
        views.push((vname, spec));
        places.push(place);
        Ok(())
    };
    for (k, v) in &file.views {
        // a named view's line: where its table is opened (the table keeps no spans)
        let place = text
            .find(&format!("views.{k}"))
            .map_or(name.to_string(), |o| format!("{name}:{}", line_of(text, o)));
        let spec: ViewSpec = v
            .clone()
            .try_into()
            .map_err(|e: toml::de::Error| format!("{place}: view '{k}': {}", e.message()))?;
        if spec.options.is_none() && spec.file.is_none() {
            return Err(format!("{place}: view '{k}' needs options or file"));
        }
        add(&mut views, &mut places, k.clone(), spec, place)?;
    }
    let finite = |v: &Spanned<[f64; 3]>, what: &str| -> Result<[f64; 3], String> {
        let x = *v.get_ref();
        if x.iter().any(|c| !c.is_finite()) {
            return Err(format!(
                "{}: {what} [{}, {}, {}]: three finite numbers expected",
                at(&v.span()),
                x[0],
                x[1],
                x[2]
            ));
        }
        Ok(x)
    };
    if let Some(list) = &file.view_points {
        if list.get_ref().is_empty() {
            return Err(format!(
                "{}: view_points is an empty list (give [[view_points]] tables with name, point and direction)",
                at(&list.span())
            ));
        }
        for p in list.get_ref() {
            let place = at(&p.name.span());
            let vp = finite(&p.point, "point")?;
            let vd = finite(&p.direction, "direction")?;
            let len = (vd[0] * vd[0] + vd[1] * vd[1] + vd[2] * vd[2]).sqrt();
            if len.is_nan() || len <= 1e-9 || len.is_infinite() {
                return Err(format!(
                    "{}: direction [{}, {}, {}] of view '{}' has no length: a direction the view looks along expected",
                    at(&p.direction.span()),
                    vd[0],
                    vd[1],
                    vd[2],
                    p.name.get_ref()
                ));
            }
            let spec = point_view(&p.options, vp, vd);
            add(
                &mut views,
                &mut places,
                p.name.get_ref().clone(),
                spec,
                place,
            )?;
        }
    }
    if let Some(list) = &file.view_rings {
        if list.get_ref().is_empty() {
            return Err(format!(
                "{}: view_rings is an empty list (give [[view_rings]] tables with name, point and count)",
                at(&list.span())
            ));
        }
        for r in list.get_ref() {
            let vp = finite(&r.point, "point")?;
            let count = *r.count.get_ref();
            if !(1..=3600).contains(&count) {
                return Err(format!(
                    "{}: count {count} of view ring '{}': 1 to 3600 views expected",
                    at(&r.count.span()),
                    r.name.get_ref()
                ));
            }
            let angle = |a: &Option<Spanned<f64>>, what: &str, lim: f64| -> Result<f64, String> {
                let Some(a) = a else { return Ok(0.0) };
                let x = *a.get_ref();
                if !x.is_finite() || x.abs() > lim {
                    return Err(format!(
                        "{}: {what} {x}: degrees from -{lim} to {lim} expected",
                        at(&a.span())
                    ));
                }
                Ok(x)
            };
            let az0 = angle(&r.azimuth, "azimuth", 360.0)?;
            let el = angle(&r.elevation, "elevation", 89.0)?.to_radians();
            for i in 0..count {
                let az = (az0 + 360.0 * i as f64 / count as f64).rem_euclid(360.0);
                let label = if (az - az.round()).abs() < 1e-9 {
                    format!("{:03}", az.round() as i64 % 360)
                } else {
                    format!("{az:05.1}").replace('.', "p")
                };
                let (sa, ca) = az.to_radians().sin_cos();
                let vd = [sa * el.cos(), ca * el.cos(), el.sin()];
                let spec = point_view(&r.options, vp, vd);
                let vname = format!("{}_{label}", r.name.get_ref());
                add(&mut views, &mut places, vname, spec, at(&r.name.span()))?;
            }
        }
    }
    Ok((views, places))
}

/// Whether `name` matches a glob with `*` (any run) and `?` (one character).
pub fn glob_match(pattern: &str, name: &str) -> bool {
    let (p, n): (Vec<char>, Vec<char>) = (pattern.chars().collect(), name.chars().collect());
    let (mut pi, mut ni) = (0usize, 0usize);
    let (mut star, mut mark) = (None, 0usize);
    while ni < n.len() {
        if pi < p.len() && (p[pi] == '?' || p[pi] == n[ni]) {
            pi += 1;
            ni += 1;
        } else if pi < p.len() && p[pi] == '*' {
            star = Some(pi);
            mark = ni;
            pi += 1;
        } else if let Some(s) = star {
            pi = s + 1;
            mark += 1;
            ni = mark;
        } else {
            return false;
        }
    }
    p[pi..].iter().all(|&c| c == '*')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glob_matches_rows() {
        assert!(glob_match("A1.*", "A1.panel001"));
        assert!(!glob_match("A1.*", "A2.panel001"));
        assert!(glob_match("?1.panel0*", "B1.panel012"));
        assert!(glob_match("*", ""));
        assert!(!glob_match("A1", "A10"));
    }

    #[test]
    fn unknown_key_and_wrong_type_name_the_line() {
        let dir = Path::new(".");
        let e = parse("step_minutes = 10\nthresold = 3\n", "s.toml", dir).unwrap_err();
        assert!(e.starts_with("s.toml:2:"), "{e}");
        assert!(e.contains("thresold"), "{e}");
        let e = parse("\n\nstep_minutes = \"ten\"\n", "s.toml", dir).unwrap_err();
        assert!(e.starts_with("s.toml:3:"), "{e}");
    }

    #[test]
    fn missing_scene_file_and_duplicate_variants_are_refused() {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("a.rad"), "").unwrap();
        let e = parse("scene = [\"a.rad\",\n \"nope.rad\"]\n", "s.toml", d.path()).unwrap_err();
        assert!(e.starts_with("s.toml:2:") && e.contains("nope.rad"), "{e}");
        let two = "scene = [\"a.rad\"]\n[[variants]]\nname = \"x\"\n[[variants]]\nname = \"x\"\n";
        let e = parse(two, "s.toml", d.path()).unwrap_err();
        assert!(
            e.starts_with("s.toml:5:") && e.contains("two variants"),
            "{e}"
        );
        let e = parse(
            "[site]\nlatitude = 95\nlongitude = 0\nmeridian = 0\n",
            "s.toml",
            d.path(),
        )
        .unwrap_err();
        assert!(e.contains("latitude 95"), "{e}");
    }
}
