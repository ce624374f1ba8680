//! What each budget means for the visuomotor stages (thesis Sec. 2.5.3), shared by the
//! `closedloop visuomotor` commands and the Fig. 2.4 / 2.7 reproductions.
//!
//! - `tiny`: a pipeline check in seconds (2 demonstrations, 1 + 1 iterations of 2 samples).
//! - `small`: minutes (5 demonstrations, 2 + 3 / 2 + 8 iterations of 5 samples, 10 tests).
//! - `full`: the thesis protocol — 5 demonstrations, 2 initialisation iterations, then 5
//!   (door) or 20 (pick-and-place) iterations of 10 samples × 5 instances, 30 test poses.

use crate::Budget;
use closedloop_visuomotor::pose_data::PoseDataConfig;
use closedloop_visuomotor::{AfterInit, GpsVisionConfig, HeadTrainConfig};

/// Pose-data sizes: tiny ≈ 40 frames, small ≈ 800, full ≈ 3800 (1800 random-pose frames
/// and 2000 practice frames; the thesis used ≈ 17 000 at 256×320).
pub fn pose_config(
    budget: Budget,
    size: (usize, usize),
    camera: &str,
    seed: u64,
) -> PoseDataConfig {
    let (random_episodes, frames_per_episode, practice_episodes, practice_stride) =
        budget.pick((4, 5, 2, 10), (40, 10, 20, 5), (180, 10, 100, 5));
    PoseDataConfig {
        random_episodes,
        frames_per_episode,
        practice_episodes,
        practice_stride,
        camera: camera.to_string(),
        width: size.0,
        height: size.1,
        seed,
        ..PoseDataConfig::default()
    }
}

/// Pose pre-training epochs.
pub fn pose_epochs(budget: Budget) -> usize {
    budget.pick(1, 8, 15)
}

/// The GPS run settings for `scene` under `budget`.
pub fn gps_config(
    scene: &str,
    budget: Budget,
    after_init: AfterInit,
    seed: u64,
) -> GpsVisionConfig {
    let preset = GpsVisionConfig::for_task(scene);
    let base = GpsVisionConfig {
        after_init,
        seed,
        ..preset.clone()
    };
    match budget {
        Budget::Tiny => GpsVisionConfig {
            demos: 2,
            init_iterations: 1,
            iterations_after_init: 1,
            samples: 2,
            test_instances: 2,
            head: HeadTrainConfig {
                epochs: 2,
                ..HeadTrainConfig::default()
            },
            ..base
        },
        Budget::Small => GpsVisionConfig {
            iterations_after_init: if preset.iterations_after_init > 5 {
                8
            } else {
                3
            },
            samples: 5,
            test_instances: 10,
            ..base
        },
        Budget::Full => base,
    }
}
