//! A learner restored from a snapshot (and its environments from their saved states)
//! continues exactly as the uninterrupted learner does, for PPO and TRPO.

use crate::engine::{OnPolicy, OnPolicyConfig};
use crate::resume::Snapshot;
use crate::test_envs::envs;
use crate::{PpoConfig, TrpoConfig};
use closedloop_core::Env;
use closedloop_nets::Backend;

fn run(config: &OnPolicyConfig, kill_after: Option<usize>, total: usize) -> Vec<f64> {
    let mut envs = envs("point_mass_v1", config.agents());
    let (obs, act) = {
        let s = envs[0].spec();
        (s.observation.dim(), s.action.dim())
    };
    let mut learner = OnPolicy::new(config, obs, act, Backend::Flex).expect("learner");
    let mut returns = Vec::new();
    let mut i = 0;
    while i < total {
        returns.push(learner.iteration(&mut envs).expect("iteration").mean_return);
        i += 1;
        if Some(i) == kill_after {
            // Save, drop everything, rebuild from the saved data alone.
            let snap = learner.snapshot().expect("snapshot");
            let text = serde_json::to_string(&snap.state).expect("state to JSON");
            let states: Vec<_> = envs.iter().map(|e| e.get_state()).collect();
            drop(learner);
            envs = crate::test_envs::envs("point_mass_v1", config.agents());
            for (e, s) in envs.iter_mut().zip(&states) {
                e.set_state(s).expect("env state");
            }
            learner = OnPolicy::new(config, obs, act, Backend::Flex).expect("learner");
            let snap = Snapshot {
                state: serde_json::from_str(&text).expect("state from JSON"),
                tensors: snap.tensors,
                optimizer: snap.optimizer,
            };
            learner.restore(&snap).expect("restore");
        }
    }
    let mut out = returns;
    for (_, (_, v)) in learner.named_tensors().expect("tensors") {
        out.extend(v.iter().map(|x| f64::from(*x)));
    }
    out
}

#[test]
fn a_restored_learner_continues_bit_for_bit() {
    let ppo = OnPolicyConfig::Ppo(PpoConfig {
        agents: 2,
        steps_per_agent: 30,
        minibatch_per_agent: 10,
        seed: 3,
        ..PpoConfig::default()
    });
    let trpo = OnPolicyConfig::Trpo(TrpoConfig {
        agents: 2,
        steps_per_agent: 30,
        seed: 3,
        ..TrpoConfig::default()
    });
    for config in [ppo, trpo] {
        let straight = run(&config, None, 4);
        let resumed = run(&config, Some(2), 4);
        assert_eq!(straight.len(), resumed.len());
        let same = straight
            .iter()
            .zip(&resumed)
            .all(|(a, b)| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
        assert!(same, "{:?}: resumed run differs", config.agents());
    }
}
