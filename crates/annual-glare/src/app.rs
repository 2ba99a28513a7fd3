//! The annual-glare command: options (Radiance style) and the study file merged into one
//! study, the run, and every result file. The bin is a thin wrapper over [`run`].
//!
//! `annual-glare [study.toml] [-vf view | -v*] [-x res] [-y res] [-a lat] [-o lon] [-m mer]
//!  [+s|-s|-c|-u|+i|-i] [-step minutes] [-t cd/m2] [-mask picture] [-out dir] [-direct]
//!  [-allpix] [-compact] [-maxmem MB] [-shard K/N] [-resume] [-ck steps] [-at MM DD HH:MM] [-compare file[,file...]]
//!  [-weather file.epw|.csv|.wea] [rendering options] [scene.rad ...]`

use crate::accumulate::GlareMaps;
use crate::schedule::Schedule;
use crate::study::{read_mask, RunOptions, Study, StudyConfig};
use crate::studyfile::{self, Loaded};
use crate::{output, plot, products, DISABILITY_GLARE_THRESHOLD};
use gensky_rs::{Site, SkyType};
use std::path::PathBuf;

/// What the command line says (None: not given, the study file or the default decides).
#[derive(Default)]
struct Cli {
    study: Option<PathBuf>,
    view_words: Vec<String>,
    render_words: Vec<String>,
    res: (Option<usize>, Option<usize>),
    site: [Option<f64>; 3],
    sky: Option<String>,
    step: Option<u32>,
    threshold: Option<f64>,
    mask: Option<PathBuf>,
    out: Option<PathBuf>,
    resume: bool,
    direct: bool,
    shade_all: bool,
    compact: bool,
    every: Option<usize>,
    max_memory_mb: Option<u64>,
    compare: Option<Vec<String>>,
    at: Option<(u32, u32, f64, bool)>,
    weather: Option<PathBuf>,
    scene: Vec<String>,
    /// -shard K/N: (K, N), K from 1.
    shard: Option<(usize, usize)>,
}

/// Parse `-shard K/N`: 1 <= K <= N <= 100000.
pub fn parse_shard(v: &str) -> Result<(usize, usize), String> {
    let bad =
        || format!("bad -shard '{v}': K/N expected, whole numbers with 1 <= K <= N (e.g. 2/8)");
    let (k, n) = v.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || k == 0 || k > n || n > 100_000 {
        return Err(bad());
    }
    Ok((k, n))
}

/// The part of the year's steps (indices) that shard K of N runs: contiguous, in order,
/// together the whole year.
pub fn shard_range(len: usize, k: usize, n: usize) -> std::ops::Range<usize> {
    (k - 1) * len / n..k * len / n
}

/// The command line without what only says how or where to run (-shard, -out, -resume,
/// -ck): the study itself, the same for one run and for its shards.
fn study_args(args: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "-shard" | "-out" | "-ck" => i += 2,
            "-resume" => i += 1,
            _ => {
                out.push(args[i].clone());
                i += 1;
            }
        }
    }
    out
}

fn num(args: &[String], i: usize, opt: &str) -> Result<f64, String> {
    let v = args
        .get(i)
        .ok_or_else(|| format!("missing value for {opt}"))?;
    v.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("bad value '{v}' for {opt}"))
}

/// `HH:MM` (standard time) or `+HH:MM` (solar time, as gensky's `+`), or a decimal hour.
fn parse_clock(s: &str) -> Result<(f64, bool), String> {
    let (solar, t) = match s.strip_prefix('+') {
        Some(t) => (true, t),
        None => (false, s),
    };
    let h = match t.split_once(':') {
        Some((h, m)) => {
            let (h, m): (u32, u32) = (
                h.parse().map_err(|_| format!("bad hour in '{s}'"))?,
                m.parse().map_err(|_| format!("bad minutes in '{s}'"))?,
            );
            if m >= 60 {
                return Err(format!("bad minutes in '{s}'"));
            }
            f64::from(h) + f64::from(m) / 60.0
        }
        None => t.parse::<f64>().map_err(|_| format!("bad time '{s}'"))?,
    };
    if !(0.0..24.0).contains(&h) {
        return Err(format!("time '{s}' outside 00:00..23:59"));
    }
    Ok((h, solar))
}

fn parse_cli(args: &[String]) -> Result<Cli, String> {
    let mut c = Cli::default();
    let mut i = 0;
    while i < args.len() {
        let a = args[i].as_str();
        if !(a.starts_with('-') || a.starts_with('+')) || a.len() < 2 {
            if a.ends_with(".toml") && c.study.is_none() && c.scene.is_empty() {
                c.study = Some(PathBuf::from(a));
                i += 1;
                continue;
            }
            c.scene.push(a.to_string());
            i += 1;
            continue;
        }
        if !c.scene.is_empty() {
            return Err(format!("option '{a}' after the scene files"));
        }
        if a.starts_with("-v") {
            let mut probe = rad_picture::View::default();
            match probe.parse_option(&args[i..]).map_err(|e| e.to_string())? {
                Some(n) => {
                    c.view_words.extend_from_slice(&args[i..i + n]);
                    i += n;
                    continue;
                }
                None => return Err(format!("bad view option '{a}'")),
            }
        }
        match a {
            "-x" => c.res.0 = Some(num(args, i + 1, a)? as usize),
            "-y" => c.res.1 = Some(num(args, i + 1, a)? as usize),
            "-a" => c.site[0] = Some(num(args, i + 1, a)?),
            "-o" => c.site[1] = Some(num(args, i + 1, a)?),
            "-m" => c.site[2] = Some(num(args, i + 1, a)?),
            "-step" => {
                let s = num(args, i + 1, a)?;
                if !((1.0..=1440.0).contains(&s) && s.fract() == 0.0) {
                    return Err(format!("bad -step {s}: whole minutes expected"));
                }
                c.step = Some(s as u32);
            }
            "-t" => c.threshold = Some(num(args, i + 1, a)?),
            "-ck" => c.every = Some(num(args, i + 1, a)?.max(1.0) as usize),
            "-shard" => {
                let v = args
                    .get(i + 1)
                    .ok_or_else(|| "missing value for -shard".to_string())?;
                c.shard = Some(parse_shard(v)?);
            }
            "-maxmem" => {
                let m = num(args, i + 1, a)?;
                if !(m.is_finite() && m >= 1.0) {
                    return Err(format!("bad -maxmem {m}: megabytes, at least 1"));
                }
                c.max_memory_mb = Some(m as u64);
            }
            "-at" => {
                let (m, d) = (num(args, i + 1, a)?, num(args, i + 2, a)?);
                let t = args
                    .get(i + 3)
                    .ok_or("missing time for -at (MM DD HH:MM)")?;
                let (h, solar) = parse_clock(t)?;
                if !(1.0..=12.0).contains(&m) || !(1.0..=31.0).contains(&d) {
                    return Err(format!("bad date {m} {d} for -at"));
                }
                c.at = Some((m as u32, d as u32, h, solar));
                i += 4;
                continue;
            }
            "-mask" | "-out" | "-compare" | "-weather" => {
                let v = args
                    .get(i + 1)
                    .ok_or_else(|| format!("missing value for {a}"))?
                    .clone();
                match a {
                    "-mask" => c.mask = Some(PathBuf::from(v)),
                    "-out" => c.out = Some(PathBuf::from(v)),
                    "-weather" => c.weather = Some(PathBuf::from(v)),
                    _ => c.compare = Some(v.split(',').map(String::from).collect()),
                }
            }
            "-allpix" => c.shade_all = true,
            "-compact" => c.compact = true,
            "-direct" => c.direct = true,
            "-resume" => c.resume = true,
            "+s" | "-s" | "+i" | "-i" | "-c" | "-u" => c.sky = Some(a.to_string()),
            _ => {
                let mut probe = rtrace_rs::rpict::rpict_render_defaults();
                match probe.parse_option(&args[i..]).map_err(|e| e.to_string())? {
                    Some(n) => {
                        c.render_words.extend_from_slice(&args[i..i + n + 1]);
                        i += n + 1;
                        continue;
                    }
                    None => return Err(format!("unknown option '{a}'")),
                }
            }
        }
        let takes_value = !matches!(
            a,
            "-allpix"
                | "-compact"
                | "-direct"
                | "-resume"
                | "+s"
                | "-s"
                | "+i"
                | "-i"
                | "-c"
                | "-u"
        );
        i += if takes_value { 2 } else { 1 };
    }
    Ok(c)
}

fn sky_of(code: &str) -> Result<(SkyType, bool), String> {
    Ok(match code {
        "+s" => (SkyType::Clear, true),
        "-s" => (SkyType::Clear, false),
        "+i" => (SkyType::Intermediate, true),
        "-i" => (SkyType::Intermediate, false),
        "-c" => (SkyType::Overcast, false),
        "-u" => (SkyType::Uniform, false),
        _ => return Err(format!("bad sky '{code}' (+s, -s, +i, -i, -c or -u)")),
    })
}

fn words(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

/// Apply view option words to a view (`what` names the view in messages).
fn apply_view_words(view: &mut rad_picture::View, w: &[String], what: &str) -> Result<(), String> {
    let mut i = 0;
    while i < w.len() {
        match view
            .parse_option(&w[i..])
            .map_err(|e| format!("{what}{e}"))?
        {
            Some(n) => i += n,
            None => return Err(format!("{what}bad view option '{}'", w[i])),
        }
    }
    Ok(())
}

/// The study's views, each named (the names name the views' folders): with -vf given more
/// than once on the command line, one view per -vf (the -v options before the first -vf
/// for all of them, those after a -vf for its view), named after the view files; else
/// the study file's views (all of them) or rpict's default view, each with the command
/// line's view options applied after it.
fn views_of(c: &Cli, file: Option<&Loaded>) -> Result<Vec<(String, rad_picture::View)>, String> {
    let w = &c.view_words;
    let vf_at: Vec<usize> = (0..w.len()).filter(|&i| w[i] == "-vf").collect();
    let mut out: Vec<(String, rad_picture::View)> = Vec::new();
    if vf_at.len() >= 2 {
        let mut seen: Vec<&str> = Vec::new();
        for (j, &i) in vf_at.iter().enumerate() {
            let end = vf_at.get(j + 1).copied().unwrap_or(w.len());
            let path = w.get(i + 1).map_or("", String::as_str);
            let stem = std::path::Path::new(path)
                .file_stem()
                .map_or(String::new(), |s| s.to_string_lossy().into_owned());
            let name: String = stem
                .chars()
                .map(|ch| {
                    if ch.is_ascii_alphanumeric() || ch == '_' || ch == '-' {
                        ch
                    } else {
                        '_'
                    }
                })
                .collect();
            if name.is_empty() {
                return Err(format!("-vf {path}: no file name to name the view after"));
            }
            if let Some(k) = out.iter().position(|(n, _)| *n == name) {
                return Err(format!(
                    "two views named '{name}' (-vf {} and -vf {path}): the views are named after their files' names, which must differ",
                    seen[k]
                ));
            }
            let mut view = rad_picture::View::default();
            apply_view_words(&mut view, &w[..vf_at[0]], "")?;
            apply_view_words(&mut view, &w[i..end], &format!("view '{name}': "))?;
            seen.push(path);
            out.push((name, view));
        }
    } else {
        let listed: Vec<(String, String, &studyfile::ViewSpec)> = match file {
            Some(l) if !l.views.is_empty() => l
                .views
                .iter()
                .zip(&l.view_places)
                .map(|((n, v), p)| (n.clone(), p.clone(), v))
                .collect(),
            _ => Vec::new(),
        };
        if listed.is_empty() {
            let mut view = rad_picture::View::default();
            apply_view_words(&mut view, w, "")?;
            out.push(("view".into(), view));
        }
        for (name, place, v) in listed {
            let what = format!("{place}: view '{name}': ");
            let mut view = rad_picture::View::default();
            if let Some(vf) = &v.file {
                let p = file.map_or(PathBuf::from(vf), |l| l.dir.join(vf));
                view.read_view_file(&p.display().to_string())
                    .map_err(|e| format!("{what}{e}"))?;
            }
            if let Some(o) = &v.options {
                apply_view_words(&mut view, &words(o), &what)?;
            }
            apply_view_words(&mut view, w, &what)?;
            out.push((name, view));
        }
    }
    let default_view = vf_at.len() < 2 && file.is_none_or(|l| l.views.is_empty());
    for (name, view) in &mut out {
        if default_view {
            view.setup().map_err(|e| e.to_string())?;
            continue;
        }
        let place = file
            .and_then(|l| {
                let i = l.views.iter().position(|(n, _)| n == name)?;
                l.view_places.get(i).cloned()
            })
            .map_or(String::new(), |p| format!("{p}: "));
        view.setup()
            .map_err(|e| format!("{place}view '{name}': {e}"))?;
    }
    Ok(out)
}

/// The study as the command line and the study file give it.
#[derive(Clone)]
pub struct Setup {
    /// The views (name, view), at least one; `config.view` is the first.
    pub views: Vec<(String, rad_picture::View)>,
    pub config: StudyConfig,
    pub names: Vec<String>,
    pub scenes: Vec<Vec<String>>,
    pub outdir: PathBuf,
    pub file: Option<Loaded>,
    pub step: u32,
    /// The weather file read (-weather or `weather =`), for the weather-driven year.
    pub weather: Option<gendaylit_rs::weather::Weather>,
}

fn setup(c: &Cli) -> Result<Setup, String> {
    let file = match &c.study {
        Some(p) => Some(studyfile::load(p)?),
        None => None,
    };
    let f = file.as_ref().map(|l| &l.file);
    let views = views_of(c, file.as_ref())?;
    let view = views[0].1.clone();
    let mut render = rtrace_rs::rpict::rpict_render_defaults();
    let mut rw = f
        .and_then(|f| f.render.as_deref())
        .map(words)
        .unwrap_or_default();
    rw.extend(c.render_words.iter().cloned());
    let mut i = 0;
    while i < rw.len() {
        match render.parse_option(&rw[i..]).map_err(|e| e.to_string())? {
            Some(n) => i += n + 1,
            None => return Err(format!("unknown rendering option '{}'", rw[i])),
        }
    }
    let res = f.and_then(|f| f.resolution);
    let xres = c.res.0.or(res.map(|r| r[0])).unwrap_or(512);
    let yres = c.res.1.or(res.map(|r| r[1])).unwrap_or(512);
    if xres == 0 || yres == 0 || xres > 8192 || yres > 8192 {
        return Err(format!("bad resolution {xres} x {yres} (1..8192)"));
    }
    let weather = weather_file(c, file.as_ref())?;
    let d = Site::default();
    let deg = 180.0 / std::f64::consts::PI;
    let fs = f.and_then(|f| f.site.as_ref());
    let ws = weather.as_ref().map(|w| &w.site);
    // the site: the command line, the study file, else the weather file, else gensky's
    let lat = c.site[0]
        .or(fs.map(|s| s.latitude))
        .or(ws.map(|w| w.latitude))
        .unwrap_or(d.latitude * deg);
    let lon = c.site[1]
        .or(fs.map(|s| s.longitude))
        .or(ws.map(|w| w.longitude))
        .unwrap_or(d.longitude * deg);
    let mer = c.site[2]
        .or(fs.map(|s| s.meridian))
        .or(ws.map(|w| w.meridian))
        .unwrap_or(d.meridian * deg);
    if let Some(w) = &weather {
        for (what, opt, given, file_value) in [
            ("latitude", "-a", lat, w.site.latitude),
            ("longitude", "-o", lon, w.site.longitude),
            ("meridian", "-m", mer, w.site.meridian),
        ] {
            if crate::weather::site_disagrees(given, file_value) {
                rad_cli::warning(format!(
                    "the study's {what} {given} ({opt} or the study file) is not the weather file's {file_value} ({}): the study's site is used, the weather data stand in for its climate",
                    w.file
                ));
            }
        }
    }
    if !(-90.0..=90.0).contains(&lat) {
        return Err(format!("latitude {lat} outside -90..90 (-a)"));
    }
    if !(-360.0..=360.0).contains(&lon) || !(-360.0..=360.0).contains(&mer) {
        return Err(format!(
            "longitude {lon} or meridian {mer} outside -360..360 (-o, -m)"
        ));
    }
    let step = c.step.or(f.and_then(|f| f.step_minutes)).unwrap_or(10);
    let schedule = Schedule::new(step).map_err(|e| e.to_string())?;
    let threshold = c
        .threshold
        .or(f.and_then(|f| f.threshold))
        .unwrap_or(DISABILITY_GLARE_THRESHOLD);
    if !(threshold.is_finite() && threshold > 0.0) {
        return Err(format!("bad threshold {threshold}"));
    }
    let sky = c
        .sky
        .clone()
        .or(f.and_then(|f| f.sky.clone()))
        .unwrap_or("+s".into());
    let (sky_type, sun) = sky_of(&sky)?;
    let mut cfg = StudyConfig::new(view, xres, yres);
    cfg.site = Site::from_degrees(lat, lon, mer);
    cfg.schedule = schedule;
    cfg.sky_type = sky_type;
    cfg.sun = sun;
    cfg.threshold = threshold;
    cfg.direct = c.direct;
    cfg.render = render;
    if let Some(m) = c.max_memory_mb {
        cfg.max_memory_mb = m;
    }
    cfg.compact = c.compact;
    if let Some(m) = &c.mask {
        cfg.mask = Some(read_mask(m, xres, yres).map_err(|e| e.to_string())?);
    }
    let (mut names, mut scenes): (Vec<String>, Vec<Vec<String>>) = match &file {
        Some(l) if c.scene.is_empty() => l.variants.iter().cloned().unzip(),
        _ => {
            if c.scene.is_empty() {
                return Err("no scene files (give them last, or a study file)".into());
            }
            (vec!["design".into()], vec![c.scene.clone()])
        }
    };
    if let Some(cmp) = &c.compare {
        names.push("option".into());
        scenes.push(cmp.clone());
    }
    let outdir = c
        .out
        .clone()
        .or(f.and_then(|f| f.out.as_ref()).map(PathBuf::from))
        .unwrap_or(PathBuf::from("."));
    Ok(Setup {
        views,
        config: cfg,
        names,
        scenes,
        outdir,
        file,
        step,
        weather,
    })
}

/// The weather file of -weather or the study file's `weather =` (relative to the study
/// file), read, its warnings printed.
fn weather_file(
    c: &Cli,
    file: Option<&Loaded>,
) -> Result<Option<gendaylit_rs::weather::Weather>, String> {
    let path = match (
        &c.weather,
        file.and_then(|l| l.file.weather.as_ref().map(|w| l.dir.join(w))),
    ) {
        (Some(p), _) => p.clone(),
        (None, Some(p)) => p,
        (None, None) => return Ok(None),
    };
    let w = gendaylit_rs::weather::read(&path.display().to_string()).map_err(|e| e.to_string())?;
    for m in &w.warnings {
        rad_cli::warning(m);
    }
    Ok(Some(w))
}

/// One view of the study: its setup (its view as `config.view`, its output folder), its
/// traced study and its reflector groups.
struct ViewJob {
    setup: Setup,
    study: Study,
    groups: Vec<crate::groups::GroupMap>,
}

/// Each view's setup: the study's, with the view as `config.view` and, when the study has
/// several views, the folder `outdir/NAME` for its files.
fn view_setups(s: &Setup) -> Vec<Setup> {
    let multi = s.views.len() > 1;
    s.views
        .iter()
        .map(|(name, view)| {
            let mut v = s.clone();
            v.config.view = view.clone();
            v.views = vec![(name.clone(), view.clone())];
            if multi {
                v.outdir = s.outdir.join(name);
            }
            v
        })
        .collect()
}

/// Load the scenes once and trace every view in them (the memory of all the views checked
/// before anything is loaded).
fn trace_jobs(s: &Setup) -> Result<Vec<ViewJob>, String> {
    // all the views compact when their hits together would not fit
    let compact = Study::storage_views(&s.config, s.scenes.len(), s.views.len())
        .map_err(|e| e.to_string())?;
    let renderers = crate::study::load_scenes(&s.config, &s.scenes).map_err(|e| e.to_string())?;
    view_setups(s)
        .into_iter()
        .map(|mut vs| {
            vs.config.compact |= compact;
            let mut study = Study::with_renderers(vs.config.clone(), &s.scenes, &renderers)
                .map_err(|e| e.to_string())?;
            for (v, n) in study.variants.iter_mut().zip(&s.names) {
                v.name = n.clone();
            }
            let groups = products::variant_groups(&study, vs.file.as_ref());
            Ok(ViewJob {
                setup: vs,
                study,
                groups,
            })
        })
        .collect()
}

/// Let every view's fast-path index go: the year is run, the files are written from the
/// maps, the step log and the hits.
fn release_indexes(jobs: &mut [ViewJob]) {
    for j in jobs {
        for v in &mut j.study.variants {
            v.fast.release();
        }
    }
}

/// The study's fingerprint: its view's, or its views' joined (a checkpoint's and a
/// shard's "study" line).
fn study_fingerprint(s: &Setup) -> String {
    view_setups(s)
        .iter()
        .map(|v| v.config.fingerprint(&v.scenes))
        .collect::<Vec<_>>()
        .join(" ;; ")
}

/// Refuse to write over another study's checkpoint, or an unfinished run without -resume.
fn check_checkpoint(vs: &Setup, resume: bool) -> Result<(), String> {
    let cp = vs.outdir.join("checkpoint.txt");
    if !cp.exists() {
        return Ok(());
    }
    let fp = vs.config.fingerprint(&vs.scenes);
    let text = std::fs::read_to_string(&cp).unwrap_or_default();
    if text.lines().nth(1) != Some(fp.as_str()) {
        return Err(format!(
            "{} holds the checkpoint of another study (view, site, step, threshold or scenes differ): choose another -out directory or remove it",
            cp.display()
        ));
    }
    if !resume {
        return Err(format!(
            "{} holds an unfinished run of this study: give -resume to continue it, or remove it",
            cp.display()
        ));
    }
    Ok(())
}

/// The command: parse, set up, run (or render one moment with -at), write everything.
pub fn run(args: Vec<String>) -> Result<(), String> {
    if args.first().map(String::as_str) == Some("merge") {
        return merge(&args[1..]);
    }
    let cli = parse_cli(&args)?;
    let s = setup(&cli)?;
    let multi = s.views.len() > 1;
    if multi && s.weather.is_some() {
        return Err(format!(
            "the weather-driven year (-weather or the study file's weather) runs one view, this study has {}: run it view by view",
            s.views.len()
        ));
    }
    if cli.shard.is_some() && s.weather.is_some() {
        return Err("-weather is not combined with -shard (run the weather year whole)".into());
    }
    std::fs::create_dir_all(&s.outdir)
        .map_err(|e| format!("cannot make output directory {}: {e}", s.outdir.display()))?;
    if cli.at.is_none() {
        for vs in view_setups(&s) {
            check_checkpoint(&vs, cli.resume)?;
        }
    }
    let t0 = std::time::Instant::now();
    let mut jobs = trace_jobs(&s)?;
    let traced = t0.elapsed().as_secs_f64();
    for j in &jobs {
        std::fs::create_dir_all(&j.setup.outdir).map_err(|e| {
            format!(
                "cannot make output directory {}: {e}",
                j.setup.outdir.display()
            )
        })?;
    }
    if let Some((m, d, h, solar)) = cli.at {
        for j in &jobs {
            crate::moment::render(&j.study, &j.setup.outdir, m, d, h, solar)
                .map_err(|e| e.to_string())?;
        }
        return Ok(());
    }
    if multi {
        // a view that sees no reflector is told, the study refused only if none does
        let mut blind = 0;
        for j in &jobs {
            if let Err(e) = products::check_reflectors_visible(&j.study, &j.groups) {
                rad_cli::warning(format!("view '{}': {e}", j.setup.views[0].0));
                blind += 1;
            }
        }
        if blind == jobs.len() {
            return Err(
                "no view sees a reflector (no pixel of a specular surface or of a group): check the views and the scene".into(),
            );
        }
    } else {
        products::check_reflectors_visible(&jobs[0].study, &jobs[0].groups)?;
    }
    let opts = RunOptions {
        progress: true,
        checkpoint: None,
        checkpoint_every: cli.every.unwrap_or(500),
        resume: cli.resume,
        steps: cli
            .shard
            .map(|(k, n)| shard_range(s.config.schedule.len(), k, n)),
        shade_all: cli.shade_all,
    };
    let mut logs: Vec<crate::steplog::StepLog> = jobs
        .iter()
        .map(|j| {
            crate::steplog::StepLog::new(
                j.study.variants.len(),
                Some(j.setup.outdir.join("steps.log")),
            )
        })
        .collect();
    let results = {
        let mut runs: Vec<crate::study::ViewRun> = jobs
            .iter()
            .zip(logs.iter_mut())
            .map(|(j, log)| crate::study::ViewRun {
                study: &j.study,
                checkpoint: Some(j.setup.outdir.join("checkpoint.txt")),
                sink: log,
            })
            .collect();
        crate::study::run_views(&mut runs, &opts).map_err(|e| e.to_string())?
    };
    let clear_seconds = t0.elapsed().as_secs_f64() - traced;
    if let Some((k, n)) = cli.shard {
        return write_shard(&s, &args, k, n, &jobs, &results);
    }
    if s.weather.is_none() {
        release_indexes(&mut jobs);
    }
    for ((j, res), log) in jobs.iter().zip(&results).zip(&logs) {
        finish(&args, &j.setup, &j.study, &j.groups, res, log, traced, t0)?;
    }
    if multi {
        print!("{}", write_ranking(&s, &jobs, &results)?);
    }
    if let Some(w) = &s.weather {
        // the weather-driven year beside the clear-sky year just written (one view)
        let glows = (s.config.sky_glow, s.config.ground_glow);
        let (ws, notes) = crate::weather::WeatherSky::new(w, s.config.site, s.step, glows);
        for n in &notes {
            rad_cli::warning(n);
        }
        let text = crate::weather_year::run(
            &mut jobs[0].study,
            ws,
            &results[0].maps,
            &s.names,
            &s.outdir,
            &opts,
            clear_seconds,
        )
        .map_err(|e| e.to_string())?;
        let path = s.outdir.join("summary.txt");
        let mut summary = std::fs::read_to_string(&path).unwrap_or_default();
        summary.push('\n');
        summary.push_str(&text);
        output::write_text(&path, &summary).map_err(|e| e.to_string())?;
        print!("\n{text}");
    }
    Ok(())
}

/// The ranking of a study's views by the sr-h of its first variant (the design):
/// ranking.csv, summary.txt, summary.json and ranking.png in the study's folder; returns
/// the summary's text.
fn write_ranking(
    s: &Setup,
    jobs: &[ViewJob],
    results: &[crate::study::StudyResult],
) -> Result<String, String> {
    let rows: Vec<crate::ranking::ViewRow> = jobs
        .iter()
        .zip(results)
        .map(|(j, r)| {
            crate::ranking::ViewRow::new(&j.setup.views[0].0, &j.setup.config.view, &r.maps)
        })
        .collect();
    crate::ranking::write(&s.outdir, &s.names, s.config.threshold, rows).map_err(|e| e.to_string())
}

const SHARD_MAGIC: &str = "annual-glare shard 1";

/// A finished shard: its part of the study's maps (with the study and the part; of every
/// view in turn when the study has several), next to each view's step log, for
/// `annual-glare merge`.
fn write_shard(
    s: &Setup,
    args: &[String],
    k: usize,
    n: usize,
    jobs: &[ViewJob],
    results: &[crate::study::StudyResult],
) -> Result<(), String> {
    let daylight = results.first().map_or(0, |r| r.daylight_steps);
    let mut t = format!(
        "{SHARD_MAGIC}\nargs\t{}\nstudy\t{}\npart {k} {n}\ndaylight {daylight}\nvariants {}\n",
        study_args(args).join("\t"),
        study_fingerprint(s),
        results.iter().map(|r| r.maps.len()).sum::<usize>()
    );
    for r in results {
        for m in &r.maps {
            m.write_text(&mut t);
        }
    }
    let path = s.outdir.join("shard.txt");
    output::write_text(&path, &t).map_err(|e| e.to_string())?;
    for j in jobs {
        let _ = std::fs::remove_file(j.setup.outdir.join("checkpoint.txt"));
    }
    println!(
        "annual-glare: shard {k}/{n} done ({daylight} daylight steps): {}",
        path.display()
    );
    Ok(())
}

/// `annual-glare merge -out DIR SHARD_DIR...`: the shards of one study, every part once,
/// into the files one run of the study writes.
pub fn merge(args: &[String]) -> Result<(), String> {
    let mut out = None;
    let mut dirs = Vec::new();
    let mut i = 0;
    while i < args.len() {
        if args[i] == "-out" {
            out = Some(PathBuf::from(
                args.get(i + 1).ok_or("missing value for -out")?,
            ));
            i += 2;
        } else if args[i].starts_with('-') {
            return Err(format!(
                "merge: unknown option '{}' (merge -out DIR SHARD_DIR...)",
                args[i]
            ));
        } else {
            dirs.push(PathBuf::from(&args[i]));
            i += 1;
        }
    }
    let out = out.ok_or("merge: no -out DIR")?;
    if dirs.is_empty() {
        return Err("merge: no shard directories".into());
    }
    struct Part {
        dir: PathBuf,
        args: Vec<String>,
        study: String,
        k: usize,
        n: usize,
        daylight: usize,
        body: usize,
    }
    let mut parts = Vec::new();
    for d in &dirs {
        let f = d.join("shard.txt");
        let text = std::fs::read_to_string(&f)
            .map_err(|e| format!("{}: {e} (not a finished shard)", f.display()))?;
        let lines: Vec<&str> = text.lines().take(6).collect();
        let at = |n: usize, what: &str| format!("{}:{}: expected {what}", f.display(), n + 1);
        if lines.first() != Some(&SHARD_MAGIC) {
            return Err(at(0, &format!("'{SHARD_MAGIC}'")));
        }
        let field = |n: usize, key: &str| -> Result<&str, String> {
            lines
                .get(n)
                .and_then(|l| l.strip_prefix(key))
                .ok_or_else(|| at(n, &format!("'{key}...'")))
        };
        let a: Vec<String> = field(1, "args\t")?.split('\t').map(String::from).collect();
        let study = field(2, "study\t")?.to_string();
        let kn: Vec<usize> = field(3, "part ")?
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect();
        if kn.len() != 2 || kn[0] == 0 || kn[0] > kn[1] {
            return Err(at(3, "'part K N' with 1 <= K <= N"));
        }
        let daylight = field(4, "daylight ")?
            .trim()
            .parse()
            .map_err(|_| at(4, "'daylight N'"))?;
        field(5, "variants ")?;
        let body = lines.iter().map(|l| l.len() + 1).sum();
        parts.push(Part {
            dir: d.clone(),
            args: a,
            study,
            k: kn[0],
            n: kn[1],
            daylight,
            body,
        });
    }
    let first = &parts[0];
    for p in &parts[1..] {
        if p.study != first.study || p.args != first.args {
            return Err(format!(
                "merge: {} is a shard of another study than {} (view, site, step, threshold, scenes or options differ)",
                p.dir.display(),
                first.dir.display()
            ));
        }
        if p.n != first.n {
            return Err(format!(
                "merge: {} is part of {} shards, {} of {}",
                p.dir.display(),
                p.n,
                first.dir.display(),
                first.n
            ));
        }
    }
    let n = first.n;
    let mut seen = vec![None; n + 1];
    for p in &parts {
        if let Some(other) = seen[p.k].replace(p.dir.clone()) {
            return Err(format!(
                "merge: part {}/{n} given twice ({} and {})",
                p.k,
                other.display(),
                p.dir.display()
            ));
        }
    }
    let missing: Vec<String> = (1..=n)
        .filter(|&k| seen[k].is_none())
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(format!("merge: missing part(s) {}", missing.join(", ")));
    }
    let (first_args, first_study, first_dir) =
        (first.args.clone(), first.study.clone(), first.dir.clone());
    parts.sort_by_key(|p| p.k);
    // the study again, from its command line, writing into -out
    let mut study_cmd = first_args;
    study_cmd.insert(0, out.display().to_string());
    study_cmd.insert(0, "-out".into());
    let cli = parse_cli(&study_cmd)?;
    let s = setup(&cli)?;
    if study_fingerprint(&s) != first_study {
        return Err(format!(
            "merge: the study of {} no longer matches its scene files or options",
            first_dir.display()
        ));
    }
    std::fs::create_dir_all(&s.outdir)
        .map_err(|e| format!("cannot make output directory {}: {e}", s.outdir.display()))?;
    let t0 = std::time::Instant::now();
    let mut jobs = trace_jobs(&s)?;
    release_indexes(&mut jobs);
    let traced = t0.elapsed().as_secs_f64();
    let sched = s.config.schedule;
    let (w, h) = (s.config.width, s.config.height);
    let mut maps: Vec<Vec<GlareMaps>> = jobs
        .iter()
        .map(|j| {
            j.study
                .variants
                .iter()
                .map(|_| GlareMaps::new(&sched, w, h))
                .collect()
        })
        .collect();
    let mut daylight = 0;
    let mut logfiles: Vec<Vec<PathBuf>> = vec![Vec::new(); jobs.len()];
    for p in &parts {
        // read again here rather than held from the checks (a 4000 x 4000 shard is 64 MB)
        let f = p.dir.join("shard.txt");
        let text = std::fs::read_to_string(&f).map_err(|e| format!("{}: {e}", f.display()))?;
        let mut lines = text[p.body.min(text.len())..].lines();
        for m in maps.iter_mut().flatten() {
            let mut part = GlareMaps::new(&sched, w, h);
            part.read_text(&mut lines)
                .map_err(|e| format!("{}/shard.txt: {e}", p.dir.display()))?;
            m.merge(&part)
                .map_err(|e| format!("merge: {}: {e}", p.dir.display()))?;
        }
        daylight += p.daylight;
        for (j, files) in jobs.iter().zip(logfiles.iter_mut()) {
            // each view's log where its run wrote it: the shard's folder, or the view's
            let rel = j
                .setup
                .outdir
                .strip_prefix(&s.outdir)
                .unwrap_or(&j.setup.outdir);
            files.push(p.dir.join(rel).join("steps.log"));
        }
    }
    let mut results = Vec::new();
    let mut logs = Vec::new();
    for ((j, files), maps) in jobs.iter().zip(&logfiles).zip(maps) {
        std::fs::create_dir_all(&j.setup.outdir).map_err(|e| {
            format!(
                "cannot make output directory {}: {e}",
                j.setup.outdir.display()
            )
        })?;
        let logpath = j.setup.outdir.join("steps.log");
        concatenate(&logpath, files)?;
        let mut log = crate::steplog::StepLog::new(j.study.variants.len(), Some(logpath));
        crate::study::StepSink::resume(&mut log, usize::MAX).map_err(|e| e.to_string())?;
        logs.push(log);
        results.push(crate::study::StudyResult {
            maps,
            daylight_steps: daylight,
            resumed_from: 0,
        });
    }
    for ((j, res), log) in jobs.iter().zip(&results).zip(&logs) {
        finish(
            &study_cmd, &j.setup, &j.study, &j.groups, res, log, traced, t0,
        )?;
    }
    if jobs.len() > 1 {
        print!("{}", write_ranking(&s, &jobs, &results)?);
    }
    Ok(())
}

/// The shards' step logs, in order, into one log at `path` (atomically, streamed: the
/// logs of a large view are gigabytes).
fn concatenate(path: &std::path::Path, files: &[PathBuf]) -> Result<(), String> {
    crate::checkpoint::write_atomic_with(path, &mut |out| {
        for f in files {
            let mut log = std::fs::File::open(f)
                .map_err(|e| std::io::Error::new(e.kind(), format!("{}: {e}", f.display())))?;
            std::io::copy(&mut log, out)?;
        }
        Ok(())
    })
    .map_err(|e| e.to_string())
}

/// Write every result file of a finished study.
#[allow(clippy::too_many_arguments)]
fn finish(
    args: &[String],
    s: &Setup,
    study: &Study,
    groups: &[crate::groups::GroupMap],
    res: &crate::study::StudyResult,
    log: &crate::steplog::StepLog,
    traced: f64,
    t0: std::time::Instant,
) -> Result<(), String> {
    let cp = s.outdir.join("checkpoint.txt");
    let args = &study_args(args);
    let wall = t0.elapsed().as_secs_f64();
    let step = s.step;
    let (xres, yres) = (s.config.width, s.config.height);
    let threshold = s.config.threshold;
    let view = &s.config.view;
    let mut summary = format!(
        "annual-glare {}\nview\t{}\nresolution\t{xres} x {yres}\nthreshold\t{threshold} cd/m2\nstep\t{step} min\ndaylight_steps_run\t{}\nresumed_from_step\t{}\ntrace_seconds\t{traced:.2}\nwall_seconds\t{wall:.2}\n\n",
        rad_picture::headerio::args_line(args),
        view.to_options(),
        res.daylight_steps,
        res.resumed_from,
    );
    let schedule = s.config.schedule;
    // a grey picture of the design for the spatial map's background: 21 June, 12:00
    let noon = schedule.step(171 * schedule.steps_per_day() as usize + (720 / step) as usize);
    // one colour scale for all variants, so that the pictures of a comparison compare
    let top = |f: &dyn Fn(&GlareMaps) -> &[f64]| {
        res.maps
            .iter()
            .flat_map(|m| f(m).iter().copied())
            .fold(0.0, f64::max)
    };
    let temporal_max = top(&|m| m.temporal_map());
    let hours_max = res
        .maps
        .iter()
        .map(|m| m.max_pixel_hours())
        .fold(0.0, f64::max);
    let outdir = &s.outdir;
    let mut backgrounds = Vec::new();
    for (k, maps) in res.maps.iter().enumerate() {
        let name = &s.names[k];
        summary.push_str(&output::summary(name, maps, step));
        summary.push('\n');
        let w = |e: crate::study::StudyError| e.to_string();
        output::write_text(
            &outdir.join(format!("{name}_temporal.csv")),
            &output::temporal_csv(maps, step),
        )
        .map_err(w)?;
        output::write_spatial_picture(&outdir.join(format!("{name}_hours.hdr")), maps, view)
            .map_err(w)?;
        let title = format!(
            "{name}: {:.3} sr-h over {threshold} cd/m2",
            maps.total_sr_hours()
        );
        plot::temporal_png(maps, &title, Some(temporal_max))
            .save(&outdir.join(format!("{name}_temporal.png")))?;
        let bg = noon
            .and_then(|st| study.luminance_step(k, &st))
            .map(|l| plot::Background::new(&l));
        let title = format!("{name}: hours over {threshold} cd/m2 per pixel");
        plot::spatial_png(maps, bg.as_ref(), &title, Some(hours_max))
            .save(&outdir.join(format!("{name}_hours.png")))?;
        backgrounds.push(bg);
    }
    if res.maps.len() == 2 {
        summary.push_str(&output::comparison(&res.maps[0], &res.maps[1]));
    }
    let ctx = products::Context {
        study,
        names: &s.names,
        maps: &res.maps,
        log,
        groups,
        file: s.file.as_ref(),
        outdir,
        backgrounds: &backgrounds,
        wall_seconds: wall,
        args,
    };
    summary.push_str(&products::write_all(&ctx).map_err(|e| e.to_string())?);
    output::write_text(&outdir.join("summary.txt"), &summary).map_err(|e| e.to_string())?;
    // the run is complete: its checkpoint and step log are spent
    let _ = std::fs::remove_file(&cp);
    let _ = std::fs::remove_file(outdir.join("steps.log"));
    print!("{summary}");
    Ok(())
}
