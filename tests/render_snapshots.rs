//! Rendered figures against reference PNGs in tests/snapshots/, compared perceptually (FLIP).
//! A missing reference fails; `UPDATE_SNAPSHOTS=1` writes it. A failure leaves NAME.actual.png
//! and NAME.diff.png beside the reference. They run on whatever adapter wgpu finds (lavapipe
//! with WGPU_BACKEND=vulkan, llvmpipe with WGPU_BACKEND=gl) and fail when there is none.

mod common;

use common::{check_snapshot, gpu};
use glam::DVec2;
use vortex_apf::grid::{FieldGrid, GridSpec};
use vortex_apf::render::{
    compare_images, render_draw_list_tiled, render_field, render_line_chart, Colormap, FieldFigure,
    Layer, Layers, LineChart, Marker, MarkerKind, PathOverlay, Scale, Style, SERIES_COLORS,
};
use vortex_apf::{plan, FieldMode, Scene};

/// The CPU grid: the same on every adapter, so only the drawing is under test.
fn grid_of(scene: &Scene, w: u32, h: u32) -> FieldGrid {
    FieldGrid::cpu(scene, GridSpec::new(scene.bounds, w, h).unwrap())
}

fn figure_of<'a>(scene: &'a Scene, grid: &'a FieldGrid, modes: &[FieldMode]) -> FieldFigure<'a> {
    let mut fig = FieldFigure::new(grid);
    fig.obstacles = &scene.obstacles;
    fig.start = Some(scene.start);
    fig.goal = Some(scene.goal);
    fig.title = format!("scene {}", scene.name);
    fig.colorbar_label = "Uₜ".into();
    for (i, &mode) in modes.iter().enumerate() {
        let mut s = scene.clone();
        s.field.mode = mode;
        let result = plan(&s);
        fig.paths.push(PathOverlay {
            label: format!("{mode}: {}", result.outcome.name()),
            points: result.path,
            color: SERIES_COLORS[i],
            body: None,
        });
        if let Some(trap) = result.trap {
            fig.markers.push(Marker {
                position: trap.position,
                kind: MarkerKind::Trap,
                label: "trap".into(),
            });
        }
    }
    fig
}

#[test]
fn default_field_figure() {
    let scene = Scene::default_scene();
    let grid = grid_of(&scene, 256, 256);
    let fig = figure_of(&scene, &grid, &[FieldMode::Conventional, FieldMode::Vortex]);
    let image = render_field(&gpu(), &fig, &Style::default(), 480, 360).unwrap();
    check_snapshot("field_default", &image);
}

#[test]
fn streamlines_magma_linear_with_markers() {
    let scene = Scene::default_scene();
    let grid = grid_of(&scene, 200, 200);
    let mut fig = figure_of(&scene, &grid, &[FieldMode::Vortex]);
    fig.markers.push(Marker {
        position: DVec2::new(320.0, 60.0),
        kind: MarkerKind::Saddle,
        label: "saddle".into(),
    });
    fig.markers.push(Marker {
        position: DVec2::new(60.0, 60.0),
        kind: MarkerKind::Minimum,
        label: "minimum".into(),
    });
    let style = Style {
        layers: Layers::default()
            .with(Layer::Streamlines)
            .without(Layer::Arrows),
        colormap: Colormap::Magma,
        scale: Scale::Asinh,
        ..Style::default()
    };
    let image = render_field(&gpu(), &fig, &style, 400, 400).unwrap();
    check_snapshot("field_streamlines_magma", &image);
}

#[test]
fn polygons_and_circles_without_heatmap() {
    let scene = Scene::builtin("u-trap").unwrap();
    let grid = grid_of(&scene, 160, 160);
    let fig = figure_of(&scene, &grid, &[FieldMode::Conventional, FieldMode::Vortex]);
    let style = Style {
        layers: Layers::parse("obstacles,endpoints,paths,markers,axes,title,legend,contours")
            .unwrap(),
        ..Style::default()
    };
    let image = render_field(&gpu(), &fig, &style, 400, 400).unwrap();
    check_snapshot("configuration_space_u_trap", &image);
}

/// A unicycle that starts facing away from the goal and turns round: its heading chevrons and
/// its body at both ends, through the bridge `render` and the figures draw plans with.
#[test]
fn unicycle_headings_and_bodies() {
    let overrides = [
        "robot.model=unicycle",
        "robot.w_max=0.1",
        "robot.heading=3.0",
    ];
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let scene = Scene::load(Some("sarog"), &overrides).unwrap();
    let grid = grid_of(&scene, 160, 160);
    let style = Style {
        layers: Layers::parse("heatmap,obstacles,endpoints,paths,legend,title").unwrap(),
        ..Style::default()
    };
    let plans = [plan(&scene)];
    let fig = vortex_apf::overlays::scene_figure(&grid, &scene, &plans, &style);
    assert!(
        fig.paths[0].body.is_some(),
        "a unicycle's path carries its headings"
    );
    let image = render_field(&gpu(), &fig, &style, 400, 400).unwrap();
    check_snapshot("field_unicycle", &image);
}

#[test]
fn line_chart() {
    let chart = LineChart {
        title: "Success rate".into(),
        x_label: "obstacles".into(),
        y_label: "reached goal (%)".into(),
        series: vec![
            (
                "conventional".into(),
                vec![(1.0, 90.0), (2.0, 71.0), (4.0, 40.0), (8.0, 12.0)],
            ),
            (
                "vortex".into(),
                vec![(1.0, 100.0), (2.0, 96.0), (4.0, 88.0), (8.0, 70.0)],
            ),
        ],
        y_range: Some((0.0, 100.0)),
    };
    let image = render_line_chart(&chart, 480, 320).unwrap();
    check_snapshot("line_chart", &image);
}

#[test]
fn tiles_join_without_seams() {
    let scene = Scene::default_scene();
    let grid = grid_of(&scene, 96, 96);
    let fig = figure_of(&scene, &grid, &[FieldMode::Vortex]);
    let list = vortex_apf::render::field_draw_list(&fig, &Style::default(), 300, 200).unwrap();
    let ctx = gpu();
    let whole = render_draw_list_tiled(&ctx, &list, 4096).unwrap();
    assert_tiles_match(&ctx, &list, &whole);
}

/// `list` drawn in 64-pixel tiles looks like `whole`, the same list drawn at once.
fn assert_tiles_match(
    ctx: &vortex_apf::gpu::GpuContext,
    list: &vortex_apf::render::DrawList,
    whole: &image::RgbaImage,
) {
    let tiled = render_draw_list_tiled(ctx, list, 64).unwrap();
    let c = compare_images(whole, &tiled).unwrap();
    assert!(
        c.mean < 1e-3 && c.visible_fraction < 1e-3,
        "tiles differ: mean {} visible {}",
        c.mean,
        c.visible_fraction
    );
}

/// A figure written band by band, each tile drawn from just the window of cells it shows, equals
/// the same figure drawn at once from the whole grid.
#[test]
fn tiles_drawn_from_windows_of_cells_match_the_whole_grid() {
    use vortex_apf::render::draw_list::CellWindow;
    use vortex_apf::render::figure::color_range;
    use vortex_apf::render::streamed::{write_png_streamed, TileCells};
    use vortex_apf::render::{offscreen, render_draw_list, FigureRenderer};

    let scene = Scene::default_scene();
    // Cells that are not square and more cells than pixels: the windows' margins matter.
    let (gw, gh) = (700, 520);
    let grid = grid_of(&scene, gw, gh);
    let style = Style::default();
    let fig = figure_of(&scene, &grid, &[FieldMode::Vortex]);
    let list = vortex_apf::render::field_draw_list(&fig, &style, 520, 400).unwrap();
    let ctx = gpu();
    let whole = render_draw_list(&ctx, &list).unwrap();

    let scaled = color_range(&grid.potential, &style).scaled(&grid.potential);
    let windows = std::cell::RefCell::new(Vec::new());
    let cells = TileCells {
        grid: [gw, gh],
        cells: Box::new(|w: CellWindow| {
            windows.borrow_mut().push(w);
            let [x0, y0] = w.origin.map(|v| v as usize);
            let mut out = Vec::with_capacity(w.cells());
            for row in y0..y0 + w.size[1] as usize {
                let start = row * gw as usize + x0;
                out.extend_from_slice(&scaled[start..start + w.size[0] as usize]);
            }
            Ok(out)
        }),
    };
    let dir = std::env::temp_dir().join(format!("vortex-apf-streamed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("streamed.png");
    let renderer = FigureRenderer::new(&ctx.device, offscreen::FORMAT);
    write_png_streamed(&ctx, &renderer, &list, 96, &path, Some(cells)).unwrap();
    let streamed = image::open(&path).unwrap().to_rgba8();
    std::fs::remove_dir_all(&dir).unwrap();

    let windows = windows.into_inner();
    assert!(windows.len() >= 20, "{} tiles", windows.len());
    assert!(
        windows.iter().all(|w| w.cells() < grid.potential.len() / 4),
        "every tile reads a small window: {windows:?}"
    );
    let c = compare_images(&whole, &streamed).unwrap();
    assert!(
        c.mean < 1e-4 && c.visible_fraction < 1e-4,
        "windows differ from the whole grid: mean {} visible {}",
        c.mean,
        c.visible_fraction
    );
}

#[test]
fn drawing_instances_in_small_chunks_changes_nothing() {
    use vortex_apf::render::{field_draw_list, offscreen, FigureRenderer, DEFAULT_TILE};
    let ctx = gpu();
    let scene = Scene::default_scene();
    let grid = grid_of(&scene, 80, 60);
    let fig = figure_of(&scene, &grid, &[FieldMode::Conventional, FieldMode::Vortex]);
    let list = field_draw_list(&fig, &Style::default(), 400, 300).unwrap();
    let chunk = 1000;
    assert!(
        list.shapes.len() * 64 > 20 * chunk,
        "{} shapes",
        list.shapes.len()
    );
    let draw = |renderer: FigureRenderer| {
        let frame = renderer.prepare(&ctx.device, &ctx.queue, &list).unwrap();
        offscreen::render_tiled(&ctx, &renderer, &frame, DEFAULT_TILE).unwrap()
    };
    let whole = draw(FigureRenderer::new(&ctx.device, offscreen::FORMAT));
    let chunked =
        draw(FigureRenderer::new(&ctx.device, offscreen::FORMAT).with_chunk_bytes(chunk as u64));
    assert!(whole == chunked, "drawing in chunks changed the figure");
}

/// The LIC layer over the heatmap (tinting its colours) and alone in grey, with the paths on
/// top: the noise comes from a fixed seed, so both drivers draw the references.
#[test]
fn lic_tinted_and_grey() {
    let scene = Scene::default_scene();
    let grid = grid_of(&scene, 160, 160);
    let fig = figure_of(&scene, &grid, &[FieldMode::Vortex]);
    let tinted = Style {
        layers: Layers::default()
            .with(Layer::Lic)
            .without(Layer::Arrows)
            .without(Layer::Contours),
        ..Style::default()
    };
    let image = render_field(&gpu(), &fig, &tinted, 400, 300).unwrap();
    check_snapshot("field_lic_tinted", &image);
    let grey = Style {
        layers: Layers::parse("lic,obstacles,endpoints,paths,axes,title").unwrap(),
        lic_length: Some(60.0),
        ..Style::default()
    };
    let image = render_field(&gpu(), &fig, &grey, 400, 300).unwrap();
    check_snapshot("field_lic_grey", &image);
}

/// The LIC texture is a function of the figure pixel, not of the tile drawing it: small tiles
/// give the figure drawn at once, and a longer streak gives a different picture.
#[test]
fn lic_tiles_match_the_whole_figure_and_the_length_matters() {
    let scene = Scene::default_scene();
    let grid = grid_of(&scene, 96, 96);
    let fig = figure_of(&scene, &grid, &[]);
    let style = |length| Style {
        layers: Layers::parse("lic").unwrap(),
        lic_length: Some(length),
        ..Style::default()
    };
    let list = vortex_apf::render::field_draw_list(&fig, &style(30.0), 300, 200).unwrap();
    let ctx = gpu();
    let whole = render_draw_list_tiled(&ctx, &list, 4096).unwrap();
    assert_tiles_match(&ctx, &list, &whole);
    let longer = vortex_apf::render::field_draw_list(&fig, &style(120.0), 300, 200).unwrap();
    let longer = render_draw_list_tiled(&ctx, &longer, 4096).unwrap();
    let c = compare_images(&whole, &longer).unwrap();
    assert!(c.visible_fraction > 0.2, "{}", c.visible_fraction);
}

/// The TurtleBot3 world as `render` draws it (the scene's figure from the viewer's overlays),
/// `width`×`height` pixels with `layers` in tiles of `tile` pixels, and the pixel rectangle of
/// the world rectangle `lo`..`hi` inside it.
fn tb3_world_figure(
    scene: &Scene,
    layers: Layers,
    (width, height, tile): (u32, u32, u32),
    (lo, hi): (DVec2, DVec2),
) -> (image::RgbaImage, [u32; 4]) {
    use vortex_apf::overlays::{plan_modes, scene_figure};
    let grid = grid_of(scene, 480, 480);
    let style = Style {
        layers,
        ..Style::default()
    };
    let plans = plan_modes(scene, &[scene.field.mode]);
    let figure = scene_figure(&grid, scene, &plans, &style);
    let list = vortex_apf::render::field_draw_list(&figure, &style, width, height).unwrap();
    let plot = list.plot.unwrap();
    let (b, to) = (scene.bounds, |v: f64| v as f32);
    let px = |p: DVec2| {
        let t = (p - b.min) / b.size();
        [plot.x + to(t.x) * plot.w, plot.bottom() - to(t.y) * plot.h]
    };
    let ([x0, y0], [x1, y1]) = (px(DVec2::new(lo.x, hi.y)), px(DVec2::new(hi.x, lo.y)));
    let region = [x0.ceil(), y0.ceil(), x1.floor(), y1.floor()].map(|v| v as u32);
    let image = render_draw_list_tiled(common::shared_gpu(), &list, tile).unwrap();
    (image, region)
}

/// The distinct colours of `image` in the pixel rectangle `[x0, y0, x1, y1)`.
fn colours_in(image: &image::RgbaImage, [x0, y0, x1, y1]: [u32; 4]) -> Vec<[u8; 4]> {
    let mut colours: Vec<[u8; 4]> = (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .map(|(x, y)| image.get_pixel(x, y).0)
        .collect();
    colours.sort_unstable();
    colours.dedup();
    colours
}

/// Issue #29: the map layer is one seamless image, and no flow is drawn over blocked cells. In
/// the unknown area beyond the arena's wall every pixel has one colour, at two sizes (map cells
/// 6.4 and 5.2 pixels wide), in small tiles as in one, and with arrows, streamlines and the LIC
/// texture switched on; once unknown cells count as free, the flow shows there.
#[test]
fn the_unknown_area_of_a_map_is_one_colour_at_any_size() {
    let scene = Scene::builtin("tb3-world").unwrap();
    // The upper-left corner of the world, outside the arena's wall, away from the legend.
    let corner = (DVec2::new(-2.9, 2.0), DVec2::new(-2.2, 2.9));
    let flow = Layers::default()
        .with(Layer::Arrows)
        .with(Layer::Streamlines)
        .with(Layer::Lic);
    let mut seen = Vec::new();
    for size in [(1200, 900, 2048), (1000, 733, 2048), (1000, 733, 96)] {
        for layers in [Layers::default(), flow] {
            let (image, region) = tb3_world_figure(&scene, layers, size, corner);
            assert!(region[2] > region[0] + 40 && region[3] > region[1] + 40);
            let colours = colours_in(&image, region);
            assert_eq!(colours.len(), 1, "{size:?} {layers:?}: {colours:?}");
            seen.push(colours[0]);
        }
    }
    seen.dedup();
    assert_eq!(
        seen.len(),
        1,
        "the unknown area's colour changed with the size: {seen:?}"
    );
    assert!(
        seen[0] != [255; 4],
        "the region shows the map, not the background"
    );

    let open = Scene::load(Some("tb3-world"), &["map.unknown=\"free\"".into()]).unwrap();
    let (image, region) = tb3_world_figure(&open, flow, (1000, 733, 2048), corner);
    assert!(
        colours_in(&image, region).len() > 10,
        "flow is drawn on free unknown cells"
    );
}

/// An animation keeps its LIC texture from frame to frame and redraws it only where the field
/// changed (`FigureRenderer::prepare_kept`): each frame of the crossing disc, tinting the
/// heatmap or grey alone, is the pixels that drawing the frame afresh gives, whether the field
/// changed near the disc, not at all, or everywhere (another streak length).
#[test]
fn a_kept_lic_texture_draws_the_pixels_drawn_afresh() {
    use vortex_apf::render::{field_draw_list, offscreen, FigureRenderer, DEFAULT_TILE};
    let ctx = gpu();
    let renderer = FigureRenderer::new(&ctx.device, offscreen::FORMAT);
    let scene = Scene::builtin("crossing").unwrap();
    let (w, h) = (400, 300);
    for layers in [
        Layers::default().with(Layer::Lic),
        Layers::default().with(Layer::Lic).without(Layer::Heatmap),
    ] {
        let mut kept = renderer.keep_lic(&ctx.device, w, h).unwrap();
        for (time, length) in [(2.0, None), (2.2, None), (2.2, None), (2.2, Some(0.5))] {
            let now = scene.at(time);
            let grid = grid_of(&now, 200, 200);
            let mut fig = FieldFigure::new(&grid);
            fig.obstacles = &now.obstacles;
            fig.goal = Some(now.goal);
            let style = Style {
                layers,
                lic_length: length,
                ..Style::default()
            };
            let list = field_draw_list(&fig, &style, w, h).unwrap();
            let draw = |frame| offscreen::render_tiled(&ctx, &renderer, &frame, DEFAULT_TILE);
            let fresh = draw(renderer.prepare(&ctx.device, &ctx.queue, &list).unwrap());
            let kept_frame = renderer.prepare_kept(&ctx.device, &ctx.queue, &list, &mut kept);
            let from_kept = draw(kept_frame.unwrap());
            assert!(
                fresh.unwrap() == from_kept.unwrap(),
                "{layers:?} at t = {time}, length {length:?}: the kept texture drew other pixels"
            );
        }
    }
}
