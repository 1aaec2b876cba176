//! The page's viewer: the desktop viewer's state, input and frame code ([`ViewerState`],
//! [`frame`]), driven by the browser's events and animation frames instead of winit's.
//!
//! Events change the state at once; the frame loop, once per animation frame, recomputes the
//! field when it is stale (awaiting the GPU on WebGPU), draws, and writes the test hooks and the
//! link back into the page.

use std::cell::RefCell;
use std::rc::Rc;

use image::codecs::png::PngEncoder;
use image::{ExtendedColorType, ImageEncoder};
use vortex_apf_model::basins::BasinMap;
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::Scene;
use vortex_apf_render::draw_list::DrawList;
use vortex_apf_render::layout::Rect;
use vortex_apf_render::{render_draw_list_async, Style};
use vortex_apf_viewer::frame::{self, basin_spec, field_spec};
use vortex_apf_viewer::input::Input;
use vortex_apf_viewer::state::{Request, ViewerState};

use crate::dom;
use crate::gfx::{Gfx, Path};
use crate::link;

/// Everything that changes while the page is open; shared by the event handlers and the frame
/// loop, which never hold it across an await.
pub struct Page {
    pub state: ViewerState,
    /// The built-in scene the view started from, for the link.
    pub base: String,
    /// The canvas size a link pinned with `size=`.
    pub pinned_size: Option<(u32, u32)>,
    grid: Option<FieldGrid>,
    basins: Option<BasinMap>,
    field_stale: bool,
    redraw: bool,
    /// The plot rectangle of the last frame: how pointer pixels map to the world.
    pub plot: Rect,
    /// A PNG of the next frame is wanted.
    want_png: bool,
    frames: u32,
    /// Milliseconds of work (field and drawing) summed over every frame, and of it the field's
    /// (kernel or CPU reference, with its read-back), for the page's figures.
    busy_ms: f64,
    field_ms: f64,
}

pub type Shared = Rc<RefCell<Page>>;

impl Page {
    pub fn new(scene: Scene, base: String, pinned_size: Option<(u32, u32)>) -> Page {
        let style = Style::from_look(&scene.render);
        Page {
            state: ViewerState::new(scene, style),
            base,
            pinned_size,
            grid: None,
            basins: None,
            field_stale: true,
            redraw: true,
            plot: Rect {
                x: 0.0,
                y: 0.0,
                w: 1.0,
                h: 1.0,
            },
            want_png: false,
            frames: 0,
            busy_ms: 0.0,
            field_ms: 0.0,
        }
    }

    /// Shows another scene from scratch (the scene list, a dropped file).
    /// The page's figures (frames drawn, time spent) carry on.
    pub fn replace_scene(&mut self, scene: Scene, base: String) {
        let fresh = Page::new(scene, base, self.pinned_size);
        let (frames, busy_ms, field_ms) = (self.frames, self.busy_ms, self.field_ms);
        *self = Page {
            frames,
            busy_ms,
            field_ms,
            ..fresh
        };
    }

    /// Applies one input through the viewer's state machine, as the desktop window does.
    pub fn apply(&mut self, input: Input) {
        let response = self.state.handle(input, self.plot);
        self.field_stale |= response.field_changed;
        self.redraw |= response.redraw;
        match response.request {
            Some(Request::Screenshot) => self.request_png(),
            Some(Request::SaveScene) => self.save_scene(),
            // A page is closed by its tab; Escape only ends a drag.
            Some(Request::Quit) | None => {}
        }
    }

    /// Moves a playing scene's clock on by `seconds` of wall-clock time, as the desktop window
    /// does every frame.
    fn tick(&mut self, seconds: f64) {
        if self.state.tick(seconds) {
            // A crowd in a still world moves its robots, not the field.
            self.field_stale |= self.state.scene.moves();
            self.redraw = true;
        }
    }

    /// Replans after a change made outside the state machine (the mode and direction lists).
    pub fn scene_edited(&mut self) {
        self.state.replan();
        self.field_stale = true;
        self.redraw = true;
    }

    pub fn request_png(&mut self) {
        self.want_png = true;
        self.redraw = true;
    }

    pub fn save_scene(&self) {
        let scene = &self.state.scene;
        let name = format!("{}-edited.toml", scene.name);
        if let Err(e) = dom::download(scene.to_toml_string().as_bytes(), "text/plain", &name) {
            dom::show_error(&format!("cannot save the scene: {e:?}"));
        }
    }

    pub fn link(&self) -> String {
        link::hash_of(
            &self.state.scene,
            &self.base,
            self.pinned_size,
            self.state.clock.time,
        )
    }

    /// The field grid (and basin grid, when shown) this frame needs, if the field is stale.
    fn field_job(&mut self, size: (u32, u32)) -> Option<Result<Job, String>> {
        if !self.field_stale {
            return None;
        }
        self.field_stale = false;
        let dragging = self.state.is_dragging();
        let job = field_spec(self.state.camera.view, size, dragging).and_then(|spec| {
            let basins = match self.state.show_basins && !dragging {
                true => Some(basin_spec(spec)?),
                false => None,
            };
            Ok(Job {
                shown: self.state.now().into_owned(),
                scene: self.state.scene.clone(),
                spec,
                basins,
            })
        });
        Some(job.map_err(|e| e.to_string()))
    }

    fn frame_list(&self, size: (u32, u32)) -> Option<Result<DrawList, String>> {
        let grid = self.grid.as_ref()?;
        let list = frame::draw_list(&self.state, grid, self.basins.as_ref(), size.0, size.1);
        Some(list.map_err(|e| e.to_string()))
    }
}

/// A field to compute, taken from the page so the page is free while the GPU works.
struct Job {
    /// The scene as it stands at the time shown, whose field is drawn.
    shown: Scene,
    /// The scene itself, whose basin map starts every robot at its own time.
    scene: Scene,
    spec: GridSpec,
    basins: Option<GridSpec>,
}

/// The frame loop, for the life of the page.
pub async fn run_frames(page: Shared, gfx: Rc<Gfx>) {
    let mut shown_link = String::new();
    let mut last_frame = dom::now_ms();
    loop {
        dom::next_frame().await;
        let begun = dom::now_ms();
        page.borrow_mut().tick((begun - last_frame) / 1000.0);
        last_frame = begun;
        let job = page.borrow_mut().field_job(gfx.size());
        if let Some(job) = job {
            if let Err(e) = compute(&page, &gfx, job).await {
                dom::show_error(&e);
            }
            page.borrow_mut().field_ms += dom::now_ms() - begun;
        }
        let list = {
            let mut p = page.borrow_mut();
            let due = std::mem::take(&mut p.redraw);
            match p.frame_list(gfx.size()) {
                Some(list) if due => list,
                _ => continue,
            }
        };
        let list = match list.and_then(|list| gfx.draw(&list).map(|drawn| (list, drawn))) {
            Ok((list, true)) => list,
            Ok((_, false)) => {
                page.borrow_mut().redraw = true;
                continue;
            }
            Err(e) => {
                dom::show_error(&e);
                continue;
            }
        };
        let mut p = page.borrow_mut();
        if let Some(plot) = list.plot {
            p.plot = plot;
        }
        p.frames += 1;
        p.busy_ms += dom::now_ms() - begun;
        publish(&p, &mut shown_link);
        if std::mem::take(&mut p.want_png) {
            let (gfx, name) = (gfx.clone(), p.state.scene.name.clone());
            wasm_bindgen_futures::spawn_local(async move {
                if let Err(e) = save_png(&gfx, &list, &name).await {
                    dom::show_error(&format!("cannot save the view as a PNG: {e}"));
                }
            });
        }
    }
}

async fn compute(page: &Shared, gfx: &Gfx, job: Result<Job, String>) -> Result<(), String> {
    let job = job?;
    let grid = gfx
        .field(&job.shown, job.spec)
        .await
        .map_err(|e| e.to_string())?;
    let basins = match job.basins {
        Some(spec) => Some(
            gfx.basins(&job.scene, spec)
                .await
                .map_err(|e| e.to_string())?,
        ),
        None => None,
    };
    let mut p = page.borrow_mut();
    p.grid = Some(grid);
    p.basins = basins;
    p.redraw = true;
    Ok(())
}

/// The test hooks, the figures and the link, after a frame is on screen.
fn publish(page: &Page, shown_link: &mut String) {
    let plan = &page.state.plan;
    dom::set_text(
        "outcome",
        &format!("{} in {} steps", plan.outcome.name(), plan.iterations),
    );
    dom::set_body_data("frames", &page.frames.to_string());
    // Where the plot sits on the canvas, in canvas pixels, and the world it shows: a scripted
    // drag aims at world points through these.
    let (r, view) = (page.plot, page.state.camera.view);
    dom::set_body_data("plot", &format!("{} {} {} {}", r.x, r.y, r.w, r.h));
    dom::set_body_data(
        "view",
        &format!(
            "{} {} {} {}",
            view.min.x, view.min.y, view.max.x, view.max.y
        ),
    );
    dom::set_body_data("busyMs", &format!("{:.1}", page.busy_ms));
    dom::set_body_data("fieldMs", &format!("{:.1}", page.field_ms));
    if page.frames == 1 {
        dom::set_body_data("readyMs", &format!("{:.0}", dom::now_ms()));
        dom::set_body_data("state", "ready");
    }
    let link = page.link();
    if link != *shown_link {
        let history = dom::window().history();
        if let Ok(history) = history {
            let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&link));
        }
        *shown_link = link;
    }
}

/// Offers the frame as a PNG named after the scene.
///
/// On WebGPU the draw list is drawn offscreen by the same renderer and read back, as the
/// desktop viewer's screenshot is: Chromium without a GPU gives a blank image for a WebGPU
/// canvas. On WebGL2 the canvas itself is read, in this task, while it still holds the frame: a
/// WebGL buffer mapping would only finish in a later task, which the read-back does not await.
async fn save_png(gfx: &Gfx, list: &DrawList, scene_name: &str) -> Result<(), String> {
    let name = format!("vortex-apf-{scene_name}.png");
    if gfx.path == Path::WebGl2 {
        return canvas_png(name);
    }
    let image = render_draw_list_async(&gfx.ctx, list)
        .await
        .map_err(|e| e.to_string())?;
    let mut png = Vec::new();
    PngEncoder::new(&mut png)
        .write_image(
            image.as_raw(),
            image.width(),
            image.height(),
            ExtendedColorType::Rgba8,
        )
        .map_err(|e| e.to_string())?;
    dom::download(&png, "image/png", &name).map_err(|e| format!("{e:?}"))
}

fn canvas_png(name: String) -> Result<(), String> {
    let canvas: web_sys::HtmlCanvasElement = dom::by_id("view")?;
    let saved =
        wasm_bindgen::closure::Closure::once_into_js(move |blob: Option<web_sys::Blob>| match blob
            .map(|blob| dom::download_blob(&blob, &name))
        {
            Some(Ok(())) => {}
            _ => dom::show_error("cannot read the canvas back as a PNG"),
        });
    canvas
        .to_blob(wasm_bindgen::JsCast::unchecked_ref(&saved))
        .map_err(|e| format!("{e:?}"))
}
