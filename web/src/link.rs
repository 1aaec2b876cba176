//! The view in the page's address:
//! `#scene=NAME&mode=M&direction=D&escape=E&size=WxH&time=T&toml=B64`, read when the page opens
//! and written back after every change, so a link shows what its author saw. `escape=` is
//! written only when the planner escapes, `time=` (the instant shown, in seconds) only when the
//! scene moves, so older links read as they did.
//!
//! `toml=` carries the whole scene (base64url, no padding) once it has been edited; without it
//! the scene is the named built-in one, with `mode=`, `direction=` and `escape=` applied on top.

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine;
use vortex_apf_model::grid::{parse_size, SizeUnit};
use vortex_apf_model::scene::{builtin_text, Escape, BUILTIN_SCENES, DEFAULT_SCENE};
use vortex_apf_model::Scene;

/// What a link opened: the scene to show, the canvas size it pins (if any), and the one-line
/// reason when part of it could not be used (the page shows it; the scene is then the default).
#[derive(Debug)]
pub struct Opened {
    pub scene: Scene,
    /// The built-in scene the view started from (the scene list's selection).
    pub base: String,
    pub size: Option<(u32, u32)>,
    /// The instant of a moving scene the link shows (the page opens paused there).
    pub time: Option<f64>,
    pub error: Option<String>,
}

/// The keys a link may hold, as the error for an unknown one lists them.
const KEYS: &str = "scene, mode, direction, escape, size, time, toml";

/// Reads a location hash (with or without its `#`).
pub fn open(hash: &str) -> Opened {
    let mut fields = Fields::default();
    let mut errors = Vec::new();
    for pair in hash
        .trim_start_matches('#')
        .split('&')
        .filter(|p| !p.is_empty())
    {
        let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
        let slot = match key {
            "scene" => &mut fields.scene,
            "mode" => &mut fields.mode,
            "direction" => &mut fields.direction,
            "escape" => &mut fields.escape,
            "size" => &mut fields.size,
            "time" => &mut fields.time,
            "toml" => &mut fields.toml,
            _ => {
                errors.push(format!("link: unknown key `{key}=` (expected {KEYS})"));
                continue;
            }
        };
        *slot = Some(value.to_string());
    }
    let size = fields.size.as_deref().and_then(|text| {
        parse_size("link size=", text, SizeUnit::Pixels)
            .map_err(|e| errors.push(e))
            .ok()
    });
    let time = fields
        .time
        .as_deref()
        .and_then(|text| match text.parse::<f64>() {
            Ok(t) if t.is_finite() && t >= 0.0 => Some(t),
            _ => {
                errors.push(format!(
                    "link time={text}: expected a number of seconds, 0 or more"
                ));
                None
            }
        });
    let base = fields.scene.clone().unwrap_or(DEFAULT_SCENE.into());
    let (scene, base) = match fields.scene_of(&base) {
        Ok(scene) => (scene, base),
        Err(e) => {
            errors.insert(0, e);
            (Scene::default_scene(), DEFAULT_SCENE.to_string())
        }
    };
    Opened {
        scene,
        base,
        size,
        time,
        error: errors.into_iter().next(),
    }
}

#[derive(Default)]
struct Fields {
    scene: Option<String>,
    mode: Option<String>,
    direction: Option<String>,
    escape: Option<String>,
    size: Option<String>,
    time: Option<String>,
    toml: Option<String>,
}

impl Fields {
    /// The scene: `toml=` when given, else the built-in `base`, with mode, direction and escape
    /// on top.
    fn scene_of(&self, base: &str) -> Result<Scene, String> {
        let mut overrides = Vec::new();
        if let Some(mode) = &self.mode {
            overrides.push(format!("field.mode={mode}"));
        }
        if let Some(direction) = &self.direction {
            overrides.push(format!("field.direction={direction}"));
        }
        if let Some(escape) = &self.escape {
            overrides.push(format!("planner.escape={escape}"));
        }
        let (text, source) = match &self.toml {
            Some(encoded) => (decode(encoded)?, "link toml=".to_string()),
            None => {
                let text = builtin_text(base).map_err(|e| format!("link scene=: {e}"))?;
                (text.to_string(), format!("link scene={base}"))
            }
        };
        Scene::from_toml_str(&text, &source, &overrides).map_err(|e| one_line(&e.to_string()))
    }
}

/// The built-in scenes' names, for the scene list and messages.
pub fn scene_names() -> Vec<&'static str> {
    BUILTIN_SCENES.iter().map(|(name, _)| *name).collect()
}

fn decode(encoded: &str) -> Result<String, String> {
    let bytes = URL_SAFE_NO_PAD
        .decode(encoded.trim_end_matches('='))
        .map_err(|e| format!("link toml=: not base64url ({e})"))?;
    String::from_utf8(bytes).map_err(|_| "link toml=: the decoded scene is not UTF-8 text".into())
}

/// Parse errors may quote the offending line below the message; the page shows the first line.
fn one_line(message: &str) -> String {
    message
        .lines()
        .next()
        .unwrap_or_default()
        .trim()
        .to_string()
}

/// The hash that reproduces `scene` (started from the built-in `base`) at `size`, showing
/// `time` when the scene moves. `toml=` is left out while the scene is still that built-in one
/// with its mode, direction and escape changed.
pub fn hash_of(scene: &Scene, base: &str, size: Option<(u32, u32)>, time: f64) -> String {
    let field = &scene.field;
    let mut hash = format!(
        "#scene={base}&mode={}&direction={}",
        field.mode.name(),
        field.direction.name()
    );
    let escape = scene.planner.escape;
    if escape != Escape::None {
        hash += &format!("&escape={escape}");
    }
    if let Some((w, h)) = size {
        hash += &format!("&size={w}x{h}");
    }
    if scene.moves() {
        hash += &format!("&time={time:.2}");
    }
    let unchanged = Scene::builtin(base).is_ok_and(|mut b| {
        b.field.mode = field.mode;
        b.field.direction = field.direction;
        b.planner.escape = escape;
        b == *scene
    });
    if !unchanged {
        hash += "&toml=";
        hash += &URL_SAFE_NO_PAD.encode(scene.to_toml_string());
    }
    hash
}

#[cfg(test)]
mod tests {
    use super::*;
    use vortex_apf_model::{Direction, FieldMode};

    #[test]
    fn names_and_overrides() {
        let opened = open("#scene=sarog&mode=conventional&direction=ccw&size=640x480");
        assert_eq!(opened.error, None);
        assert_eq!(opened.scene.field.mode, FieldMode::Conventional);
        assert_eq!(opened.scene.field.direction, Direction::Ccw);
        assert_eq!(opened.size, Some((640, 480)));
        assert_eq!(
            hash_of(&opened.scene, &opened.base, opened.size, 0.0),
            "#scene=sarog&mode=conventional&direction=ccw&size=640x480"
        );
    }

    #[test]
    fn an_escape_rides_in_the_link_without_the_whole_scene() {
        let opened = open("#scene=u-trap&mode=conventional&escape=guided");
        assert_eq!(opened.error, None);
        assert_eq!(opened.scene.planner.escape, Escape::Guided);
        assert_eq!(
            hash_of(&opened.scene, &opened.base, None, 0.0),
            "#scene=u-trap&mode=conventional&direction=auto&escape=guided"
        );
        let bad = open("#scene=u-trap&escape=teleport").error.unwrap();
        assert!(bad.contains("planner.escape"), "{bad}");
    }

    #[test]
    fn an_edited_scene_round_trips_through_toml() {
        let mut scene = Scene::default_scene();
        scene.obstacles[1].shape = vortex_apf_model::scene::Shape::Point {
            center: glam::DVec2::new(231.5, 244.25),
        };
        let hash = hash_of(&scene, "sarog", None, 0.0);
        assert!(hash.contains("&toml="), "{hash}");
        let opened = open(&hash);
        assert_eq!(opened.error, None);
        assert_eq!(opened.scene, scene);
    }

    #[test]
    fn broken_links_say_why_and_fall_back_to_the_default() {
        for (hash, says) in [
            ("#toml=bm90IHRvbWwgWw", "link toml="),
            ("#toml=@@@", "not base64url"),
            ("#scene=nowhere", "link scene=: "),
            ("#scene=sarog&mode=sideways", "link scene=sarog"),
        ] {
            let opened = open(hash);
            let error = opened.error.expect(hash);
            assert!(error.contains(says), "{hash}: {error}");
            assert!(!error.contains('\n'), "{error}");
            assert_eq!(opened.scene, Scene::default_scene(), "{hash}");
        }
        let opened = open("#size=0x4");
        assert!(opened.error.unwrap().starts_with("link size= 0x4"));
        assert_eq!(opened.size, None);
        let opened = open("#scene=u-trap&colour=red");
        assert!(opened.error.unwrap().contains("unknown key `colour=`"));
        assert_eq!(opened.base, "u-trap");
    }

    #[test]
    fn a_moving_scenes_link_holds_the_instant_shown() {
        let opened = open("#scene=crossing&time=2.5");
        assert_eq!(opened.error, None);
        assert_eq!(opened.time, Some(2.5));
        assert_eq!(
            hash_of(&opened.scene, &opened.base, None, 2.5),
            "#scene=crossing&mode=vortex&direction=auto&time=2.50"
        );
        // A still scene's link has no time, whatever the clock says.
        let still = open("#scene=sarog");
        assert!(!hash_of(&still.scene, &still.base, None, 3.0).contains("time="));
        let bad = open("#scene=crossing&time=-1");
        assert!(bad.error.unwrap().starts_with("link time=-1"));
        assert_eq!(bad.time, None);
    }
}
