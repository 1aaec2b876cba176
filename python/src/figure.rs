//! Field figures as `render` draws them, and PNG bytes in and out.

use std::path::PathBuf;

use image::RgbaImage;
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray3};
use pyo3::prelude::*;
use vortex_apf_figures::figure_file::{write_field_figure_on, FigureRequest};
use vortex_apf_gpu::evaluator::Backend;
use vortex_apf_model::look::{Look, LookText};
use vortex_apf_model::scene::{parse_mode_list, Scene};
use vortex_apf_render::style::Style;
use vortex_apf_render::{RenderError, DEFAULT_TILE};

use crate::device::drawing_device;
use crate::errors::{bad_input, detached, render_error, runtime};

/// `render`'s style flags as text, each `None` where the scene's `[render]` section (or the
/// default) applies: layers, colormap, scale, limits.
pub type StyleText = (
    Option<String>,
    Option<String>,
    Option<String>,
    Option<String>,
);

/// One `render` call's arguments, checked as the CLI checks them.
pub struct FigureArgs {
    pub path: PathBuf,
    pub size: (u32, u32),
    pub style: StyleText,
    pub modes: Option<String>,
    pub grid: Option<(u32, u32)>,
    pub title: Option<String>,
    pub backend: Backend,
}

fn request(scene: &Scene, args: FigureArgs) -> Result<FigureRequest, RenderError> {
    let (layers, colormap, scale, limits) = args.style;
    let given = Look::parse(&LookText {
        layers,
        colormap,
        scale,
        limits,
    })
    .map_err(|e| RenderError::from(e.error))?;
    // What the caller says wins over the scene's [render] section, key by key.
    let style = Style::from_look(&given.or(&scene.render));
    let modes = match &args.modes {
        None => vec![scene.field.mode],
        Some(list) => parse_mode_list(list).map_err(RenderError::BadInput)?,
    };
    Ok(FigureRequest {
        out: args.path,
        width: args.size.0,
        height: args.size.1,
        style,
        modes,
        grid: args.grid,
        title: args.title,
        tile: DEFAULT_TILE,
        backend: args.backend,
        robot: None,
    })
}

/// Writes the figure `render` would write for these arguments to `args.path`; returns the
/// adapter it was drawn on.
pub fn render(py: Python<'_>, scene: &Scene, args: FigureArgs) -> PyResult<String> {
    let request = request(scene, args).map_err(render_error)?;
    detached(py, || {
        let ctx = drawing_device()?;
        let written = write_field_figure_on(ctx, scene, &request).map_err(render_error)?;
        Ok(format!("{} ({})", written.adapter, written.backend))
    })
}

/// An image as PNG bytes.
pub fn encode_png(image: &RgbaImage) -> PyResult<Vec<u8>> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, image::ImageFormat::Png)
        .map_err(runtime)?;
    Ok(bytes.into_inner())
}

/// PNG bytes as an `(H, W, 4)` uint8 RGBA array.
#[pyfunction]
pub fn decode_png<'py>(py: Python<'py>, png: &[u8]) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let image = image::load_from_memory_with_format(png, image::ImageFormat::Png)
        .map_err(|e| bad_input(format!("not a PNG image: {e}")))?
        .into_rgba8();
    let shape = (image.height() as usize, image.width() as usize, 4);
    Ok(Array3::from_shape_vec(shape, image.into_raw())
        .map_err(runtime)?
        .into_pyarray(py))
}
