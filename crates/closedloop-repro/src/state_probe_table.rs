//! The state probe's variants and its Markdown table (see the parent module).

use super::{Row, Variant, run};
use closedloop_traj::{GlobalTargets, Noise, PolicyWeights};

/// Variants from `PROBE_SET`: `name:key=value,key=value;name2:…`, each starting from the
/// pre-issue-33 baseline (keys: accel, gscale, smooth (σ steps, 0 = white), kl, pcw,
/// epochs, batch, lr0, lr1, inst, weights (precision|uniform), hidden (e.g. 256x256),
/// time (0|1), pd, replay, targets (shift|linearization), curriculum, seed, spread (0|1),
/// mintemp).
pub(crate) fn parsed_variants(spec: &str) -> Vec<Variant> {
    spec.split(';')
        .filter(|v| !v.trim().is_empty())
        .map(|v| {
            let (name, kv) = v.split_once(':').unwrap_or((v, ""));
            let mut out = Variant {
                name: Box::leak(name.trim().to_string().into_boxed_str()),
                ..Variant::default()
            };
            for pair in kv.split(',').filter(|p| !p.is_empty()) {
                let (k, val) = pair.split_once('=').expect("key=value");
                let f = || val.parse::<f64>().expect("number");
                match k.trim() {
                    "accel" => out.accel_std = f(),
                    "gscale" => out.global_noise_scale = f(),
                    "smooth" => {
                        out.noise = if f() > 0.0 {
                            Noise::Smoothed { sigma_steps: f() }
                        } else {
                            Noise::White
                        }
                    }
                    "kl" => out.kl_step = f(),
                    "pcw" => out.policy_cost_weight = f(),
                    "epochs" => out.epochs = f() as usize,
                    "batch" => out.batch = f() as usize,
                    "lr0" => out.lr_init = f(),
                    "lr1" => out.lr_after = f(),
                    "inst" => out.instances = f() as usize,
                    "weights" => {
                        out.weights = if val == "uniform" {
                            PolicyWeights::Uniform
                        } else {
                            PolicyWeights::Precision
                        }
                    }
                    "hidden" => {
                        out.hidden = val.split('x').map(|h| h.parse().expect("width")).collect()
                    }
                    "time" => out.time_input = f() > 0.0,
                    "pd" => out.pd_bandwidth = f(),
                    "replay" => out.replay = f() as usize,
                    "curriculum" => out.curriculum = Some(f()),
                    "seed" => out.seed = f() as u64,
                    "spread" => out.spread = f() > 0.0,
                    "mintemp" => out.min_temperature = f(),
                    "targets" => {
                        out.targets = if val == "shift" {
                            GlobalTargets::PolicyShift
                        } else {
                            GlobalTargets::Linearization
                        }
                    }
                    other => panic!("unknown probe key {other}"),
                }
            }
            out
        })
        .collect()
}

/// Runs the variants named in `PROBE` (comma-separated; all when unset) on `scene`, global
/// sampling and local, and prints one Markdown row per variant and arm.
pub(crate) fn table(
    scene: &str,
    after: usize,
    variants: Vec<Variant>,
) -> Vec<(String, bool, Vec<Row>)> {
    let variants = match std::env::var("PROBE_SET") {
        Ok(set) => parsed_variants(&set),
        Err(_) => variants,
    };
    let after = std::env::var("PROBE_AFTER").map_or(after, |a| a.parse().expect("PROBE_AFTER"));
    let pick = std::env::var("PROBE").ok();
    let arms = std::env::var("PROBE_ARMS").unwrap_or_else(|_| "global,local".into());
    let mut out = Vec::new();
    for v in variants {
        if let Some(p) = &pick
            && !p.split(',').any(|n| n == v.name)
        {
            continue;
        }
        for global in [true, false] {
            if !arms.contains(if global { "global" } else { "local" }) {
                continue;
            }
            let r = run(scene, global, after, &v);
            out.push((v.name.to_string(), global, r));
        }
    }
    eprintln!(
        "| variant | arm | samples % per iteration | test % per iteration | demonstrated % per iteration |"
    );
    eprintln!("|---|---|---|---|---|");
    for (name, global, r) in &out {
        let col = |f: &dyn Fn(&Row) -> f64| {
            r.iter()
                .map(|x| format!("{:.0}", 100.0 * f(x)))
                .collect::<Vec<_>>()
                .join(" / ")
        };
        eprintln!(
            "| {name} | {} | {} | {} | {} |",
            if *global { "global" } else { "local" },
            col(&|x| x.0),
            col(&|x| x.1),
            col(&|x| x.2)
        );
    }
    out
}

/// The settings tried, one change each from the baseline.
pub(crate) fn variants() -> Vec<Variant> {
    let b = Variant::default;
    let v = |name: &'static str, f: &dyn Fn(&mut Variant)| {
        let mut x = b();
        x.name = name;
        f(&mut x);
        x
    };
    let i = |name: &'static str, f: &dyn Fn(&mut Variant)| {
        let mut x = Variant::issue33();
        x.name = name;
        f(&mut x);
        x
    };
    vec![
        b(),
        v("smoothed-noise", &|x| x.noise = Noise::REFERENCE),
        v("noise-x2", &|x| x.accel_std = 2.0),
        v("noise-x0.5", &|x| x.accel_std = 0.5),
        v("smoothed-noise-x2", &|x| {
            x.noise = Noise::REFERENCE;
            x.accel_std = 2.0;
        }),
        v("kl-0.5", &|x| x.kl_step = 0.5),
        v("kl-2", &|x| x.kl_step = 2.0),
        v("global-noise-x1", &|x| x.global_noise_scale = 1.0),
        v("policy-cost-0", &|x| x.policy_cost_weight = 0.0),
        v("instances-10", &|x| x.instances = 10),
        v("epochs-100", &|x| x.epochs = 100),
        v("lr-5e-3-then-1e-3", &|x| {
            x.lr_init = 5e-3;
            x.lr_after = 1e-3;
        }),
        v("weights-uniform", &|x| x.weights = PolicyWeights::Uniform),
        v("hidden-256", &|x| x.hidden = vec![256, 256]),
        v("time-input", &|x| x.time_input = true),
        v("pd-soft-0.5", &|x| x.pd_bandwidth = 0.5),
        v("pd-stiff-1.5", &|x| x.pd_bandwidth = 1.5),
        v("replay-6", &|x| x.replay = 6),
        Variant::issue33(),
        i("issue-33-random-demos", &|x| x.spread = false),
        i("issue-33-kl-1", &|x| x.kl_step = 1.0),
        i("issue-33-curriculum-0.25", &|x| x.curriculum = Some(0.25)),
        i("issue-33-policy-shift", &|x| {
            x.targets = GlobalTargets::PolicyShift
        }),
        i("issue-33-min-temperature-1", &|x| x.min_temperature = 1.0),
    ]
}
