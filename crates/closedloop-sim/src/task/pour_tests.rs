//! The pouring task: the scripted pour moves most beads and the Table 5.3 attributes follow
//! it through the episode.

use super::PourTask;
use crate::{MujocoEnv, Scene};
use closedloop_core::Env;

#[test]
fn scripted_pour_transfers_the_beads_and_the_labels_follow() {
    let scene = Scene::load("pour_v1").expect("scene");
    let mut env = MujocoEnv::new(&scene, &[]).expect("env");
    let task = PourTask::new(env.model()).expect("task");
    env.reset(3).expect("reset");
    let first = task.labels(env.data());
    assert!(
        first.hand_contact,
        "the robot holds the source from the start"
    );
    assert_eq!(first.in_source, task.beads().len());
    assert_eq!((first.angle_class, first.recipient_has_beads), (0, false));
    let mut seen = Vec::new();
    for _ in 0..env.spec().max_episode_steps {
        let a = env.scripted_action();
        env.step(&a).expect("step");
        seen.push(task.labels(env.data()));
    }
    let last = *seen.last().expect("steps");
    eprintln!("{last:?}");
    assert!(env.task().success(env.data()), "{last:?}");
    assert!(seen.iter().any(|l| l.flowing), "beads flowed");
    assert!(!last.flowing, "and stopped");
    assert!(seen.iter().any(|l| l.within_pouring_distance));
    assert!(
        seen.iter().any(|l| l.angle_class == 3),
        "tilted past horizontal"
    );
    assert_eq!(last.angle_class, 0, "upright again");
    // Flowing starts only once the source is tilted.
    let flow = seen.iter().position(|l| l.flowing).expect("flow");
    assert!(seen[flow].angle_class >= 1);
}
