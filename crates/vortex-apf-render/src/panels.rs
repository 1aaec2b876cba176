//! Several rendered figures side by side in one image, for comparisons across modes.

use image::RgbaImage;

/// The panels left to right, top-aligned, on white where heights differ.
pub fn side_by_side(panels: &[RgbaImage]) -> RgbaImage {
    let width = panels.iter().map(|p| p.width()).sum();
    let height = panels.iter().map(|p| p.height()).max().unwrap_or(0);
    let mut out = RgbaImage::from_pixel(width, height, image::Rgba([255, 255, 255, 255]));
    let mut x = 0;
    for panel in panels {
        image::imageops::replace(&mut out, panel, x as i64, 0);
        x += panel.width();
    }
    out
}

/// The rows top to bottom, left-aligned, on white where widths differ.
pub fn stacked(rows: &[RgbaImage]) -> RgbaImage {
    let width = rows.iter().map(|p| p.width()).max().unwrap_or(0);
    let height = rows.iter().map(|p| p.height()).sum();
    let mut out = RgbaImage::from_pixel(width, height, image::Rgba([255, 255, 255, 255]));
    let mut y = 0;
    for row in rows {
        image::imageops::replace(&mut out, row, 0, y as i64);
        y += row.height();
    }
    out
}
