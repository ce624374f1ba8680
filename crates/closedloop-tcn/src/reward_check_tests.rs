//! The reward check on the imitation's env: the scripted robot pour transfers beads where
//! holding still does not, and a demonstration that *is* that pour (its own pixel
//! embeddings) makes the pour the best-rewarded script.

use crate::imitate::ImitationConfig;
use crate::model::Embedder;
use crate::motion::SequenceKind;
use crate::reward_check::{Script, check_reward, play};
use crate::tcn_env::TcnEnv;
use closedloop_core::Env;
use closedloop_core::seed::SeedSeq;
use closedloop_sim::Scene;
use closedloop_traj::Condition;
use std::sync::Arc;

#[test]
fn a_demonstration_of_the_scripted_pour_ranks_the_pour_first() {
    let scene = Scene::load("pour_v1").expect("scene");
    let config = ImitationConfig::default();
    let embedder = Arc::new(Embedder::Pixels(4));
    let mut env = TcnEnv::new(
        &scene,
        Arc::clone(&embedder),
        Arc::new(vec![vec![0.0; 48]]),
        config.reward,
        &config.camera,
        config.size,
    )
    .expect("env");
    let condition = Condition::from_seed(config.instance_seed);
    let root = 11;
    let pour = Script::Path(SequenceKind::Pour);
    let (_, beads, demo) =
        play(&mut env, &condition, pour, SeedSeq::new(root).child(0)).expect("pour");
    assert!(
        beads >= 10,
        "the scripted robot pour transfers beads: {beads}"
    );
    assert_eq!(demo.len(), env.spec().max_episode_steps + 1);
    let check = check_reward(&scene, embedder, demo, &config, 1, root).expect("check");
    assert_eq!(check.rollouts.len(), Script::ALL.len());
    let hold = check
        .rollouts
        .iter()
        .find(|r| r.script == Script::Hold)
        .expect("hold");
    assert_eq!(hold.beads, 0, "holding still pours nothing");
    let best = check
        .rollouts
        .iter()
        .max_by(|a, b| a.reward.total_cmp(&b.reward))
        .expect("rollouts");
    assert_eq!(best.script, pour, "{:?}", check.rollouts);
    assert_eq!(check.pour_rank_accuracy, 1.0);
    assert!(check.mean_reward(pour) > check.mean_reward(Script::Hold));
}
