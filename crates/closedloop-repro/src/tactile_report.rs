//! The write-up of `table4.1-regrasp` (see `tactile_regrasp`): the Sec. 4.5.1 accuracy
//! table, Fig. 4.4's REPS curves, Table 4.1 with the thesis' numbers beside ours.

use crate::plot::{LinePlot, Series};
use crate::tactile_regrasp::Protocol;
use crate::{Budget, Report, ReproError};
use closedloop_tactile::InputSource;
use closedloop_tactile::evaluate::RegraspEvaluation;
use closedloop_tactile::hand::GraspObject;
use closedloop_tactile::transfer::{GeneralFit, TransferSet};
use serde::Serialize;
use std::fmt::Write;

/// One object's results.
#[derive(Debug, Clone, Serialize)]
pub struct ObjectResult {
    /// The object.
    pub object: GraspObject,
    /// Grasps in its grasp set.
    pub grasps: usize,
    /// Of those, held through the shake.
    pub held: usize,
    /// Cross-validated SVM accuracy, tactile ST-HMP only (none: a degenerate fold).
    pub cv_tactile: Option<f64>,
    /// The same with the pooled force-torque and finger angles appended.
    pub cv_combined: Option<f64>,
    /// REPS: mean reward of each update's regrasps (Fig. 4.4).
    pub reps_reward: Vec<f64>,
    /// Table 4.1 row of the individual policy.
    pub individual: Option<RegraspEvaluation>,
    /// Its transfer pairs.
    #[serde(skip)]
    pub transfer: Option<TransferSet>,
}

/// Everything the run measured.
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    /// The budget's protocol.
    pub protocol: Protocol,
    /// Grasp trials in the grasp set.
    pub trials: usize,
    /// Wall time of the grasp set (s).
    pub collect_s: f64,
    /// Wall time of the per-object predictors, REPS and evaluations (s).
    pub learn_s: f64,
    /// Wall time of the whole run (s).
    pub wall_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Per object, in `GraspObject::ALL` order.
    pub objects: Vec<ObjectResult>,
    /// Pairs in the pooled transfer set.
    pub transfer_pairs: usize,
    /// The general policy, if the transfer set was large enough.
    pub general: Option<GeneralFit>,
    /// Its evaluation with one regrasp, per object in `GraspObject::ALL` order.
    pub general_eval: Option<Vec<RegraspEvaluation>>,
}

/// Thesis Sec. 4.5.1 accuracy (%) and Table 4.1 (%): no regrasp, 1, 2, 3 regrasps,
/// combined policy.
fn thesis(o: GraspObject) -> (Option<f64>, [Option<f64>; 5]) {
    match o {
        GraspObject::Cylinder => (Some(90.7), [41.8, 83.5, 90.3, 97.1, 92.3].map(Some)),
        GraspObject::Box => (Some(82.4), [40.7, 85.4, 93.7, 96.8, 87.6].map(Some)),
        GraspObject::Ball => (Some(86.4), [52.9, 84.8, 91.2, 95.1, 91.4].map(Some)),
        GraspObject::Novel => (None, [Some(40.1), None, None, None, Some(80.7)]),
    }
}

fn pct(v: Option<f64>) -> String {
    v.map_or("–".into(), |x| format!("{x:.1}"))
}

/// The report.
pub fn report(budget: Budget, seed: u64, o: &Outcome) -> Result<Report, ReproError> {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Tactile regrasping (thesis Sec. 4.5, Fig. 4.4, Table 4.1) — simulated hand\n\n\
         Budget `{budget:?}`, seed {seed}, {} threads. {} grasp trials ({} per object) in \
         {:.0} s ({:.1} trials/s); predictors, REPS and evaluations {:.0} s; total {:.0} s.\n",
        o.threads,
        o.trials,
        o.protocol.grasps_per_object,
        o.collect_s,
        o.trials as f64 / o.collect_s.max(1e-9),
        o.learn_s,
        o.wall_s
    );
    let _ = writeln!(
        md,
        "## Grasp-stability prediction (Sec. 4.5.1)\n\n{}-fold cross-validated accuracy (%) of \
         the linear SVM on ST-HMP descriptors (the regrasp experiments below judge grasps \
         with the combined descriptor and balanced class weights).\n\n\
         | object | grasps | held | majority class | tactile ST-HMP | + force-torque, finger angles | thesis (tactile) |\n\
         |---|---|---|---|---|---|---|",
        o.protocol.folds
    );
    for r in &o.objects {
        let f = r.held as f64 / r.grasps.max(1) as f64;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.1} | {} | {} | {} |",
            r.object.name(),
            r.grasps,
            r.held,
            100.0 * f.max(1.0 - f),
            pct(r.cv_tactile.map(|a| 100.0 * a)),
            pct(r.cv_combined.map(|a| 100.0 * a)),
            pct(thesis(r.object).0)
        );
    }
    let _ = writeln!(
        md,
        "\n## REPS learning curves (Fig. 4.4)\n\n{} regrasps per update, up to 3 per failed \
         grasp, rewards 0 / 0.5 / 1. The policies read {}. ![REPS](fig4_4_reps.png)\n",
        o.protocol.samples_per_update,
        match o.protocol.policy_input {
            InputSource::Descriptor => {
                "the whitened principal components of the whole descriptor (the thesis)"
            }
            InputSource::State => {
                "the whitened principal components of the standardised force-torque / \
                 finger-angle part of the descriptor (`table4.1-regrasp-state`)"
            }
        }
    );
    let _ = writeln!(
        md,
        "## Regrasping (Table 4.1)\n\nSuccess (%) over {} random grasps per object: without \
         regrasp, within 1 / 2 / 3 regrasps of the individual policy, and with one regrasp of \
         the combined policy (judged by a predictor trained on cylinder, box and ball). \
         Thesis in brackets.\n\n\
         | object | no regrasp | 1 regrasp | 2 regrasps | 3 regrasps | combined policy |\n\
         |---|---|---|---|---|---|",
        o.protocol.eval_trials
    );
    for (i, r) in o.objects.iter().enumerate() {
        let t = thesis(r.object).1;
        let ind = r.individual.as_ref();
        let general = o.general_eval.as_ref().and_then(|g| g.get(i));
        let base = ind.or(general).map(|e| 100.0 * e.base_rate());
        let cell = |ours: Option<f64>, th: Option<f64>| format!("{} ({})", pct(ours), pct(th));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            r.object.name(),
            cell(base, t[0]),
            cell(ind.map(|e| 100.0 * e.rate_within(1)), t[1]),
            cell(ind.map(|e| 100.0 * e.rate_within(2)), t[2]),
            cell(ind.map(|e| 100.0 * e.rate_within(3)), t[3]),
            cell(general.map(|e| 100.0 * e.rate_within(1)), t[4]),
        );
    }
    match &o.general {
        Some(g) => {
            let _ = writeln!(
                md,
                "\nCombined policy: {} transfer pairs (train / validation / test {} / {} / {}), \
                 {} parameters, stopped at epoch {}, test MSE {:.3e} per output.",
                o.transfer_pairs,
                g.split[0],
                g.split[1],
                g.split[2],
                g.policy.parameters(),
                g.history.best_epoch,
                g.test_mse
            );
        }
        None => {
            let _ = writeln!(
                md,
                "\nCombined policy: not trained ({} transfer pairs are too few to split).",
                o.transfer_pairs
            );
        }
    }
    let series = o
        .objects
        .iter()
        .filter(|r| !r.reps_reward.is_empty())
        .map(|r| Series {
            name: r.object.name().into(),
            x: (0..r.reps_reward.len()).map(|i| i as f64).collect(),
            mean: r.reps_reward.clone(),
            std: None,
        })
        .collect();
    let plot = LinePlot {
        title: "REPS regrasping (Fig. 4.4)".into(),
        x_label: "policy updates".into(),
        y_label: "mean reward".into(),
        series,
        log_x: false,
    };
    Ok(Report {
        markdown: md,
        json: serde_json::json!({
            "experiment": match o.protocol.policy_input {
                InputSource::Descriptor => "table4.1-regrasp",
                InputSource::State => "table4.1-regrasp-state",
            },
            "budget": budget,
            "seed": seed,
            "outcome": o,
        }),
        plots: vec![("fig4_4_reps.png".into(), plot.into())],
    })
}
