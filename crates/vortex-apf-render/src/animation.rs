//! Animations written as they are drawn: an animated GIF (the `gif` crate, one global palette)
//! or an animated PNG (the `png` crate's APNG). Frames arrive one at a time and only the last is
//! kept, to find what changed: every frame after the first stores just the rectangle of pixels
//! that changed, with the unchanged ones in it transparent, which keeps a still background (a
//! LIC texture, say) from being stored once per frame. Written atomically, like every output.

use std::collections::HashMap;
use std::io::{self, Write};
use std::path::Path;

use color_quant::NeuQuant;
use image::RgbaImage;

use super::png::check_output_path;
use super::RenderError;
use crate::output::write_atomic_try;

/// Which container an animation is written in, from its file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnimationFormat {
    Gif,
    Apng,
}

impl AnimationFormat {
    /// `.gif` or `.png` (any case); anything else is refused, naming the file.
    pub fn of_path(path: &Path) -> Result<AnimationFormat, RenderError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("gif") => Ok(AnimationFormat::Gif),
            Some("png") => Ok(AnimationFormat::Apng),
            _ => Err(RenderError::BadInput(format!(
                "{}: an animation is written as .gif or .png (APNG); give one of those extensions",
                path.display()
            ))),
        }
    }
}

/// Most frames per second: a GIF's delays are whole hundredths of a second, and below two of
/// them browsers slow the animation down.
pub const MAX_FPS: u32 = 50;

/// The animation's shape, known before the first frame.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimationSpec {
    pub width: u32,
    pub height: u32,
    pub fps: u32,
    pub frames: u32,
    /// Colours given palette entries of their own in a GIF (markers that must keep their exact
    /// colour); the other entries are fitted to the first frame.
    pub exact_colors: Vec<[u8; 3]>,
}

/// One frame in, stored however the format stores it; `previous` is the frame before it.
trait FrameSink {
    fn push(&mut self, frame: &RgbaImage, previous: Option<&RgbaImage>) -> io::Result<()>;
    fn finish(self: Box<Self>) -> io::Result<()>;
}

/// A rectangle of pixels: columns `x..x + w`, rows `y..y + h`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Region {
    pub x: u32,
    pub y: u32,
    pub w: u32,
    pub h: u32,
}

/// Writes the frames `produce` pushes (each `spec.width`×`spec.height`, exactly `spec.frames` of
/// them) to `path`; on any failure no file is left behind.
pub fn write_animation_atomic(
    path: &Path,
    format: AnimationFormat,
    spec: &AnimationSpec,
    produce: impl FnOnce(
        &mut dyn FnMut(&RgbaImage) -> Result<(), RenderError>,
    ) -> Result<(), RenderError>,
) -> Result<(), RenderError> {
    check_output_path(path)?;
    check_spec(spec)?;
    let io_error = |e: io::Error| RenderError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    write_atomic_try(
        path,
        |out| {
            let mut sink: Box<dyn FrameSink + '_> = match format {
                AnimationFormat::Gif => Box::new(GifSink::new(out, spec)),
                AnimationFormat::Apng => {
                    Box::new(ApngSink::new(out, spec).map_err(|e| io_error(io::Error::other(e)))?)
                }
            };
            let mut previous: Option<RgbaImage> = None;
            let mut pushed = 0u32;
            produce(&mut |frame| {
                if frame.dimensions() != (spec.width, spec.height) || pushed == spec.frames {
                    return Err(RenderError::BadInput(format!(
                        "animation frame {pushed} is {:?}; expected {} frames of {}x{}",
                        frame.dimensions(),
                        spec.frames,
                        spec.width,
                        spec.height
                    )));
                }
                sink.push(frame, previous.as_ref()).map_err(io_error)?;
                previous = Some(frame.clone());
                pushed += 1;
                Ok(())
            })?;
            if pushed != spec.frames {
                return Err(RenderError::BadInput(format!(
                    "the animation got {pushed} frames of the {} it announced",
                    spec.frames
                )));
            }
            sink.finish().map_err(io_error)
        },
        io_error,
    )
}

/// What a frame identical to the one before stores: one transparent pixel.
const EMPTY: Region = Region {
    x: 0,
    y: 0,
    w: 1,
    h: 1,
};

fn check_spec(spec: &AnimationSpec) -> Result<(), RenderError> {
    super::check_size(spec.width, spec.height)?;
    if spec.width > u16::MAX as u32 || spec.height > u16::MAX as u32 {
        return Err(RenderError::BadInput(format!(
            "an animation is at most {0}x{0} pixels",
            u16::MAX
        )));
    }
    if spec.fps == 0 || spec.fps > MAX_FPS || spec.frames == 0 {
        return Err(RenderError::BadInput(format!(
            "an animation needs 1 to {MAX_FPS} frames per second and at least one frame (got {} fps, {} frames)",
            spec.fps, spec.frames
        )));
    }
    Ok(())
}

/// The smallest rectangle holding every pixel that differs between the two frames; `None` when
/// none does.
pub(crate) fn changed_region(before: &RgbaImage, after: &RgbaImage) -> Option<Region> {
    let w = after.width() as usize;
    let (a, b): (&[u8], &[u8]) = (before, after);
    let rows = a.chunks_exact(w * 4).zip(b.chunks_exact(w * 4));
    let (mut x0, mut x1, mut y0, mut y1) = (usize::MAX, 0, usize::MAX, 0);
    for (y, (ra, rb)) in rows.enumerate() {
        if ra == rb {
            continue;
        }
        let differs = |x: &usize| ra[x * 4..x * 4 + 4] != rb[x * 4..x * 4 + 4];
        let first = (0..w).find(differs).unwrap_or(0);
        let last = (0..w).rev().find(differs).unwrap_or(w - 1);
        (x0, x1, y0, y1) = (x0.min(first), x1.max(last), y0.min(y), y);
    }
    (y0 != usize::MAX).then(|| Region {
        x: x0 as u32,
        y: y0 as u32,
        w: (x1 - x0 + 1) as u32,
        h: (y1 - y0 + 1) as u32,
    })
}

/// What a frame stores: the whole first frame; after it, the rectangle that changed since
/// `previous` (one pixel when nothing did), its unchanged pixels transparent.
fn patch(frame: &RgbaImage, previous: Option<&RgbaImage>) -> (Region, Vec<[u8; 4]>) {
    let whole = Region {
        x: 0,
        y: 0,
        w: frame.width(),
        h: frame.height(),
    };
    let region = match previous {
        None => whole,
        Some(prev) => changed_region(prev, frame).unwrap_or(EMPTY),
    };
    let mut pixels = Vec::with_capacity(region.w as usize * region.h as usize);
    for y in region.y..region.y + region.h {
        for x in region.x..region.x + region.w {
            let p = frame.get_pixel(x, y).0;
            let same = previous.is_some_and(|prev| prev.get_pixel(x, y).0 == p);
            pixels.push(if same { [0; 4] } else { p });
        }
    }
    (region, pixels)
}

/// The GIF writer: one global palette of 256 entries (entry 0 transparent, then the exact
/// colours, then NeuQuant's fit to the first frame, which shows the whole background) and each
/// frame's patch.
struct GifSink<W: Write> {
    /// The output until the first frame gives the palette, which the header holds.
    out: Option<W>,
    encoder: Option<(gif::Encoder<W>, Palette)>,
    size: (u16, u16),
    fps: u32,
    exact: Vec<[u8; 3]>,
    index: u32,
}

/// The colour table and the lookup from a colour to its entry, memoised: most frames repeat
/// most colours.
struct Palette {
    quant: NeuQuant,
    /// Where NeuQuant's entries start in the table.
    offset: usize,
    exact: HashMap<[u8; 3], u8>,
    memo: HashMap<[u8; 3], u8>,
}

/// NeuQuant's sampling factor: 1 learns from every pixel, 30 from one in thirty (faster).
const NEUQUANT_SAMPLING: i32 = 10;
/// Most colours kept exact; the rest of the 255 opaque entries are fitted.
const MAX_EXACT: usize = 64;

impl<W: Write> GifSink<W> {
    fn new(out: W, spec: &AnimationSpec) -> GifSink<W> {
        let mut exact = spec.exact_colors.clone();
        exact.sort_unstable();
        exact.dedup();
        exact.truncate(MAX_EXACT);
        GifSink {
            out: Some(out),
            encoder: None,
            size: (spec.width as u16, spec.height as u16),
            fps: spec.fps,
            exact,
            index: 0,
        }
    }

    /// This frame's delay in hundredths of a second, rounded so that the delays add up to the
    /// frame rate's times exactly (3, 3, 4, 3, 3, 4, … at 30 fps).
    fn delay(&self) -> u16 {
        let at = |k: u32| (k as u64 * 100 + self.fps as u64 / 2) / self.fps as u64;
        (at(self.index + 1) - at(self.index)) as u16
    }

    /// The encoder, started with the palette fitted to `first` when there is none yet.
    fn encoder(&mut self, first: &RgbaImage) -> io::Result<&mut (gif::Encoder<W>, Palette)> {
        if let Some(out) = self.out.take() {
            let palette = Palette::fit(first, &self.exact);
            let table = palette.table(&self.exact);
            let mut encoder = gif::Encoder::new(out, self.size.0, self.size.1, &table)
                .map_err(io::Error::other)?;
            encoder
                .set_repeat(gif::Repeat::Infinite)
                .map_err(io::Error::other)?;
            self.encoder = Some((encoder, palette));
        }
        self.encoder
            .as_mut()
            .ok_or_else(|| io::Error::other("the GIF encoder was not started"))
    }
}

impl Palette {
    fn fit(first: &RgbaImage, exact: &[[u8; 3]]) -> Palette {
        let offset = 1 + exact.len();
        let quant = NeuQuant::new(NEUQUANT_SAMPLING, 256 - offset, first.as_raw());
        let exact = exact
            .iter()
            .enumerate()
            .map(|(i, &c)| (c, (i + 1) as u8))
            .collect();
        Palette {
            quant,
            offset,
            exact,
            memo: HashMap::new(),
        }
    }

    /// The table as the GIF stores it: 256 RGB triples.
    fn table(&self, exact: &[[u8; 3]]) -> Vec<u8> {
        let mut table = vec![0u8; 3];
        table.extend(exact.iter().flatten());
        table.extend(self.quant.color_map_rgb());
        table.resize(256 * 3, 0);
        table
    }

    /// The entry for a pixel: 0 when transparent, an exact colour's own, else NeuQuant's nearest.
    fn index_of(&mut self, [r, g, b, a]: [u8; 4]) -> u8 {
        if a == 0 {
            return 0;
        }
        let key = [r, g, b];
        if let Some(&i) = self.exact.get(&key) {
            return i;
        }
        let (quant, offset) = (&self.quant, self.offset);
        *self
            .memo
            .entry(key)
            .or_insert_with(|| (offset + quant.index_of(&[r, g, b, 255])) as u8)
    }
}

impl<W: Write> FrameSink for GifSink<W> {
    fn push(&mut self, frame: &RgbaImage, previous: Option<&RgbaImage>) -> io::Result<()> {
        let delay = self.delay();
        let (region, pixels) = patch(frame, previous);
        let (encoder, palette) = self.encoder(frame)?;
        let indices: Vec<u8> = pixels.into_iter().map(|p| palette.index_of(p)).collect();
        let mut out = gif::Frame::from_indexed_pixels(
            region.w as u16,
            region.h as u16,
            indices,
            previous.is_some().then_some(0),
        );
        (out.left, out.top, out.delay) = (region.x as u16, region.y as u16, delay);
        encoder.write_frame(&out).map_err(io::Error::other)?;
        self.index += 1;
        Ok(())
    }

    fn finish(self: Box<Self>) -> io::Result<()> {
        match self.encoder {
            Some((encoder, _)) => encoder.into_inner().map_err(io::Error::other)?.flush(),
            None => Err(io::Error::other("an animation with no frames")),
        }
    }
}

/// The APNG writer: the first frame whole (it is also the still image a plain PNG reader
/// shows), then each patch blended over what is shown.
struct ApngSink<W: Write> {
    writer: png::Writer<W>,
}

impl<W: Write> ApngSink<W> {
    fn new(out: W, spec: &AnimationSpec) -> Result<ApngSink<W>, png::EncodingError> {
        let mut encoder = png::Encoder::new(out, spec.width, spec.height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        encoder.set_animated(spec.frames, 0)?;
        encoder.set_frame_delay(1, spec.fps as u16)?;
        Ok(ApngSink {
            writer: encoder.write_header()?,
        })
    }
}

impl<W: Write> FrameSink for ApngSink<W> {
    fn push(&mut self, frame: &RgbaImage, previous: Option<&RgbaImage>) -> io::Result<()> {
        let (region, pixels) = patch(frame, previous);
        let w = &mut self.writer;
        let set = |r: Result<(), png::EncodingError>| r.map_err(io::Error::other);
        if previous.is_some() {
            set(w.set_blend_op(png::BlendOp::Over))?;
            set(w.set_dispose_op(png::DisposeOp::None))?;
            // Position first to the corner, so the new size fits whatever the old position.
            set(w.set_frame_position(0, 0))?;
            set(w.set_frame_dimension(region.w, region.h))?;
            set(w.set_frame_position(region.x, region.y))?;
        }
        set(w.write_image_data(bytemuck::cast_slice(&pixels)))
    }

    fn finish(self: Box<Self>) -> io::Result<()> {
        self.writer.finish().map_err(io::Error::other)
    }
}
