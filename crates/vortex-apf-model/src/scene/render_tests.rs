//! The `[render]` table as the scene reader checks it: parsed with the rest of the scene,
//! refused by key, written back in the form it was read.

use super::Scene;
use crate::look::{Colormap, Layer, Layers, Limits, Scale};

/// The default scene with `table` as its `[render]` section.
fn with_render(table: &str) -> String {
    Scene::default_scene()
        .to_toml_string()
        .replace("[gains]", &format!("[render]\n{table}\n\n[gains]"))
}

#[test]
fn a_render_table_is_parsed_with_the_scene() {
    let text = with_render(
        "layers = \"+streamlines,-arrows\"\ncolormap = \"Magma\"\nscale = \"asinh\"\nlimits = \"p2,p98\"",
    );
    let scene = Scene::from_toml_str(&text, "look.toml", &[]).unwrap();
    let look = scene.render;
    assert_eq!(look.colormap, Some(Colormap::Magma));
    assert_eq!(look.scale, Some(Scale::Asinh));
    assert_eq!(
        look.limits,
        Some(Limits::Percentiles {
            low: 2.0,
            high: 98.0
        })
    );
    let layers = look.layers.unwrap().over(Layers::default());
    assert!(layers.contains(Layer::Streamlines) && !layers.contains(Layer::Arrows));
}

#[test]
fn a_render_table_is_written_back_as_it_was_meant() {
    let text = with_render("layers = \"+streamlines,-arrows\"\nlimits = \"0,5000\"");
    let scene = Scene::from_toml_str(&text, "look.toml", &[]).unwrap();
    let written = scene.to_toml_string();
    assert!(
        written.contains("layers = \"+streamlines,-arrows\""),
        "{written}"
    );
    assert!(written.contains("limits = \"0,5000\""), "{written}");
    assert_eq!(Scene::from_toml_str(&written, "again", &[]).unwrap(), scene);
    assert!(!Scene::default_scene().to_toml_string().contains("[render]"));
}

#[test]
fn each_bad_render_value_is_refused_by_its_key() {
    for (table, start) in [
        (
            "colormap = \"jet\"",
            "look.toml: key `render.colormap`: unknown colormap `jet`",
        ),
        (
            "layers = \"+glow\"",
            "look.toml: key `render.layers`: unknown layer `glow`",
        ),
        (
            "scale = \"sqrt\"",
            "look.toml: key `render.scale`: unknown scale `sqrt`",
        ),
        (
            "limits = \"p9,p1\"",
            "look.toml: key `render.limits`: limits `p9,p1`: expected",
        ),
    ] {
        let err = Scene::from_toml_str(&with_render(table), "look.toml", &[]).unwrap_err();
        let message = err.to_string();
        assert!(message.starts_with(start), "{table}: {message}");
        assert_eq!(message.lines().count(), 1, "{message}");
    }
}

#[test]
fn a_bad_render_value_given_by_set_names_the_scene_and_the_key() {
    let err = Scene::load(Some("sarog"), &["render.scale=cubic".to_string()]).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("<built-in sarog>: key `render.scale`: unknown scale `cubic`"),
        "{err}"
    );
}

#[test]
fn other_faults_are_named_before_the_render_table() {
    let text = with_render("colormap = \"jet\"").replace("k_a = 1.0", "k_a = -1.0");
    let err = Scene::from_toml_str(&text, "look.toml", &[]).unwrap_err();
    assert!(err.to_string().contains("`gains.k_a`"), "{err}");
}
