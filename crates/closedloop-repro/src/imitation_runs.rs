//! The parts chapter 6's reproductions share, for any multi-skill task (the reacher of
//! Figs. 6.3–6.4, the walker of Fig. 6.5): one PPO expert per skill evaluated on fixed test
//! resets and rolled out into one shuffled, unlabelled demonstration set, the
//! normalisation's two ends (each skill's expert return and a zero action's, under that
//! skill's reward), and one generator variant trained adversarially and evaluated with
//! every intention of its grid held fixed, with per-intention evaluations during
//! training. Task geometry (the reacher's targets, its split rule) stays with the callers.

use crate::ReproError;
use closedloop_imitation::ImitationError;
use closedloop_imitation::demos::Demonstrations;
use closedloop_imitation::discriminator::DiscriminatorTraining;
use closedloop_imitation::evaluate::{
    IntentionRollouts, mean_returns, per_intention, roll_out, skill_score,
};
use closedloop_imitation::expert::{ExpertTraining, train_expert};
use closedloop_imitation::gan::{GanConfig, GanIteration, GanRun};
use closedloop_imitation::latent::LatentSpec;
use closedloop_imitation::metrics::{Coverage, coverage, normalised_returns, path_separation};
use closedloop_imitation::noise::InstanceNoise;
use closedloop_imitation::reward::GeneratorReward;
use closedloop_imitation::tasks::SkillTask;
use closedloop_rl::{OnPolicyConfig, Policy, PpoConfig};
use serde::Serialize;

/// Sizes of one budget.
pub(crate) struct Protocol {
    /// Target counts (reacher only; empty otherwise).
    pub targets: Vec<usize>,
    pub agents: usize,
    pub steps: usize,
    pub expert_iterations: usize,
    pub demo_episodes: usize,
    pub gan_iterations: usize,
    pub evaluations: usize,
    pub test_episodes: usize,
    /// The PPO settings of experts and generators (agents, steps and seed set per run).
    pub base: PpoConfig,
}

impl Protocol {
    pub(crate) fn ppo(&self, seed: u64) -> PpoConfig {
        PpoConfig {
            agents: self.agents,
            steps_per_agent: self.steps,
            seed,
            ..self.base.clone()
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
    /// Per intention: the best normalised return over the skills.
    pub best_normalised: Vec<f64>,
    /// Per intention and skill: the normalised return.
    pub normalised: Vec<Vec<f64>>,
}

/// One generator's results.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct VariantResult {
    pub variant: Variant,
    pub seconds: f64,
    pub env_steps: usize,
    pub coverage: Coverage,
    /// How two intentions share the targets (two-intention reachers only).
    pub split: Option<crate::imitation_split::SplitRule>,
    /// Mean distance between the two intentions' plotted points at equal steps of the test
    /// resets (m; two intentions only).
    pub separation: Option<f64>,
    pub normalised: Vec<Vec<f64>>,
    pub intentions: Vec<Vec<f64>>,
    pub log: Vec<GanIteration>,
    pub curve: Vec<Checkpoint>,
    /// The first test reset's paths, one per intention, and its targets (reacher only).
    pub paths: Vec<Vec<Vec<f64>>>,
    pub targets: Vec<[f64; 2]>,
}

pub(crate) const TEST_SEED: u64 = 1_000_000;

pub(crate) fn imitation_err(e: ImitationError) -> ReproError {
    ReproError::Usage(format!("imitation: {e}"))
}

/// A task of the experiment: `make(Some(j))` rewards skill j, `make(None)` nothing.
pub(crate) type Make<'a, E> = &'a dyn Fn(Option<usize>) -> Result<E, ImitationError>;

/// The experts' results, their shuffled demonstrations, and the normalisation's two ends.
pub(crate) struct Experts {
    pub results: Vec<ExpertResult>,
    /// The trained experts, in skill order.
    pub policies: Vec<Policy>,
    pub demos: Demonstrations,
    pub expert_returns: Vec<f64>,
    pub baseline: Vec<f64>,
}

/// One expert per skill of `make`'s task, labelled `label` in progress lines. Each
/// skill's expert is tested, recorded and given its zero-action baseline on `make(Some(j))`
/// (the gripper-pusher's skills start from different states).
pub(crate) fn experts<E: SkillTask + Send>(
    make: Make<'_, E>,
    label: &str,
    p: &Protocol,
    seed: u64,
    progress: &dyn Fn(&str),
) -> Result<Experts, ImitationError> {
    let skills = make(None)?.skills();
    let mut demos = Demonstrations::default();
    let (mut results, mut policies) = (Vec::new(), Vec::new());
    let (mut expert_returns, mut baseline) = (Vec::new(), Vec::new());
    for j in 0..skills {
        let mut test = make(Some(j))?;
        let t0 = std::time::Instant::now();
        let tasks = (0..p.agents)
            .map(|_| make(Some(j)))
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
            "{label}: expert {j} achieves its skill on {:.0}% (return {own:.2}; demonstrations with its noise, std {std:.2?})",
            100.0 * reached
        ));
        expert_returns.push(own);
        results.push(ExpertResult {
            skill: j,
            training_seconds: t0.elapsed().as_secs_f64(),
            own_return: own,
            reached,
        });
        let zero = vec![0.0; test.spec().action.dim()];
        let mut still = |_: &[f64]| -> Result<Vec<f64>, ImitationError> { Ok(zero.clone()) };
        let still = roll_out(&mut test, &mut still, p.test_episodes, TEST_SEED)?;
        baseline.push(mean_returns(&still)[j]);
        policies.push(expert);
    }
    Ok(Experts {
        results,
        policies,
        demos: demos.shuffled(seed ^ 0x5_4FF1E),
        expert_returns,
        baseline,
    })
}

fn checkpoint(
    iteration: usize,
    results: &[IntentionRollouts],
    ends: (&[f64], &[f64]),
) -> Checkpoint {
    let normalised = normalised_returns(results, ends.0, ends.1);
    Checkpoint {
        iteration,
        best_normalised: normalised
            .iter()
            .map(|row| row.iter().copied().fold(f64::NEG_INFINITY, f64::max))
            .collect(),
        normalised,
    }
}

/// Trains one generator variant on `make(None)` tasks and evaluates it; returns its
/// results (targets and split left empty), its final per-intention rollouts and policy.
#[allow(clippy::too_many_arguments)]
pub(crate) fn train_variant<E: SkillTask + Send>(
    make: Make<'_, E>,
    label: &str,
    variant: &Variant,
    demos: &Demonstrations,
    ends: (&[f64], &[f64]),
    p: &Protocol,
    seed: u64,
    progress: &dyn Fn(&str),
) -> Result<(VariantResult, Vec<IntentionRollouts>, Policy), ImitationError> {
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
        .map(|_| make(None))
        .collect::<Result<Vec<_>, _>>()?;
    let t0 = std::time::Instant::now();
    let mut run = GanRun::new(tasks, &demos.pairs, &config)?;
    let mut test = make(None)?;
    let skills = test.skills();
    let every = (p.gan_iterations / p.evaluations).max(1);
    let (mut log, mut curve) = (Vec::new(), Vec::new());
    for i in 0..p.gan_iterations {
        log.push(run.iteration()?);
        if (i + 1) % every == 0 && i + 1 < p.gan_iterations {
            let policy = run.generator().policy();
            let n = p.test_episodes.min(5);
            let r = per_intention(&mut test, &policy, latent, n, TEST_SEED)?;
            curve.push(checkpoint(i + 1, &r, ends));
        }
    }
    let env_steps = log.last().map_or(0, |l| l.env_steps);
    let policy = run.generator().policy();
    let results = per_intention(&mut test, &policy, latent, p.test_episodes, TEST_SEED)?;
    let last = checkpoint(p.gan_iterations, &results, ends);
    let normalised = last.normalised.clone();
    curve.push(last);
    let cov = coverage(&results, skills);
    let separation = match results.as_slice() {
        [a, b] => Some(path_separation(a, b)?),
        _ => None,
    };
    progress(&format!(
        "{label}, {}: covers {} of {skills} ({:.0} % per reset), MI {:.2} of ln {skills}",
        variant.name,
        cov.covered,
        100.0 * cov.per_reset,
        cov.normalised_mi
    ));
    let result = VariantResult {
        variant: variant.clone(),
        seconds: t0.elapsed().as_secs_f64(),
        env_steps,
        normalised,
        intentions: results.iter().map(|r| r.intention.clone()).collect(),
        paths: results.iter().map(|r| r.rollouts[0].path.clone()).collect(),
        coverage: cov,
        split: None,
        separation,
        log,
        curve,
        targets: Vec::new(),
    };
    Ok((result, results, policy))
}
