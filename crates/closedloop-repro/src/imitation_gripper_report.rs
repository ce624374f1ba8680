//! The write-up of Fig. 6.6 (`imitation_gripper`): the experts, per generator variant the
//! table of sub-task success per intention, the switching test against the experts' and
//! against keeping the grasping intention, the first test reset's time-lapse and paths,
//! and the collapse diagnostics and speed shared with the other chapter-6 reports.

use crate::frames::FrameGrid;
use crate::imitation_gripper::{FRAMES, GripperResult, Picture, SwitchSummary, paths_plot};
use crate::imitation_report::{diagnostics_plot, intention_label, performance_table, slug};
use crate::imitation_runs::Protocol;
use crate::report::{Figure, Report};
use crate::{Budget, ReproError};
use closedloop_imitation::tasks::GRASP_PUSH_SKILLS;
use serde_json::json;
use std::fmt::Write;

fn pct(x: f64) -> String {
    format!("{:.0} %", 100.0 * x)
}

fn switch_row(md: &mut String, name: &str, s: &SwitchSummary) -> std::fmt::Result {
    writeln!(
        md,
        "| {name} | {} | {} | {:.3} |",
        pct(s.switched),
        pct(s.success),
        s.final_distance
    )
}

pub(crate) fn report(
    budget: Budget,
    seed: u64,
    p: &Protocol,
    all: &GripperResult,
    pictures: &[Picture],
    seconds: f64,
) -> Result<Report, ReproError> {
    let w = |e: std::fmt::Error| ReproError::Usage(e.to_string());
    let mut md = String::new();
    writeln!(
        md,
        "# Fig. 6.6: grasping and pushing-when-grasped options on the gripper-pusher\n\nBudget `{budget:?}`, seed {seed}: {} agents × {} steps per iteration, experts {} PPO iterations, {} demonstration episodes (100 steps of 0.05 s) per skill — {} shuffled, unlabelled pairs — {} generator iterations (PPO; each episode starts from either sub-task's start), {} test resets per measure. Wall time {seconds:.0} s.\n",
        p.agents, p.steps, p.expert_iterations, p.demo_episodes, all.demo_pairs, p.gan_iterations, p.test_episodes
    )
    .map_err(w)?;
    writeln!(
        md,
        "| expert | achieves its skill (from its start) | own return | a zero action's return | training (s) |\n|---|---|---|---|---|"
    )
    .map_err(w)?;
    for e in &all.experts {
        writeln!(
            md,
            "| {} | {} | {:.1} | {:.1} | {:.0} |",
            GRASP_PUSH_SKILLS[e.skill],
            pct(e.reached),
            e.own_return,
            all.baseline_returns[e.skill],
            e.training_seconds
        )
        .map_err(w)?;
    }
    writeln!(
        md,
        "\nThe switching test (from the grasp start: the first policy until the block has been held 3 steps, then the second for 100 steps):\n\n| policies | held and switched | block at the goal (< 5 cm) | final block–goal distance (m) |\n|---|---|---|---|"
    )
    .map_err(w)?;
    switch_row(&mut md, "grasp expert → push expert", &all.experts_switched).map_err(w)?;
    let mut plots: Vec<(String, Figure)> = Vec::new();
    for (v, pic) in all.variants.iter().zip(pictures) {
        let r = &v.result;
        writeln!(
            md,
            "\n## {}\n\n| intention | grasps (grasp start) | block at the goal (in-hand start) |\n|---|---|---|",
            r.variant.name
        )
        .map_err(w)?;
        for (i, s) in r.intentions.iter().zip(&v.sub_tasks) {
            writeln!(
                md,
                "| {} | {} | {} |",
                intention_label(i),
                pct(s[0]),
                pct(s[1])
            )
            .map_err(w)?;
        }
        let (g, q) = (
            intention_label(&r.intentions[v.grasp_intention]),
            intention_label(&r.intentions[v.push_intention]),
        );
        writeln!(
            md,
            "\nGrasping option {g}, pushing option {q}.\n\n| policies | held and switched | block at the goal (< 5 cm) | final block–goal distance (m) |\n|---|---|---|---|"
        )
        .map_err(w)?;
        switch_row(&mut md, &format!("{g} → {q}"), &v.switched).map_err(w)?;
        switch_row(&mut md, &format!("{g} kept"), &v.kept).map_err(w)?;
        let lapse = format!("fig6_6_gripper_{}_timelapse.png", slug(r));
        let paths = format!("fig6_6_gripper_{}_paths.png", slug(r));
        writeln!(
            md,
            "\nTest reset 0 ({} frames of the top camera; switched at step {:?}):\n\n![time-lapse]({lapse})\n\n![paths]({paths})",
            pic.frames.len(),
            pic.rollout.switched_at
        )
        .map_err(w)?;
        plots.push((
            lapse,
            Figure::Frames(FrameGrid {
                frames: pic.frames.clone(),
                columns: FRAMES / 2,
                scale: 1,
            }),
        ));
        plots.push((paths, paths_plot(&r.variant.name, pic).into()));
    }
    let results: Vec<_> = all.variants.iter().map(|v| v.result.clone()).collect();
    performance_table(&mut md, &results).map_err(w)?;
    let diag = "diagnostics_gripper.png".to_string();
    writeln!(md, "\n![diagnostics]({diag})").map_err(w)?;
    plots.push((diag, diagnostics_plot("gripper-pusher", &results).into()));
    Ok(Report {
        markdown: md,
        json: json!({
            "experiment": "fig6.6-gripper",
            "budget": budget,
            "seed": seed,
            "seconds": seconds,
            "results": all,
        }),
        plots,
    })
}
