//! The field figure's draw list: layers, ranges, legends and what a map keeps off its walls.

use super::*;
use crate::draw_list::{ShapeInstance, SEGMENT, TRIANGLE};
use vortex_apf_model::grid::GridSpec;
use vortex_apf_model::map::{Occupancy, OccupancyGrid, UnknownAs};
use vortex_apf_model::scene::Scene;

#[test]
fn percentile_limits_ignore_the_spikes() {
    let mut values: Vec<f32> = (0..990).map(|i| i as f32 / 990.0).collect();
    values.extend(std::iter::repeat_n(1e9, 10));
    let style = Style {
        scale: Scale::Linear,
        ..Style::default()
    };
    let r = color_range(&values, &style);
    assert!(r.high < 1.0 && r.low > 0.0, "{r:?}");
    let style = Style {
        limits: Limits::Values {
            min: 0.0,
            max: 10.0,
        },
        scale: Scale::Linear,
        ..Style::default()
    };
    assert_eq!(
        (
            color_range(&values, &style).low,
            color_range(&values, &style).high
        ),
        (0.0, 10.0)
    );
}

#[test]
fn log_limits_skip_zeros_and_constant_fields_get_a_range() {
    let values = [0.0f32, 10.0, 100.0, 1000.0];
    let style = Style {
        limits: Limits::Percentiles {
            low: 0.0,
            high: 100.0,
        },
        ..Style::default()
    };
    let r = color_range(&values, &style);
    assert!(
        (r.low - 1.0).abs() < 1e-9 && (r.high - 3.0).abs() < 1e-9,
        "{r:?}"
    );
    let r = color_range(
        &[5.0; 4],
        &Style {
            scale: Scale::Linear,
            ..Style::default()
        },
    );
    assert!(r.high > r.low);
}

/// A 10×10 map of unit cells: columns 0..3 unknown, a wall of occupied cells at columns
/// 6..8, rows 4..6; under a uniform force along +x.
fn walled_map(unknown: UnknownAs) -> (MapBodies, FieldGrid) {
    let cells = (0..100)
        .map(|k| match (k % 10, k / 10) {
            (0..3, _) => Occupancy::Unknown,
            (6..8, 4..6) => Occupancy::Occupied,
            _ => Occupancy::Free,
        })
        .collect();
    let grid = OccupancyGrid {
        width: 10,
        height: 10,
        resolution: 1.0,
        origin: DVec2::ZERO,
        cells,
    };
    let bounds = grid.extent();
    let mut field = FieldGrid::zeroed(GridSpec::new(bounds, 40, 40).unwrap());
    field.force_x.fill(1.0);
    (MapBodies::new(grid, unknown), field)
}

/// The world position of every vertex the flow layers drew, and the LIC layer.
fn flow_of(map: &MapBodies, field: &FieldGrid) -> (Vec<DVec2>, LicLayer) {
    let mut fig = FieldFigure::new(field);
    fig.map = Some(map);
    let style = Style {
        layers: Layers::NONE
            .with(Layer::Arrows)
            .with(Layer::Streamlines)
            .with(Layer::Lic),
        arrow_count: 10,
        ..Style::default()
    };
    let list = field_draw_list(&fig, &style, 400, 400).unwrap();
    let plot = list.plot.unwrap();
    let world = |p: [f32; 2]| {
        let t = DVec2::new(
            ((p[0] - plot.x) / plot.w) as f64,
            ((plot.bottom() - p[1]) / plot.h) as f64,
        );
        field.spec.bounds.min + t * field.spec.bounds.size()
    };
    let vertices = list
        .shapes
        .iter()
        .flat_map(|s| match s.kind {
            TRIANGLE => vec![s.p0, s.p1, s.p2],
            _ => vec![s.p0, s.p1],
        })
        .map(world)
        .collect();
    (vertices, list.lic.unwrap())
}

#[test]
fn flow_stays_off_a_maps_blocked_cells() {
    let (map, field) = walled_map(UnknownAs::Obstacle);
    let (vertices, lic) = flow_of(&map, &field);
    assert!(vertices.len() > 50, "{}", vertices.len());
    for p in &vertices {
        assert!(
            map.component_at(*p).is_none(),
            "flow drawn at {p} on a blocked cell"
        );
    }
    let spec = field.spec;
    for (k, texel) in lic.texels.iter().enumerate() {
        let p = spec.position(k as u32 % spec.width, k as u32 / spec.width);
        let blocked = map.component_at(p).is_some();
        assert_eq!(texel[3], if blocked { 0.0 } else { 1.0 }, "LIC at {p}");
    }
    // Unknown cells counted as free take the flow like any free cell.
    let (open, field) = walled_map(UnknownAs::Free);
    let (vertices, lic) = flow_of(&open, &field);
    assert!(vertices.iter().any(|p| p.x < 3.0));
    assert!(vertices.iter().all(|p| open.component_at(*p).is_none()));
    let unknown_texels = lic.texels.iter().enumerate().filter(|(k, _)| k % 40 < 12);
    assert!(unknown_texels.clone().count() > 0);
    assert!(unknown_texels.into_iter().all(|(_, t)| t[3] == 1.0));
}

#[test]
fn swatches_apart_sit_below_a_rule() {
    let grid = FieldGrid::zeroed(GridSpec::new(Scene::default_scene().bounds, 4, 4).unwrap());
    let mut fig = FieldFigure::new(&grid);
    fig.swatches = vec![("a".into(), [1.0; 4]), ("b".into(), [1.0; 4])];
    fig.swatches_apart = vec![("c".into(), [0.5, 0.5, 0.5, 1.0])];
    let style = Style {
        layers: Layers::NONE.with(Layer::Legend),
        ..Style::default()
    };
    let list = field_draw_list(&fig, &style, 400, 300).unwrap();
    let y = |t: &str| list.texts.iter().find(|i| i.text == t).unwrap().anchor[1];
    let row = y("b") - y("a");
    assert!(row > 0.0);
    // Half a row for the rule between the groups.
    assert!((y("c") - y("b") - 1.5 * row).abs() < 1e-3, "{row}");
    let rule = |s: &&ShapeInstance| s.kind == SEGMENT && s.p0[1] == s.p1[1];
    let ruled = list.shapes.iter().filter(rule).any(|s| {
        let at = s.p0[1];
        at > y("b") && at < y("c")
    });
    assert!(ruled, "a rule between the swatches and those apart");
}

#[test]
fn field_figure_lists_every_layer() {
    let scene = Scene::default_scene();
    let grid = FieldGrid::cpu(&scene, GridSpec::new(scene.bounds, 40, 40).unwrap());
    let mut fig = FieldFigure::new(&grid);
    fig.obstacles = &scene.obstacles;
    fig.start = Some(scene.start);
    fig.goal = Some(scene.goal);
    fig.title = "t".into();
    let list = field_draw_list(&fig, &Style::default(), 400, 300).unwrap();
    assert!(list.heatmap.is_some() && list.heat_quads.len() == 2);
    assert!(list.texts.iter().any(|t| t.text == "t" && t.bold));
    assert!(list.texts.iter().any(|t| t.text == "goal"));
}
