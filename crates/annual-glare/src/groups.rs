//! Reflector groups (the paper's array rows A1..C3): which pixels of the view see which
//! group, by the identifier (glob pattern) or the modifier of the surface each pixel's
//! primary ray hits, and the covering plan: per month and group, hours and sr-h of glare.

use crate::schedule::Schedule;
use crate::steplog::StepRecord;
use crate::study::Variant;
use crate::studyfile::{glob_match, GroupSpec};

/// No group.
pub const NONE: u16 = u16::MAX;

/// The group of every pixel of one variant's view.
#[derive(Debug, Clone)]
pub struct GroupMap {
    pub names: Vec<String>,
    /// Per pixel (rows from the top), the group index or [`NONE`] (empty without groups).
    pub pixel_group: Vec<u16>,
    /// Pixels of each group.
    pub pixels: Vec<usize>,
}

impl GroupMap {
    /// Match each pixel's surface (its first sample) against the groups, first match wins.
    /// Returns the map and the names of the groups that match no surface of the scene.
    pub fn new(v: &Variant, specs: &[GroupSpec]) -> (GroupMap, Vec<String>) {
        let scene = &v.renderer.scene;
        let n = v.records.width * v.records.height;
        let mut recs = Vec::new();
        let groups = object_groups(scene, specs);
        let of_object = |obj: usize| groups.get(obj).copied().unwrap_or(NONE);
        let mut pixels = vec![0usize; specs.len()];
        if specs.is_empty() {
            // no group to find (a compact view would trace every pixel again for nothing)
            let map = GroupMap {
                names: Vec::new(),
                pixel_group: Vec::new(),
                pixels,
            };
            return (map, Vec::new());
        }
        let mut pixel_group = vec![NONE; n];
        for (p, g) in pixel_group.iter_mut().enumerate() {
            v.records_of(p, &mut recs);
            let r = &recs[0];
            if r.obj < u32::MAX - 1 {
                *g = of_object(r.obj as usize);
                if *g != NONE {
                    pixels[*g as usize] += 1;
                }
            }
        }
        // a group that matches no surface at all (not merely none in view) is a typo
        let mut unmatched = Vec::new();
        for (i, g) in specs.iter().enumerate() {
            if pixels[i] > 0 {
                continue;
            }
            let any = scene
                .objects
                .iter()
                .any(|o| match (&g.pattern, &g.modifier) {
                    (Some(p), _) => o.otype != "source" && glob_match(p, &o.name),
                    (None, Some(m)) => {
                        o.modifier >= 0
                            && scene
                                .objects
                                .get(o.modifier as usize)
                                .is_some_and(|mo| &mo.name == m)
                    }
                    _ => false,
                });
            if !any {
                unmatched.push(g.name.clone());
            }
        }
        (
            GroupMap {
                names: specs.iter().map(|g| g.name.clone()).collect(),
                pixel_group,
                pixels,
            },
            unmatched,
        )
    }
}

/// The group of every object of a scene (first match wins; [`NONE`] for none): by its
/// identifier against the glob pattern, or by its modifier's name.
pub fn object_groups(scene: &rtrace_rs::scene::Scene, specs: &[GroupSpec]) -> Vec<u16> {
    scene
        .objects
        .iter()
        .map(|o| {
            let modname = (o.modifier >= 0)
                .then(|| {
                    scene
                        .objects
                        .get(o.modifier as usize)
                        .map(|m| m.name.as_str())
                })
                .flatten();
            specs
                .iter()
                .position(|g| match (&g.pattern, &g.modifier) {
                    (Some(p), _) => glob_match(p, &o.name),
                    (None, Some(m)) => modname == Some(m.as_str()),
                    _ => false,
                })
                .map_or(NONE, |i| i as u16)
        })
        .collect()
}

/// Per month (0..12) and group: hours with glare from the group and its sr-h; the last
/// column is "ungrouped" (pixels of no group).
#[derive(Debug, Clone)]
pub struct CoveringPlan {
    pub names: Vec<String>,
    pub hours: Vec<[f64; 12]>,
    pub sr_hours: Vec<[f64; 12]>,
}

/// `solid_angle` gives a pixel's solid angle (sr), the one its steps were recorded with.
pub fn covering_plan(
    map: &GroupMap,
    records: &[StepRecord],
    sched: &Schedule,
    solid_angle: &dyn Fn(u32) -> f64,
) -> CoveringPlan {
    let ng = map.names.len() + 1;
    let mut hours = vec![[0.0; 12]; ng];
    let mut sr_hours = vec![[0.0; 12]; ng];
    let mut seen = vec![false; ng];
    for r in records {
        let Some(step) = sched.step(r.index) else {
            continue;
        };
        let m = (step.month as usize).clamp(1, 12) - 1;
        seen.iter_mut().for_each(|s| *s = false);
        for p in r.pixels() {
            let o = solid_angle(p);
            let g = map.pixel_group.get(p as usize).copied().unwrap_or(NONE);
            let g = if g == NONE { ng - 1 } else { g as usize };
            sr_hours[g][m] += o * step.hours;
            seen[g] = true;
        }
        for (g, s) in seen.iter().enumerate() {
            if *s {
                hours[g][m] += step.hours;
            }
        }
    }
    let mut names = map.names.clone();
    names.push("ungrouped".into());
    CoveringPlan {
        names,
        hours,
        sr_hours,
    }
}

impl CoveringPlan {
    /// `month,group,glare_hours,sr_hours`, every month and group.
    pub fn csv(&self) -> String {
        let mut s = String::from("month,group,glare_hours,sr_hours\n");
        for m in 0..12 {
            for (g, name) in self.names.iter().enumerate() {
                s.push_str(&format!(
                    "{},{name},{:.4},{:e}\n",
                    m + 1,
                    self.hours[g][m],
                    self.sr_hours[g][m]
                ));
            }
        }
        s
    }

    /// The groups to cover in a month (those with glare), in the file's order.
    pub fn to_cover(&self, month: usize) -> Vec<&str> {
        self.names
            .iter()
            .enumerate()
            .filter(|&(g, _)| self.hours[g][month] > 0.0)
            .map(|(_, n)| n.as_str())
            .collect()
    }
}
