//! The legend: its rows for a field figure, and where it goes so it covers the least.

use super::*;

/// The field legend's rows, for the layers that show: paths, start and goal, the raster's
/// swatches, those listed apart below a rule, then one row per distinct marker label.
pub(super) fn field_legend_entries(fig: &FieldFigure, layers: Layers) -> Vec<LegendEntry> {
    let mut entries: Vec<LegendEntry> = Vec::new();
    if layers.contains(Layer::Paths) {
        entries.extend(
            fig.paths
                .iter()
                .map(|p| LegendEntry::line(&p.label, p.color)),
        );
    }
    if layers.contains(Layer::Endpoints) {
        entries.extend(endpoint_entries(fig.start.is_some(), fig.goal.is_some()));
    }
    let swatch = |(label, color): &(String, Rgba)| {
        LegendEntry::marker(label, MarkerShape::Square, *color, INK)
    };
    entries.extend(fig.swatches.iter().map(swatch));
    if !fig.swatches_apart.is_empty() {
        entries.push(LegendEntry::rule());
        entries.extend(fig.swatches_apart.iter().map(swatch));
    }
    if layers.contains(Layer::Markers) {
        for marker in &fig.markers {
            if !entries.iter().any(|e| e.label == marker.label) {
                let (shape, color) = marker.kind.look();
                entries.push(LegendEntry::marker(&marker.label, shape, color, INK));
            }
        }
    }
    entries
}

/// The pixels of what the legend should not hide: the paths' points, the start and goal, the
/// obstacles' centroids and the markers (whether or not their layers show).
pub(super) fn field_occupied(fig: &FieldFigure, to_px: &WorldToPixel) -> Vec<[f32; 2]> {
    let mut occupied: Vec<[f32; 2]> = fig
        .paths
        .iter()
        .flat_map(|p| p.points.iter().map(|&q| to_px.map(q)))
        .collect();
    occupied.extend(
        fig.start
            .iter()
            .chain(fig.goal.iter())
            .map(|&p| to_px.map(p)),
    );
    occupied.extend(fig.obstacles.iter().map(|o| to_px.map(o.centroid())));
    occupied.extend(fig.markers.iter().map(|mk| to_px.map(mk.position)));
    occupied
}

/// The legend's start and goal entries, for those a figure shows.
pub(crate) fn endpoint_entries(start: bool, goal: bool) -> Vec<LegendEntry> {
    [("start", START, start), ("goal", GOAL, goal)]
        .into_iter()
        .filter(|&(_, _, shown)| shown)
        .map(|(label, color, _)| LegendEntry::marker(label, MarkerShape::Disc, color, [1.0; 4]))
        .collect()
}

/// One legend row: a line sample or a marker, and its text; or a rule between groups of rows.
pub(crate) struct LegendEntry {
    label: String,
    symbol: LegendSymbol,
}

pub(super) enum LegendSymbol {
    Line(Rgba),
    Marker(MarkerShape, Rgba, Rgba),
    /// A thin line across the legend, half a row high, with no text.
    Rule,
}

impl LegendEntry {
    /// A row whose symbol is a line sample, as for a path or a series.
    pub(crate) fn line(label: &str, color: Rgba) -> LegendEntry {
        LegendEntry {
            label: label.to_string(),
            symbol: LegendSymbol::Line(color),
        }
    }
    /// A row whose symbol is a marker (or a swatch) of `shape`, `color` and `outline`.
    pub(crate) fn marker(
        label: &str,
        shape: MarkerShape,
        color: Rgba,
        outline: Rgba,
    ) -> LegendEntry {
        LegendEntry {
            label: label.to_string(),
            symbol: LegendSymbol::Marker(shape, color, outline),
        }
    }
    /// A rule that sets the rows after it apart from those before.
    pub(crate) fn rule() -> LegendEntry {
        LegendEntry {
            label: String::new(),
            symbol: LegendSymbol::Rule,
        }
    }
}

/// A boxed legend in the plot's corner that covers the fewest of `occupied`'s points.
pub(crate) fn draw_legend(
    list: &mut DrawList,
    entries: &[LegendEntry],
    plot: &Rect,
    m: &Metrics,
    occupied: &[[f32; 2]],
) {
    if entries.is_empty() {
        return;
    }
    let look = LegendLook::new(m);
    let frame = legend_frame(entries, plot, m, occupied, &look);
    list.rect(
        frame,
        [1.0, 1.0, 1.0, 0.88],
        m.line,
        [0.5, 0.5, 0.5, 1.0],
        0.4 * m.pad,
    );
    let mut top = frame.y + 0.7 * m.pad;
    for e in entries {
        let cy = top + 0.5 * look.height(e);
        if let LegendSymbol::Rule = e.symbol {
            let (a, b) = ([frame.x + m.pad, cy], [frame.right() - m.pad, cy]);
            list.segment(a, b, 0.8 * m.line, [0.5, 0.5, 0.5, 1.0], false);
        } else {
            draw_legend_row(list, e, [frame.x + m.pad, cy], m, &look);
        }
        top += look.height(e);
    }
}

/// A legend's sizes, all from the figure's font size: its text, the height of a row and the
/// length of a row's symbol sample.
pub(super) struct LegendLook {
    size: f32,
    row: f32,
    sample: f32,
}

impl LegendLook {
    /// The sizes for a figure of metrics `m`: text at 0.9 of its font size, the rest from that.
    fn new(m: &Metrics) -> LegendLook {
        let size = 0.9 * m.font;
        LegendLook {
            size,
            row: 1.45 * size,
            sample: 2.2 * size,
        }
    }

    /// The height of `e`'s row: a rule takes half a row.
    fn height(&self, e: &LegendEntry) -> f32 {
        match e.symbol {
            LegendSymbol::Rule => 0.5 * self.row,
            _ => self.row,
        }
    }
}

/// The legend's box: as wide as a sample and the widest label, as tall as its rows, in the
/// plot corner (top right, top left, bottom right, bottom left, the first on a tie) holding
/// the fewest `occupied` points.
pub(super) fn legend_frame(
    entries: &[LegendEntry],
    plot: &Rect,
    m: &Metrics,
    occupied: &[[f32; 2]],
    look: &LegendLook,
) -> Rect {
    let fonts = Fonts::get();
    let text_w = entries
        .iter()
        .map(|e| fonts.width(&e.label, look.size, false))
        .fold(0.0, f32::max);
    let (w, h) = (
        m.pad * 2.0 + look.sample + 0.6 * m.pad + text_w,
        m.pad * 1.4 + entries.iter().map(|e| look.height(e)).sum::<f32>(),
    );
    let inset = m.pad;
    let corners = [
        (plot.right() - inset - w, plot.y + inset),
        (plot.x + inset, plot.y + inset),
        (plot.right() - inset - w, plot.bottom() - inset - h),
        (plot.x + inset, plot.bottom() - inset - h),
    ];
    let covered = |&(x, y): &(f32, f32)| {
        occupied
            .iter()
            .filter(|p| p[0] >= x && p[0] <= x + w && p[1] >= y && p[1] <= y + h)
            .count()
    };
    let (x, y) = corners
        .iter()
        .copied()
        .min_by_key(covered)
        .unwrap_or(corners[0]);
    Rect { x, y, w, h }
}

/// One legend row with its left edge at `at[0]` and its middle at `at[1]`: the entry's line
/// sample (haloed like a path) or marker, then its label.
pub(super) fn draw_legend_row(
    list: &mut DrawList,
    e: &LegendEntry,
    at: [f32; 2],
    m: &Metrics,
    look: &LegendLook,
) {
    let ([x0, cy], sample) = (at, look.sample);
    match e.symbol {
        LegendSymbol::Line(color) => {
            list.segment(
                [x0, cy],
                [x0 + sample, cy],
                2.6 * m.line + 2.0 * m.line,
                HALO,
                true,
            );
            list.segment([x0, cy], [x0 + sample, cy], 2.6 * m.line, color, true);
        }
        LegendSymbol::Marker(shape, color, outline) => list.marker(
            shape,
            [x0 + 0.5 * sample, cy],
            0.8 * look.size,
            color,
            outline,
        ),
        LegendSymbol::Rule => return,
    }
    list.texts.push(TextItem::new(
        &e.label,
        [x0 + sample + 0.6 * m.pad, cy],
        look.size,
        HAlign::Left,
        VAlign::Middle,
    ));
}
