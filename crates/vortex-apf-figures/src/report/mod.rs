//! The figure set's report: one self-contained HTML page (figures embedded as base64 `data:`
//! URIs, styles inline) with the scene and its parameters, every figure with its caption, and a
//! table of the planner's outcome for every mode and direction — something to paste into a lab
//! notebook or a paper draft, or to mail as one file.

mod remedies;

use std::fmt::Write as _;
use std::path::Path;

use crate::moving_figure::{moving_table, MovingRuns};
use crate::options::FigureOptions;
use crate::set::{Section, WrittenFigure};
use crate::study::Study;
use vortex_apf_model::planner::PlanResult;
use vortex_apf_model::scene::{FieldMode, Scene, Shape};
use vortex_apf_render::output::write_atomic;
use vortex_apf_render::RenderError;

pub const FILE_NAME: &str = "report.html";

/// How the figures were made, for the page's footer.
pub struct About {
    /// The GPU adapter that drew them, with its backend.
    pub adapter: String,
    pub options: FigureOptions,
    /// The animation's file in the same folder (`animate`'s GIF), shown above the figures.
    pub animation: Option<String>,
}

/// The animation a report shows, by default: a small GIF of the robots and tracers.
pub const ANIMATION_FILE: &str = "animation.gif";

/// Writes `dir/report.html` (atomically), embedding the figures already written in `dir`.
pub fn write(
    dir: &Path,
    study: &Study,
    figures: &[WrittenFigure],
    about: &About,
) -> Result<(), RenderError> {
    let io = |path: &Path, e: std::io::Error| RenderError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let mut embedded = Vec::with_capacity(figures.len());
    for figure in figures {
        let path = dir.join(figure.file);
        let png = std::fs::read(&path).map_err(|e| io(&path, e))?;
        embedded.push((figure, png));
    }
    let animation = match &about.animation {
        Some(file) => {
            let path = dir.join(file);
            Some((
                file.as_str(),
                std::fs::read(&path).map_err(|e| io(&path, e))?,
            ))
        }
        None => None,
    };
    let path = dir.join(FILE_NAME);
    let page = html(study, &embedded, animation, about);
    write_atomic(&path, page.as_bytes()).map_err(|e| io(&path, e))
}

/// The page, with each figure's PNG bytes and the animation's GIF bytes.
fn html(
    study: &Study,
    figures: &[(&WrittenFigure, Vec<u8>)],
    animation: Option<(&str, Vec<u8>)>,
    about: &About,
) -> String {
    let scene = &study.scene;
    let mut page = String::new();
    let name = escape(&scene.name);
    let _ = write!(
        page,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>vortex-apf — scene {name}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n\
         <h1>Vortex APF on scene <code>{name}</code></h1>\n\
         <p>Artificial potential field path planning, conventional and with a vortex field, on \
         one scene: the potentials, the paths, and how each planner set-up ends.</p>\n"
    );
    if let Some((file, gif)) = animation {
        animation_section(&mut page, study, file, &gif);
    }
    scene_section(&mut page, scene);
    outcomes_section(&mut page, study);
    let mut section = None;
    for (figure, png) in figures {
        if section != Some(figure.section) {
            section = Some(figure.section);
            let _ = writeln!(page, "<h2>{}</h2>", figure.section.heading());
            if let (Section::Remedies, Some(remedies)) = (figure.section, study.remedies.get()) {
                remedies::table(&mut page, remedies);
            }
            if figure.section == Section::Moving {
                moving_table(&mut page, &MovingRuns::new());
            }
        }
        figure_html(&mut page, figure, png);
    }
    let o = &about.options;
    let _ = write!(
        page,
        "<footer>Made by vortex-apf {} on {}: panels {}×{} px, field grids of {} cells and \
         surface meshes of {} cells along the longer side, 3-D view azimuth {}°, elevation {}°.\
         </footer>\n</body>\n</html>\n",
        env!("CARGO_PKG_VERSION"),
        escape(&about.adapter),
        o.size.0,
        o.size.1,
        o.grid,
        o.mesh,
        o.view.azimuth,
        o.view.elevation
    );
    page
}

/// One figure, embedded, with its title and caption.
fn figure_html(page: &mut String, figure: &WrittenFigure, png: &[u8]) {
    let _ = write!(
        page,
        "<figure id=\"{id}\">\n<img src=\"data:image/png;base64,{data}\" alt=\"{title}\">\n\
         <figcaption><b>{title}.</b> {caption} <a href=\"{file}\">{file}</a></figcaption>\n\
         </figure>\n",
        id = figure.file.trim_end_matches(".png"),
        data = base64(png),
        title = escape(figure.title.trim_end_matches('.')),
        caption = escape(&figure.caption),
        file = escape(figure.file),
    );
}

const STYLE: &str = "body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;\
padding:0 1em;color:#222;line-height:1.45}h1{font-size:1.6em}h2{margin-top:2em;border-bottom:\
1px solid #ddd}table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #ccc;\
padding:.3em .7em;text-align:left}td.n{text-align:right;font-variant-numeric:tabular-nums}\
th{background:#f3f3f3}figure{margin:2em 0}figure img{max-width:100%;height:auto;border:1px \
solid #eee}figcaption{margin-top:.5em}pre{background:#f7f7f7;padding:1em;overflow-x:auto}\
footer{margin-top:3em;font-size:.85em;color:#666}";

/// The robots moving, as `animate` draws them, with what to look for.
fn animation_section(page: &mut String, study: &Study, file: &str, gif: &[u8]) {
    let ends: Vec<String> = [FieldMode::Conventional, FieldMode::Vortex]
        .iter()
        .map(|&mode| {
            let r = study.plan(mode, study.scene.field.direction);
            format!("{mode} {}", r.outcome.name().replace('_', " "))
        })
        .collect();
    let _ = write!(
        page,
        "<figure id=\"animation\">\n<img src=\"data:image/gif;base64,{data}\" \
         alt=\"the robots moving\">\n<figcaption><b>The robots moving</b> over the potential \
         with its LIC texture, white tracers carried along F<sub>t</sub>: {ends}. \
         <a href=\"{file}\">{file}</a></figcaption>\n</figure>\n",
        data = base64(gif),
        ends = escape(&ends.join("; ")),
        file = escape(file),
    );
}

fn scene_section(page: &mut String, scene: &Scene) {
    let g = &scene.gains;
    let p = &scene.planner;
    let b = &scene.bounds;
    let rows = [
        (
            "world",
            format!("x {} to {}, y {} to {}", b.min.x, b.max.x, b.min.y, b.max.y),
        ),
        (
            "start → goal",
            format!(
                "({}, {}) → ({}, {})",
                scene.start.x, scene.start.y, scene.goal.x, scene.goal.y
            ),
        ),
        (
            "attraction",
            format!(
                "{} law, k<sub>a</sub> = {}{}",
                g.attractive.name(),
                g.k_a,
                if g.attractive == vortex_apf_model::scene::AttractiveLaw::Hybrid {
                    format!(", d* = {}", g.d_star)
                } else {
                    String::new()
                }
            ),
        ),
        (
            "repulsion",
            format!(
                "k<sub>r</sub> = {}, ρ<sub>0</sub> = {}, ρ<sub>min</sub> = {}",
                g.k_r, g.rho0, g.rho_min
            ),
        ),
        (
            "planner",
            format!(
                "step {}, at most {} iterations, goal tolerance {}, stall window {} steps",
                p.step, p.max_iterations, p.goal_tolerance, p.stall_window
            ),
        ),
    ];
    page.push_str("<h2>Scene</h2>\n<table>\n");
    for (key, value) in rows {
        // The values hold only numbers and fixed words; `escape` is for what users type.
        let _ = writeln!(page, "<tr><th>{key}</th><td>{value}</td></tr>");
    }
    page.push_str(
        "</table>\n<table>\n<tr><th>obstacle</th><th>shape</th><th>ρ<sub>0</sub></th></tr>\n",
    );
    for (i, o) in scene.obstacles.iter().enumerate() {
        let shape = match &o.shape.as_written(scene.robot.radius) {
            Shape::Point { center } => format!("point at ({}, {})", center.x, center.y),
            Shape::Circle { center, radius } => {
                format!("disc at ({}, {}), radius {radius}", center.x, center.y)
            }
            Shape::Polygon { vertices, .. } => {
                let v: Vec<String> = vertices
                    .iter()
                    .map(|v| format!("({}, {})", v.x, v.y))
                    .collect();
                format!("polygon {}", v.join(" "))
            }
        };
        let _ = writeln!(
            page,
            "<tr><td class=\"n\">{}</td><td>{shape}</td><td class=\"n\">{}</td></tr>",
            i + 1,
            o.rho0
        );
    }
    let _ = write!(
        page,
        "</table>\n<details><summary>The scene as TOML (reads back with <code>--scene \
         FILE</code>)</summary>\n<pre>{}</pre>\n</details>\n",
        escape(&scene.to_toml_string())
    );
}

fn outcomes_section(page: &mut String, study: &Study) {
    page.push_str(
        "<h2>Outcomes</h2>\n<p>Every mode and vortex direction from the same start. Clearance \
         is the smallest distance from the path to an obstacle's boundary (a point obstacle's \
         centre); obstacles are numbered from 1.</p>\n<table>\n<tr><th>mode</th><th>direction\
         </th><th>outcome</th><th>iterations</th><th>path length</th><th>minimum clearance</th>\
         <th>distance to goal</th><th>where it ended</th></tr>\n",
    );
    for r in &study.plans {
        let _ = writeln!(
            page,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{:.1}\
             </td><td class=\"n\">{}</td><td class=\"n\">{:.1}</td><td>{}</td></tr>",
            r.mode,
            if !r.mode.has_vortex() {
                "—".to_string()
            } else {
                r.direction.to_string()
            },
            r.outcome.name().replace('_', " "),
            r.iterations,
            r.path_length,
            clearance(r),
            r.distance_to_goal,
            ending(r)
        );
    }
    page.push_str("</table>\n");
}

/// "18.1 (obstacle 2)": the closest approach over all obstacles.
fn clearance(r: &PlanResult) -> String {
    r.min_clearance
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, c)| format!("{c:.1} (obstacle {})", i + 1))
        .or_else(|| r.map_clearance.map(|c| format!("{c:.2} (a map cell)")))
        .unwrap_or_else(|| "—".to_string())
}

fn ending(r: &PlanResult) -> String {
    if let Some(t) = r.trap {
        let turning = if t.spirals { ", spiralling" } else { "" };
        format!(
            "stopped at ({:.1}, {:.1}), a {}{turning}",
            t.position.x,
            t.position.y,
            t.kind.name()
        )
    } else if let Some(i) = r.collided_with {
        format!("hit obstacle {}", i + 1)
    } else {
        r.path
            .last()
            .map_or(String::new(), |p| format!("at ({:.1}, {:.1})", p.x, p.y))
    }
}

/// Text made safe for HTML element content and attribute values.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Standard base64 (RFC 4648, with padding): a dozen lines do not warrant a dependency.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::FigureOptions;

    #[test]
    fn base64_matches_the_rfc_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, encoded) in cases {
            assert_eq!(base64(plain.as_bytes()), encoded, "{plain}");
        }
        assert_eq!(base64(&[0xff, 0xfe]), "//4=");
    }

    #[test]
    fn the_page_holds_the_table_and_escapes_names() {
        let mut scene = Scene::default_scene();
        scene.name = "<a&b>".into();
        let study = Study::new(&scene);
        let figure = WrittenFigure {
            file: "fig1_attractive.png",
            title: "Figure 1. Attractive potential",
            caption: "A bowl.".into(),
            section: Section::Figures,
        };
        let about = About {
            adapter: "test adapter".into(),
            options: FigureOptions::default(),
            animation: None,
        };
        let page = html(
            &study,
            &[(&figure, vec![1, 2, 3])],
            Some(("animation.gif", vec![4, 5])),
            &about,
        );
        assert!(page.contains("data:image/gif;base64,BAU="));
        assert!(page.contains("&lt;a&amp;b&gt;") && !page.contains("<a&b>"));
        assert!(page.contains("data:image/png;base64,AQID"));
        assert!(
            page.contains("<td>conventional</td><td>—</td><td>trapped</td>"),
            "{page}"
        );
        assert_eq!(page.matches("<tr><td>vortex</td>").count(), 3);
        assert!(page.contains("(obstacle 2)"));
    }
}
