//! A line chart of named series (the sweep's success rates), laid out like the field figures.

use super::*;

/// A chart of named polylines over x and y.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Each series: its legend name and its (x, y) points, drawn in order.
    pub series: Vec<(String, Vec<(f64, f64)>)>,
    /// The y axis' range; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
}

/// Lays out and lists everything a line chart draws.
pub fn chart_draw_list(
    chart: &LineChart,
    width: u32,
    height: u32,
) -> Result<DrawList, RenderError> {
    let (min, max) = chart_extent(chart)?;
    let m = Metrics::for_size(width, height);
    let x_ticks = linear_ticks(min.x, max.x, tick_target(width, &m));
    let y_ticks = linear_ticks(min.y, max.y, tick_target(height, &m));
    let frame = Frame {
        title: (!chart.title.is_empty()).then_some(chart.title.as_str()),
        x_label: Some(&chart.x_label),
        y_label: Some(&chart.y_label),
        x_ticks: &x_ticks,
        y_ticks: &y_ticks,
        colorbar: None,
        aspect: None,
    };
    let layout = PlotLayout::compute(width, height, &m, &frame);
    let plot = layout.plot;
    let to_px = WorldToPixel {
        world_min: min,
        world_max: max,
        rect: plot,
    };
    let mut list = DrawList::new(width, height);
    draw_chart_grid(&mut list, &to_px, &x_ticks, &y_ticks, &m);
    let (entries, occupied) = draw_series(&mut list, chart, &to_px, &m);
    draw_axes(
        &mut list,
        &plot,
        &m,
        &to_px,
        &x_ticks,
        &y_ticks,
        (&chart.x_label, &chart.y_label),
    );
    if let Some(title) = frame.title {
        draw_title(&mut list, title, layout.title_at, &m);
    }
    draw_legend(&mut list, &entries, &plot, &m, &occupied);
    Ok(list)
}

/// The chart's world rectangle: x fitted to the points, y the chart's range or the points'
/// with 5% to spare above and below. An empty extent spans 0..1 and a single value one unit
/// about it, so every chart has a scale. Non-finite points and a bad y range are refused.
pub(super) fn chart_extent(chart: &LineChart) -> Result<(DVec2, DVec2), RenderError> {
    let points = || chart.series.iter().flat_map(|(_, p)| p.iter().copied());
    if points().any(|(x, y)| !x.is_finite() || !y.is_finite()) {
        return Err(RenderError::BadInput(
            "a line chart's points must be finite".into(),
        ));
    }
    let extent = |values: &mut dyn Iterator<Item = f64>| {
        values.fold(None, |r: Option<(f64, f64)>, v| {
            Some(r.map_or((v, v), |(a, b)| (a.min(v), b.max(v))))
        })
    };
    let widen = |(a, b): (f64, f64)| if b > a { (a, b) } else { (a - 0.5, a + 0.5) };
    let (x0, x1) = widen(extent(&mut points().map(|p| p.0)).unwrap_or((0.0, 1.0)));
    let (y0, y1) = match chart.y_range {
        Some((a, b)) if a.is_finite() && b.is_finite() && b > a => (a, b),
        Some(r) => {
            return Err(RenderError::BadInput(format!(
                "y range {r:?} must be finite and increasing"
            )))
        }
        None => {
            let (a, b) = widen(extent(&mut points().map(|p| p.1)).unwrap_or((0.0, 1.0)));
            let pad = 0.05 * (b - a);
            (a - pad, b + pad)
        }
    };
    Ok((DVec2::new(x0, y0), DVec2::new(x1, y1)))
}

/// Faint grid lines across the plot at every tick, under the series.
pub(super) fn draw_chart_grid(
    list: &mut DrawList,
    to_px: &WorldToPixel,
    x_ticks: &[Tick],
    y_ticks: &[Tick],
    m: &Metrics,
) {
    let plot = to_px.rect;
    let grid_ink = [0.0, 0.0, 0.0, 0.1];
    for t in x_ticks {
        let x = to_px.map(DVec2::new(t.at, to_px.world_min.y))[0];
        list.segment([x, plot.y], [x, plot.bottom()], m.line, grid_ink, false);
    }
    for t in y_ticks {
        let y = to_px.map(DVec2::new(to_px.world_min.x, t.at))[1];
        list.segment([plot.x, y], [plot.right(), y], m.line, grid_ink, false);
    }
}

/// Each series in its colour: its segments clipped to the plot, and a dot at each point inside
/// it. Returns the legend's entries and every point's pixel, for placing the legend.
pub(super) fn draw_series(
    list: &mut DrawList,
    chart: &LineChart,
    to_px: &WorldToPixel,
    m: &Metrics,
) -> (Vec<LegendEntry>, Vec<[f32; 2]>) {
    let plot = to_px.rect;
    let mut occupied = Vec::new();
    let mut entries = Vec::new();
    for (i, (name, data)) in chart.series.iter().enumerate() {
        let color = crate::style::SERIES_COLORS[i % crate::style::SERIES_COLORS.len()];
        let pixels: Vec<[f32; 2]> = data
            .iter()
            .map(|&(x, y)| to_px.map(DVec2::new(x, y)))
            .collect();
        for w in pixels.windows(2) {
            if let Some((a, b)) = clip_segment(w[0], w[1], &plot) {
                list.segment(a, b, 2.0 * m.line, color, true);
            }
        }
        for &p in pixels.iter().filter(|p| inside(p, &plot)) {
            list.circle(p, 2.2 * m.line, color, m.line, [1.0; 4]);
        }
        occupied.extend(pixels);
        entries.push(LegendEntry::line(name, color));
    }
    (entries, occupied)
}

/// Whether pixel `p` lies in `r`, give or take half a pixel (so points on the frame count).
pub(super) fn inside(p: &[f32; 2], r: &Rect) -> bool {
    p[0] >= r.x - 0.5 && p[0] <= r.right() + 0.5 && p[1] >= r.y - 0.5 && p[1] <= r.bottom() + 0.5
}

/// The part of a→b inside `r` (Liang–Barsky), if any.
pub(super) fn clip_segment(a: [f32; 2], b: [f32; 2], r: &Rect) -> Option<([f32; 2], [f32; 2])> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for (p, q) in [
        (-d[0], a[0] - r.x),
        (d[0], r.right() - a[0]),
        (-d[1], a[1] - r.y),
        (d[1], r.bottom() - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| {
        (
            [a[0] + t0 * d[0], a[1] + t0 * d[1]],
            [a[0] + t1 * d[0], a[1] + t1 * d[1]],
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_are_clipped_to_the_plot() {
        let r = Rect {
            x: 0.0,
            y: 0.0,
            w: 10.0,
            h: 10.0,
        };
        assert_eq!(
            clip_segment([-5.0, 5.0], [5.0, 5.0], &r),
            Some(([0.0, 5.0], [5.0, 5.0]))
        );
        assert_eq!(clip_segment([-5.0, -5.0], [-1.0, 5.0], &r), None);
    }
}
