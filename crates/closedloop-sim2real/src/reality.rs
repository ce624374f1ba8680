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
use crate::recorded::{RealData, RealEpisode};
use crate::rollout::{Episode, Start, simulate};
use closedloop_core::Env;
use closedloop_sim::{MujocoEnv, Override, Scene};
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
    /// The checked dataset.
    data: RealData,
}

impl DatasetReality {
    /// Opens `root` and checks it against `scene` ([`RealData::open`]: every observation
    /// name a probe of the scene, every actuator's `ctrl:<actuator>` command recorded, no
    /// NaN frames), and the frame rate must be the task's control rate.
    pub fn open(root: &Path, scene: &Scene) -> Result<Self, Sim2RealError> {
        let data = RealData::open(root, scene, 1)?;
        let env = MujocoEnv::new(scene, &[])?;
        let rate = 1.0 / env.spec().dt_s;
        if (data.fps - rate).abs() > 1e-6 * rate {
            return Err(Sim2RealError::Reality {
                reality: data.label.clone(),
                reason: format!(
                    "recorded at {} fps, the scene's task is controlled at {} Hz",
                    data.fps,
                    (rate * 1e6).round() / 1e6
                ),
            });
        }
        Ok(Self { data })
    }

    /// Every observed name.
    pub fn names(&self) -> &[String] {
        &self.data.names
    }

    /// Number of recorded episodes.
    pub fn len(&self) -> usize {
        self.data.episodes.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.data.episodes.is_empty()
    }
}

impl Reality for DatasetReality {
    fn describe(&self) -> String {
        format!("dataset {}", self.data.label)
    }

    fn rollouts(
        &mut self,
        _policy: &mut dyn BatchPolicy,
        names: &[String],
        episodes: usize,
        _seed: u64,
    ) -> Result<Vec<Episode>, Sim2RealError> {
        let idx: Vec<usize> =
            names
                .iter()
                .map(|n| {
                    self.data.names.iter().position(|m| m == n).ok_or_else(|| {
                        Sim2RealError::Reality {
                            reality: self.describe(),
                            reason: format!("'{n}' is not observed (it has {:?})", self.data.names),
                        }
                    })
                })
                .collect::<Result<_, _>>()?;
        Ok(self
            .data
            .episodes
            .iter()
            .take(episodes.max(1))
            .map(|RealEpisode { obs, actions, .. }| {
                let joints = self
                    .data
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
                    actions: actions[..actions.len().saturating_sub(1)].to_vec(),
                    success: None,
                    episode_return: None,
                }
            })
            .collect())
    }
}
