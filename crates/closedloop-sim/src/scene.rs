//! Scene loading. A scene is an MJCF file; the versioned scenes of this project live in
//! `scenes/` (one file per task, e.g. `reacher_v1.xml`) and can be named without a path.
//!
//! The scenes folder is `$CLOSEDLOOP_SCENES` when set, else `./scenes` when it exists, else
//! the workspace's `scenes/` (known at compile time).

use crate::SimError;
use mujoco_rs::prelude::MjModel;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A compiled MJCF model and where it came from.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Scene name: the file stem (`reacher_v1`).
    pub name: String,
    /// The MJCF file.
    pub path: PathBuf,
    /// The compiled model, shared by every env made from it without overrides.
    pub model: Arc<MjModel>,
}

/// The folder holding the project's versioned scenes.
pub fn scenes_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("CLOSEDLOOP_SCENES") {
        return PathBuf::from(dir);
    }
    let local = PathBuf::from("scenes");
    if local.is_dir() {
        return local;
    }
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes"))
}

/// A scene file in the scenes folder with the first line of its leading comment.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SceneEntry {
    /// Scene name.
    pub name: String,
    /// File path.
    pub path: PathBuf,
    /// First sentence of the file's leading `<!-- -->` comment.
    pub description: String,
}

/// Lists the `*.xml` scenes of the scenes folder, sorted by name.
pub fn list_scenes() -> Vec<SceneEntry> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(scenes_dir()) else {
        return out;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|e| e == "xml") {
            let name = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let description = std::fs::read_to_string(&path)
                .map(|t| describe(&t))
                .unwrap_or_default();
            out.push(SceneEntry {
                name,
                path,
                description,
            });
        }
    }
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

fn describe(text: &str) -> String {
    let Some(start) = text.find("<!--") else {
        return String::new();
    };
    let rest = &text[start + 4..];
    let body = &rest[..rest.find("-->").unwrap_or(rest.len())];
    let flat = body.split_whitespace().collect::<Vec<_>>().join(" ");
    let flat = flat
        .split_once(": ")
        .map(|(_, d)| d.to_string())
        .unwrap_or(flat);
    match flat.find(". ") {
        Some(i) => flat[..=i].to_string(),
        None => flat,
    }
}

impl Scene {
    /// Resolves `name_or_path`: a path to an existing file, or a scene name in the scenes
    /// folder (with or without `.xml`).
    pub fn resolve(name_or_path: &str) -> Result<PathBuf, SimError> {
        let direct = PathBuf::from(name_or_path);
        if direct.is_file() {
            return Ok(direct);
        }
        let looks_like_path = name_or_path.contains('/') || name_or_path.ends_with(".xml");
        let in_dir = scenes_dir().join(if name_or_path.ends_with(".xml") {
            name_or_path.to_string()
        } else {
            format!("{name_or_path}.xml")
        });
        if !looks_like_path && in_dir.is_file() {
            return Ok(in_dir);
        }
        let known = list_scenes()
            .into_iter()
            .map(|s| s.name)
            .collect::<Vec<_>>()
            .join(", ");
        Err(SimError::SceneNotFound {
            path: if looks_like_path { direct } else { in_dir },
            known,
        })
    }

    /// Loads a scene by name or path; MuJoCo's compiler message is kept on failure.
    pub fn load(name_or_path: &str) -> Result<Self, SimError> {
        let path = Self::resolve(name_or_path)?;
        Self::load_path(&path)
    }

    /// Loads an MJCF file.
    pub fn load_path(path: &Path) -> Result<Self, SimError> {
        if !path.is_file() {
            return Err(SimError::SceneNotFound {
                path: path.to_path_buf(),
                known: String::new(),
            });
        }
        let model = MjModel::from_xml(path).map_err(|e| SimError::Compile {
            path: path.to_path_buf(),
            message: match e {
                mujoco_rs::prelude::MjModelError::LoadFailed(m) => m.trim().to_string(),
                other => other.to_string(),
            },
        })?;
        let timestep = model.opt().timestep;
        if !(timestep.is_finite() && timestep > 0.0) {
            return Err(SimError::Compile {
                path: path.to_path_buf(),
                message: format!(
                    "<option timestep=\"{timestep}\">: the simulator timestep must be a \
                     positive number of seconds"
                ),
            });
        }
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Ok(Self {
            name,
            path: path.to_path_buf(),
            model: Arc::new(model),
        })
    }

    /// The compiled model with `overrides` applied: the shared model itself when there are
    /// none, else a private copy.
    pub fn model_with(&self, overrides: &[crate::Override]) -> Result<Arc<MjModel>, SimError> {
        if overrides.is_empty() {
            return Ok(Arc::clone(&self.model));
        }
        let mut m = (*self.model).clone();
        crate::overrides::apply_all(&mut m, overrides)?;
        Ok(Arc::new(m))
    }

    /// The same scene (name, path) with `overrides` baked into its model, e.g. the effects
    /// a gap diagnosis found, so that every env made from it trains on the corrected model.
    pub fn with_overrides(&self, overrides: &[crate::Override]) -> Result<Scene, SimError> {
        Ok(Scene {
            name: self.name.clone(),
            path: self.path.clone(),
            model: self.model_with(overrides)?,
        })
    }

    /// The scene's MJCF with `overrides` applied, as MuJoCo writes it back from the
    /// compiled model (`mj_saveLastXML`): joint, actuator and geom parameters round-trip;
    /// MuJoCo's writer decides how masses appear (an explicit inertial where it has one).
    pub fn patched_xml(&self, overrides: &[crate::Override]) -> Result<String, SimError> {
        // mj_saveLastXML writes the XML of the process' last mj_loadXML: load and save under
        // one lock so that no other load comes in between.
        static LAST_XML: std::sync::Mutex<()> = std::sync::Mutex::new(());
        let _guard = LAST_XML.lock().unwrap_or_else(|e| e.into_inner());
        let fresh = Self::load_path(&self.path)?;
        let mut m = (*fresh.model).clone();
        crate::overrides::apply_all(&mut m, overrides)?;
        let tmp = std::env::temp_dir().join(format!(
            "closedloop-patched-{}-{}.xml",
            std::process::id(),
            self.name
        ));
        let fail = |message: String| SimError::Compile {
            path: self.path.clone(),
            message,
        };
        m.save_last_xml(&tmp).map_err(|e| fail(e.to_string()))?;
        let xml = std::fs::read_to_string(&tmp).map_err(|e| fail(e.to_string()));
        let _ = std::fs::remove_file(&tmp);
        xml
    }

    /// Control-free simulator timestep in seconds.
    pub fn timestep_s(&self) -> f64 {
        self.model.opt().timestep
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loads_every_committed_scene() {
        let scenes = list_scenes();
        for required in ["point_mass_v1", "reacher_v1", "gripper_pusher_v1"] {
            assert!(
                scenes.iter().any(|s| s.name == required),
                "{required} missing"
            );
        }
        for s in scenes {
            let scene = Scene::load(&s.name).unwrap_or_else(|e| panic!("{e}"));
            assert!(scene.timestep_s() > 0.0);
            assert!(
                !s.description.is_empty(),
                "{} has no leading comment",
                s.name
            );
        }
    }

    #[test]
    fn compiler_message_and_path_are_reported() {
        let dir = std::env::temp_dir().join(format!("cl-scene-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let bad = dir.join("bad.xml");
        std::fs::write(
            &bad,
            "<mujoco><worldbody><geom type='sphere'/></worldbody><bogus/></mujoco>",
        )
        .expect("write");
        let err = Scene::load(bad.to_str().expect("utf8"))
            .expect_err("must fail")
            .to_string();
        assert!(err.contains("bad.xml") && err.contains("bogus"), "{err}");
        let missing = Scene::load("no_such_scene_v9")
            .expect_err("must fail")
            .to_string();
        assert!(
            missing.contains("reacher_v1"),
            "lists known scenes: {missing}"
        );
    }
}
