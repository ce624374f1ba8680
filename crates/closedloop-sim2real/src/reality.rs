//! "Reality" for SimOpt: any source of rollouts held out from the optimiser (Alg. 3 line 6).
//! The optimiser only ever sees the observation dimensions it asks for — the thesis' joint
//! angles and tracked object position — never the parameters behind them.
//!
//! - [`SceneReality`]: a differently-parameterised scene on this machine (sim-to-sim, the
//!   thesis' ablation, Sec. 7.4.3); the policy is run closed-loop on it.
//! - [`DatasetReality`]: a LeRobot v3.0 dataset recorded elsewhere (`observation.state` /
//!   `observation.environment_state` named by probes, `action` named `ctrl:<actuator>`);
//!   its episodes are fixed, so it cannot run a new policy — it returns what was recorded,
//!   and each episode starts at rest at its first observed joint positions.

use crate::Sim2RealError;
use crate::policy::BatchPolicy;
use crate::rollout::{Episode, Start, simulate};
use closedloop_core::Env;
use closedloop_data::Dataset;
use closedloop_sim::{MujocoEnv, Override, Probe, Scene};
use std::path::Path;

/// A source of "real" episodes.
pub trait Reality {
    /// A one-line description for reports.
    fn describe(&self) -> String;
    /// `episodes` episodes of `policy`, observed on `names`, starting from seeds `seed..`
    /// where the reality can choose its starts.
    fn rollouts(
        &mut self,
        policy: &mut dyn BatchPolicy,
        names: &[String],
        episodes: usize,
        seed: u64,
    ) -> Result<Vec<Episode>, Sim2RealError>;
}

/// A scene with hidden overrides standing in for the real system.
pub struct SceneReality {
    scene: Scene,
    hidden: Vec<Override>,
    max_steps: usize,
}

impl SceneReality {
    /// The scene with `hidden` applied (checked now, so a bad override fails early).
    pub fn new(scene: Scene, hidden: Vec<Override>) -> Result<Self, Sim2RealError> {
        let env = MujocoEnv::new(&scene, &hidden)?;
        let max_steps = env.spec().max_episode_steps;
        Ok(Self {
            scene,
            hidden,
            max_steps,
        })
    }
}

impl Reality for SceneReality {
    fn describe(&self) -> String {
        let h: Vec<String> = self.hidden.iter().map(|o| o.to_string()).collect();
        format!("scene {} with hidden [{}]", self.scene.name, h.join(" "))
    }

    fn rollouts(
        &mut self,
        policy: &mut dyn BatchPolicy,
        names: &[String],
        episodes: usize,
        seed: u64,
    ) -> Result<Vec<Episode>, Sim2RealError> {
        let starts: Vec<Start> = (0..episodes as u64)
            .map(|k| Start::Seed(seed + k))
            .collect();
        let runs = simulate(
            &self.scene,
            std::slice::from_ref(&self.hidden),
            &starts,
            None,
            names,
            policy,
            self.max_steps,
        )?;
        runs.into_iter()
            .next()
            .flatten()
            .ok_or_else(|| Sim2RealError::Reality {
                reality: self.describe(),
                reason: "the real scene's simulation diverged".into(),
            })
    }
}

/// Recorded episodes from a LeRobot dataset.
pub struct DatasetReality {
    label: String,
    /// Every observed name, in dataset column order.
    names: Vec<String>,
    /// The recorded episodes.
    episodes: Vec<Recorded>,
}

/// One recorded episode: observations over all names, actions in the env's actuator order.
struct Recorded {
    obs: Vec<Vec<f64>>,
    act: Vec<Vec<f64>>,
}

fn feature_names(ds: &Dataset, key: &str) -> Vec<String> {
    ds.info
        .features
        .get(key)
        .and_then(|f| f.names.clone())
        .unwrap_or_default()
}

impl DatasetReality {
    /// Opens `root` and checks it against `scene`: every observation name must be a probe of
    /// the scene, every action name `ctrl:<actuator>` of it, and the frame rate must be the
    /// task's control rate.
    pub fn open(root: &Path, scene: &Scene) -> Result<Self, Sim2RealError> {
        let label = root.display().to_string();
        let bad = |reason: String| Sim2RealError::Reality {
            reality: label.clone(),
            reason,
        };
        let ds = Dataset::open(root)?;
        let env = MujocoEnv::new(scene, &[])?;
        let rate = 1.0 / env.spec().dt_s;
        if (f64::from(ds.info.fps) - rate).abs() > 1e-6 * rate {
            return Err(bad(format!(
                "recorded at {} fps, the scene's task is controlled at {} Hz",
                ds.info.fps,
                (rate * 1e6).round() / 1e6
            )));
        }
        let keys = ["observation.state", "observation.environment_state"];
        let mut names = Vec::new();
        for k in keys {
            names.extend(feature_names(&ds, k));
        }
        if names.is_empty() {
            return Err(bad("no named observation.state features".into()));
        }
        let unknown: Vec<&String> = names
            .iter()
            .filter(|n| Probe::parse(env.model(), n).is_err())
            .collect();
        if !unknown.is_empty() {
            return Err(bad(format!(
                "observation names not found in scene {}: {unknown:?}",
                scene.name
            )));
        }
        let act_names = feature_names(&ds, "action");
        let env_actions = &env.spec().action.names;
        let order: Vec<usize> = env_actions
            .iter()
            .map(|a| {
                act_names.iter().position(|n| n == a).ok_or_else(|| {
                    bad(format!(
                        "action '{a}' of scene {} is not recorded (dataset actions: {act_names:?})",
                        scene.name
                    ))
                })
            })
            .collect::<Result<_, _>>()?;
        let mut episodes = Vec::new();
        for ep in 0..ds.episodes.len() {
            let rows = ds
                .episode_rows(ep)
                .ok_or_else(|| bad(format!("episode {ep} has no rows")))?;
            let mut obs = Vec::with_capacity(rows.len());
            let mut act = Vec::with_capacity(rows.len());
            for i in rows {
                let mut o = Vec::with_capacity(names.len());
                for k in keys {
                    if let Some(c) = ds.column(k) {
                        o.extend_from_slice(c.float_row(i).unwrap_or(&[]));
                    }
                }
                obs.push(o);
                let a = ds
                    .column("action")
                    .and_then(|c| c.float_row(i))
                    .ok_or_else(|| bad(format!("episode {ep}: no action at frame {i}")))?;
                act.push(order.iter().map(|&k| a[k]).collect());
            }
            episodes.push(Recorded { obs, act });
        }
        Ok(Self {
            label,
            names,
            episodes,
        })
    }

    /// Every observed name.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of recorded episodes.
    pub fn len(&self) -> usize {
        self.episodes.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.episodes.is_empty()
    }
}

impl Reality for DatasetReality {
    fn describe(&self) -> String {
        format!("dataset {}", self.label)
    }

    fn rollouts(
        &mut self,
        _policy: &mut dyn BatchPolicy,
        names: &[String],
        episodes: usize,
        _seed: u64,
    ) -> Result<Vec<Episode>, Sim2RealError> {
        let idx: Vec<usize> = names
            .iter()
            .map(|n| {
                self.names
                    .iter()
                    .position(|m| m == n)
                    .ok_or_else(|| Sim2RealError::Reality {
                        reality: self.describe(),
                        reason: format!("'{n}' is not observed (it has {:?})", self.names),
                    })
            })
            .collect::<Result<_, _>>()?;
        Ok(self
            .episodes
            .iter()
            .take(episodes.max(1))
            .map(|Recorded { obs, act }| {
                let joints = self
                    .names
                    .iter()
                    .zip(&obs[0])
                    .filter(|(n, _)| n.starts_with("qpos:"))
                    .map(|(n, v)| (n.clone(), *v))
                    .collect();
                // Frame t holds o_t and the command a_t held until frame t+1: T frames give
                // T observations and T−1 applied actions.
                Episode {
                    start: Start::Joints(joints),
                    observations: obs
                        .iter()
                        .map(|o| idx.iter().map(|&k| o[k]).collect())
                        .collect(),
                    actions: act[..act.len().saturating_sub(1)].to_vec(),
                    success: None,
                    episode_return: None,
                }
            })
            .collect())
    }
}
