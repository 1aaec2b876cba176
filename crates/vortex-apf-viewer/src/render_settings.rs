//! A scene's look: its `[render]` section (text, kept as written by the model) turned into the
//! renderer's [`Style`]. It sits above both the scene and the renderer, which know nothing of
//! each other.

use vortex_apf_model::scene::{source_name, RenderSettings, Scene, SceneError};
use vortex_apf_render::style::{Colormap, Layers, Limits, Scale, Style};
use vortex_apf_render::RenderError;

/// The style `settings` describe, with `overrides` (the command line's) taking precedence key by
/// key.
pub fn style(settings: &RenderSettings, overrides: &RenderSettings) -> Result<Style, RenderError> {
    let pick = |cli: &Option<String>, file: &Option<String>| cli.clone().or_else(|| file.clone());
    let mut style = Style::default();
    if let Some(layers) = pick(&overrides.layers, &settings.layers) {
        style.layers = Layers::parse(&layers)?;
    }
    if let Some(colormap) = pick(&overrides.colormap, &settings.colormap) {
        style.colormap = colormap.parse::<Colormap>()?;
    }
    if let Some(scale) = pick(&overrides.scale, &settings.scale) {
        style.scale = scale.parse::<Scale>()?;
    }
    if let Some(limits) = pick(&overrides.limits, &settings.limits) {
        style.limits = limits.parse::<Limits>()?;
    }
    Ok(style)
}

/// The scene's own style, as figures of it look unless the command line says otherwise.
pub fn scene_style(scene: &Scene) -> Result<Style, RenderError> {
    style(&scene.render, &RenderSettings::default())
}

/// Refuses a `[render]` section the renderer cannot follow, naming the key, as the scene's
/// other keys are refused.
pub fn check(settings: &RenderSettings, source_name: &str) -> Result<(), SceneError> {
    let invalid = |key: &str, e: RenderError| SceneError::Invalid {
        source_name: source_name.to_string(),
        key: key.to_string(),
        message: e.to_string(),
    };
    if let Some(v) = &settings.layers {
        Layers::parse(v).map_err(|e| invalid("render.layers", e))?;
    }
    if let Some(v) = &settings.colormap {
        v.parse::<Colormap>()
            .map_err(|e| invalid("render.colormap", e))?;
    }
    if let Some(v) = &settings.scale {
        v.parse::<Scale>().map_err(|e| invalid("render.scale", e))?;
    }
    if let Some(v) = &settings.limits {
        v.parse::<Limits>()
            .map_err(|e| invalid("render.limits", e))?;
    }
    Ok(())
}

/// [`Scene::load`] with the `[render]` section checked too: how every command reads `--scene`.
pub fn load(arg: Option<&str>, overrides: &[String]) -> Result<Scene, SceneError> {
    let scene = Scene::load(arg, overrides)?;
    check(
        &scene.render,
        &source_name(arg.unwrap_or(vortex_apf_model::scene::DEFAULT_SCENE)),
    )?;
    Ok(scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_render_key_is_refused_by_name() {
        let text = Scene::builtin("sarog")
            .unwrap()
            .to_toml_string()
            .replace("[gains]", "[render]\ncolormap = \"jet\"\n\n[gains]");
        let scene = Scene::from_toml_str(&text, "look.toml", &[]).unwrap();
        let message = check(&scene.render, "look.toml").unwrap_err().to_string();
        assert!(
            message.starts_with("look.toml: key `render.colormap`: unknown colormap `jet`"),
            "{message}"
        );
    }

    #[test]
    fn the_command_line_wins_key_by_key() {
        let file = RenderSettings {
            colormap: Some("magma".into()),
            scale: Some("linear".into()),
            ..RenderSettings::default()
        };
        let cli = RenderSettings {
            scale: Some("asinh".into()),
            ..RenderSettings::default()
        };
        let s = style(&file, &cli).unwrap();
        assert_eq!(s.colormap, "magma".parse::<Colormap>().unwrap());
        assert_eq!(s.scale, Scale::Asinh);
    }
}
