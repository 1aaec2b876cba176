//! Small helpers over web-sys for the page: elements by id, the test hooks, downloads, and a
//! future for the next animation frame.

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;
use web_sys::{Document, HtmlElement, Window};

pub fn window() -> Window {
    web_sys::window().expect("the page runs in a window")
}

pub fn document() -> Document {
    window().document().expect("the window has a document")
}

/// The element with this id, as the type the page's HTML gives it.
pub fn by_id<T: JsCast>(id: &str) -> Result<T, String> {
    document()
        .get_element_by_id(id)
        .ok_or_else(|| format!("index.html has no element #{id}"))?
        .dyn_into::<T>()
        .map_err(|_| format!("#{id} is not the element the page expects"))
}

pub fn set_text(id: &str, text: &str) {
    if let Ok(element) = by_id::<HtmlElement>(id) {
        element.set_text_content(Some(text));
    }
}

/// Sets `data-NAME` on the body: `data-state` is the tests' hook, the others carry figures.
pub fn set_body_data(name: &str, value: &str) {
    if let Some(body) = document().body() {
        let _ = body.dataset().set(name, value);
    }
}

/// Shows a one-line problem on the page (empty hides it).
pub fn show_error(message: &str) {
    set_text("error", message);
}

/// Milliseconds since the page started loading.
pub fn now_ms() -> f64 {
    window().performance().map_or(0.0, |p| p.now())
}

/// Offers `bytes` as a download named `file_name`.
pub fn download(bytes: &[u8], mime: &str, file_name: &str) -> Result<(), JsValue> {
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options)?;
    download_blob(&blob, file_name)
}

pub fn download_blob(blob: &web_sys::Blob, file_name: &str) -> Result<(), JsValue> {
    let url = web_sys::Url::create_object_url_with_blob(blob)?;
    let anchor: web_sys::HtmlAnchorElement = document().create_element("a")?.dyn_into()?;
    anchor.set_href(&url);
    anchor.set_download(file_name);
    anchor.click();
    web_sys::Url::revoke_object_url(&url)
}

/// Resolves at the next animation frame.
pub async fn next_frame() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        let _ = window().request_animation_frame(&resolve);
    });
    let _ = JsFuture::from(promise).await;
}

/// Runs `handler` on each `event` from `target`, for the life of the page.
pub fn listen<E: JsCast + 'static>(
    target: &web_sys::EventTarget,
    event: &str,
    mut handler: impl FnMut(E) + 'static,
) {
    let closure = Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
        if let Ok(e) = e.dyn_into::<E>() {
            handler(e);
        }
    });
    let _ = target.add_event_listener_with_callback(event, closure.as_ref().unchecked_ref());
    // The page lives as long as the listener; handing the closure to JS keeps it alive.
    closure.forget();
}
