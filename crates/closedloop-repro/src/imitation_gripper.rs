//! Fig. 6.6: options from the gripper-pusher (thesis Sec. 6.6.3). Two PPO experts on the
//! gripper-pusher's own rewards — grasp the block, and push it to the goal once it is in
//! the hand, each from its own start — rolled out into one shuffled, unlabelled
//! demonstration set; a generator with a two-valued categorical intention trained on it
//! with the intention cost (λ_I = 1) and without it (λ_I = 0); the generator's episodes
//! start from either sub-task's start, half each. Computed per intention: how often it
//! grasps from the grasp start and brings the block to the goal from the in-hand start.
//! The intention that grasps most is the grasping option, the other the pushing one; then
//! Fig. 6.6's test: grasp with the first, switch to the second once the block is held
//! (`closedloop_imitation::switching`), and count the episodes whose block reaches the goal
//! — against the same test with the two experts and with no switch. The first test reset
//! of the switched generator is drawn as a time-lapse (the scene's top camera) and as
//! paths. The thesis shows one time-lapse; the rates are ours.

use crate::frames::Frame;
use crate::imitation_gripper_report::report;
use crate::imitation_report::intention_label;
use crate::imitation_runs::{
    ExpertResult, Experts, Make, Protocol, TEST_SEED, Variant, VariantResult, experts,
    imitation_err, train_variant,
};
use crate::report::Report;
use crate::scatter::Scatter;
use crate::{Budget, ReproError};
use closedloop_imitation::ImitationError;
use closedloop_imitation::evaluate::per_intention;
use closedloop_imitation::expert::manipulation_ppo;
use closedloop_imitation::latent::LatentSpec;
use closedloop_imitation::switching::{
    SwitchRollout, SwitchRule, switch_rates, switch_rollouts, unwatched,
};
use closedloop_imitation::tasks::{GRASP_PUSH_SKILLS, GraspPush, GraspPushConfig};
use closedloop_rl::Policy;
use closedloop_sim::Scene;
use serde::Serialize;

impl Protocol {
    pub(crate) fn gripper(budget: Budget) -> Self {
        Self {
            targets: Vec::new(),
            agents: budget.pick(2, 8, 16),
            steps: budget.pick(32, 250, 250),
            // Full: 1.2 M steps per expert, where the CLI's experts (seed 0) grasped and
            // pushed on 20 of 20 test resets each.
            expert_iterations: budget.pick(2, 60, 300),
            demo_episodes: budget.pick(1, 10, 40),
            // Full: 2 M generator steps.
            gan_iterations: budget.pick(2, 60, 500),
            evaluations: budget.pick(1, 3, 5),
            test_episodes: budget.pick(1, 10, 20),
            base: manipulation_ppo(),
        }
    }
}

/// Frames of the time-lapse and the rendered size.
pub(crate) const FRAMES: usize = 8;
const FRAME_SIZE: (usize, usize) = (320, 240);

/// One switching test's outcome.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct SwitchSummary {
    /// Share of episodes whose block was held long enough to switch.
    pub(crate) switched: f64,
    /// Share whose block ended within 5 cm of the goal.
    pub(crate) success: f64,
    /// Mean final distance of the block from the goal (m).
    pub(crate) final_distance: f64,
}

impl SwitchSummary {
    fn of(r: &[SwitchRollout]) -> Self {
        let (switched, success) = switch_rates(r);
        let final_distance =
            r.iter().map(|x| x.final_distance).sum::<f64>() / r.len().max(1) as f64;
        Self {
            switched,
            success,
            final_distance,
        }
    }
}

/// One generator variant on the gripper-pusher.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct GripperVariant {
    pub(crate) result: VariantResult,
    /// Per intention: [grasps from the grasp start, reaches the goal from the in-hand start].
    pub(crate) sub_tasks: Vec<[f64; 2]>,
    pub(crate) grasp_intention: usize,
    pub(crate) push_intention: usize,
    pub(crate) switched: SwitchSummary,
    /// The grasping intention kept throughout.
    pub(crate) kept: SwitchSummary,
}

/// All results.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct GripperResult {
    pub(crate) experts: Vec<ExpertResult>,
    pub(crate) demo_pairs: usize,
    pub(crate) baseline_returns: Vec<f64>,
    pub(crate) expert_returns: Vec<f64>,
    /// The grasp expert, then the push expert, switched by the same rule.
    pub(crate) experts_switched: SwitchSummary,
    pub(crate) variants: Vec<GripperVariant>,
}

fn task(
    scene: &Scene,
    skill: Option<usize>,
    start: Option<usize>,
) -> Result<GraspPush, ImitationError> {
    GraspPush::new(
        scene,
        GraspPushConfig {
            skill,
            start,
            ..GraspPushConfig::default()
        },
    )
}

/// The generator's mean action with `intention` appended to the observation.
fn with_intention<'a>(
    policy: &'a Policy,
    intention: &'a [f64],
) -> impl FnMut(&[f64]) -> Result<Vec<f64>, ImitationError> + 'a {
    move |obs| {
        let x: Vec<f64> = obs.iter().chain(intention).copied().collect();
        Ok(policy.act(&x)?)
    }
}

/// Per intention of `latent`: the share of test resets of each sub-task's start on which
/// it achieves that sub-task.
fn sub_tasks(
    scene: &Scene,
    policy: &Policy,
    latent: LatentSpec,
    p: &Protocol,
) -> Result<Vec<[f64; 2]>, ImitationError> {
    let mut out = vec![[0.0; 2]; latent.grid().len()];
    for (s, _) in GRASP_PUSH_SKILLS.iter().enumerate() {
        let mut env = task(scene, None, Some(s))?;
        let rolled = per_intention(&mut env, policy, latent, p.test_episodes, TEST_SEED)?;
        for (row, r) in out.iter_mut().zip(&rolled) {
            let hit = r.rollouts.iter().filter(|x| x.achieved == Some(s)).count();
            row[s] = hit as f64 / r.rollouts.len().max(1) as f64;
        }
    }
    Ok(out)
}

/// The switching test from the grasp start, with `watch` on every step.
fn switch_test(
    scene: &Scene,
    first: &mut closedloop_imitation::demos::Actor<'_>,
    second: &mut closedloop_imitation::demos::Actor<'_>,
    episodes: usize,
    watch: &mut closedloop_imitation::switching::Watcher<'_>,
) -> Result<Vec<SwitchRollout>, ImitationError> {
    let mut env = task(scene, None, Some(0))?;
    switch_rollouts(
        &mut env,
        first,
        second,
        SwitchRule::default(),
        episodes,
        TEST_SEED,
        watch,
    )
}

/// The time-lapse and paths of the switched generator's first test reset.
pub(crate) struct Picture {
    pub(crate) frames: Vec<Frame>,
    pub(crate) goal: [f64; 2],
    pub(crate) rollout: SwitchRollout,
}

/// The switching test of `first` → `second`, rendering its first test reset on the way;
/// returns the rollouts and that reset's picture.
fn switch_test_pictured(
    scene: &Scene,
    first: &mut closedloop_imitation::demos::Actor<'_>,
    second: &mut closedloop_imitation::demos::Actor<'_>,
    episodes: usize,
) -> Result<(Vec<SwitchRollout>, Picture), ImitationError> {
    let (mut all, mut goal, mut resets) = (Vec::new(), [0.0; 2], 0);
    let mut watch = |env: &mut GraspPush, t: usize| -> Result<(), ImitationError> {
        resets += usize::from(t == 0);
        if resets > 1 {
            return Ok(());
        }
        let img = env.render("top", FRAME_SIZE.0, FRAME_SIZE.1)?;
        goal = env.goal();
        all.push(Frame {
            width: img.width,
            height: img.height,
            rgb: img.rgb,
        });
        Ok(())
    };
    let rollouts = switch_test(scene, first, second, episodes, &mut watch)?;
    let first_reset = rollouts
        .first()
        .cloned()
        .ok_or_else(|| ImitationError::Config("a switching test of no episodes".into()))?;
    let picture = picture(all, goal, first_reset);
    Ok((rollouts, picture))
}

/// `FRAMES` of the first reset's rendered frames `all`, evenly spaced, the switch among
/// them.
fn picture(all: Vec<Frame>, goal: [f64; 2], rollout: SwitchRollout) -> Picture {
    let n = all.len();
    let mut keep: Vec<usize> = (0..FRAMES).map(|k| k * (n - 1) / (FRAMES - 1)).collect();
    if let Some(s) = rollout.switched_at {
        let nearest = (0..FRAMES)
            .min_by_key(|&k| keep[k].abs_diff(s))
            .unwrap_or(0);
        keep[nearest] = s;
        keep.sort_unstable();
        keep.dedup();
    }
    let frames = keep.into_iter().map(|k| all[k].clone()).collect();
    Picture {
        frames,
        goal,
        rollout,
    }
}

pub(crate) fn paths_plot(name: &str, pic: &Picture) -> Scatter {
    let r = &pic.rollout;
    let cut = r.switched_at.map_or(r.path.len(), |s| s + 1);
    let grip = |range: &[Vec<f64>]| range.iter().map(|q| [q[0], q[1]]).collect::<Vec<_>>();
    Scatter {
        title: format!(
            "gripper-pusher, {name}: test reset 0 (black: the goal), switched at step {:?}",
            r.switched_at
        ),
        groups: vec![
            ("targets".into(), vec![pic.goal]),
            ("grip, grasping intention".into(), grip(&r.path[..cut])),
            (
                "grip, pushing intention".into(),
                grip(&r.path[cut.min(r.path.len())..]),
            ),
            (
                "block".into(),
                r.path.iter().map(|q| [q[2], q[3]]).collect(),
            ),
        ],
        axes: ["x (m)".into(), "y (m)".into()],
    }
}

/// Runs the reproduction.
pub fn run(budget: Budget, seed: u64, progress: &dyn Fn(&str)) -> Result<Report, ReproError> {
    let p = Protocol::gripper(budget);
    let scene = Scene::load("gripper_pusher_v1")?;
    let make: Make<'_, GraspPush> = &|skill| task(&scene, skill, skill);
    let t0 = std::time::Instant::now();
    let Experts {
        results: expert,
        policies,
        demos,
        expert_returns,
        baseline,
    } = experts(make, "gripper", &p, seed, progress).map_err(imitation_err)?;
    let mut grasp = |x: &[f64]| -> Result<Vec<f64>, ImitationError> { Ok(policies[0].act(x)?) };
    let mut push = |x: &[f64]| -> Result<Vec<f64>, ImitationError> { Ok(policies[1].act(x)?) };
    let experts_switched = SwitchSummary::of(
        &switch_test(
            &scene,
            &mut grasp,
            &mut push,
            p.test_episodes,
            &mut unwatched,
        )
        .map_err(imitation_err)?,
    );
    progress(&format!(
        "gripper: experts switched — held {:.0} %, at the goal {:.0} %",
        100.0 * experts_switched.switched,
        100.0 * experts_switched.success
    ));
    let mut variants = Vec::new();
    let mut pictures = Vec::new();
    for lambda in [1.0, 0.0] {
        let variant = Variant {
            name: format!(
                "categorical, {} intention cost",
                if lambda > 0.0 { "with" } else { "without" }
            ),
            latent: format!("categorical:{}", GRASP_PUSH_SKILLS.len()),
            lambda_intention: lambda,
        };
        let ends = (expert_returns.as_slice(), baseline.as_slice());
        let (result, _, policy) =
            train_variant(make, "gripper", &variant, &demos, ends, &p, seed, progress)
                .map_err(imitation_err)?;
        let latent: LatentSpec = variant.latent.parse().map_err(imitation_err)?;
        let sub = sub_tasks(&scene, &policy, latent, &p).map_err(imitation_err)?;
        let by = |s: usize| {
            let sub = &sub;
            move |a: &usize, b: &usize| sub[*a][s].total_cmp(&sub[*b][s]).then(b.cmp(a))
        };
        let g = (0..sub.len()).max_by(by(0)).unwrap_or(0);
        let q = (0..sub.len())
            .filter(|&i| i != g)
            .max_by(by(1))
            .unwrap_or(g);
        let grid = latent.grid();
        let mut first = with_intention(&policy, &grid[g]);
        let mut second = with_intention(&policy, &grid[q]);
        let (rolled, pic) = switch_test_pictured(&scene, &mut first, &mut second, p.test_episodes)
            .map_err(imitation_err)?;
        let switched = SwitchSummary::of(&rolled);
        pictures.push(pic);
        let mut again = with_intention(&policy, &grid[g]);
        let kept = SwitchSummary::of(
            &switch_test(
                &scene,
                &mut first,
                &mut again,
                p.test_episodes,
                &mut unwatched,
            )
            .map_err(imitation_err)?,
        );
        progress(&format!(
            "gripper, {}: {} grasps, {} pushes; switched — at the goal {:.0} % (kept: {:.0} %)",
            variant.name,
            intention_label(&grid[g]),
            intention_label(&grid[q]),
            100.0 * switched.success,
            100.0 * kept.success
        ));
        variants.push(GripperVariant {
            result,
            sub_tasks: sub,
            grasp_intention: g,
            push_intention: q,
            switched,
            kept,
        });
    }
    let all = GripperResult {
        experts: expert,
        demo_pairs: demos.len(),
        baseline_returns: baseline,
        expert_returns,
        experts_switched,
        variants,
    };
    report(
        budget,
        seed,
        &p,
        &all,
        &pictures,
        t0.elapsed().as_secs_f64(),
    )
}
