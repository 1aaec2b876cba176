//! Comparing two images perceptually with NVIDIA's FLIP (the `nv-flip` crate), as wgpu's own
//! tests do: a per-pixel error in 0..=1, its mean, and an error map to look at.

use image::RgbaImage;

use super::RenderError;

/// How different two images look.
#[derive(Debug)]
pub struct Comparison {
    /// Mean FLIP error over all pixels: 0 identical, 1 as different as can be.
    pub mean: f32,
    /// Share of pixels whose error exceeds [`VISIBLE_ERROR`]: a local change (a missing line) shows
    /// here even when it barely moves the mean.
    pub visible_fraction: f32,
    /// The error map through FLIP's magma colours.
    pub diff: RgbaImage,
}

/// A per-pixel FLIP error above which a difference is plainly visible.
pub const VISIBLE_ERROR: f32 = 0.3;

/// Compares `test` against `reference`; images of different sizes are bad input.
pub fn compare_images(reference: &RgbaImage, test: &RgbaImage) -> Result<Comparison, RenderError> {
    if reference.dimensions() != test.dimensions() {
        return Err(RenderError::BadInput(format!(
            "the images differ in size: {}x{} and {}x{}",
            reference.width(),
            reference.height(),
            test.width(),
            test.height()
        )));
    }
    let (w, h) = reference.dimensions();
    if w == 0 || h == 0 {
        return Err(RenderError::BadInput("the images are empty".into()));
    }
    let flip_image = |i: &RgbaImage| nv_flip::FlipImageRgb8::with_data(w, h, &over_white(i));
    let error = nv_flip::flip(
        flip_image(reference),
        flip_image(test),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let pool = nv_flip::FlipPool::from_image(&error);
    let values = error.to_vec();
    let visible = values.iter().filter(|&&e| e > VISIBLE_ERROR).count();
    let magma = error.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    let diff = RgbaImage::from_fn(w, h, |x, y| {
        let k = 3 * (y * w + x) as usize;
        image::Rgba([magma[k], magma[k + 1], magma[k + 2], 255])
    });
    Ok(Comparison {
        mean: pool.mean(),
        visible_fraction: visible as f32 / values.len() as f32,
        diff,
    })
}

/// RGB8 of an RGBA8 image composited over white.
fn over_white(image: &RgbaImage) -> Vec<u8> {
    image
        .pixels()
        .flat_map(|p| {
            let a = p[3] as u32;
            [0, 1, 2].map(|c| ((p[c] as u32 * a + 255 * (255 - a) + 127) / 255) as u8)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_score_zero_and_a_change_shows() {
        let a = RgbaImage::from_fn(64, 64, |x, y| {
            image::Rgba([(x * 4) as u8, (y * 4) as u8, 128, 255])
        });
        let same = compare_images(&a, &a).unwrap();
        assert_eq!(same.mean, 0.0);
        let mut b = a.clone();
        for x in 0..64 {
            b.put_pixel(x, 32, image::Rgba([255, 255, 255, 255]));
        }
        let changed = compare_images(&a, &b).unwrap();
        assert!(
            changed.mean > 0.0 && changed.visible_fraction > 0.01,
            "{} {}",
            changed.mean,
            changed.visible_fraction
        );
        assert_eq!(changed.diff.dimensions(), (64, 64));
        assert!(compare_images(&a, &RgbaImage::new(3, 3))
            .unwrap_err()
            .is_bad_input());
    }
}
