//! Tests of `MujocoEnv`: the shared `check_env` contract on every scene, observation names,
//! scripted controllers and per-instance overrides.

use super::*;
use closedloop_core::{Rollout, check_env};

fn env(name: &str) -> MujocoEnv {
    MujocoEnv::new(&Scene::load(name).expect("scene"), &[]).expect("env")
}

#[test]
fn every_scene_passes_check_env() {
    for name in [
        "point_mass_v1",
        "reacher_v1",
        "reacher_ref_v1",
        "gripper_pusher_v1",
        "gripper_pusher_ref_v1",
        "door_ref_v1",
        "door_v1",
        "drawer_v1",
        "swing_peg_v1",
    ] {
        check_env(&mut env(name)).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn observation_names_match_the_model() {
    let e = env("reacher_v1");
    assert_eq!(e.spec().observation.names[0], "cos:qpos:joint0");
    assert_eq!(e.spec().observation.names[4], "qvel:joint0");
    assert_eq!(e.spec().action.names, vec!["ctrl:joint0", "ctrl:joint1"]);
    assert!((e.spec().dt_s - 0.02).abs() < 1e-12);
}

/// Both reachers observe fingertip − target; the reference one is Gym's 11 values, and on
/// both the cost's headline distance is the fingertip–target distance in the plane.
#[test]
fn reachers_observe_the_fingertip_to_target_vector() {
    use closedloop_core::ResolvedCost;
    for (name, dim) in [("reacher_v1", 12), ("reacher_ref_v1", 11)] {
        let mut e = env(name);
        let names = e.spec().observation.names.clone();
        assert_eq!(names.len(), dim, "{name}: {names:?}");
        let cost = ResolvedCost::resolve(e.cost_spec(), &names).expect("cost binds");
        e.reset(7).expect("reset");
        let obs = e.step(&[0.3, -0.2]).expect("step").obs;
        let ix = |n: &str| names.iter().position(|m| m == n).expect(n);
        let (dx, dy) = (
            obs[ix("rel:site:fingertip:body:target:x")],
            obs[ix("rel:site:fingertip:body:target:y")],
        );
        let tip = e.data().site_xpos()[0];
        let target = e.data().mocap_pos()[0];
        assert!((dx - (tip[0] - target[0])).abs() < 1e-12, "{name}");
        assert!((dy - (tip[1] - target[1])).abs() < 1e-12, "{name}");
        let d = cost.distance(&obs).expect("a distance term");
        assert!((d - dx.hypot(dy)).abs() < 1e-12, "{name}: {d}");
    }
    let e = env("reacher_ref_v1");
    assert_eq!(e.spec().observation.names[0], "cos:qpos:joint0");
    assert_eq!(e.spec().observation.names[2], "sin:qpos:joint0");
}

/// Learning-free sanity of the scripted controllers: they solve their own tasks.
#[test]
fn scripted_controllers_solve_their_tasks() {
    for (name, episodes, need) in [
        ("point_mass_v1", 5, 5),
        ("reacher_v1", 5, 5),
        ("reacher_ref_v1", 5, 5),
    ] {
        let mut e = env(name);
        let mut solved = 0;
        for seed in 0..episodes {
            e.reset(seed).expect("reset");
            loop {
                let a = e.scripted_action();
                let s = e.step(&a).expect("step");
                if s.outcome.is_done() {
                    solved += usize::from(s.info.success);
                    break;
                }
            }
        }
        assert!(
            solved >= need,
            "{name}: scripted controller solved {solved}/{episodes}"
        );
    }
    // The gripper pusher's scripted controller only approaches the pre-push pose.
    let scene = Scene::load("gripper_pusher_v1").expect("scene");
    let task = crate::task::GripperPusherTask::new(&scene.model).expect("task");
    let mut e = env("gripper_pusher_v1");
    let mut reached = 0;
    for seed in 0..5 {
        e.reset(seed).expect("reset");
        while !e
            .step(&e.scripted_action())
            .expect("step")
            .outcome
            .is_done()
        {}
        let p = task.pre_push_point(e.data());
        let x = e.data().site_xpos()[e
            .model()
            .name_to_id(mujoco_rs::prelude::MjtObjBase::mjOBJ_SITE, "grip")
            .expect("grip")];
        reached += usize::from((x[0] - p[0]).hypot(x[1] - p[1]) < 0.03);
    }
    // Zero or random controls reach it in none of these episodes.
    assert!(reached >= 3, "gripper pusher approach reached {reached}/5");
    let mut e = env("point_mass_v1");
    let t = Rollout::run(
        &mut e,
        &mut |_o: &[f64], _t: usize| vec![0.0, 0.0],
        1,
        Some(10),
    )
    .expect("rollout");
    assert_eq!(t.len(), 10);
    assert_eq!(t.observations.len(), 11);
}

#[test]
fn overrides_change_the_dynamics_of_one_instance_only() {
    let scene = Scene::load("point_mass_v1").expect("scene");
    let heavy: Override = "joint.damping:x=20".parse().expect("parses");
    let mut a = MujocoEnv::new(&scene, &[]).expect("env");
    let mut b = MujocoEnv::new(&scene, &[heavy]).expect("env");
    a.reset(0).expect("reset");
    b.reset(0).expect("reset");
    let (mut sa, mut sb) = (Vec::new(), Vec::new());
    for _ in 0..10 {
        sa = a.step(&[1.0, 0.0]).expect("step").obs;
        sb = b.step(&[1.0, 0.0]).expect("step").obs;
    }
    assert!(
        sa[2] > 2.0 * sb[2],
        "damped x velocity {} vs {}",
        sb[2],
        sa[2]
    );
    assert_eq!(
        scene.model.dof_damping()[0],
        0.5,
        "the shared model is untouched"
    );
}
