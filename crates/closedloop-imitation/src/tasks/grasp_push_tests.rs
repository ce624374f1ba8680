//! Tests of the gripper-pusher's skills: widths, the two starts, that a closed hand holds
//! the block and an opened one lets it go, each skill's reward, and bad settings.

use super::*;
use crate::tasks::SkillTask;

fn task(config: GraspPushConfig) -> GraspPush {
    let scene = Scene::load("gripper_pusher_v1").expect("scene");
    GraspPush::new(&scene, config).expect("task")
}

/// Zero torques and a gripper command (−1 closed, +1 open).
fn hold(command: f64) -> Vec<f64> {
    vec![0.0, 0.0, 0.0, 0.0, command]
}

#[test]
fn widths_and_the_grasp_start_has_an_empty_hand() {
    let mut t = task(GraspPushConfig::expert(0));
    assert_eq!(t.spec().observation.dim(), SCENE_OBS + 4);
    assert_eq!(t.spec().action.dim(), 5);
    assert_eq!(
        (t.spec().action.low[4], t.spec().action.high[4]),
        (-1.0, 1.0)
    );
    assert_eq!(t.skills(), 2);
    for seed in 0..5 {
        let obs = t.reset(seed).expect("reset");
        assert_eq!(t.started(), 0);
        assert!(!t.grasped(), "seed {seed}: {:?}", t.block_in_hand());
        assert!(obs.iter().all(|v| v.is_finite()));
        let [along, across, _] = t.block_in_hand();
        assert!((obs[SCENE_OBS] - along).abs() < 1e-12);
        assert!((obs[SCENE_OBS + 1] - across).abs() < 1e-12);
    }
}

#[test]
fn a_closed_hand_holds_the_block_and_an_open_one_lets_go() {
    let mut t = task(GraspPushConfig::expert(1));
    for seed in 0..4 {
        t.reset(seed).expect("reset");
        assert_eq!(t.started(), 1);
        assert!(t.grasped(), "seed {seed}: {:?}", t.block_in_hand());
        assert!(t.block_to_goal() > 0.12);
        for _ in 0..20 {
            t.step(&hold(-1.0)).expect("step");
        }
        assert!(t.grasped(), "closed, seed {seed}: {:?}", t.block_in_hand());
        assert_eq!(t.achieved(), None, "the block is not at the goal");
        for _ in 0..20 {
            t.step(&hold(1.0)).expect("step");
        }
        assert!(!t.grasped(), "opened, seed {seed}");
    }
}

#[test]
fn each_skill_rewards_its_own_goal() {
    let mut t = task(GraspPushConfig::expert(1));
    t.reset(2).expect("reset");
    let s = t.step(&hold(-1.0)).expect("step");
    let r = t.skill_rewards(&hold(-1.0));
    assert!((s.reward - r[1]).abs() < 1e-12, "the env pays its skill");
    assert!(
        (r[1] + t.block_to_goal()).abs() < 1e-9,
        "no bonus away from the goal"
    );
    let bonus = GraspPushConfig::default().grasp_bonus;
    assert!(
        r[0] > bonus - 0.02,
        "in hand: grasp pays its bonus ({})",
        r[0]
    );
    // From the grasp start the hand is empty and far from the block.
    let mut g = task(GraspPushConfig::expert(0));
    g.reset(2).expect("reset");
    g.step(&hold(-1.0)).expect("step");
    let r = g.skill_rewards(&hold(-1.0));
    assert!(r[0] < -0.05, "{r:?}");
    // Torques cost, the gripper's command does not.
    let busy = g.skill_rewards(&[1.0, 1.0, 1.0, 1.0, 1.0]);
    assert!((r[0] - busy[0] - 4e-3).abs() < 1e-9, "{r:?} {busy:?}");
}

#[test]
fn the_generators_starts_are_drawn_half_each() {
    let mut t = task(GraspPushConfig::default());
    let starts: Vec<usize> = (0..40)
        .map(|s| {
            t.reset(s).expect("reset");
            t.started()
        })
        .collect();
    let in_hand = starts.iter().filter(|&&s| s == 1).count();
    assert!((10..=30).contains(&in_hand), "{starts:?}");
    let s = t.step(&hold(-1.0)).expect("step");
    assert_eq!(s.reward, 0.0, "no skill, no reward");
}

#[test]
fn a_skill_it_does_not_have_is_refused() {
    let scene = Scene::load("gripper_pusher_v1").expect("scene");
    let err = GraspPush::new(&scene, GraspPushConfig::expert(2))
        .err()
        .expect("refused");
    assert!(err.to_string().contains("push when grasped"), "{err}");
    let bad_start = GraspPushConfig {
        start: Some(2),
        ..GraspPushConfig::expert(0)
    };
    assert!(
        GraspPush::new(&scene, bad_start).is_err(),
        "a start it lacks"
    );
    let limp = GraspPushConfig {
        torque_scale: 0.0,
        ..GraspPushConfig::default()
    };
    assert!(GraspPush::new(&scene, limp).is_err(), "no torque at all");
    let other = Scene::load("reacher_v1").expect("scene");
    assert!(GraspPush::new(&other, GraspPushConfig::default()).is_err());
}
