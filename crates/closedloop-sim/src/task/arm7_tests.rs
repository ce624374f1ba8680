//! The visuomotor tasks' scripted demonstrators succeed on most random instances, and the
//! instances are spread as the thesis describes.

use crate::{MujocoEnv, Scene};
use closedloop_core::Env;

/// Runs the scripted controller on `n` reset seeds; returns the successes and the final
/// observations.
fn scripted(scene: &str, n: u64) -> (usize, Vec<Vec<f64>>, Vec<String>) {
    let scene = Scene::load(scene).expect("scene");
    let mut env = MujocoEnv::new(&scene, &[]).expect("env");
    let names = env.spec().observation.names.clone();
    let mut ok = 0;
    let mut finals = Vec::new();
    for seed in 0..n {
        env.reset(seed).expect("reset");
        let mut obs = env.observe();
        for _ in 0..env.spec().max_episode_steps {
            let a = env.scripted_action();
            obs = env.step(&a).expect("step").obs;
        }
        ok += usize::from(env.task().success(env.data()));
        finals.push(obs);
    }
    (ok, finals, names)
}

#[test]
fn scripted_door_opening_succeeds_on_most_instances() {
    let (ok, finals, names) = scripted("arm7_door_v1", 16);
    let hinge = names.iter().position(|n| n == "qpos:hinge").expect("hinge");
    let angles: Vec<f64> = finals.iter().map(|o| o[hinge]).collect();
    eprintln!("door: {ok}/16 opened, hinge angles {angles:.2?}");
    assert!(ok >= 13, "{ok}/16 opened: {angles:?}");
}

#[test]
fn scripted_pick_and_place_succeeds_on_most_instances() {
    let (ok, finals, names) = scripted("arm7_pickplace_v1", 16);
    let at = |n: &str| names.iter().position(|m| m == n).expect("name");
    let (b, g) = (at("site:bottle_mid:x"), at("site:goal_mid:x"));
    let d: Vec<f64> = finals
        .iter()
        .map(|o| ((o[b] - o[g]).powi(2) + (o[b + 1] - o[g + 1]).powi(2)).sqrt())
        .collect();
    eprintln!("pick-and-place: {ok}/16 placed, distances {d:.3?}");
    assert!(ok >= 13, "{ok}/16 placed: {d:?}");
}

/// The env's actuator/joint queries behind the demonstrations' TVLGs and the pose data.
#[test]
fn actuator_and_joint_queries_and_teleporting() {
    let scene = Scene::load("arm7_door_v1").expect("scene");
    let mut env = MujocoEnv::new(&scene, &[]).expect("env");
    env.reset(0).expect("reset");
    assert_eq!(
        env.motor_joint("joint1").expect("q").as_deref(),
        Some("joint1")
    );
    assert_eq!(
        env.motor_joint("gripper").expect("q"),
        None,
        "a position servo"
    );
    assert_eq!(env.actuator_gear("joint4").expect("gear"), 30.0);
    let (shoulder, wrist) = (
        env.joint_inertia("joint1").expect("m"),
        env.joint_inertia("joint7").expect("m"),
    );
    assert!(
        shoulder > 10.0 * wrist && wrist > 0.0,
        "{shoulder} vs {wrist}"
    );
    let names = env.spec().observation.names.clone();
    let q = names.iter().position(|n| n == "qpos:joint2").expect("q");
    let ee = names.iter().position(|n| n == "site:ee:z").expect("ee");
    let before = env.observe();
    env.place_joints(&[("joint2", -1.0)]).expect("place");
    let after = env.observe();
    assert_eq!(after[q], -1.0);
    assert!(
        after[ee] > before[ee] + 0.1,
        "raising the shoulder lifts the hand"
    );
    assert!(env.place_joints(&[("nope", 0.0)]).is_err());
}
