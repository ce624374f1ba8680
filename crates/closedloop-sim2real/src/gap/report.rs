//! The diagnosis' machine-readable result (`report.json`) and its corrected-effects file
//! (`corrected.json`). Field names are the contract; everything else is extra.

use super::bootstrap::TestResult;
use super::effects::Effect;
use super::locate::Where;
use super::noise_model::NoiseModel;
use closedloop_sim::Override;
use serde::{Deserialize, Serialize};

/// One fitted candidate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CandidateResult {
    /// Library name.
    pub effect: Effect,
    /// Element or observation name, or `all`.
    pub target: String,
    /// Fitted value (see [`super::effects`] for units).
    pub value: f64,
    /// The value of the nominal model (`null` in JSON for an unlimited actuator).
    pub nominal: f64,
    /// Training discrepancy at `value` (for candidates not refined: on the screening
    /// episodes only).
    pub train: Option<f64>,
    /// Held-out discrepancy at `value` (`None`: the scene diverged).
    pub heldout: Option<f64>,
    /// 1 − heldout / baseline held-out.
    pub heldout_shrink: Option<f64>,
    /// Whether CEM refined it (otherwise `value` is its best screening grid value).
    pub refined: bool,
    /// Fitted parameters.
    pub params: usize,
}

/// One chosen effect.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChosenEffect {
    /// Library name.
    pub effect: Effect,
    /// Element or observation name, or `all`.
    pub target: String,
    /// Value in SI units.
    pub value: f64,
}

impl std::fmt::Display for ChosenEffect {
    /// `effect:target=value`, the value to the formatter's precision if one is given.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}=", self.effect.name(), self.target)?;
        match f.precision() {
            Some(p) => write!(f, "{:.*}", p, self.value),
            None => write!(f, "{}", self.value),
        }
    }
}

/// The verdict's tests (see [`super::bootstrap`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VerdictTest {
    /// How the null distribution is made.
    pub method: String,
    /// Level: a model stands while its p-value is at least this.
    pub alpha: f64,
    /// The corrected model's test (the closest effects); `None` when no effect was kept.
    pub corrected: Option<TestResult>,
    /// The nominal model's test: "no gap" when it stands and the corrected model is no
    /// clearly better.
    pub nominal: Option<TestResult>,
    /// Paired per-segment z that the corrected model fits the held-out episodes better
    /// than the nominal one (`None` when no effect was kept). At `tie_z` or more, with a
    /// held-out improvement above `tie_z`·√2 nominal bootstrap spreads, there is a gap
    /// whatever the nominal test says: its noise model, fitted under the corrected model,
    /// may then hold a missed effect as noise.
    pub improvement_z: Option<f64>,
}

/// The answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// Whether the chosen effects (or the nominal model, for "no gap") stand the test.
    pub explained: bool,
    /// `explained`, `unexplained` or `no gap`.
    pub kind: String,
    /// The statistical test behind it.
    pub test: VerdictTest,
    /// Whether the data single the effects out; `false` when `alternatives` fit the
    /// held-out episodes as well (then `separate_by` says what would tell them apart).
    pub identified: bool,
    /// What excitation would separate the chosen effect from its alternatives.
    pub separate_by: Option<String>,
    /// The chosen effects (empty when unexplained or when there is no gap).
    pub effects: Vec<ChosenEffect>,
    /// The best effects found even when they do not explain the gap.
    pub closest: Vec<ChosenEffect>,
    /// Single effects that fit the held-out episodes as well as the first one (the paired
    /// per-segment difference within [`super::DiagnoseConfig::tie_z`] standard errors):
    /// the data cannot tell them apart — e.g. a delay of every sensor and of every
    /// actuator look the same under replayed commands.
    pub alternatives: Vec<ChosenEffect>,
    /// 1 − after / before on the held-out episodes (for `closest`).
    pub heldout_shrink: f64,
    /// 1 − (after − floor) / (before − floor): the share of the gap above noise removed.
    pub excess_shrink: f64,
    /// Held-out discrepancy after the effects over what the corrected model scores on its
    /// own bootstrap recordings (the test's null mean).
    pub residual_over_noise: f64,
    /// One line for people.
    pub summary: String,
}

/// The unknown history before the recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct History {
    /// Frames neither anchored nor scored at each episode's start.
    pub burn_in_frames: usize,
    /// The same in seconds.
    pub burn_in_s: f64,
    /// How.
    pub method: String,
}

/// The shooting horizon tried and chosen.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HorizonTrial {
    /// Frames per segment.
    pub frames: usize,
    /// Nominal training discrepancy.
    pub baseline: f64,
    /// Its noise floor.
    pub floor: f64,
}

/// Horizon choice.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HorizonChoice {
    /// Frames per segment.
    pub frames: usize,
    /// Seconds per segment.
    pub seconds: f64,
    /// Why this one.
    pub why: String,
    /// Every horizon tried.
    pub tried: Vec<HorizonTrial>,
}

/// Discrepancies of the nominal and the corrected model; the held-out ones and the floor
/// are in the refined noise levels, the candidates' in the fitting ones.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Discrepancies {
    /// Nominal, training episodes (fitting noise levels).
    pub baseline_train: f64,
    /// Nominal, held-out, with the fitting noise levels (the candidates' reference).
    pub baseline_heldout_fit: f64,
    /// Nominal, held-out episodes.
    pub baseline_heldout: f64,
    /// Corrected (closest effects), held-out.
    pub corrected_heldout: f64,
    /// What the corrected model scores on its own bootstrap recordings (held-out; the
    /// verdict test's null mean).
    pub noise_floor: f64,
}

/// Per-frame residual profiles (held-out mean) before and after, per dimension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Profiles {
    /// Time of each frame (s).
    pub time_s: Vec<f64>,
    /// Dimension names.
    pub names: Vec<String>,
    /// Nominal model: `[frame][dim]`.
    pub before: Vec<Vec<f64>>,
    /// Corrected model: `[frame][dim]`.
    pub after: Vec<Vec<f64>>,
}

/// One greedy forward-selection step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SelectionStep {
    /// The effects of the set tried.
    pub effects: Vec<ChosenEffect>,
    /// Its held-out discrepancy.
    pub heldout: Option<f64>,
    /// Whether it was kept.
    pub accepted: bool,
}

/// The whole diagnosis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnosis {
    /// Scene name.
    pub scene: String,
    /// Dataset folder.
    pub dataset: String,
    /// `replay` or `policy`.
    pub commands: String,
    /// Dataset episode indices used for fitting.
    pub train_episodes: Vec<usize>,
    /// Dataset episode indices held out.
    pub heldout_episodes: Vec<usize>,
    /// Noise level per observed dimension (its unit): the smaller of the model-free
    /// estimate and the corrected model's one-frame prediction spread.
    pub noise: Vec<(String, f64)>,
    /// The model-free (difference-based) estimate the fitting was normalised with.
    pub noise_model_free: Vec<(String, f64)>,
    /// The fitted noise model (measurement per dimension, process per dof) of the
    /// verdict's bootstrap.
    pub noise_model: NoiseModel,
    /// How the unknown history before the first frame is handled.
    pub history: History,
    /// Joints observed by position only, whose anchor velocities are estimated.
    pub estimated_velocities: Vec<String>,
    /// The multiple-shooting horizon.
    pub horizon: HorizonChoice,
    /// Discrepancies.
    pub discrepancy: Discrepancies,
    /// Where the nominal model departs from the data (all episodes).
    #[serde(rename = "where")]
    pub location: Where,
    /// Every candidate, ranked (best first).
    pub candidates: Vec<CandidateResult>,
    /// Greedy forward selection.
    pub selection: Vec<SelectionStep>,
    /// The answer.
    pub verdict: Verdict,
    /// The model-parameter part of the verdict's effects, as overrides (empty when none).
    pub overrides: Vec<Override>,
    /// Profiles for plots.
    pub profiles: Profiles,
    /// Hypotheses discarded because the scene diverged.
    pub diverged: usize,
    /// Hypotheses scored.
    pub evaluated: usize,
    /// Warnings (e.g. discarded samples).
    pub warnings: Vec<String>,
    /// Wall time (s).
    pub elapsed_s: f64,
}

/// `corrected.json`: the effects to train with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Corrected {
    /// The nominal scene the effects apply to.
    pub scene: String,
    /// The effects in library terms.
    pub effects: Vec<ChosenEffect>,
    /// The model-parameter part, as overrides (`joint.frictionloss:elbow=0.31`).
    pub overrides: Vec<Override>,
    /// Effects that are not model parameters (command delay and deadzone, sensor bias
    /// and delay): a patched MJCF cannot hold them.
    pub runtime: Vec<ChosenEffect>,
}
