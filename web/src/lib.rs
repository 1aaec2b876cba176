//! vortex-apf in the browser: the desktop viewer's state, input and drawing, compiled to wasm32,
//! on WebGPU (the field from the same WGSL kernels) or WebGL2 (the field from the f64 CPU
//! reference). `bash web/build.sh` makes the static site; see the README's "In the browser".
//!
//! The page's hooks for tests: `<body data-state>` is `ready` once the first frame is on screen
//! (`error` if the page could not start), `#outcome` starts with the plan's outcome, `#backend`
//! names the path (`webgpu` or `webgl2`).

pub mod link;

#[cfg(target_arch = "wasm32")]
mod controls;
#[cfg(target_arch = "wasm32")]
mod dom;
#[cfg(target_arch = "wasm32")]
mod gfx;
#[cfg(target_arch = "wasm32")]
mod page;

#[cfg(target_arch = "wasm32")]
mod start {
    use std::cell::RefCell;
    use std::rc::Rc;

    use wasm_bindgen::prelude::*;
    use web_sys::HtmlCanvasElement;

    use crate::gfx::Gfx;
    use crate::page::Page;
    use crate::{controls, dom, link};

    #[wasm_bindgen(start)]
    pub fn start() {
        console_error_panic_hook::set_once();
        wasm_bindgen_futures::spawn_local(async {
            if let Err(e) = open().await {
                dom::show_error(&e);
                dom::set_body_data("state", "error");
            }
        });
    }

    /// Opens the view the address asks for, then runs the frame loop for the page's life.
    async fn open() -> Result<(), String> {
        let hash = dom::window().location().hash().unwrap_or_default();
        let opened = link::open(&hash);
        if let Some(e) = &opened.error {
            dom::show_error(e);
        }
        let canvas: HtmlCanvasElement = dom::by_id("view")?;
        size_canvas(&canvas, opened.size);
        let gfx = Rc::new(Gfx::open(&canvas).await?);
        dom::set_text("backend", gfx.path.name());
        // Browsers may keep the adapter's name to themselves.
        let adapter = &gfx.ctx.info.name;
        if !adapter.is_empty() {
            dom::set_text("adapter", &format!(" · {adapter}"));
        }
        let scenes: web_sys::HtmlSelectElement = dom::by_id("scene")?;
        let page = Rc::new(RefCell::new(Page::new(
            opened.scene,
            opened.base.clone(),
            opened.size,
        )));
        if let Some(t) = opened.time {
            // The instant the link shows, paused there as its author saw it.
            let mut p = page.borrow_mut();
            p.state.clock.time = t;
            p.state.clock.playing = false;
        }
        controls::wire(&page, &canvas)?;
        scenes.set_value(&opened.base);
        controls::sync_lists(&page.borrow().state.scene);
        crate::page::run_frames(page, gfx).await;
        Ok(())
    }

    /// The canvas's pixels: the link's `size=`, or the space the page leaves it. Its CSS size
    /// is the same in CSS pixels, so one canvas pixel is one screen pixel.
    fn size_canvas(canvas: &HtmlCanvasElement, pinned: Option<(u32, u32)>) {
        let window = dom::window();
        let ratio = window.device_pixel_ratio().max(1.0);
        let (w, h) = pinned.unwrap_or_else(|| {
            let area = canvas.parent_element();
            let width = area.as_ref().map_or(1280, |a| a.client_width().max(320));
            let height = area.as_ref().map_or(800, |a| a.client_height().max(240));
            (
                (width as f64 * ratio) as u32,
                (height as f64 * ratio) as u32,
            )
        });
        canvas.set_width(w);
        canvas.set_height(h);
        let style = canvas.style();
        let _ = style.set_property("width", &format!("{}px", w as f64 / ratio));
        let _ = style.set_property("height", &format!("{}px", h as f64 / ratio));
    }
}
