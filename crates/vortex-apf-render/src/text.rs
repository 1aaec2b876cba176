//! Text: measuring and laying out strings with DejaVu Sans (shipped by the `dejavu` crate),
//! rasterised by `ab_glyph` into one coverage atlas per frame that the text pass samples.

use std::collections::HashMap;
use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, GlyphId, PxScale, ScaleFont};
use bytemuck::{Pod, Zeroable};

use super::style::Rgba;

/// The fonts every figure uses.
pub struct Fonts {
    regular: FontRef<'static>,
    bold: FontRef<'static>,
}

impl Fonts {
    /// DejaVu Sans regular and bold, parsed once per process.
    pub fn get() -> &'static Fonts {
        static FONTS: OnceLock<Fonts> = OnceLock::new();
        FONTS.get_or_init(|| Fonts {
            // The bytes are a font file compiled into the `dejavu` crate; they always parse.
            regular: FontRef::try_from_slice(dejavu::sans::regular()).expect("DejaVu Sans parses"),
            bold: FontRef::try_from_slice(dejavu::sans::bold()).expect("DejaVu Sans Bold parses"),
        })
    }

    /// The regular or the bold face.
    fn font(&self, bold: bool) -> &FontRef<'static> {
        if bold {
            &self.bold
        } else {
            &self.regular
        }
    }

    /// Advance width of `text` at `size` pixels, kerning included.
    pub fn width(&self, text: &str, size: f32, bold: bool) -> f32 {
        let font = self.font(bold).as_scaled(PxScale::from(size));
        let mut width = 0.0;
        let mut previous: Option<GlyphId> = None;
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = previous {
                width += font.kern(p, id);
            }
            width += font.h_advance(id);
            previous = Some(id);
        }
        width
    }

    /// Height above the baseline of capital letters and digits (what "vertically centred" means
    /// for a number next to a tick).
    pub fn cap_height(&self, size: f32) -> f32 {
        let font = self.regular.as_scaled(PxScale::from(size));
        font.ascent() * 0.73
    }
}

/// Where the anchor point sits on the text's box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HAlign {
    Left,
    Center,
    Right,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VAlign {
    /// The top of capital letters.
    Top,
    /// Half the capital height above the baseline.
    Middle,
    Baseline,
}

/// One string to draw, in figure pixels (y down).
#[derive(Debug, Clone, PartialEq)]
pub struct TextItem {
    pub text: String,
    pub anchor: [f32; 2],
    pub size: f32,
    pub color: Rgba,
    pub h_align: HAlign,
    pub v_align: VAlign,
    /// Turned 90° counter-clockwise, reading upwards (a y-axis label).
    pub vertical: bool,
    pub bold: bool,
}

impl TextItem {
    /// Regular, horizontal, near-black text of `size` pixels, anchored as the alignments say.
    pub fn new(
        text: impl Into<String>,
        anchor: [f32; 2],
        size: f32,
        h_align: HAlign,
        v_align: VAlign,
    ) -> TextItem {
        TextItem {
            text: text.into(),
            anchor,
            size,
            color: [0.1, 0.1, 0.1, 1.0],
            h_align,
            v_align,
            vertical: false,
            bold: false,
        }
    }
}

/// One glyph's quad: a parallelogram from `origin` along `axis_x` and `axis_y` (pixels), showing
/// the atlas between `uv_min` and `uv_max`. Mirrors `GlyphInstance` in shaders/text.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GlyphInstance {
    pub origin: [f32; 2],
    pub axis_x: [f32; 2],
    pub axis_y: [f32; 2],
    pub uv_min: [f32; 2],
    pub uv_max: [f32; 2],
    pub color: Rgba,
}

/// Glyph coverage for a frame: an R8 image and the quads that sample it.
pub struct GlyphAtlas {
    pub width: u32,
    pub height: u32,
    pub coverage: Vec<u8>,
    pub glyphs: Vec<GlyphInstance>,
}

/// A rasterised glyph's place in the atlas and its offset from the pen position.
#[derive(Clone, Copy)]
struct AtlasSlot {
    x: u32,
    y: u32,
    w: u32,
    h: u32,
    left: f32,
    top: f32,
}

/// Atlas width; rows are added as needed.
const ATLAS_WIDTH: u32 = 1024;
/// Empty texels around each glyph, so linear sampling never bleeds a neighbour in.
const PAD: u32 = 1;

impl GlyphAtlas {
    /// Rasterises every glyph the items use, once per (font, glyph, size), and lays out the quads.
    pub fn build(items: &[TextItem]) -> GlyphAtlas {
        let fonts = Fonts::get();
        let mut builder = AtlasBuilder::default();
        for item in items {
            builder.lay_out(fonts, item);
        }
        builder.finish()
    }
}

/// A glyph atlas while it is being filled: the packer, each glyph's slot (`None` for a glyph
/// with no outline, such as a space), the coverage bitmaps still to copy in, and the quads laid
/// out so far, whose texture coordinates are in texels until the atlas' height is known.
#[derive(Default)]
struct AtlasBuilder {
    packer: ShelfPacker,
    slots: HashMap<(bool, GlyphId, u32), Option<AtlasSlot>>,
    bitmaps: Vec<(AtlasSlot, Vec<u8>)>,
    glyphs: Vec<GlyphInstance>,
}

impl AtlasBuilder {
    /// Adds one item's quads, one per glyph with an outline, along its baseline with kerning,
    /// rasterising the glyphs not yet in the atlas.
    fn lay_out(&mut self, fonts: &Fonts, item: &TextItem) {
        let font = fonts.font(item.bold);
        let scaled = font.as_scaled(PxScale::from(item.size));
        let pen_frame = PenFrame::of(fonts, item);
        let mut pen = 0.0f32;
        let mut previous: Option<GlyphId> = None;
        for c in item.text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = previous {
                pen += scaled.kern(p, id);
            }
            previous = Some(id);
            if let Some(slot) = self.slot(font, item.bold, id, item.size) {
                self.glyphs.push(pen_frame.quad(&slot, pen, item.color));
            }
            pen += scaled.h_advance(id);
        }
    }

    /// The glyph's slot at `size`, rasterising and packing it the first time it is asked for;
    /// `None` for a glyph with no outline.
    fn slot(
        &mut self,
        font: &FontRef<'static>,
        bold: bool,
        id: GlyphId,
        size: f32,
    ) -> Option<AtlasSlot> {
        let (packer, bitmaps) = (&mut self.packer, &mut self.bitmaps);
        *self
            .slots
            .entry((bold, id, size.to_bits()))
            .or_insert_with(|| {
                let (slot, bitmap) = rasterise(font, id, size, packer)?;
                bitmaps.push((slot, bitmap));
                Some(slot)
            })
    }

    /// Copies the bitmaps into one coverage image as tall as the packed rows, and turns the
    /// quads' texture coordinates from texels into the 0..1 the shader samples with.
    fn finish(self) -> GlyphAtlas {
        let (width, height) = (ATLAS_WIDTH, self.packer.height().max(1));
        let mut coverage = vec![0u8; (width * height) as usize];
        for (slot, bitmap) in &self.bitmaps {
            for row in 0..slot.h {
                let src = &bitmap[(row * slot.w) as usize..((row + 1) * slot.w) as usize];
                let start = ((slot.y + row) * width + slot.x) as usize;
                coverage[start..start + slot.w as usize].copy_from_slice(src);
            }
        }
        let texel = [1.0 / width as f32, 1.0 / height as f32];
        let mut glyphs = self.glyphs;
        for g in &mut glyphs {
            g.uv_min = [g.uv_min[0] * texel[0], g.uv_min[1] * texel[1]];
            g.uv_max = [g.uv_max[0] * texel[0], g.uv_max[1] * texel[1]];
        }
        GlyphAtlas {
            width,
            height,
            coverage,
            glyphs,
        }
    }
}

/// The glyph's coverage at `size` pixels and the slot packed for it (with [`PAD`] empty texels
/// around it), or `None` for a glyph with no outline, which takes no room.
fn rasterise(
    font: &FontRef<'static>,
    id: GlyphId,
    size: f32,
    packer: &mut ShelfPacker,
) -> Option<(AtlasSlot, Vec<u8>)> {
    let glyph = id.with_scale_and_position(size, ab_glyph::point(0.0, 0.0));
    let outline = font.outline_glyph(glyph)?;
    let bounds = outline.px_bounds();
    let (w, h) = (bounds.width() as u32, bounds.height() as u32);
    let (x, y) = packer.place(w + 2 * PAD, h + 2 * PAD);
    let slot = AtlasSlot {
        x: x + PAD,
        y: y + PAD,
        w,
        h,
        left: bounds.min.x,
        top: bounds.min.y,
    };
    let mut bitmap = vec![0u8; (w * h) as usize];
    outline.draw(|gx, gy, c| {
        if gx < w && gy < h {
            bitmap[(gy * w + gx) as usize] = (c.clamp(0.0, 1.0) * 255.0).round() as u8;
        }
    });
    Some((slot, bitmap))
}

/// Where an item's text starts and which way it runs, in figure pixels: the pen's origin on the
/// baseline after alignment, and unit vectors along the baseline and "down" from it (turned for
/// vertical text).
struct PenFrame {
    baseline: [f32; 2],
    along: [f32; 2],
    down: [f32; 2],
}

impl PenFrame {
    /// The frame that puts the item's anchor where its alignment says, the baseline snapped to
    /// whole pixels.
    fn of(fonts: &Fonts, item: &TextItem) -> PenFrame {
        let width = fonts.width(&item.text, item.size, item.bold);
        let dx = match item.h_align {
            HAlign::Left => 0.0,
            HAlign::Center => -0.5 * width,
            HAlign::Right => -width,
        };
        let cap = fonts.cap_height(item.size);
        let dy = match item.v_align {
            VAlign::Top => cap,
            VAlign::Middle => 0.5 * cap,
            VAlign::Baseline => 0.0,
        };
        // Along the baseline and "down" from it, in figure pixels.
        let (along, down) = if item.vertical {
            ([0.0, -1.0], [1.0, 0.0])
        } else {
            ([1.0, 0.0], [0.0, 1.0])
        };
        let at = |u: f32, v: f32| {
            [
                item.anchor[0] + u * along[0] + v * down[0],
                item.anchor[1] + u * along[1] + v * down[1],
            ]
        };
        // Snapping the pen to whole pixels keeps glyphs as crisp as they were rasterised.
        let baseline = at(dx, dy);
        let baseline = [baseline[0].round(), baseline[1].round()];
        PenFrame {
            baseline,
            along,
            down,
        }
    }

    /// The quad showing `slot` with the pen `pen` pixels along the baseline (rounded, like the
    /// baseline, to keep the glyph crisp); texture coordinates in texels.
    fn quad(&self, slot: &AtlasSlot, pen: f32, color: Rgba) -> GlyphInstance {
        let (baseline, along, down) = (self.baseline, self.along, self.down);
        let pen_x = pen.round();
        let u = pen_x + slot.left;
        let v = slot.top;
        let origin = [
            baseline[0] + u * along[0] + v * down[0],
            baseline[1] + u * along[1] + v * down[1],
        ];
        let axis_x = [along[0] * slot.w as f32, along[1] * slot.w as f32];
        let axis_y = [down[0] * slot.h as f32, down[1] * slot.h as f32];
        GlyphInstance {
            origin,
            axis_x,
            axis_y,
            uv_min: [slot.x as f32, slot.y as f32],
            uv_max: [(slot.x + slot.w) as f32, (slot.y + slot.h) as f32],
            color,
        }
    }
}

/// Packs rectangles into rows of a fixed-width atlas, left to right, top to bottom.
#[derive(Default)]
struct ShelfPacker {
    x: u32,
    y: u32,
    row_height: u32,
}

impl ShelfPacker {
    /// The top-left corner for a `w`×`h` rectangle: next in the current row, or at the start
    /// of a new row below it when the row is full.
    fn place(&mut self, w: u32, h: u32) -> (u32, u32) {
        if self.x + w > ATLAS_WIDTH {
            self.y += self.row_height;
            self.x = 0;
            self.row_height = 0;
        }
        let at = (self.x, self.y);
        self.x += w;
        self.row_height = self.row_height.max(h);
        at
    }

    /// The height the rows packed so far take.
    fn height(&self) -> u32 {
        self.y + self.row_height
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_measured_and_glyphs_share_the_atlas() {
        let fonts = Fonts::get();
        let short = fonts.width("10", 20.0, false);
        let long = fonts.width("1000", 20.0, false);
        assert!(
            short > 10.0 && (long - 2.0 * short).abs() < 1.0,
            "{short} {long}"
        );
        let items = vec![TextItem::new(
            "aaa 10³",
            [100.0, 50.0],
            20.0,
            HAlign::Center,
            VAlign::Middle,
        )];
        let atlas = GlyphAtlas::build(&items);
        // The space has no outline; the three a's share one slot.
        assert_eq!(atlas.glyphs.len(), 6);
        assert_eq!(atlas.glyphs[0].uv_min, atlas.glyphs[2].uv_min);
        assert!(atlas.coverage.contains(&255));
    }

    #[test]
    fn the_font_has_the_characters_labels_use() {
        let font = &Fonts::get().regular;
        for c in "⁰¹²³⁴⁵⁶⁷⁸⁹⁻×−ρₜ₀–".chars() {
            assert_ne!(font.glyph_id(c).0, 0, "{c:?} is missing from DejaVu Sans");
        }
    }
}
