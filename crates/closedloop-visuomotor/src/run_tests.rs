//! A tiny visuomotor PI-GPS run: both phases execute, the policy's inputs exclude the
//! object, and a run resumed from its JSON continues exactly as an uninterrupted one.

use crate::config::GpsVisionConfig;
use crate::demos;
use crate::run::GpsVisionRun;
use crate::visual_env::{Timers, VisualEnv};
use crate::visual_env_tests::small_trunk;
use closedloop_core::{Env, ResolvedCost};
use closedloop_sim::{MujocoEnv, Scene};
use std::sync::Arc;

#[test]
fn tiny_run_goes_through_both_phases_and_resumes_exactly() {
    let scene = Scene::load("arm7_door_v1").expect("scene");
    let (demos, _) = demos::record(&scene, 2, 10, 1).expect("demos");
    let trunk = small_trunk(25, 8);
    let timers = Arc::new(Timers::default());
    let mut envs: Vec<VisualEnv> = (0..2)
        .map(|_| VisualEnv::new(&scene, "shoulder", trunk.clone(), timers.clone()).expect("env"))
        .collect();
    let mut base = MujocoEnv::new(&scene, &[]).expect("env");
    let cost = ResolvedCost::resolve(&base.task().cost(), &envs[0].spec().observation.names)
        .expect("cost");
    let config = GpsVisionConfig {
        demos: 2,
        init_iterations: 1,
        iterations_after_init: 2,
        samples: 2,
        test_instances: 2,
        eval_every: 2,
        curriculum_start: Some(0.5),
        head: crate::HeadTrainConfig {
            epochs: 2,
            ..Default::default()
        },
        ..GpsVisionConfig::default()
    };
    let mut run = GpsVisionRun::new(&scene, config, &trunk, &demos, &envs[0]).expect("run");
    // The head reads robot state and points only: no handle, door or IMU dimension.
    let names = &envs[0].spec().observation.names;
    let inputs = run.policy.inputs().clone();
    for &i in inputs
        .state
        .iter()
        .chain(&inputs.points)
        .chain(&inputs.first_points)
    {
        let n = &names[i];
        assert!(
            !(n.contains("handle") || n.contains("hinge") || n.contains("imu")),
            "the policy sees {n}"
        );
    }
    run.iterate(&mut envs, &mut base, &cost, &timers)
        .expect("init iteration");
    let saved = serde_json::to_string(&run).expect("save");
    let r = run
        .iterate(&mut envs, &mut base, &cost, &timers)
        .expect("global iteration");
    assert_eq!(r.phase, "global");
    assert_eq!(r.curriculum, Some(0.5));
    assert!(r.test.is_some(), "evaluated every 2nd iteration");
    assert!(r.timing.frames > 0 && r.stats.policy_loss.is_some_and(f64::is_finite));
    run.iterate(&mut envs, &mut base, &cost, &timers)
        .expect("last iteration");
    assert!(run.done());
    assert_eq!(run.history[2].curriculum, Some(1.0));

    let mut resumed: GpsVisionRun = serde_json::from_str(&saved).expect("load");
    resumed.trainer.after_load();
    resumed
        .iterate(&mut envs, &mut base, &cost, &timers)
        .expect("resumed");
    resumed
        .iterate(&mut envs, &mut base, &cost, &timers)
        .expect("resumed");
    for (a, b) in run.history.iter().zip(&resumed.history) {
        assert_eq!(a.stats.cost, b.stats.cost, "iteration {}", a.iteration);
        assert_eq!(a.test, b.test);
    }
}
