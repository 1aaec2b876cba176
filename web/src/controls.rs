//! The page's input: pointer, wheel and keys on the canvas become the viewer's [`Input`], as
//! winit events do on the desktop; the toolbar's lists and buttons, a dropped scene file and a
//! changed address act on the page directly.

use glam::DVec2;
use vortex_apf_model::scene::{Direction, Escape, FieldMode, RobotModel};
use vortex_apf_model::Scene;
use vortex_apf_viewer::input::Input;
use vortex_apf_viewer::state::{choose_direction, choose_mode, choose_robot};
use wasm_bindgen::JsCast;
use web_sys::{
    DragEvent, EventTarget, HtmlCanvasElement, HtmlSelectElement, KeyboardEvent, PointerEvent,
    WheelEvent,
};

use crate::dom;
use crate::page::Shared;

/// Wheel pixels per line: Chromium scrolls 100 pixels a notch.
const WHEEL_PIXELS_PER_LINE: f64 = 100.0;

pub fn wire(page: &Shared, canvas: &HtmlCanvasElement) -> Result<(), String> {
    pointer(page, canvas);
    keys(page);
    toolbar(page)?;
    dropped_files(page);
    // A changed address is a new view: reload, and the page opens it as it opens any link.
    dom::listen::<web_sys::Event>(&dom::window(), "hashchange", |_| {
        let _ = dom::window().location().reload();
    });
    Ok(())
}

/// Canvas pixels (what the plot rectangle is measured in) of a pointer event.
fn canvas_px(canvas: &HtmlCanvasElement, e: &web_sys::MouseEvent) -> DVec2 {
    let scale_x = canvas.width() as f64 / canvas.client_width().max(1) as f64;
    let scale_y = canvas.height() as f64 / canvas.client_height().max(1) as f64;
    DVec2::new(e.offset_x() as f64 * scale_x, e.offset_y() as f64 * scale_y)
}

fn pointer(page: &Shared, canvas: &HtmlCanvasElement) {
    let target: &EventTarget = canvas;
    let (p, c) = (page.clone(), canvas.clone());
    dom::listen(target, "pointermove", move |e: PointerEvent| {
        p.borrow_mut().apply(Input::CursorMoved(canvas_px(&c, &e)));
    });
    let (p, c) = (page.clone(), canvas.clone());
    dom::listen(target, "pointerdown", move |e: PointerEvent| {
        if e.button() != 0 {
            return;
        }
        // Keep the moves coming while the pointer leaves the canvas mid-drag.
        let _ = c.set_pointer_capture(e.pointer_id());
        let mut page = p.borrow_mut();
        page.apply(Input::CursorMoved(canvas_px(&c, &e)));
        page.apply(Input::Button {
            pressed: true,
            modifier: e.ctrl_key() || e.shift_key(),
        });
    });
    let p = page.clone();
    let c = canvas.clone();
    dom::listen(target, "pointerup", move |e: PointerEvent| {
        if e.button() == 0 {
            // The release's own position ends the drag, whatever moves the browser merged.
            let mut page = p.borrow_mut();
            page.apply(Input::CursorMoved(canvas_px(&c, &e)));
            page.apply(Input::Button {
                pressed: false,
                modifier: false,
            });
        }
    });
    let p = page.clone();
    dom::listen(target, "wheel", move |e: WheelEvent| {
        e.prevent_default();
        let pixels = match e.delta_mode() {
            WheelEvent::DOM_DELTA_PIXEL => e.delta_y() / WHEEL_PIXELS_PER_LINE,
            _ => e.delta_y(),
        };
        p.borrow_mut().apply(Input::Wheel(-pixels));
    });
}

fn keys(page: &Shared) {
    let p = page.clone();
    dom::listen(&dom::document(), "keydown", move |e: KeyboardEvent| {
        // Typing in the toolbar's lists is theirs, and browser shortcuts stay the browser's.
        let in_control = e
            .target()
            .and_then(|t| t.dyn_into::<web_sys::HtmlElement>().ok())
            .is_some_and(|t| t.tag_name() == "SELECT");
        if in_control || e.ctrl_key() || e.meta_key() || e.alt_key() {
            return;
        }
        let key = e.key();
        let input = match key.as_str() {
            "Delete" | "Backspace" => Some(Input::Delete),
            "Escape" => Some(Input::Escape),
            _ => {
                let mut chars = key.chars();
                match (chars.next(), chars.next()) {
                    (Some(c), None) => Some(Input::Key(c)),
                    _ => None,
                }
            }
        };
        if let Some(input) = input {
            e.prevent_default();
            let mut page = p.borrow_mut();
            page.apply(input);
            sync_lists(&page.state.scene);
        }
    });
}

/// The toolbar: scene, mode, direction, escape and robot lists; copy-link, save and help
/// buttons.
fn toolbar(page: &Shared) -> Result<(), String> {
    fill_list("scene", &crate::link::scene_names())?;
    fill_list("mode", &FieldMode::ALL.map(FieldMode::name))?;
    fill_list("direction", &Direction::ALL.map(Direction::name))?;
    fill_list("escape", &Escape::ALL.map(Escape::name))?;
    fill_list("robot", &RobotModel::ALL.map(RobotModel::name))?;
    let p = page.clone();
    on_select("scene", move |name| {
        let mut page = p.borrow_mut();
        match Scene::builtin(&name) {
            Ok(scene) => {
                page.replace_scene(scene, name);
                dom::show_error("");
            }
            Err(e) => dom::show_error(&e.to_string()),
        }
    })?;
    on_scene_choice(page, "mode", FieldMode::parse, choose_mode)?;
    on_scene_choice(page, "direction", Direction::parse, choose_direction)?;
    on_scene_choice(page, "escape", Escape::parse, |s, e| s.planner.escape = e)?;
    on_scene_choice(page, "robot", RobotModel::parse, choose_robot)?;
    // Every change writes the view into the address, so the address is the link.
    on_click("copy-link", || {
        let href = dom::window().location().href().unwrap_or_default();
        let _ = dom::window().navigator().clipboard().write_text(&href);
        dom::set_text("copied", "link copied");
    })?;
    let p = page.clone();
    on_click("save-scene", move || p.borrow().save_scene())?;
    let p = page.clone();
    on_click("save-png", move || p.borrow_mut().request_png())?;
    let p = page.clone();
    on_click("help", move || p.borrow_mut().apply(Input::Key('?')))?;
    Ok(())
}

/// The lists' options come from the library, so the page offers exactly what a scene may say.
fn fill_list(id: &str, names: &[&str]) -> Result<(), String> {
    let list: HtmlSelectElement = dom::by_id(id)?;
    for name in names {
        let option = web_sys::HtmlOptionElement::new_with_text_and_value(name, name)
            .map_err(|_| format!("cannot fill the list #{id}"))?;
        let _ = list.add_with_html_option_element(&option);
    }
    Ok(())
}

/// Puts the mode, direction, escape and robot lists on the scene's values (after a key changed
/// them).
pub fn sync_lists(scene: &Scene) {
    for (id, value) in [
        ("mode", scene.field.mode.name()),
        ("direction", scene.field.direction.name()),
        ("escape", scene.planner.escape.name()),
        ("robot", scene.robot.model.name()),
    ] {
        if let Ok(list) = dom::by_id::<HtmlSelectElement>(id) {
            list.set_value(value);
        }
    }
}

fn on_select(id: &str, mut chosen: impl FnMut(String) + 'static) -> Result<(), String> {
    let list: HtmlSelectElement = dom::by_id(id)?;
    let target = list.clone();
    dom::listen(&list, "change", move |_: web_sys::Event| {
        chosen(target.value());
        let _ = target.blur();
    });
    Ok(())
}

/// A list whose choice, once `parse` names it, is written into the scene by `apply`, which
/// re-plans it.
fn on_scene_choice<T: 'static>(
    page: &Shared,
    id: &str,
    parse: fn(&str) -> Option<T>,
    apply: impl Fn(&mut Scene, T) + 'static,
) -> Result<(), String> {
    let p = page.clone();
    on_select(id, move |name| {
        if let Some(choice) = parse(&name) {
            let mut page = p.borrow_mut();
            apply(&mut page.state.scene, choice);
            page.scene_edited();
            // A choice may change another list's (a unicycle takes no escape).
            sync_lists(&page.state.scene);
        }
    })
}

fn on_click(id: &str, mut clicked: impl FnMut() + 'static) -> Result<(), String> {
    let button: web_sys::HtmlElement = dom::by_id(id)?;
    dom::listen(&button, "click", move |_: web_sys::Event| clicked());
    Ok(())
}

/// A `.toml` scene dropped anywhere on the page replaces the view.
fn dropped_files(page: &Shared) {
    let body = dom::document();
    dom::listen(&body, "dragover", |e: DragEvent| e.prevent_default());
    let p = page.clone();
    dom::listen(&body, "drop", move |e: DragEvent| {
        e.prevent_default();
        let file = e
            .data_transfer()
            .and_then(|d| d.files())
            .and_then(|f| f.get(0));
        let Some(file) = file else { return };
        let p = p.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
            let text = text.ok().and_then(|t| t.as_string()).unwrap_or_default();
            let mut page = p.borrow_mut();
            match Scene::from_toml_str(&text, &file.name(), &[]) {
                Ok(scene) => {
                    let base = page.base.clone();
                    page.replace_scene(scene, base);
                    dom::show_error("");
                    sync_lists(&page.state.scene);
                }
                Err(e) => dom::show_error(e.to_string().lines().next().unwrap_or_default()),
            }
        });
    });
}
