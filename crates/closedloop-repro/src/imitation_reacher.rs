//! Figs. 6.3–6.4: multi-modal imitation on the reacher with 2 and 4 targets (thesis
//! Sec. 6.6). Per target count: one PPO expert per target; their rollouts pooled and
//! shuffled into one unlabelled demonstration set (the skill is kept for evaluation
//! only); then four generators trained adversarially on it — categorical and continuous
//! latents, each with the intention cost (the intention GAN, λ_I = 1) and without it
//! (λ_I = 0: GAIL with an ignored latent input). Each is evaluated with every intention of
//! its grid held fixed, on the same test resets, for the computed measures: targets
//! covered, mutual information between intention and reached target, and each
//! intention's return under every target's reward normalised between holding still (0)
//! and that target's expert (1). Per-intention evaluations during training give Fig.
//! 6.4's curves. The report is written by `imitation_report`.
//!
//! Not here: the 1-target reacher heat maps of Fig. 6.4 (right, `imitation_single`), the
//! walker (Fig. 6.5) and the gripper-pusher (Fig. 6.6).

use crate::imitation_split::{SplitRule, split_rule};
use crate::{Budget, ReproError};
use closedloop_core::Env;
use closedloop_imitation::demos::Demonstrations;
use closedloop_imitation::evaluate::{
    IntentionRollouts, mean_returns, per_intention, roll_out, skill_score,
};
use closedloop_imitation::expert::{ExpertTraining, short_horizon_ppo, train_expert};
use closedloop_imitation::gan::{GanConfig, GanIteration, GanRun};
use closedloop_imitation::latent::LatentSpec;
use closedloop_imitation::metrics::{Coverage, coverage, normalised_returns, path_separation};
use closedloop_imitation::noise::InstanceNoise;
use closedloop_imitation::reward::GeneratorReward;
use closedloop_imitation::tasks::{MultiReacher, MultiReacherConfig};
use closedloop_imitation::{ImitationError, discriminator::DiscriminatorTraining};
use closedloop_rl::{OnPolicyConfig, Policy, PpoConfig};
use closedloop_sim::Scene;
use serde::Serialize;

/// Sizes of one budget.
pub(crate) struct Protocol {
    pub targets: Vec<usize>,
    pub agents: usize,
    pub steps: usize,
    pub expert_iterations: usize,
    pub demo_episodes: usize,
    pub gan_iterations: usize,
    pub evaluations: usize,
    pub test_episodes: usize,
}

impl Protocol {
    pub(crate) fn of(budget: Budget) -> Self {
        Self {
            targets: budget.pick(vec![2], vec![2], vec![2, 4]),
            agents: budget.pick(2, 8, 16),
            steps: budget.pick(50, 250, 250),
            expert_iterations: budget.pick(2, 150, 250),
            demo_episodes: budget.pick(2, 10, 100),
            // Full: 6 M generator steps, where a 2-target generator first reaches targets
            // from 85 % of test resets (100 iterations, 200 k steps: none).
            gan_iterations: budget.pick(2, 100, 1500),
            evaluations: budget.pick(1, 5, 10),
            test_episodes: budget.pick(2, 10, 20),
        }
    }

    fn ppo(&self, seed: u64) -> PpoConfig {
        PpoConfig {
            agents: self.agents,
            steps_per_agent: self.steps,
            seed,
            ..short_horizon_ppo()
        }
    }
}

/// One generator variant.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Variant {
    pub name: String,
    pub latent: String,
    pub lambda_intention: f64,
}

fn variants(k: usize) -> Vec<Variant> {
    let mut out = Vec::new();
    for latent in [format!("categorical:{k}"), "continuous:1".to_string()] {
        for lambda in [1.0, 0.0] {
            let kind = latent.split(':').next().unwrap_or_default();
            let cost = if lambda > 0.0 { "with" } else { "without" };
            out.push(Variant {
                name: format!("{kind}, {cost} intention cost"),
                latent: latent.clone(),
                lambda_intention: lambda,
            });
        }
    }
    out
}

/// What one expert achieved on the test resets.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct ExpertResult {
    pub skill: usize,
    pub training_seconds: f64,
    pub own_return: f64,
    pub reached: f64,
}

/// Per-intention returns at one point of training.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Checkpoint {
    pub iteration: usize,
    /// Per intention: the best normalised return over the targets.
    pub best_normalised: Vec<f64>,
}

/// One generator's results.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct VariantResult {
    pub variant: Variant,
    pub seconds: f64,
    pub env_steps: usize,
    pub coverage: Coverage,
    /// How two intentions share the targets (two intentions only).
    pub split: Option<SplitRule>,
    /// Mean distance between the two intentions' fingertips at equal steps of the test
    /// resets (m; two intentions only).
    pub separation: Option<f64>,
    pub normalised: Vec<Vec<f64>>,
    pub intentions: Vec<Vec<f64>>,
    pub log: Vec<GanIteration>,
    pub curve: Vec<Checkpoint>,
    /// The first test reset's paths, one per intention, and its targets.
    pub paths: Vec<Vec<Vec<f64>>>,
    pub targets: Vec<[f64; 2]>,
}

/// All results of one target count.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct TargetsResult {
    pub targets: usize,
    pub experts: Vec<ExpertResult>,
    pub demo_pairs: usize,
    pub baseline_returns: Vec<f64>,
    pub expert_returns: Vec<f64>,
    pub variants: Vec<VariantResult>,
}

pub(crate) const TEST_SEED: u64 = 1_000_000;

pub(crate) fn reacher(
    scene: &Scene,
    k: usize,
    skill: Option<usize>,
) -> Result<MultiReacher, ImitationError> {
    MultiReacher::new(
        scene,
        MultiReacherConfig {
            targets: k,
            skill,
            ..MultiReacherConfig::default()
        },
    )
}

pub(crate) fn reacher_err(e: ImitationError) -> ReproError {
    ReproError::Usage(format!("imitation: {e}"))
}

/// The experts' results, their shuffled demonstrations, and the normalisation's two ends
/// (each target's expert return and holding still's, under that target's reward).
pub(crate) struct Experts {
    pub results: Vec<ExpertResult>,
    pub demos: Demonstrations,
    pub expert_returns: Vec<f64>,
    pub baseline: Vec<f64>,
}

/// Experts, demonstrations and the normalisation's two ends for `k` targets.
pub(crate) fn experts(
    scene: &Scene,
    k: usize,
    p: &Protocol,
    seed: u64,
    progress: &dyn Fn(&str),
) -> Result<Experts, ImitationError> {
    let mut test = reacher(scene, k, None)?;
    let mut demos = Demonstrations::default();
    let mut results = Vec::new();
    let mut expert_returns = Vec::new();
    for j in 0..k {
        let t0 = std::time::Instant::now();
        let tasks = (0..p.agents)
            .map(|_| reacher(scene, k, Some(j)))
            .collect::<Result<Vec<_>, _>>()?;
        let training = ExpertTraining {
            iterations: p.expert_iterations,
            optimiser: OnPolicyConfig::Ppo(p.ppo(seed + 17 * j as u64)),
        };
        let (expert, _) = train_expert(tasks, &training, &mut |_| {})?;
        let mut act = |x: &[f64]| -> Result<Vec<f64>, ImitationError> { Ok(expert.act(x)?) };
        let rolled = roll_out(&mut test, &mut act, p.test_episodes, TEST_SEED)?;
        let (own, reached) = skill_score(&rolled, j);
        let std = expert.std()?;
        demos.record(
            &mut test,
            &mut act,
            j,
            p.demo_episodes,
            seed * 1000 + 100 * j as u64,
            &std,
        )?;
        progress(&format!(
            "{k} targets: expert {j} reaches {:.0}% (return {own:.2}; demonstrations with its noise, std {std:.2?})",
            100.0 * reached
        ));
        expert_returns.push(own);
        results.push(ExpertResult {
            skill: j,
            training_seconds: t0.elapsed().as_secs_f64(),
            own_return: own,
            reached,
        });
    }
    let mut still = |_: &[f64]| -> Result<Vec<f64>, ImitationError> { Ok(vec![0.0, 0.0]) };
    let baseline = mean_returns(&roll_out(
        &mut test,
        &mut still,
        p.test_episodes,
        TEST_SEED,
    )?);
    Ok(Experts {
        results,
        demos: demos.shuffled(seed ^ 0x5_4FF1E),
        expert_returns,
        baseline,
    })
}

fn best_normalised(results: &[IntentionRollouts], expert: &[f64], baseline: &[f64]) -> Vec<f64> {
    normalised_returns(results, expert, baseline)
        .iter()
        .map(|row| row.iter().copied().fold(f64::NEG_INFINITY, f64::max))
        .collect()
}

/// Trains and evaluates one generator variant.
#[allow(clippy::too_many_arguments)]
pub(crate) fn generator(
    scene: &Scene,
    k: usize,
    variant: &Variant,
    demos: &Demonstrations,
    ends: (&[f64], &[f64]),
    p: &Protocol,
    seed: u64,
    progress: &dyn Fn(&str),
) -> Result<(VariantResult, Policy), ImitationError> {
    let (expert, baseline) = ends;
    let latent: LatentSpec = variant.latent.parse()?;
    let config = GanConfig {
        iterations: p.gan_iterations,
        latent: Some(latent),
        discriminator: DiscriminatorTraining {
            noise: InstanceNoise {
                anneal_iterations: (p.gan_iterations / 2).max(1),
                ..InstanceNoise::default()
            },
            ..DiscriminatorTraining::default()
        },
        reward: GeneratorReward {
            lambda_intention: variant.lambda_intention,
            ..GeneratorReward::default()
        },
        generator: OnPolicyConfig::Ppo(p.ppo(seed)),
        ..GanConfig::default()
    };
    let tasks = (0..p.agents)
        .map(|_| reacher(scene, k, None))
        .collect::<Result<Vec<_>, _>>()?;
    let t0 = std::time::Instant::now();
    let mut run = GanRun::new(tasks, &demos.pairs, &config)?;
    let mut test = reacher(scene, k, None)?;
    let every = (p.gan_iterations / p.evaluations).max(1);
    let (mut log, mut curve) = (Vec::new(), Vec::new());
    let evaluate = |policy: &Policy, test: &mut MultiReacher, n: usize| {
        per_intention(test, policy, latent, n, TEST_SEED)
    };
    for i in 0..p.gan_iterations {
        log.push(run.iteration()?);
        if (i + 1) % every == 0 && i + 1 < p.gan_iterations {
            let r = evaluate(&run.generator().policy(), &mut test, p.test_episodes.min(5))?;
            curve.push(Checkpoint {
                iteration: i + 1,
                best_normalised: best_normalised(&r, expert, baseline),
            });
        }
    }
    let env_steps = log.last().map_or(0, |l| l.env_steps);
    let policy = run.generator().policy();
    let results = evaluate(&policy, &mut test, p.test_episodes)?;
    curve.push(Checkpoint {
        iteration: p.gan_iterations,
        best_normalised: best_normalised(&results, expert, baseline),
    });
    test.reset(TEST_SEED)
        .map_err(|e| ImitationError::Config(e.to_string()))?;
    let targets = test.targets().to_vec();
    let cov = coverage(&results, k);
    let split = split_rule(&results);
    let separation = match results.as_slice() {
        [a, b] => Some(path_separation(a, b)?),
        _ => None,
    };
    progress(&format!(
        "{k} targets, {}: covers {} of {k} ({:.0} % per reset), MI {:.2} of ln {k}",
        variant.name,
        cov.covered,
        100.0 * cov.per_reset,
        cov.normalised_mi
    ));
    let result = VariantResult {
        variant: variant.clone(),
        seconds: t0.elapsed().as_secs_f64(),
        env_steps,
        normalised: normalised_returns(&results, expert, baseline),
        intentions: results.iter().map(|r| r.intention.clone()).collect(),
        paths: results.iter().map(|r| r.rollouts[0].path.clone()).collect(),
        coverage: cov,
        split,
        separation,
        log,
        curve,
        targets,
    };
    Ok((result, policy))
}

/// Runs the reproduction.
pub fn run(
    budget: Budget,
    seed: u64,
    progress: &dyn Fn(&str),
) -> Result<crate::Report, ReproError> {
    let p = Protocol::of(budget);
    let scene = Scene::load("reacher_v1")?;
    let t0 = std::time::Instant::now();
    let mut all = Vec::new();
    for &k in &p.targets {
        let Experts {
            results: experts,
            demos,
            expert_returns,
            baseline,
        } = experts(&scene, k, &p, seed, progress).map_err(reacher_err)?;
        let variants = variants(k)
            .iter()
            .map(|v| {
                generator(
                    &scene,
                    k,
                    v,
                    &demos,
                    (&expert_returns, &baseline),
                    &p,
                    seed,
                    progress,
                )
                .map(|(result, _)| result)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(reacher_err)?;
        all.push(TargetsResult {
            targets: k,
            experts,
            demo_pairs: demos.len(),
            baseline_returns: baseline,
            expert_returns,
            variants,
        });
    }
    crate::imitation_report::report(budget, seed, &p, &all, t0.elapsed().as_secs_f64())
}
