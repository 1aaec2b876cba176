//! A field figure's frame: title, axes with ticks and labels, and the colorbar.

use super::*;

/// A figure's title, bold and centred at `at` (the top of its text).
pub(super) fn draw_title(list: &mut DrawList, title: &str, at: [f32; 2], m: &Metrics) {
    let mut t = TextItem::new(title, at, m.title_font, HAlign::Center, VAlign::Top);
    t.bold = true;
    list.texts.push(t);
}

/// About one tick per five label heights of `side` pixels.
pub(super) fn tick_target(side: u32, m: &Metrics) -> usize {
    ((side as f32 * 0.75) / (m.font * 5.0)).clamp(3.0, 10.0) as usize
}

/// The plot's frame, ticks and tick labels on the bottom and left, and the axis titles.
pub(super) fn draw_axes(
    list: &mut DrawList,
    plot: &Rect,
    m: &Metrics,
    to_px: &WorldToPixel,
    x_ticks: &[Tick],
    y_ticks: &[Tick],
    labels: (&str, &str),
) {
    list.frame(*plot, m.line, INK);
    let gap = m.tick_length + 0.6 * m.pad;
    for t in x_ticks {
        let x = to_px.map(DVec2::new(t.at, to_px.world_min.y))[0];
        list.segment(
            [x, plot.bottom()],
            [x, plot.bottom() + m.tick_length],
            m.line,
            INK,
            false,
        );
        list.texts.push(TextItem::new(
            &t.label,
            [x, plot.bottom() + gap],
            m.font,
            HAlign::Center,
            VAlign::Top,
        ));
    }
    for t in y_ticks {
        let y = to_px.map(DVec2::new(to_px.world_min.x, t.at))[1];
        list.segment([plot.x - m.tick_length, y], [plot.x, y], m.line, INK, false);
        list.texts.push(TextItem::new(
            &t.label,
            [plot.x - gap, y],
            m.font,
            HAlign::Right,
            VAlign::Middle,
        ));
    }
    axis_labels(list, plot, m, labels.0, labels.1, y_ticks);
}

/// The axis titles: below the x tick labels, and left of the y tick labels reading upwards.
pub(super) fn axis_labels(
    list: &mut DrawList,
    plot: &Rect,
    m: &Metrics,
    x_label: &str,
    y_label: &str,
    y_ticks: &[Tick],
) {
    let fonts = Fonts::get();
    let cap = fonts.cap_height(m.font);
    let x_at = [
        plot.x + 0.5 * plot.w,
        plot.bottom() + m.tick_length + 0.6 * m.pad + cap + 0.6 * m.font,
    ];
    list.texts.push(TextItem::new(
        x_label,
        x_at,
        m.font,
        HAlign::Center,
        VAlign::Top,
    ));
    let widest = y_ticks
        .iter()
        .map(|t| fonts.width(&t.label, m.font, false))
        .fold(0.0, f32::max);
    let mut y = TextItem::new(
        y_label,
        [
            plot.x - m.tick_length - 0.6 * m.pad - widest - 0.6 * m.font,
            plot.y + 0.5 * plot.h,
        ],
        m.font,
        HAlign::Center,
        VAlign::Baseline,
    );
    y.vertical = true;
    list.texts.push(y);
}

/// The colorbar's frame, ticks and labels on its right, and its title turned to read upwards
/// beside them (the gradient itself is a heatmap quad).
pub(super) fn draw_colorbar(
    list: &mut DrawList,
    bar: &Rect,
    m: &Metrics,
    range: &ColorRange,
    ticks: &[Tick],
    label: &str,
) {
    list.frame(*bar, m.line, INK);
    let span = range.high - range.low;
    let fonts = Fonts::get();
    let mut widest = 0.0f32;
    for t in ticks {
        let y = bar.bottom() - ((t.at - range.low) / span) as f32 * bar.h;
        list.segment(
            [bar.right(), y],
            [bar.right() + m.tick_length, y],
            m.line,
            INK,
            false,
        );
        let at = [bar.right() + m.tick_length + 0.6 * m.pad, y];
        list.texts.push(TextItem::new(
            &t.label,
            at,
            m.font,
            HAlign::Left,
            VAlign::Middle,
        ));
        widest = widest.max(fonts.width(&t.label, m.font, false));
    }
    let x = bar.right() + m.tick_length + 0.6 * m.pad + widest + 0.5 * m.font;
    let mut text = TextItem::new(
        label,
        [x, bar.y + 0.5 * bar.h],
        m.font,
        HAlign::Center,
        VAlign::Top,
    );
    text.vertical = true;
    // Turned text's "top" faces left, towards the tick labels.
    list.texts.push(text);
}
