//! `view --watch`: follows the scene file on disk. A poll of the file's size and modification
//! time is cheap enough to run a few times a second, needs no watcher thread, and sees editors
//! that save by writing a new file and renaming it over the old one.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

use vortex_apf_model::look::Look;
use vortex_apf_model::scene::Scene;
use vortex_apf_render::style::Style;

/// How often the file is looked at.
pub(crate) const POLL_EVERY: Duration = Duration::from_millis(200);

/// What a look at the file found.
pub enum Change {
    /// The file changed and parses: the new scene, and its style when its `[render]` section
    /// changed (otherwise the window keeps the look its keys gave it).
    Reloaded {
        scene: Box<Scene>,
        style: Option<Style>,
    },
    /// The file changed and does not load: the error's one line.
    Failed(String),
}

/// The file's size and modification time: what a change on disk changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Stamp {
    len: u64,
    modified: Option<SystemTime>,
}

fn stamp(path: &Path) -> Option<Stamp> {
    let meta = std::fs::metadata(path).ok()?;
    Some(Stamp {
        len: meta.len(),
        modified: meta.modified().ok(),
    })
}

#[derive(Debug, Clone)]
pub struct SceneWatch {
    path: PathBuf,
    overrides: Vec<String>,
    /// The file as last loaded, failed or written by the window itself.
    seen: Option<Stamp>,
    /// The `[render]` section of the last scene loaded, to tell whether the file changed it.
    render: Look,
    next_look: Instant,
}

impl SceneWatch {
    /// Follows `path`, whose current contents gave `scene` (with `overrides` applied).
    pub fn new(path: &Path, overrides: &[String], scene: &Scene) -> SceneWatch {
        SceneWatch {
            path: path.to_path_buf(),
            overrides: overrides.to_vec(),
            seen: stamp(path),
            render: scene.render,
            next_look: Instant::now() + POLL_EVERY,
        }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// When the next look is due, for an event loop that sleeps until then.
    pub fn next_look(&self) -> Instant {
        self.next_look
    }

    /// Looks at the file if a look is due; `None` when it has not changed since the last look.
    pub fn poll(&mut self) -> Option<Change> {
        let now = Instant::now();
        if now < self.next_look {
            return None;
        }
        self.next_look = now + POLL_EVERY;
        self.look()
    }

    /// Looks at the file now.
    pub fn look(&mut self) -> Option<Change> {
        let now = stamp(&self.path);
        if now == self.seen {
            return None;
        }
        self.seen = now;
        let arg = self.path.to_string_lossy();
        match Scene::load(Some(&arg), &self.overrides) {
            Ok(scene) => Some(self.reloaded(scene)),
            Err(e) => Some(Change::Failed(e.to_string())),
        }
    }

    fn reloaded(&mut self, scene: Scene) -> Change {
        let style = (scene.render != self.render).then(|| Style::from_look(&scene.render));
        self.render = scene.render;
        Change::Reloaded {
            scene: Box::new(scene),
            style,
        }
    }

    /// The window wrote `path` itself (`w`): when that is the watched file, its new contents
    /// are what the window already shows, so they are not reloaded.
    pub fn wrote(&mut self, path: &Path, scene: &Scene) {
        if same_file(path, &self.path) {
            self.seen = stamp(&self.path);
            self.render = scene.render;
        }
    }
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vortex_apf_model::scene::FieldMode;

    fn write_scene(path: &Path, scene: &Scene) {
        std::fs::write(path, scene.to_toml_string()).unwrap();
    }

    /// A scene file in a fresh folder, and a watch on it.
    fn watched(name: &str) -> (PathBuf, Scene, SceneWatch) {
        let dir = std::env::temp_dir().join(format!("vortex-watch-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("scene.toml");
        let scene = Scene::default_scene();
        write_scene(&path, &scene);
        let watch = SceneWatch::new(&path, &[], &scene);
        (path, scene, watch)
    }

    #[test]
    fn an_unchanged_file_is_not_reloaded_and_a_changed_one_is() {
        let (path, mut scene, mut watch) = watched("change");
        assert!(watch.look().is_none());
        scene.field.mode = FieldMode::Conventional;
        scene.name = "edited-in-a-text-editor".into();
        write_scene(&path, &scene);
        match watch.look() {
            Some(Change::Reloaded { scene: new, style }) => {
                assert_eq!(new.field.mode, FieldMode::Conventional);
                assert!(style.is_none(), "the [render] section did not change");
            }
            _ => panic!("the changed file was not reloaded"),
        }
        assert!(watch.look().is_none(), "a second look found a change");
    }

    #[test]
    fn a_broken_file_fails_with_one_line_and_fixing_it_reloads() {
        let (path, scene, mut watch) = watched("broken");
        std::fs::write(&path, "[gains]\nk_a = \"strong\"\n").unwrap();
        let Some(Change::Failed(message)) = watch.look() else {
            panic!("a broken file was not reported");
        };
        assert!(message.contains("scene.toml"), "{message}");
        assert!(!message.contains('\n'), "{message}");
        write_scene(&path, &scene);
        assert!(matches!(watch.look(), Some(Change::Reloaded { .. })));
    }

    #[test]
    fn the_windows_own_save_is_not_reloaded() {
        let (path, mut scene, mut watch) = watched("own");
        scene.gains.k_a *= 2.0;
        scene.name = "saved-by-the-window-itself".into();
        write_scene(&path, &scene);
        watch.wrote(&path, &scene);
        assert!(watch.look().is_none());
    }
}
