//! summary.json and report.html: the study's results for the person who reads them, one
//! self-contained page (every picture inline as a data: URL, readable offline) with the
//! summary beside the seed paper's numbers, the variants side by side, the covering plan,
//! the hazard plots, the visibility chart and the temporal map with a hover that shows the
//! date, time and solid angle of the step under the pointer.

use crate::products::{Context, VariantSummary};
use crate::study::StudyError;
use crate::visibility::VisRow;
use std::fmt::Write;

pub const MONTH_NAMES: [&str; 12] = [
    "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
];

/// Standard base64 (RFC 4648) for the data: URLs.
pub fn base64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                s.push(T[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn img(ctx: &Context, file: &str, alt: &str, extra: &str) -> String {
    match std::fs::read(ctx.outdir.join(file)) {
        Ok(b) => format!(
            "<img {extra} alt=\"{}\" src=\"data:image/png;base64,{}\">",
            esc(alt),
            base64(&b)
        ),
        Err(_) => format!("<p>({} missing)</p>", esc(file)),
    }
}

/// The solid angle over threshold at the step nearest a moment in solar time (the paper's
/// Figure 3: 30 August, 7:22 solar time), (standard hour of the step, sr).
pub fn nearest_solar(
    ctx: &Context,
    k: usize,
    month: u32,
    day: u32,
    solar: f64,
) -> Option<(f64, f64)> {
    let cfg = &ctx.study.config;
    let mut best: Option<(f64, f64, f64)> = None;
    for r in &ctx.log.records[k] {
        let st = cfg.schedule.step(r.index)?;
        if st.month != month || st.day != day {
            continue;
        }
        let t = cfg.sky_at(&st).and_then(|s| s.solar_time)?;
        let d = (t - solar).abs();
        if best.is_none_or(|b| d < b.0) {
            best = Some((d, st.hour, r.solid_angle()));
        }
    }
    best.map(|b| (b.1, b.2))
}

/// Write summary.json and report.html.
pub fn write(
    ctx: &Context,
    summaries: &[VariantSummary],
    vis: &[VisRow],
) -> Result<(), StudyError> {
    let cfg = &ctx.study.config;
    let fig3: Vec<Option<(f64, f64)>> = (0..summaries.len())
        .map(|k| nearest_solar(ctx, k, 8, 30, 7.0 + 22.0 / 60.0))
        .collect();
    let max_path = |variant: &str| {
        vis.iter()
            .filter(|r| r.variant == variant && r.point.path.is_some())
            .max_by(|a, b| a.front().total_cmp(&b.front()))
    };
    let view_point = |variant: &str| {
        vis.iter()
            .find(|r| r.variant == variant && r.point.path.is_none())
            .map(|r| r.front())
    };
    let json_variants: Vec<serde_json::Value> = summaries
        .iter()
        .zip(&fig3)
        .map(|(s, f)| {
            let mut v = serde_json::to_value(s).unwrap_or_default();
            if let Some(o) = v.as_object_mut() {
                o.insert("figure3_step_sr".into(), serde_json::json!(f.map(|f| f.1)));
                if let Some(r) = max_path(&s.name) {
                    o.insert(
                        "landing_paths_max_front_sr".into(),
                        serde_json::json!({"sr": r.front(), "at": r.point.name}),
                    );
                }
                if let Some(t) = view_point(&s.name) {
                    o.insert("view_point_front_sr".into(), serde_json::json!(t));
                }
            }
            v
        })
        .collect();
    let json = serde_json::json!({
        "software": format!("annual-glare {}", env!("CARGO_PKG_VERSION")),
        "command": ctx.args.join(" "),
        "wall_seconds": ctx.wall_seconds,
        "settings": {
            "view": cfg.view.to_options(),
            "resolution": [cfg.width, cfg.height],
            "latitude": cfg.site.latitude.to_degrees(),
            "longitude": cfg.site.longitude.to_degrees(),
            "meridian": cfg.site.meridian.to_degrees(),
            "step_minutes": cfg.schedule.step_minutes(),
            "sky_type": cfg.sky_type.code(),
            "sun": cfg.sun,
            "threshold_cd_m2": cfg.threshold,
        },
        "variants": json_variants,
    });
    let text = serde_json::to_string_pretty(&json).unwrap_or_default();
    crate::output::write_text(&ctx.outdir.join("summary.json"), &text)?;
    crate::output::write_text(
        &ctx.outdir.join("report.html"),
        &html(ctx, summaries, vis, &fig3),
    )
}

fn html(
    ctx: &Context,
    summaries: &[VariantSummary],
    vis: &[VisRow],
    fig3: &[Option<(f64, f64)>],
) -> String {
    let cfg = &ctx.study.config;
    let title = ctx
        .file
        .and_then(|f| f.file.name.clone())
        .unwrap_or("annual-glare study".into());
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{t}</title>\n<style>body{{font-family:sans-serif;margin:1.5em;max-width:1800px}}table{{border-collapse:collapse;margin:.5em 0}}td,th{{border:1px solid #bbb;padding:3px 8px;text-align:right}}th{{background:#eee}}td:first-child,th:first-child{{text-align:left}}.row{{display:flex;flex-wrap:wrap;gap:12px}}.row figure{{margin:0}}img{{max-width:100%}}#tip{{position:fixed;background:#222;color:#fff;padding:4px 8px;border-radius:4px;font-size:13px;pointer-events:none;display:none}}.tmap{{cursor:crosshair}}</style></head><body>\n<h1>{t}</h1>\n<p>View <code>{v}</code>, {w} x {hh} pixels; site {lat:.2} N {lon:.2} W, meridian {mer:.0} W; every {st} minutes; gensky sky type {sky}{sun}; threshold {th} cd/m2. Wall time {wall:.1} s.</p>\n",
        t = esc(&title),
        v = esc(&cfg.view.to_options()),
        w = cfg.width,
        hh = cfg.height,
        lat = cfg.site.latitude.to_degrees(),
        lon = cfg.site.longitude.to_degrees(),
        mer = cfg.site.meridian.to_degrees(),
        st = cfg.schedule.step_minutes(),
        sky = cfg.sky_type.code(),
        sun = if cfg.sun { " with sun" } else { "" },
        th = cfg.threshold,
        wall = ctx.wall_seconds,
    );
    // the summary table beside the paper's
    h.push_str("<h2>Summary</h2>\n<table id=\"summary\"><tr><th>quantity</th>");
    for s in summaries {
        let _ = write!(h, "<th>{}</th>", esc(&s.name));
    }
    h.push_str("<th>seed paper (Jakubiec &amp; Reinhart 2014)</th></tr>\n");
    let mut row = |name: &str, f: &dyn Fn(usize, &VariantSummary) -> String, paper: &str| {
        let _ = write!(h, "<tr><td>{name}</td>");
        for (k, s) in summaries.iter().enumerate() {
            let _ = write!(h, "<td>{}</td>", f(k, s));
        }
        let _ = writeln!(h, "<td>{paper}</td></tr>");
    };
    row(
        "reflections over threshold (sr-h)",
        &|_, s| format!("{:.3}", s.sr_hours),
        "3.57 (design), 3.29 less reflective, 0 rotated",
    );
    row(
        "directly visible sun (sr-h)",
        &|_, s| format!("{:.3}", s.sun_visible_sr_hours),
        "0.18",
    );
    row(
        "hours with glare",
        &|_, s| format!("{:.1}", s.glare_hours),
        "",
    );
    row(
        "first / last glare date",
        &|_, s| match (&s.first_glare_date, &s.last_glare_date) {
            (Some(a), Some(b)) => format!("{a} / {b}"),
            _ => "none".into(),
        },
        "mid-February / mid-October",
    );
    row(
        "solar-time window",
        &|_, s| {
            s.solar_time_window
                .map_or("none".into(), |w| format!("{:.2} - {:.2} h", w[0], w[1]))
        },
        "about 6 - 8 AM",
    );
    row(
        "peak solid angle of a step (sr)",
        &|_, s| format!("{:.2e}", s.peak_sr),
        "",
    );
    row(
        "30 Aug 7:22 solar, nearest step (sr)",
        &|k, _| fig3[k].map_or("-".into(), |f| format!("{:.2e}", f.1)),
        "9e-3 to 9.5e-3",
    );
    row(
        "hazard hours: low / after-image / permanent",
        &|_, s| {
            format!(
                "{:.1} / {:.1} / {:.1}",
                s.hazard_hours.low, s.hazard_hours.after_image, s.hazard_hours.permanent_damage
            )
        },
        "after-image at the Figure 3 moment",
    );
    let vp = |name: &str, path: bool| {
        vis.iter()
            .filter(|r| r.variant == name && r.point.path.is_some() == path)
            .max_by(|a, b| a.front().total_cmp(&b.front()))
            .map_or("-".into(), |r| {
                if path {
                    format!("{:.2e} ({})", r.front(), esc(&r.point.name))
                } else {
                    format!("{:.2e}", r.front())
                }
            })
    };
    row(
        "panel visible from the view point (sr)",
        &|_, s| vp(&s.name, false),
        "5e-2 from the tower",
    );
    row(
        "largest from a landing path (sr)",
        &|_, s| vp(&s.name, true),
        "1.8e-4 (path 35 at 300 ft)",
    );
    h.push_str("</table>\n");
    // temporal maps with the hover
    h.push_str("<h2>When: the temporal maps (hover for the step)</h2>\n<div class=\"row\">");
    for (k, s) in summaries.iter().enumerate() {
        let _ = write!(
            h,
            "<figure>{}<figcaption>{}</figcaption></figure>",
            img(
                ctx,
                &format!("{}_temporal.png", s.name),
                &format!("temporal map {}", s.name),
                &format!("class=\"tmap\" data-variant=\"{k}\" id=\"tmap{k}\"")
            ),
            esc(&s.name)
        );
    }
    h.push_str("</div>\n<div id=\"tip\"></div>\n");
    h.push_str("<h2>Where: hours per pixel over the year</h2>\n<div class=\"row\">");
    for s in summaries {
        let _ = write!(
            h,
            "<figure>{}<figcaption>{}</figcaption></figure>",
            img(ctx, &format!("{}_hours.png", s.name), "hours map", ""),
            esc(&s.name)
        );
    }
    h.push_str("</div>\n<h2>Monthly hours maps (one colour scale)</h2>\n");
    for s in summaries {
        let _ = write!(h, "<h3>{}</h3><div class=\"row\">", esc(&s.name));
        for (m, month) in MONTH_NAMES.iter().enumerate() {
            let _ = write!(
                h,
                "<figure style=\"width:300px\">{}</figure>",
                img(
                    ctx,
                    &format!("{}_hours_{:02}.png", s.name, m + 1),
                    month,
                    ""
                )
            );
        }
        h.push_str("</div>\n");
    }
    // the covering plan
    if summaries.iter().any(|s| s.plan.is_some()) {
        h.push_str("<h2>Covering plan: groups with glare, per month (hours)</h2>\n");
        for s in summaries {
            let Some(p) = &s.plan else { continue };
            let _ = write!(h, "<h3>{}</h3><table><tr><th>group</th>", esc(&s.name));
            for m in MONTH_NAMES {
                let _ = write!(h, "<th>{m}</th>");
            }
            h.push_str("</tr>");
            for (g, name) in p.names.iter().enumerate() {
                let _ = write!(h, "<tr><td>{}</td>", esc(name));
                for m in 0..12 {
                    let v = p.hours[g][m];
                    let bg = if v > 0.0 {
                        " style=\"background:#f6c\""
                    } else {
                        ""
                    };
                    let _ = write!(
                        h,
                        "<td{bg}>{}</td>",
                        if v > 0.0 {
                            format!("{v:.1}")
                        } else {
                            String::new()
                        }
                    );
                }
                h.push_str("</tr>");
            }
            h.push_str("</table>\n");
        }
    }
    h.push_str("<h2>Ocular hazard (Ho et al. 2011)</h2>\n<div class=\"row\">");
    for s in summaries {
        let _ = write!(
            h,
            "<figure>{}</figure>",
            img(ctx, &format!("{}_hazard.png", s.name), "hazard plot", "")
        );
    }
    h.push_str("</div>\n");
    if !vis.is_empty() {
        h.push_str("<h2>Visibility from the landing paths</h2>\n<div class=\"row\">");
        for s in summaries {
            let _ = write!(
                h,
                "<figure>{}</figure>",
                img(ctx, &format!("{}_visibility.png", s.name), "visibility", "")
            );
        }
        h.push_str("</div>\n");
    }
    // the hover: the temporal values and the plot's layout
    let spd = cfg.schedule.steps_per_day() as usize;
    let lay = crate::plot::temporal_layout(spd);
    h.push_str("<script>\nwindow.addEventListener(\"error\",e=>{document.body.dataset.errors=(document.body.dataset.errors||\"\")+e.message+\";\";});\nconst T={");
    let _ = write!(
        h,
        "spd:{spd},step:{},left:{},top:{},dx:{},dy:{},h:{},names:{},v:[",
        cfg.schedule.step_minutes(),
        lay.left,
        lay.top,
        lay.day_px,
        lay.step_px,
        lay.height,
        serde_json::to_string(&summaries.iter().map(|s| s.name.clone()).collect::<Vec<_>>())
            .unwrap_or("[]".into())
    );
    for (k, m) in ctx.maps.iter().enumerate() {
        if k > 0 {
            h.push(',');
        }
        h.push('[');
        for d in 0..365 {
            for s in 0..spd {
                if d + s > 0 {
                    h.push(',');
                }
                let v = m.temporal(d, s);
                if v > 0.0 {
                    let _ = write!(h, "{}", rad_picture::cfmt::fmt_g(v, 4));
                } else if m.is_daylight(d, s) {
                    h.push('0');
                } else {
                    h.push_str("-1");
                }
            }
        }
        h.push(']');
    }
    h.push_str("]};\n");
    h.push_str(r#"const MD=[31,28,31,30,31,30,31,31,30,31,30,31],MN=["Jan","Feb","Mar","Apr","May","Jun","Jul","Aug","Sep","Oct","Nov","Dec"];
function label(k,day,s){if(day<0||day>=365||s<0||s>=T.spd)return null;let m=0,d=day;while(d>=MD[m]){d-=MD[m];m++;}
const t=s*T.step,hh=String(Math.floor(t/60)).padStart(2,"0"),mm=String(t%60).padStart(2,"0");
const v=T.v[k][day*T.spd+s];const what=v<0?"sun down":(v>0?v.toExponential(3)+" sr":"no glare");
return T.names[k]+": "+(d+1)+" "+MN[m]+" "+hh+":"+mm+" standard time, "+what;}
const tip=document.getElementById("tip");
function show(k,day,s,x,y){const l=label(k,day,s);if(!l){tip.style.display="none";return;}tip.textContent=l;tip.style.display="block";tip.style.left=(x+14)+"px";tip.style.top=(y+14)+"px";}
function hover(k,px,py,x,y){show(k,Math.floor((px-T.left)/T.dx),Math.floor((T.top+T.h-py)/T.dy),x,y);}
document.querySelectorAll("img.tmap").forEach(im=>{im.addEventListener("mousemove",e=>{const r=im.getBoundingClientRect(),sc=im.naturalWidth/r.width;
hover(+im.dataset.variant,(e.clientX-r.left)*sc,(e.clientY-r.top)*sc,e.clientX,e.clientY);});
im.addEventListener("mouseleave",()=>{tip.style.display="none";});});
// #hover=VARIANT,X,Y: the hover at picture pixel (X, Y) of a temporal map, for tests
const pr=/hover=(\d+),([\d.]+),([\d.]+)/.exec(location.hash);if(pr)hover(+pr[1],+pr[2],+pr[3],10,10);
document.body.dataset.ready="1";
</script>
</body></html>
"#);
    h
}

#[cfg(test)]
mod tests {
    #[test]
    fn base64_matches_rfc4648_examples() {
        // RFC 4648 section 10 test vectors
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(super::base64(i.as_bytes()), o);
        }
    }
}
