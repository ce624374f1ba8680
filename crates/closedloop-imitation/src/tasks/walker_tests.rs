//! Tests of the walker task: its widths, that it falls without control, that each skill's
//! reward points its own way, and how an episode's skill is read off.

use super::*;

fn walker(skill: Option<usize>) -> Walker {
    let scene = Scene::load("walker2d_v1").expect("scene");
    Walker::new(
        &scene,
        WalkerConfig {
            skill,
            ..WalkerConfig::default()
        },
    )
    .expect("task")
}

#[test]
fn has_gyms_widths_and_falls_without_control() {
    let mut w = walker(Some(0));
    assert_eq!(w.spec().observation.dim(), 17);
    assert_eq!(w.spec().action.dim(), 6);
    assert!((w.spec().dt_s - 0.008).abs() < 1e-12);
    assert_eq!(w.skills(), 3);
    let obs = w.reset(3).expect("reset");
    assert!(
        obs.iter().all(|v| v.abs() < 1e-2),
        "near the standing pose: {obs:?}"
    );
    let mut steps = 0;
    loop {
        let s = w.step(&[0.0; 6]).expect("step");
        steps += 1;
        assert!(s.reward.is_finite());
        if s.outcome.is_done() {
            assert_eq!(s.outcome, closedloop_core::Outcome::Terminated, "it fell");
            break;
        }
    }
    assert!(
        steps < 1000,
        "an unpowered biped falls within 8 s ({steps} steps)"
    );
    assert_eq!(w.achieved(), None);
}

#[test]
fn each_skill_rewards_its_own_motion() {
    let w = walker(None);
    let moving = |vx: f64, lift: f64| {
        let mut w = walker(None);
        w.motion = Motion {
            vx,
            lift,
            ..Motion::default()
        };
        w.skill_rewards(&[0.0; 6])
    };
    let fwd = moving(2.0, 0.0);
    assert!(fwd[0] > fwd[1] && fwd[0] > fwd[2], "{fwd:?}");
    let back = moving(-2.0, 0.0);
    assert!(back[1] > back[0] && back[1] > back[2], "{back:?}");
    let hop = moving(0.0, 0.3);
    assert!(hop[2] > hop[0] && hop[2] > hop[1], "{hop:?}");
    // Without a skill the env pays nothing; torques cost under every skill.
    assert_eq!(w.config.skill, None);
    let still = moving(0.0, 0.0);
    let mut busy = walker(None);
    busy.motion = Motion::default();
    let pushed = busy.skill_rewards(&[1.0; 6]);
    for j in 0..3 {
        assert!((still[j] - pushed[j] - 6e-3).abs() < 1e-12);
    }
}

#[test]
fn an_episode_achieves_the_skill_it_did_as_a_whole() {
    let mut w = walker(None);
    let dt = w.spec().dt_s;
    let mut after = |steps: usize, dx: f64, peak: f64| {
        w.motion = Motion {
            x0: 1.0,
            x: 1.0 + dx,
            steps,
            peak,
            ..Motion::default()
        };
        w.achieved()
    };
    let t = 500.0 * dt;
    assert_eq!(after(500, t, 0.0), Some(0));
    assert_eq!(after(500, -t, 0.3), Some(1));
    assert_eq!(after(500, 0.1 * t, 0.3), Some(2));
    assert_eq!(after(500, 0.1 * t, 0.05), None, "stood still");
    assert_eq!(after(50, t, 0.0), None, "fell too soon");
}

#[test]
fn refuses_a_fourth_skill() {
    let scene = Scene::load("walker2d_v1").expect("scene");
    let err = Walker::new(
        &scene,
        WalkerConfig {
            skill: Some(3),
            ..WalkerConfig::default()
        },
    )
    .err()
    .expect("refused");
    assert!(err.to_string().contains("run backward"), "{err}");
}
