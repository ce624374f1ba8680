//! The discriminator as a checkpoint folder (closedloop-data's `Checkpoint`): the
//! network's tensors under PyTorch-style names (`net.layers.0.weight`, …), its input
//! statistics (`input_norm.mean`, `input_norm.var`, over the [s, a] rows) and a
//! `config.json` with `kind: "gail-discriminator"`, the state and action widths and the
//! training settings. Loading refuses a checkpoint of another kind or of other widths
//! than the task's — naming both — before any tensor is read into a network, and then
//! checks every tensor's name and shape. Adam's moments are not saved: a loaded
//! discriminator goes on with a fresh optimiser.

use crate::ImitationError;
use crate::discriminator::{DiscriminatorTraining, GailDiscriminator};
use closedloop_data::Checkpoint;
use closedloop_nets::{load_named, named_tensors};
use closedloop_rl::ObsNormalizer;
use std::path::{Path, PathBuf};

/// `config.json`'s `kind` of a discriminator checkpoint.
pub const DISCRIMINATOR_KIND: &str = "gail-discriminator";

fn data(dir: &Path, message: impl std::fmt::Display) -> ImitationError {
    ImitationError::Data(format!("{}: {message}", dir.display()))
}

/// Writes `discriminator` to the checkpoint folder `dir` (replaced atomically).
pub fn save_discriminator(
    dir: &Path,
    discriminator: &GailDiscriminator,
) -> Result<PathBuf, ImitationError> {
    let (obs_dim, action_dim) = discriminator.dims();
    let norm = discriminator.normalizer();
    let mut tensors = named_tensors(discriminator.net())?;
    let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<_>>();
    let d = norm.mean.len();
    tensors.insert("input_norm.mean".into(), (vec![d], f32s(&norm.mean)));
    tensors.insert("input_norm.var".into(), (vec![d], f32s(&norm.var)));
    let config = serde_json::json!({
        "kind": DISCRIMINATOR_KIND,
        "obs_dim": obs_dim,
        "action_dim": action_dim,
        "input_norm_count": norm.count,
        "input_norm_clip": norm.clip,
        "training": discriminator.config(),
    });
    Checkpoint::save(dir, &tensors, &config, &serde_json::json!({}))
        .map_err(|e| ImitationError::Data(e.to_string()))
}

/// Reads a discriminator saved by [`save_discriminator`] for a task of `obs_dim`-wide
/// states and `action_dim`-wide actions, to go on training with `training`'s schedule and
/// noise (the network's widths are the checkpoint's).
pub fn load_discriminator(
    dir: &Path,
    mut training: DiscriminatorTraining,
    obs_dim: usize,
    action_dim: usize,
) -> Result<GailDiscriminator, ImitationError> {
    let config = Checkpoint::load_config(dir).map_err(|e| ImitationError::Data(e.to_string()))?;
    if config["kind"].as_str() != Some(DISCRIMINATOR_KIND) {
        return Err(data(
            dir,
            format!(
                "not a discriminator checkpoint (config.json kind is not {DISCRIMINATOR_KIND})"
            ),
        ));
    }
    let width = |k: &str| {
        config[k]
            .as_u64()
            .map(|v| v as usize)
            .ok_or_else(|| data(dir, format!("config.json has no {k}")))
    };
    let (o, a) = (width("obs_dim")?, width("action_dim")?);
    if (o, a) != (obs_dim, action_dim) {
        return Err(ImitationError::Mismatch(format!(
            "the discriminator {} judges {o}-dimensional states and {a}-dimensional actions, \
             the task has {obs_dim} and {action_dim}",
            dir.display()
        )));
    }
    let saved: DiscriminatorTraining = serde_json::from_value(config["training"].clone())
        .map_err(|e| data(dir, format!("config.json training: {e}")))?;
    training.fit.hidden = saved.fit.hidden;
    let mut c = Checkpoint::load(dir).map_err(|e| ImitationError::Data(e.to_string()))?;
    let mut part = |name: &str| -> Result<Vec<f64>, ImitationError> {
        match c.tensors.remove(name) {
            Some((shape, v)) if shape == [o + a] => Ok(v.into_iter().map(f64::from).collect()),
            Some((shape, _)) => Err(data(
                dir,
                format!("tensor '{name}' has shape {shape:?}, expected [{}]", o + a),
            )),
            None => Err(data(dir, format!("missing tensor '{name}'"))),
        }
    };
    let norm = ObsNormalizer {
        mean: part("input_norm.mean")?,
        var: part("input_norm.var")?,
        count: config["input_norm_count"].as_f64().unwrap_or(1.0),
        clip: config["input_norm_clip"].as_f64().unwrap_or(10.0),
    };
    let fresh = GailDiscriminator::fresh_net(&training.fit.hidden, o, a, training.fit.seed)?;
    let net = load_named(fresh, &c.tensors)?;
    GailDiscriminator::from_parts(training, net, norm, o, a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::Pairs;
    use crate::fitting::Fitting;
    use crate::noise::InstanceNoise;

    fn pairs(n: usize, shift: f64) -> Pairs {
        Pairs {
            obs: (0..n)
                .map(|i| vec![(i as f64 * 0.37).sin() + shift, (i as f64 * 0.11).cos()])
                .collect(),
            actions: (0..n).map(|i| vec![(i as f64 * 0.23).sin()]).collect(),
        }
    }

    #[test]
    fn a_saved_discriminator_scores_alike_and_other_widths_are_refused() {
        let (expert, generator) = (pairs(200, 1.0), pairs(200, -1.0));
        let training = DiscriminatorTraining {
            fit: Fitting {
                hidden: vec![16],
                steps: 20,
                minibatch: 64,
                learning_rate: 3e-3,
                ..Fitting::default()
            },
            noise: InstanceNoise::NONE,
        };
        let mut d = GailDiscriminator::new(training.clone(), &expert, 2, 1).expect("new");
        d.update(&expert, &generator, 0).expect("update");
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("discriminator");
        save_discriminator(&path, &d).expect("save");
        // The run's own widths ([64, 64] by default) give way to the checkpoint's.
        let loaded =
            load_discriminator(&path, DiscriminatorTraining::default(), 2, 1).expect("load");
        assert_eq!(loaded.config().fit.hidden, vec![16]);
        for (x, y) in d
            .logits(&generator)
            .expect("logits")
            .iter()
            .zip(loaded.logits(&generator).expect("logits"))
        {
            assert!((x - y).abs() < 1e-5, "{x} vs {y}");
        }
        let err = load_discriminator(&path, training.clone(), 3, 1)
            .err()
            .expect("other widths")
            .to_string();
        assert!(
            err.contains("2-dimensional states") && err.contains("the task has 3 and 1"),
            "{err}"
        );
        // Not a discriminator: refused by kind.
        let other = dir.path().join("other");
        Checkpoint::save(
            &other,
            &Default::default(),
            &serde_json::json!({"kind": "ppo"}),
            &serde_json::json!({}),
        )
        .expect("save");
        let err = load_discriminator(&other, training, 2, 1)
            .err()
            .expect("kind")
            .to_string();
        assert!(err.contains("not a discriminator checkpoint"), "{err}");
    }
}
