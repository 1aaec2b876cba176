//! Where things go on a figure: tick values and their labels, the plot and colorbar rectangles,
//! and the one world→pixel transform (world y-up, image rows down: the flip happens here only).

use glam::DVec2;

use super::style::{Scale, ScaleFn};
use super::text::Fonts;

/// A rectangle in figure pixels, y down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub x: f32,
    pub y: f32,
    pub w: f32,
    pub h: f32,
}

impl Rect {
    pub fn right(&self) -> f32 {
        self.x + self.w
    }
    pub fn bottom(&self) -> f32 {
        self.y + self.h
    }
}

/// Maps a world rectangle (y-up) onto a pixel rectangle (y-down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldToPixel {
    pub world_min: DVec2,
    pub world_max: DVec2,
    pub rect: Rect,
}

impl WorldToPixel {
    pub fn map(&self, p: DVec2) -> [f32; 2] {
        let t = (p - self.world_min) / (self.world_max - self.world_min);
        [
            self.rect.x + (t.x as f32) * self.rect.w,
            self.rect.bottom() - (t.y as f32) * self.rect.h,
        ]
    }

    /// Pixels per world unit along x (equal to y's on an equal-aspect plot).
    pub fn scale_x(&self) -> f32 {
        self.rect.w / (self.world_max.x - self.world_min.x) as f32
    }

    pub fn scale_y(&self) -> f32 {
        self.rect.h / (self.world_max.y - self.world_min.y) as f32
    }
}

/// One tick: where it is (in the axis' own, possibly scaled, coordinate) and what it says.
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    pub at: f64,
    pub label: String,
}

/// 1, 2 or 5 times a power of ten, about `span / target` wide.
pub(crate) fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let fraction = raw / magnitude;
    let nice = if fraction < 1.5 {
        1.0
    } else if fraction < 3.5 {
        2.0
    } else if fraction < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * magnitude
}

/// Ticks on a linear axis from `lo` to `hi`, about `target` of them, labelled with as many
/// decimals as the step needs.
pub(crate) fn linear_ticks(lo: f64, hi: f64, target: usize) -> Vec<Tick> {
    if hi <= lo || !lo.is_finite() || !hi.is_finite() {
        return Vec::new();
    }
    let step = nice_step(hi - lo, target);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let largest = lo.abs().max(hi.abs());
    (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            Tick {
                at: v,
                label: format_number(v, step, largest),
            }
        })
        .collect()
}

/// Ticks for a colorbar on `scale`, between scaled limits `lo..hi`, at most `max_count`.
/// Log and asinh take round raw values (1, 5, 2 × 10ⁿ, and 0), preferring 1 × 10ⁿ, as long as they
/// stay `min_gap` (in scaled units) apart.
pub(crate) fn scale_ticks(scale: &ScaleFn, lo: f64, hi: f64, max_count: usize) -> Vec<Tick> {
    if scale.scale == Scale::Linear {
        let (a, b) = (scale.inverse(lo), scale.inverse(hi));
        return linear_ticks(a, b, max_count.saturating_sub(1).max(2));
    }
    let min_gap = (hi - lo) / max_count.max(2) as f64;
    let (raw_lo, raw_hi) = (scale.inverse(lo), scale.inverse(hi));
    let top = raw_lo.abs().max(raw_hi.abs()).max(f64::MIN_POSITIVE);
    let mut candidates = vec![(0u8, 0.0)];
    let top_exp = top.log10().ceil() as i32;
    for e in (top_exp - 30)..=top_exp {
        for (rank, m) in [(1u8, 1.0), (2, 5.0), (3, 2.0)] {
            let v = m * 10f64.powi(e);
            candidates.push((rank, v));
            candidates.push((rank, -v));
        }
    }
    candidates.sort_by_key(|c| c.0);
    let mut chosen: Vec<f64> = Vec::new();
    for (_, v) in candidates {
        if v < raw_lo || v > raw_hi {
            continue;
        }
        let s = scale.forward(v);
        if chosen
            .iter()
            .all(|&c| (scale.forward(c) - s).abs() >= min_gap)
        {
            chosen.push(v);
        }
    }
    chosen.sort_by(f64::total_cmp);
    chosen
        .into_iter()
        .map(|v| Tick {
            at: scale.forward(v),
            label: format_number(v, v.abs() * 0.1, top),
        })
        .collect()
}

/// A tick label: plain with the decimals `step` needs, or `m×10ⁿ` when the axis' largest value
/// is too big or too small to read comfortably in plain digits.
pub(crate) fn format_number(v: f64, step: f64, largest: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    if !(1e-3..1e5).contains(&largest) {
        let exponent = v.abs().log10().floor() as i32;
        let mantissa = v / 10f64.powi(exponent);
        let digits = ((mantissa.abs() * 10.0).round() as i64 % 10 != 0) as usize;
        let power = format!("10{}", superscript(exponent));
        let m = format!("{mantissa:.digits$}");
        return match m.as_str() {
            "1" => power,
            "-1" => format!("−{power}"),
            _ => format!("{}×{power}", m.replace('-', "−")),
        };
    }
    let decimals = if step > 0.0 {
        (-step.log10().floor()).max(0.0) as usize
    } else {
        0
    };
    format!("{v:.decimals$}").replace('-', "−")
}

fn superscript(n: i32) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹']
                [d.to_digit(10).unwrap_or(0) as usize],
        })
        .collect()
}

/// Font sizes and line widths for a figure, all derived from its size so a figure looks the same
/// at any resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    pub font: f32,
    pub title_font: f32,
    pub pad: f32,
    pub tick_length: f32,
    pub line: f32,
}

impl Metrics {
    pub fn for_size(width: u32, height: u32) -> Metrics {
        let font = (width.min(height) as f32 / 44.0).clamp(11.0, 64.0);
        Metrics {
            font,
            title_font: font * 1.25,
            pad: font * 0.6,
            tick_length: font * 0.35,
            line: (font / 14.0).max(1.0),
        }
    }
}

/// What sits around the plot: the text each side needs room for.
pub struct Frame<'a> {
    pub title: Option<&'a str>,
    pub x_label: Option<&'a str>,
    pub y_label: Option<&'a str>,
    pub x_ticks: &'a [Tick],
    pub y_ticks: &'a [Tick],
    /// The colorbar's tick labels and label, when there is one.
    pub colorbar: Option<(&'a [Tick], &'a str)>,
    /// Width over height of the plot in world units, when it must be kept (equal axes).
    pub aspect: Option<f64>,
}

/// The rectangles a figure is made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlotLayout {
    pub plot: Rect,
    pub colorbar: Option<Rect>,
    /// The title's anchor (its top centre).
    pub title_at: [f32; 2],
}

impl PlotLayout {
    pub fn compute(width: u32, height: u32, m: &Metrics, frame: &Frame) -> PlotLayout {
        let fonts = Fonts::get();
        let widest = |ticks: &[Tick]| {
            ticks
                .iter()
                .map(|t| fonts.width(&t.label, m.font, false))
                .fold(0.0, f32::max)
        };
        let cap = fonts.cap_height(m.font);
        let top = m.pad
            + frame
                .title
                .map_or(0.0, |_| fonts.cap_height(m.title_font) + 2.0 * m.pad)
            + cap * 0.5;
        let left = m.pad
            + frame.y_label.map_or(0.0, |_| m.font * 1.4)
            + widest(frame.y_ticks)
            + m.tick_length
            + m.pad * 0.6;
        let bottom =
            m.tick_length + m.pad * 0.6 + cap + frame.x_label.map_or(0.0, |_| m.font * 1.6) + m.pad;
        let colorbar_width = m.font * 1.1;
        let right = match frame.colorbar {
            Some((ticks, _)) => {
                2.0 * m.pad
                    + colorbar_width
                    + m.tick_length
                    + m.pad * 0.6
                    + widest(ticks)
                    + m.font * 1.6
                    + m.pad
            }
            // Room for the last x tick label, centred on the plot's right edge.
            None => {
                m.pad
                    + frame
                        .x_ticks
                        .last()
                        .map_or(0.0, |t| 0.5 * fonts.width(&t.label, m.font, false))
            }
        };
        let avail = Rect {
            x: left,
            y: top,
            w: (width as f32 - left - right).max(1.0),
            h: (height as f32 - top - bottom).max(1.0),
        };
        let plot = match frame.aspect {
            Some(aspect) if aspect.is_finite() && aspect > 0.0 => {
                let (w, h) = if (avail.w / avail.h) as f64 > aspect {
                    (avail.h * aspect as f32, avail.h)
                } else {
                    (avail.w, avail.w / aspect as f32)
                };
                // Centred on the space left over once the colorbar's share is set aside.
                Rect {
                    x: avail.x + 0.5 * (avail.w - w),
                    y: avail.y + 0.5 * (avail.h - h),
                    w,
                    h,
                }
            }
            _ => avail,
        };
        let colorbar = frame.colorbar.map(|_| Rect {
            x: plot.right() + 2.0 * m.pad,
            y: plot.y,
            w: colorbar_width,
            h: plot.h,
        });
        let title_at = [plot.x + 0.5 * plot.w, m.pad];
        PlotLayout {
            plot,
            colorbar,
            title_at,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_ticks_are_round() {
        let labels: Vec<String> = linear_ticks(0.0, 400.0, 5)
            .into_iter()
            .map(|t| t.label)
            .collect();
        assert_eq!(labels, ["0", "100", "200", "300", "400"]);
        let labels: Vec<String> = linear_ticks(-0.25, 0.27, 5)
            .into_iter()
            .map(|t| t.label)
            .collect();
        assert_eq!(labels, ["−0.2", "−0.1", "0", "0.1", "0.2"]);
    }

    #[test]
    fn large_values_use_powers_of_ten() {
        assert_eq!(format_number(20000.0, 10000.0, 60000.0), "20000");
        assert_eq!(format_number(2e6, 1e6, 5e6), "2×10⁶");
        assert_eq!(format_number(1e6, 1e6, 5e6), "10⁶");
        assert_eq!(format_number(-1.5e-5, 1e-6, 2e-5), "−1.5×10⁻⁵");
    }

    #[test]
    fn log_ticks_fall_on_decades() {
        let f = ScaleFn {
            scale: Scale::Log,
            knee: 1.0,
        };
        let ticks = scale_ticks(&f, 2.0, 6.0, 6);
        let labels: Vec<&str> = ticks.iter().map(|t| t.label.as_str()).collect();
        // Past 10⁵ every label is a power, so they read alike.
        assert_eq!(labels, ["10²", "10³", "10⁴", "10⁵", "10⁶"]);
    }

    #[test]
    fn the_world_flips_once() {
        let t = WorldToPixel {
            world_min: DVec2::new(0.0, 0.0),
            world_max: DVec2::new(10.0, 10.0),
            rect: Rect {
                x: 5.0,
                y: 5.0,
                w: 100.0,
                h: 100.0,
            },
        };
        assert_eq!(t.map(DVec2::new(0.0, 0.0)), [5.0, 105.0]);
        assert_eq!(t.map(DVec2::new(10.0, 10.0)), [105.0, 5.0]);
    }

    #[test]
    fn equal_aspect_is_kept() {
        let m = Metrics::for_size(800, 400);
        let ticks = linear_ticks(0.0, 1.0, 4);
        let frame = Frame {
            title: Some("t"),
            x_label: Some("x"),
            y_label: Some("y"),
            x_ticks: &ticks,
            y_ticks: &ticks,
            colorbar: Some((&ticks, "c")),
            aspect: Some(1.0),
        };
        let l = PlotLayout::compute(800, 400, &m, &frame);
        assert!((l.plot.w - l.plot.h).abs() < 0.01);
        assert!(l.colorbar.unwrap().right() < 800.0);
    }
}
