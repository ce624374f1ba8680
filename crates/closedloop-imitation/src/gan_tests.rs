//! The adversarial loop end to end on the reacher: GAIL moves the generator towards an
//! expert whose behaviour is unmistakable (a constant torque), and the intention GAN's
//! diagnostics are reported every iteration.

use crate::batch::Pairs;
use crate::gan::{GanConfig, train_gan};
use crate::tasks::{MultiReacher, MultiReacherConfig};
use closedloop_core::Env;
use closedloop_rl::{OnPolicyConfig, PpoConfig, TrpoConfig};
use closedloop_sim::Scene;

const EXPERT: [f64; 2] = [0.6, -0.6];

/// The reacher observing joints, fingertip and target positions only: the settings below
/// were measured on it. With the fingertip-to-target offsets observed too, the PPO
/// generator's gap wanders instead of shrinking (0.79, 0.59, 0.70, 0.90, 1.05 after 5, 10,
/// 15, 20, 25 iterations; 0.81, 0.54, 0.91 at 10, 15, 25 with 4 × the batch): with eight
/// spinning-arm episodes the discriminator has more state features to tell them apart by
/// than the actions.
fn tasks(scene: &Scene, n: usize) -> Vec<MultiReacher> {
    let config = MultiReacherConfig {
        observe_offsets: false,
        ..MultiReacherConfig::default()
    };
    (0..n)
        .map(|_| MultiReacher::new(scene, config.clone()).expect("task"))
        .collect()
}

/// The expert's pairs: the constant torque from a few resets.
fn expert(scene: &Scene) -> Pairs {
    let mut env = tasks(scene, 1).pop().expect("task");
    let mut p = Pairs::default();
    for seed in 0..8 {
        let mut x = env.reset(seed).expect("reset");
        for _ in 0..50 {
            p.obs.push(x.clone());
            p.actions.push(EXPERT.to_vec());
            x = env.step(&EXPERT).expect("step").obs;
        }
    }
    p
}

fn ppo() -> PpoConfig {
    PpoConfig {
        steps_per_agent: 100,
        epochs: 5,
        learning_rate: 1e-3,
        ..PpoConfig::default()
    }
}

/// GAIL with `generator` for `iterations`: the mean distance of the generator's mean action
/// to the expert's on the expert's first states of each episode (the constant torque
/// later spins the arm to joint angles the generator never visits; the intention input is
/// the one-hot 1). An untrained policy acts ≈ 0: a gap of ≈ 0.85.
fn gail_gap(generator: OnPolicyConfig, iterations: usize) -> f64 {
    let scene = Scene::load("reacher_v1").expect("scene");
    let demo = expert(&scene);
    let config = GanConfig {
        iterations,
        generator,
        ..GanConfig::default()
    };
    let (generator, log) = train_gan(tasks(&scene, 2), &demo, &config, &mut |_| {}).expect("train");
    assert_eq!(log.len(), iterations);
    assert!(
        log.iter().all(|p| p.predictor_loss.is_none()),
        "GAIL has no predictor"
    );
    let policy = generator.policy();
    let gap = |a: &[f64]| ((a[0] - EXPERT[0]).powi(2) + (a[1] - EXPERT[1]).powi(2)).sqrt();
    let early: Vec<&Vec<f64>> = (0..8).flat_map(|e| &demo.obs[50 * e..50 * e + 5]).collect();
    early
        .iter()
        .map(|s| {
            let x: Vec<f64> = s.iter().copied().chain([1.0]).collect();
            let a = policy.act(&x).expect("act");
            gap(&a)
        })
        .sum::<f64>()
        / early.len() as f64
}

#[test]
fn gail_moves_a_ppo_generator_towards_the_expert() {
    let gap = gail_gap(OnPolicyConfig::Ppo(ppo()), 15);
    assert!(gap < 0.5, "mean distance to the expert's action {gap}");
}

#[test]
fn gail_moves_a_trpo_generator_towards_the_expert() {
    // TRPO always takes the full trust-region step, so it needs a larger batch than PPO
    // (whose KL early stop shortens noisy updates). Measured gaps after 15 iterations:
    // 1.6 with 2 × 100 steps per iteration, 0.68 with 2 × 400, under 0.5 with 2 × 1000.
    let trpo = TrpoConfig {
        steps_per_agent: 1000,
        max_kl: 0.01,
        ..TrpoConfig::default()
    };
    let gap = gail_gap(OnPolicyConfig::Trpo(trpo), 15);
    assert!(gap < 0.5, "mean distance to the expert's action {gap}");
}

#[test]
fn the_intention_gan_reports_its_diagnostics() {
    let scene = Scene::load("reacher_v1").expect("scene");
    let config = GanConfig {
        iterations: 2,
        latent: Some("categorical:2".parse().expect("latent")),
        generator: OnPolicyConfig::Ppo(PpoConfig {
            steps_per_agent: 50,
            epochs: 1,
            ..PpoConfig::default()
        }),
        ..GanConfig::default()
    };
    let (_, log) =
        train_gan(tasks(&scene, 2), &expert(&scene), &config, &mut |_| {}).expect("train");
    for p in &log {
        let l = p.predictor_loss.expect("predictor loss");
        assert!(l.is_finite() && l > 0.0, "{l}");
        let d = p.discriminator;
        assert!(
            (0.0..=1.0).contains(&d.expert_accuracy) && (0.0..=1.0).contains(&d.generator_accuracy)
        );
    }
    assert!(
        log[1].discriminator.noise_std < log[0].discriminator.noise_std,
        "noise anneals"
    );
    // A task of other dimensions than the expert's pairs: refused.
    let wrong = Pairs {
        obs: vec![vec![0.0; 3]],
        actions: vec![vec![0.0; 2]],
    };
    assert!(train_gan(tasks(&scene, 1), &wrong, &config, &mut |_| {}).is_err());
}
