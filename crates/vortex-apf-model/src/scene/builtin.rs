//! The scenes shipped in the binary, and how `--scene ARG` tells a built-in scene's name from
//! a file's path.

use std::path::Path;

use super::{NoFiles, Scene, SceneError};

/// The built-in scenes, embedded in the binary. The first one is the default.
pub const BUILTIN_SCENES: &[(&str, &str)] = &[
    (
        "sarog",
        include_str!("../../../../assets/scenes/sarog.toml"),
    ),
    (
        "near-goal",
        include_str!("../../../../assets/scenes/near-goal.toml"),
    ),
    (
        "narrow-gap",
        include_str!("../../../../assets/scenes/narrow-gap.toml"),
    ),
    (
        "u-trap",
        include_str!("../../../../assets/scenes/u-trap.toml"),
    ),
    (
        "tb3-world",
        include_str!("../../../../assets/scenes/tb3-world.toml"),
    ),
    (
        "crossing",
        include_str!("../../../../assets/scenes/crossing.toml"),
    ),
    (
        "head-on",
        include_str!("../../../../assets/scenes/head-on.toml"),
    ),
    (
        "overtake",
        include_str!("../../../../assets/scenes/overtake.toml"),
    ),
    (
        "chase",
        include_str!("../../../../assets/scenes/chase.toml"),
    ),
    (
        "sarog-moving",
        include_str!("../../../../assets/scenes/sarog-moving.toml"),
    ),
    ("swap", include_str!("../../../../assets/scenes/swap.toml")),
    (
        "circle-8",
        include_str!("../../../../assets/scenes/circle-8.toml"),
    ),
    (
        "crossing-4",
        include_str!("../../../../assets/scenes/crossing-4.toml"),
    ),
];

pub const DEFAULT_SCENE: &str = "sarog";

impl Scene {
    /// The built-in default scene (the paper's SAROG configuration).
    pub fn default_scene() -> Scene {
        Scene::builtin(DEFAULT_SCENE).expect("the built-in default scene is valid")
    }

    /// A built-in scene by name.
    pub fn builtin(name: &str) -> Result<Scene, SceneError> {
        let text = builtin_text(name)?;
        Scene::from_toml_with(text, &builtin_source_name(name), &[], &NoFiles)
    }
}

/// Whether `--scene ARG` names a built-in scene rather than a file: no file of that name, and
/// nothing about it that looks like a path.
pub fn names_builtin(arg: &str) -> bool {
    let looks_like_path = arg.contains('/') || arg.contains('\\') || arg.ends_with(".toml");
    !looks_like_path && !Path::new(arg).exists()
}

pub(super) fn builtin_source_name(name: &str) -> String {
    format!("<built-in {name}>")
}

/// What error messages call the scene `--scene ARG` loads: the file, or `<built-in NAME>`.
pub fn source_name(arg: &str) -> String {
    if names_builtin(arg) {
        builtin_source_name(arg)
    } else {
        arg.to_string()
    }
}

pub fn builtin_text(name: &str) -> Result<&'static str, SceneError> {
    BUILTIN_SCENES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
        .ok_or_else(|| SceneError::UnknownBuiltin {
            name: name.to_string(),
            known: BUILTIN_SCENES
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_scenes_are_valid_and_round_trip() {
        for (name, _) in BUILTIN_SCENES {
            let scene = Scene::builtin(name).unwrap();
            let text = scene.to_toml_string();
            let again = Scene::from_toml_str(&text, "round-trip", &[]).unwrap();
            assert_eq!(scene, again, "scene {name} changed on a round trip");
        }
    }
}
