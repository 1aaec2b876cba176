//! The robot a study puts in every scene it generates: the `robot.*` keys as the user gave them
//! (what a shard records, so that only parts planned for the same robot merge), and the robot
//! they describe.

use vortex_apf_model::random_scene::{RandomSceneSpec, ShapeKind};
use vortex_apf_model::rng::Rng;
use vortex_apf_model::scene::{Robot, Scene, SceneError};

/// The robot of a study, and the keys that made it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StudyRobot {
    /// `robot.KEY=VALUE`, in the order given; none for the point robot.
    pub keys: Vec<String>,
    /// The robot they describe; `None` without keys (each scene keeps its own point robot).
    pub robot: Option<Robot>,
}

impl StudyRobot {
    /// The robot `keys` describe in a generated scene (every generated scene has the same
    /// planner, whose step and speed the drive's defaults follow), checked as a scene file's
    /// `[robot]` is: a misspelt or out-of-range key is the error, naming it. Keys outside
    /// `robot.` are refused: a study generates the rest of its scenes itself.
    pub fn from_keys(keys: &[String]) -> Result<StudyRobot, SceneError> {
        if keys.is_empty() {
            return Ok(StudyRobot::default());
        }
        if let Some(other) = keys.iter().find(|k| !k.starts_with("robot.")) {
            return Err(SceneError::Override {
                assignment: other.clone(),
                message: "a study generates its scenes, and only robot.* keys reach them".into(),
            });
        }
        let generated = RandomSceneSpec::new(0, ShapeKind::ALL.to_vec(), false)
            .generate(&mut Rng::new(0))
            .to_toml_string();
        let scene = Scene::from_toml_str(&generated, "<a generated scene>", keys)?;
        Ok(StudyRobot {
            keys: keys.to_vec(),
            robot: Some(scene.robot),
        })
    }

    /// `scene`, as generated, with this robot in it.
    pub fn put_in(&self, scene: Scene) -> Scene {
        match &self.robot {
            Some(robot) => scene.with_robot(robot),
            None => scene,
        }
    }
}
