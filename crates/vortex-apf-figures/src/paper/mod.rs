//! The paper's figures 1–8 and the comparison of every planner, each as a drawing function and a
//! caption written from the study's own numbers (so both stay true on any scene).
//! One file per kind of figure; this module holds what their drawings and captions share.

use glam::DVec2;

mod paths;
mod surfaces;
mod trap;
mod views;

pub(super) use paths::{
    comparison, comparison_caption, conventional, conventional_caption, vortex, vortex_caption,
};
pub(super) use surfaces::{
    attractive, attractive_caption, repulsive, repulsive_caption, total, total_caption,
};
pub(super) use trap::{sarog, sarog_caption};
pub(super) use views::{
    configuration, configuration_caption, vortex_direction, vortex_direction_caption,
};

use crate::study::Study;
use vortex_apf_model::planner::{Outcome, PlanResult};
use vortex_apf_model::scene::{Bounds, Scene};
use vortex_apf_render::layout::{Metrics, Rect, WorldToPixel};
use vortex_apf_render::text::{Fonts, HAlign, TextItem, VAlign};
use vortex_apf_render::DrawList;

/// The world→pixel map of a field figure's plot.
fn plot_transform(list: &DrawList, bounds: Bounds) -> WorldToPixel {
    WorldToPixel {
        world_min: bounds.min,
        world_max: bounds.max,
        rect: list.plot.unwrap_or(Rect {
            x: 0.0,
            y: 0.0,
            w: list.width as f32,
            h: list.height as f32,
        }),
    }
}

/// Numbers the obstacles from 1, as the paper's text does, beside each on the diagonal that
/// keeps the number farthest from `avoid` (world points: paths, markers).
fn number_obstacles(list: &mut DrawList, scene: &Scene, bounds: Bounds, avoid: &[DVec2]) {
    let to_px = plot_transform(list, bounds);
    let m = Metrics::for_size(list.width, list.height);
    let avoid: Vec<[f32; 2]> = avoid.iter().map(|&p| to_px.map(p)).collect();
    for (i, o) in scene.obstacles.iter().enumerate() {
        let [x, y] = to_px.map(o.centroid());
        let r = o.extent() as f32 * to_px.scale_x() + 0.45 * m.font;
        // Centre of the number for each diagonal, and its alignment there.
        let sides = [
            (1.0, 1.0, HAlign::Left, VAlign::Top),
            (-1.0, 1.0, HAlign::Right, VAlign::Top),
            (1.0, -1.0, HAlign::Left, VAlign::Baseline),
            (-1.0, -1.0, HAlign::Right, VAlign::Baseline),
        ];
        let clearance = |&(sx, sy, _, _): &(f32, f32, HAlign, VAlign)| {
            let c = [x + sx * (r + 0.3 * m.font), y + sy * (r + 0.4 * m.font)];
            avoid
                .iter()
                .map(|p| (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2))
                .fold(f32::INFINITY, f32::min)
        };
        let (sx, sy, h, v) = sides
            .iter()
            .copied()
            .max_by(|a, b| clearance(a).total_cmp(&clearance(b)))
            .unwrap_or(sides[0]);
        let anchor = [x + sx * r, y + sy * r];
        let label = (i + 1).to_string();
        // A pale tab behind the number keeps it readable over paths and the heatmap.
        let fonts = Fonts::get();
        let (w, cap) = (fonts.width(&label, m.font, true), fonts.cap_height(m.font));
        let left = if sx > 0.0 { anchor[0] } else { anchor[0] - w };
        let top = if sy > 0.0 { anchor[1] } else { anchor[1] - cap };
        let pad = 0.25 * m.font;
        let tab = Rect {
            x: left - pad,
            y: top - pad,
            w: w + 2.0 * pad,
            h: cap + 2.0 * pad,
        };
        list.rect(tab, [1.0, 1.0, 1.0, 0.75], 0.0, [0.0; 4], pad);
        let mut t = TextItem::new(label, anchor, m.font, h, v);
        t.bold = true;
        list.texts.push(t);
    }
}

/// One panel of a two-panel figure: no wider than a square plot with its colorbar needs, so
/// the pair is not mostly margin.
pub(super) fn panel_of_two((w, h): (u32, u32)) -> (u32, u32) {
    (w.min(h + h / 5), h)
}

/// "trapped after 203 steps", for a panel's title.
pub(super) fn outcome_title(r: &PlanResult) -> String {
    match r.outcome {
        Outcome::Reached => format!("reached the goal in {} steps", r.iterations),
        other => format!(
            "{} after {} steps",
            other.name().replace('_', " "),
            r.iterations
        ),
    }
}

/// The obstacle (numbered from 1) whose body the start–goal segment crosses, if one does.
fn aligned_obstacle(s: &Study) -> Option<usize> {
    let i = s.blocking_obstacle()?;
    let o = &s.scene.obstacles[i];
    let (a, b) = (s.scene.start, s.scene.goal);
    let ab = b - a;
    let t = ((o.centroid() - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    let miss = o.centroid().distance(a + t * ab);
    (miss <= o.extent() + s.scene.gains.rho_min).then_some(i + 1)
}

/// "reaches the goal in 312 steps", "is trapped after 203 steps, 89.8 from the goal", …
pub(super) fn outcome_words(r: &PlanResult) -> String {
    let far = format!("{:.1} from the goal", r.distance_to_goal);
    match r.outcome {
        Outcome::Reached => format!("reaches the goal in {} steps", r.iterations),
        Outcome::Trapped => format!("is trapped after {} steps, {far}", r.iterations),
        Outcome::Collided => format!("collides after {} steps, {far}", r.iterations),
        Outcome::IterationLimit => format!("runs out of its {} steps, {far}", r.iterations),
        Outcome::Unreachable => format!("cannot reach the goal from its start, {far}"),
    }
}

/// "(250, 150)", with decimals only where the coordinates have them.
pub(super) fn point(p: DVec2) -> String {
    let num = |v: f64| {
        if (v - v.round()).abs() < 1e-9 {
            format!("{v:.0}")
        } else {
            format!("{v:.1}")
        }
    };
    format!("({}, {})", num(p.x), num(p.y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn captions_tell_the_paper_scene_as_it_is() {
        let study = Study::new(&Scene::default_scene());
        assert!(
            sarog_caption(&study).contains("obstacle 2"),
            "{}",
            sarog_caption(&study)
        );
        let conv = conventional_caption(&study);
        assert!(
            conv.contains("trapped") && conv.contains("obstacle 2"),
            "{conv}"
        );
        let vortex = vortex_caption(&study);
        assert!(
            vortex.contains("obstacle 3's side") && vortex.contains("obstacle 1's side"),
            "{vortex}"
        );
        assert_eq!(point(DVec2::new(250.0, 150.5)), "(250, 150.5)");
    }
}
