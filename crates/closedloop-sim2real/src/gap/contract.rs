//! What a diagnosis needs of its data before anything is simulated: a seeded
//! train / held-out split with both parts non-empty, every actuated joint observed (by
//! position or velocity), and episodes longer than the burn-in plus one shooting segment.
//!
//! The burn-in keeps unknown pre-recording history out of the fit and the score: the
//! first frames of an episode are simulated but neither anchored nor scored, for as long
//! as the longest delay any candidate may take (and the velocity window where joints are
//! observed by position only). It does not check the dataset's own format
//! ([`crate::recorded`] does).

use super::effects::{Candidate, Effect};
use super::velocity::{VELOCITY_WINDOW, position_only};
use crate::Sim2RealError;
use crate::recorded::RealData;
use closedloop_sim::Scene;

/// Splits episode positions `0..n` into (train, held-out), held-out ≈ `share` of them,
/// by a seeded shuffle.
pub fn split(n: usize, share: f64, seed: u64) -> Result<(Vec<usize>, Vec<usize>), Sim2RealError> {
    let held = (share * n as f64).round() as usize;
    if held == 0 {
        return Err(Sim2RealError::Config(format!(
            "the held-out split is empty: {n} episode(s) × holdout {share} rounds to 0; record more episodes or raise --holdout"
        )));
    }
    if held >= n {
        return Err(Sim2RealError::Config(format!(
            "no training episodes: holdout {share} of {n} episode(s) leaves none to fit on"
        )));
    }
    let mut order: Vec<usize> = (0..n).collect();
    let mut rng = closedloop_core::seed::rng_from_seed(seed);
    use rand::seq::SliceRandom;
    order.shuffle(&mut rng);
    let mut heldout = order[..held].to_vec();
    let mut train = order[held..].to_vec();
    heldout.sort_unstable();
    train.sort_unstable();
    Ok((train, heldout))
}

/// The burn-in (frames): as long as the longest delay any candidate may take, and the
/// velocity window where joints are observed by position only.
pub fn burn_in(cands: &[Candidate], data: &RealData) -> usize {
    let frame_s = 1.0 / data.fps;
    let delay = cands
        .iter()
        .filter(|c| matches!(c.effect, Effect::ActuatorDelay | Effect::SensorDelay))
        .map(|c| c.bounds.1)
        .fold(0.0f64, f64::max);
    let mut frames = (delay / frame_s - 1e-9).ceil().max(0.0) as usize;
    if !position_only(&data.names).is_empty() {
        frames = frames.max(VELOCITY_WINDOW - 1);
    }
    frames
}

/// Every actuated hinge/slide joint must be observed, by position or velocity: the
/// re-simulation cannot otherwise set (or estimate) its state at an anchor.
pub fn check_observed(scene: &Scene, data: &RealData) -> Result<(), Sim2RealError> {
    let driven: Vec<usize> = closedloop_sim::elements::actuators(&scene.model)
        .iter()
        .filter_map(|a| a.joint)
        .collect();
    let joints = closedloop_sim::elements::joints(&scene.model);
    for j in joints
        .iter()
        .filter(|j| driven.contains(&j.id))
        .map(|j| &j.name)
    {
        let seen = |k: &str| data.names.iter().any(|n| *n == format!("{k}:{j}"));
        if !seen("qpos") && !seen("qvel") {
            return Err(Sim2RealError::Reality {
                reality: data.label.clone(),
                reason: format!(
                    "actuated joint '{j}' is observed neither by position (qpos:{j}) nor by velocity (qvel:{j}); the re-simulation needs at least its position to set or estimate its state"
                ),
            });
        }
    }
    Ok(())
}

/// The shortest episode must hold the burn-in plus one segment of the shortest horizon
/// tried (`min_horizon` frames).
pub fn check_length(
    data: &RealData,
    burn: usize,
    min_horizon: usize,
) -> Result<usize, Sim2RealError> {
    let shortest = data.episodes.iter().map(|e| e.obs.len()).min().unwrap_or(0);
    if shortest <= burn + min_horizon {
        return Err(Sim2RealError::Reality {
            reality: data.label.clone(),
            reason: format!(
                "the shortest episode has {shortest} frames; the diagnosis needs more than the {burn}-frame burn-in (the longest candidate delay{}) plus one {min_horizon}-frame segment",
                if position_only(&data.names).is_empty() {
                    ""
                } else {
                    " or the velocity window"
                }
            ),
        });
    }
    Ok(shortest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gap::effects::catalog;
    use crate::gap::scales::DataScales;
    use crate::recorded::RealEpisode;

    fn data(names: &[&str], frames: usize) -> RealData {
        RealData {
            label: "t".into(),
            names: names.iter().map(|n| n.to_string()).collect(),
            fps: 50.0,
            frame_skip: 10,
            episodes: vec![RealEpisode {
                index: 0,
                obs: (0..frames)
                    .map(|f| vec![0.01 * f as f64; names.len()])
                    .collect(),
                actions: vec![vec![0.0; 3]; frames],
                initial_qpos: None,
                initial_qvel: None,
                anchor_obs: None,
            }],
        }
    }

    #[test]
    fn an_unobserved_actuated_joint_and_short_episodes_are_refused() {
        let scene = Scene::load("gap_arm_v1").expect("scene");
        let full = [
            "qpos:shoulder_yaw",
            "qpos:shoulder_pitch",
            "qpos:elbow",
            "qvel:shoulder_yaw",
        ];
        check_observed(&scene, &data(&full, 30)).expect("positions suffice");
        let e = check_observed(&scene, &data(&full[..2], 30))
            .expect_err("elbow unobserved")
            .to_string();
        assert!(e.contains("'elbow'") && e.contains("qpos:elbow"), "{e}");
        // Burn-in: the longest candidate delay (0.25 s at 50 Hz → 13 frames); the
        // position-only joints' velocity window is shorter.
        let d = data(&full, 30);
        let cands = catalog(&scene, &d.names, &DataScales::measure(&scene, &d));
        let burn = burn_in(&cands, &d);
        assert_eq!(burn, 13);
        assert_eq!(check_length(&d, burn, 5).expect("long enough"), 30);
        let e = check_length(&data(&full, 18), burn, 5)
            .expect_err("too short")
            .to_string();
        assert!(
            e.contains("18 frames")
                && e.contains("13-frame burn-in")
                && e.contains("velocity window"),
            "{e}"
        );
    }
}
