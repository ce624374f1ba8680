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
    assert_eq!(env.spec().observation.dim(), 6 + 8 + 8);
    assert_eq!(env.spec().observation.names[12], "target3:x");
    assert_eq!(env.spec().observation.names[21], "target3:dy");
    let obs = env.reset(5).expect("reset");
    let t = env.targets().to_vec();
    assert_eq!(
        &obs[6..14],
        t.iter().flatten().copied().collect::<Vec<_>>().as_slice()
    );
    let tip = MultiReacher::fingertip(&obs);
    for (j, p) in t.iter().enumerate() {
        assert!((obs[14 + 2 * j] - (p[0] - tip[0])).abs() < 1e-12);
        assert!((obs[15 + 2 * j] - (p[1] - tip[1])).abs() < 1e-12);
    }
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

#[test]
fn the_latent_env_carries_the_intention_records_and_takes_the_slot_reward() {
    use crate::latent::LatentSpec;
    use crate::latent_env::{LatentEnv, PairReward, Recorded};
    use std::sync::{Arc, Mutex, RwLock};

    /// r = the intention's index: which intention the reward saw.
    struct WhichIntention;
    impl PairReward for WhichIntention {
        fn reward(&self, obs: &[f64], action: &[f64], i: &[f64]) -> f64 {
            assert_eq!((obs.len(), action.len()), (6 + 8, 2));
            i.iter().position(|v| *v == 1.0).map_or(-1.0, |k| k as f64)
        }
    }
    let scene = Scene::load("reacher_v1").expect("scene");
    let task = MultiReacher::new(&scene, MultiReacherConfig::default()).expect("env");
    let slot = Arc::new(RwLock::new(None));
    let record = Arc::new(Mutex::new(Recorded::default()));
    let latent: LatentSpec = "categorical:3".parse().expect("latent");
    let mut env = LatentEnv::new(task, latent, slot.clone(), record.clone());
    assert_eq!(env.spec().observation.dim(), 14 + 3);
    let obs = env.reset(1).expect("reset");
    assert_eq!(&obs[14..], env.intention());
    // Without a reward in the slot: the task's (0 without a skill).
    assert_eq!(env.step(&[0.1, 0.0]).expect("step").reward, 0.0);
    *slot.write().expect("slot") = Some(Arc::new(WhichIntention) as Arc<dyn PairReward>);
    let k = env
        .intention()
        .iter()
        .position(|v| *v == 1.0)
        .expect("one-hot") as f64;
    let step = env.step(&[0.0, 0.1]).expect("step");
    assert_eq!(step.reward, k);
    assert_eq!(step.obs.len(), 17);
    env.fix_intention(Some(vec![0.0, 0.0, 1.0]));
    env.reset(2).expect("reset");
    assert_eq!(env.step(&[0.0, 0.0]).expect("step").reward, 2.0);
    let rec = record.lock().expect("record");
    assert_eq!((rec.pairs.len(), rec.intentions.len()), (3, 3));
    assert_eq!(
        rec.pairs.obs[0],
        obs[..14].to_vec(),
        "s is the state before the step"
    );
    assert_eq!(rec.intentions[2], vec![0.0, 0.0, 1.0]);
    // Different reset seeds draw different intentions (over a few tries).
    let draws: std::collections::BTreeSet<usize> = (0..20)
        .map(|s| {
            env.fix_intention(None);
            env.reset(100 + s).expect("reset");
            env.intention()
                .iter()
                .position(|v| *v == 1.0)
                .expect("one-hot")
        })
        .collect();
    assert_eq!(draws.len(), 3);
    // PPO learns π(a | s, i) on it as on any env, from the slot's reward.
    drop(rec);
    let cfg = closedloop_rl::PpoConfig {
        agents: 2,
        steps_per_agent: 50,
        epochs: 1,
        ..closedloop_rl::PpoConfig::default()
    };
    let mut ppo = closedloop_rl::Ppo::new(cfg, 13, 2, closedloop_nets::Backend::Flex).expect("ppo");
    let mut envs: Vec<_> = (0..2)
        .map(|_| {
            let task = MultiReacher::new(&scene, MultiReacherConfig::default()).expect("env");
            LatentEnv::new(task, latent, slot.clone(), record.clone())
        })
        .collect();
    let stats = ppo.iteration(&mut envs).expect("iteration");
    assert!(stats.mean_return.is_finite());
    assert_eq!(record.lock().expect("record").pairs.len(), 3 + 100);
}

/// A state taken mid-episode and restored into another env of the same task (reset to
/// another episode) continues exactly: the task's own episode values (reacher targets,
/// walker motion statistics, grasp-push start) travel with the simulator state.
#[test]
fn every_task_state_restores_the_episode_not_only_the_simulator() {
    use super::{GraspPush, GraspPushConfig, Walker, WalkerConfig};
    fn check<E: Env>(mut a: E, mut b: E, action: &[f64]) {
        a.reset(3).expect("reset");
        for _ in 0..5 {
            a.step(action).expect("step");
        }
        b.reset(11).expect("reset");
        b.set_state(&a.get_state()).expect("set_state");
        // (Not `observe()` right after: a step's observation reads MuJoCo's kinematics of
        // the step's last substep start, a restored state's the state itself.)
        for _ in 0..5 {
            let (sa, sb) = (a.step(action).expect("a"), b.step(action).expect("b"));
            assert_eq!((sa.obs, sa.reward), (sb.obs, sb.reward));
        }
    }
    let reacher = Scene::load("reacher_v1").expect("scene");
    let rc = MultiReacherConfig {
        targets: 3,
        skill: Some(1),
        ..MultiReacherConfig::default()
    };
    check(
        MultiReacher::new(&reacher, rc.clone()).expect("env"),
        MultiReacher::new(&reacher, rc).expect("env"),
        &[0.3, -0.2],
    );
    let walker = Scene::load("walker2d_v1").expect("scene");
    let wc = WalkerConfig {
        skill: Some(2),
        ..WalkerConfig::default()
    };
    let w = Walker::new(&walker, wc.clone()).expect("env");
    let du = w.spec().action.dim();
    check(w, Walker::new(&walker, wc).expect("env"), &vec![0.2; du]);
    let gripper = Scene::load("gripper_pusher_v1").expect("scene");
    let gc = GraspPushConfig {
        skill: Some(0),
        ..GraspPushConfig::default()
    };
    let g = GraspPush::new(&gripper, gc.clone()).expect("env");
    let du = g.spec().action.dim();
    check(
        g,
        GraspPush::new(&gripper, gc).expect("env"),
        &vec![0.1; du],
    );
}
