//! The multi-target reacher: its observation layout, its targets, its skill reward.

use super::{MultiReacher, MultiReacherConfig};
use closedloop_core::Env;
use closedloop_sim::Scene;

#[test]
fn targets_are_observed_separated_and_the_skill_reward_is_the_distance() {
    let scene = Scene::load("reacher_v1").expect("scene");
    let config = MultiReacherConfig {
        targets: 4,
        skill: Some(2),
        ..MultiReacherConfig::default()
    };
    let mut env = MultiReacher::new(&scene, config.clone()).expect("env");
    assert_eq!(env.spec().observation.dim(), 6 + 8);
    assert_eq!(env.spec().observation.names[12], "target3:x");
    let obs = env.reset(5).expect("reset");
    let t = env.targets().to_vec();
    assert_eq!(
        &obs[6..],
        t.iter().flatten().copied().collect::<Vec<_>>().as_slice()
    );
    for (a, p) in t.iter().enumerate() {
        assert!(p[0].hypot(p[1]) < 0.2);
        for q in &t[a + 1..] {
            assert!((p[0] - q[0]).hypot(p[1] - q[1]) >= 0.1);
        }
    }
    let step = env.step(&[0.3, -0.2]).expect("step");
    let tip = MultiReacher::fingertip(&step.obs);
    let d = (tip[0] - t[2][0]).hypot(tip[1] - t[2][1]);
    assert!(
        (step.reward - (-d - 1e-3 * 0.13)).abs() < 1e-9,
        "{} vs {d}",
        step.reward
    );
    // The same seed draws the same targets; another seed others.
    env.reset(5).expect("reset");
    assert_eq!(env.targets(), t.as_slice());
    env.reset(6).expect("reset");
    assert_ne!(env.targets(), t.as_slice());
    // No skill: no reward. A skill beyond the targets: refused.
    let mut free = MultiReacher::new(&scene, MultiReacherConfig::default()).expect("env");
    free.reset(0).expect("reset");
    assert_eq!(free.step(&[0.1, 0.1]).expect("step").reward, 0.0);
    let bad = MultiReacherConfig {
        targets: 2,
        skill: Some(2),
        ..MultiReacherConfig::default()
    };
    assert!(MultiReacher::new(&scene, bad).is_err());
}
