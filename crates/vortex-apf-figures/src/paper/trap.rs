//! Figure 4: the SAROG trap, conventional APF stopping on the surface it descends and the same
//! place seen from above with the conventional force's streamlines.

use glam::DVec2;
use image::RgbaImage;

use super::surfaces::{bowl_clip, surface};
use super::{aligned_obstacle, outcome_words, panel_of_two, point};
use crate::options::FigureOptions;
use crate::painter::Painter;
use crate::study::{SceneVariants, Study};
use vortex_apf_model::scene::{Bounds, FieldMode, Obstacle};
use vortex_apf_render::figure::{FieldFigure, Marker, MarkerKind, PathOverlay};
use vortex_apf_render::panels::side_by_side;
use vortex_apf_render::{Layer, Layers, RenderError, Rgba, Scale, Style};
use vortex_apf_viewer::overlays::{plan_color, potential_label};

/// The start–goal line's colour: light, to stand out on the dark end of the colormap.
const GUIDE: Rgba = [0.96, 0.96, 0.96, 1.0];

pub(crate) fn sarog(p: &Painter, s: &Study, o: &FigureOptions) -> Result<RgbaImage, RenderError> {
    let direction = s.scene.field.direction;
    let scene = s.scene.with_setup(FieldMode::Conventional, direction);
    let plan = s.plan(FieldMode::Conventional, direction);
    let trap = plan.trap.map(|t| Marker {
        position: t.position,
        kind: MarkerKind::Trap,
        label: "conventional APF stops".into(),
    });

    // Left: the path laid on the surface it descends, up to where it stops.
    let grid = p.grid(&scene, o.mesh)?;
    let mut left = surface(&grid, o, bowl_clip(&scene));
    left.title = "Conventional APF descending the total potential".into();
    left.z_label = "Uₜ".into();
    left.start = Some(scene.start);
    left.goal = Some(scene.goal);
    left.paths.push(PathOverlay {
        label: "conventional path".into(),
        points: plan.path.clone(),
        color: plan_color(FieldMode::Conventional, direction),
        body: None,
    });
    left.markers.extend(trap.clone());
    let left = p.surface(&left, o.size)?;

    // Right: a top view around the blocking obstacle with the conventional force's
    // streamlines, which run into the trap along the line and away from it across.
    let mut window = scene.clone();
    window.bounds = match s.blocking_obstacle() {
        Some(i) => {
            let o = &scene.obstacles[i];
            square_around(o.centroid(), 1.2 * (o.extent() + o.rho0))
        }
        None => square_around(
            scene.start.lerp(scene.goal, 0.5),
            0.2 * scene.bounds.size().max_element(),
        ),
    };
    // Obstacles are drawn only where their influence ring fits the window: the renderer does
    // not clip outlines to the plot.
    let inside: Vec<Obstacle> = scene
        .obstacles
        .iter()
        .filter(|o| {
            let reach = DVec2::splat(o.extent() + o.rho0);
            let (lo, hi) = (o.centroid() - reach, o.centroid() + reach);
            window.bounds.contains(lo) && window.bounds.contains(hi)
        })
        .cloned()
        .collect();
    let size = panel_of_two(o.size);
    let zoom = p.grid(&window, o.grid)?;
    let mut top = FieldFigure::new(&zoom);
    top.obstacles = &inside;
    top.title = "Seen from above, with the conventional force".into();
    top.colorbar_label = potential_label(Scale::Log);
    let guide = PathOverlay {
        label: "start–goal line".into(),
        points: vec![scene.start, scene.goal],
        color: GUIDE,
        body: None,
    };
    top.paths.extend(clip_line(&guide, &window.bounds));
    top.markers.extend(trap);
    let style = Style {
        layers: Layers::default()
            .with(Layer::Streamlines)
            .without(Layer::Arrows)
            .without(Layer::Endpoints),
        ..Style::default()
    };
    let right = p.field(&top, &style, size)?;
    Ok(side_by_side(&[left, right]))
}

pub(crate) fn sarog_caption(s: &Study) -> String {
    let r = s.plan(FieldMode::Conventional, s.scene.field.direction);
    let line = match aligned_obstacle(s) {
        Some(k) => format!("Start, obstacle {k} and goal lie on one line."),
        None => "No obstacle lies on the start–goal line in this scene.".to_string(),
    };
    let stop = match r.trap {
        Some(t) => format!(
            "Left: descending the total potential from the start, conventional APF (red) stops \
             at {}, marked by the red cross, in front of the obstacle's spike, where attraction and repulsion \
             cancel. Right: the same place from above, with the conventional force's \
             streamlines and the start–goal line (white). Along the line the stopping point is \
             the lowest one; across it the potential falls away on both sides, so it is a \
             saddle of Uₜ, but a robot that starts on the line is pushed only along it and \
             never leaves it.",
            point(t.position)
        ),
        None => format!(
            "Conventional APF does not get trapped here: it {}.",
            outcome_words(r)
        ),
    };
    format!("{line} {stop}")
}

/// `line` (two points) cut to `bounds`, if any of it lies inside.
fn clip_line(line: &PathOverlay, bounds: &Bounds) -> Option<PathOverlay> {
    let (a, b) = (line.points[0], line.points[1]);
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x - bounds.min.x),
        (d.x, bounds.max.x - a.x),
        (-d.y, a.y - bounds.min.y),
        (d.y, bounds.max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    (t0 < t1).then(|| PathOverlay {
        points: vec![a + t0 * d, a + t1 * d],
        ..line.clone()
    })
}

fn square_around(centre: DVec2, half: f64) -> Bounds {
    Bounds {
        min: centre - DVec2::splat(half),
        max: centre + DVec2::splat(half),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_cut_to_the_window() {
        let line = PathOverlay {
            label: "l".into(),
            points: vec![DVec2::new(-10.0, 5.0), DVec2::new(20.0, 5.0)],
            color: GUIDE,
            body: None,
        };
        let window = square_around(DVec2::new(5.0, 5.0), 5.0);
        let cut = clip_line(&line, &window).unwrap();
        assert_eq!(cut.points, [DVec2::new(0.0, 5.0), DVec2::new(10.0, 5.0)]);
        let away = square_around(DVec2::new(5.0, 50.0), 5.0);
        assert!(clip_line(&line, &away).is_none());
    }
}
