//! The PPO update (Schulman et al. 2017, Eq. 7 and 9): clipped surrogate, squared-error
//! value loss and entropy bonus, optimised with Adam over shuffled minibatches for several
//! epochs, stopping early when the batch KL exceeds the desired step.

use super::PpoConfig;
use crate::RlError;
use crate::agent::ActorCritic;
use crate::rollout::Batch;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Int, Tensor, TensorData};
use closedloop_nets::convert::{matrix, tensor, values};
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

/// Statistics of one update.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct UpdateStats {
    /// Mean clipped-surrogate loss of the last epoch.
    pub policy_loss: f64,
    /// Mean value loss of the last epoch.
    pub value_loss: f64,
    /// Policy entropy after the update.
    pub entropy: f64,
    /// Mean KL(π_old ‖ π) of the last epoch (k3 estimator).
    pub approx_kl: f64,
    /// Fraction of samples whose ratio was clipped, last epoch.
    pub clip_fraction: f64,
    /// Epochs run (fewer than configured when the KL stopped them).
    pub epochs: usize,
}

/// Data of a batch on the training device.
struct DeviceBatch {
    obs: Tensor<2>,
    actions: Tensor<2>,
    old_log_probs: Tensor<1>,
    advantages: Tensor<1>,
    returns: Tensor<1>,
}

fn to_device(batch: &Batch, normalize: bool, device: &Device) -> Result<DeviceBatch, RlError> {
    let n = batch.obs.len();
    let adv = if normalize && n > 1 {
        batch.normalized_advantages()
    } else {
        batch.advantages.clone()
    };
    let vec1 = |v: &[f64]| tensor(v.iter().map(|&x| x as f32).collect(), [v.len()], device);
    Ok(DeviceBatch {
        obs: matrix(&batch.obs, batch.obs[0].len(), device)?,
        actions: matrix(&batch.actions, batch.actions[0].len(), device)?,
        old_log_probs: vec1(&batch.log_probs)?,
        advantages: vec1(&adv)?,
        returns: vec1(&batch.returns)?,
    })
}

fn scalar(t: Tensor<1>) -> Result<f64, RlError> {
    Ok(f64::from(values(t)?[0]))
}

/// Runs the epochs of one PPO update; returns the new model and its statistics, or a
/// `NonFinite` error (the caller keeps its previous model).
#[allow(clippy::too_many_arguments)]
pub fn update(
    mut model: ActorCritic,
    optim: &mut ModuleOptimizer,
    batch: &Batch,
    cfg: &PpoConfig,
    learning_rate: f64,
    rng: &mut ChaCha8Rng,
    device: &Device,
    iteration: usize,
) -> Result<(ActorCritic, UpdateStats), RlError> {
    let n = batch.obs.len();
    let data = to_device(batch, cfg.normalize_advantages, device)?;
    let mb = (cfg.agents * cfg.minibatch_per_agent).clamp(1, n);
    let mut order: Vec<usize> = (0..n).collect();
    let mut stats = UpdateStats::default();
    let non_finite = |what: &str| RlError::NonFinite {
        what: what.to_string(),
        iteration,
    };
    for epoch in 0..cfg.epochs {
        order.shuffle(rng);
        let (mut pl, mut vl, mut kl, mut clipped, mut count) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for chunk in order.chunks(mb) {
            let m = chunk.len();
            let idx: Vec<i64> = chunk.iter().map(|&i| i as i64).collect();
            let idx = Tensor::<1, Int>::from_data(TensorData::new(idx, [m]), device);
            let obs = data.obs.clone().select(0, idx.clone());
            let act = data.actions.clone().select(0, idx.clone());
            let old = data.old_log_probs.clone().select(0, idx.clone());
            let adv = data.advantages.clone().select(0, idx.clone());
            let ret = data.returns.clone().select(0, idx);
            let logp = model.policy.log_prob(obs.clone(), act);
            let log_ratio = logp - old;
            let ratio = log_ratio.clone().exp();
            let s1 = ratio.clone().mul(adv.clone());
            let s2 = ratio.clone().clamp(1.0 - cfg.clip, 1.0 + cfg.clip).mul(adv);
            let policy_loss = s1.min_pair(s2).mean().neg();
            let value_loss = (model.value.forward(obs) - ret).square().mean();
            let entropy = model.policy.entropy();
            let loss = policy_loss.clone() + value_loss.clone().mul_scalar(cfg.value_coef)
                - entropy.mul_scalar(cfg.entropy_coef);
            let l = scalar(loss.clone().detach())?;
            if !l.is_finite() {
                return Err(non_finite("loss"));
            }
            // KL(old‖new) ≈ E[(r − 1) − log r] (Schulman's k3), and the clipped share.
            let r = ratio.detach();
            let k3 = (r.clone() - 1.0 - log_ratio.detach()).mean();
            let frac = (r.sub_scalar(1.0).abs().greater_elem(cfg.clip))
                .float()
                .mean();
            let w = m as f64;
            pl += scalar(policy_loss.detach())? * w;
            vl += scalar(value_loss.detach())? * w;
            kl += scalar(k3)? * w;
            clipped += scalar(frac)? * w;
            count += w;
            let grads = GradientsParams::from_grads(loss.backward(), &model);
            model = optim.step(learning_rate, model, grads);
        }
        stats = UpdateStats {
            policy_loss: pl / count,
            value_loss: vl / count,
            approx_kl: kl / count,
            clip_fraction: clipped / count,
            epochs: epoch + 1,
            entropy: 0.0,
        };
        if let Some(target) = cfg.target_kl
            && stats.approx_kl > 1.5 * target
        {
            break;
        }
    }
    stats.entropy = scalar(model.policy.entropy().detach())?;
    if !stats.entropy.is_finite() {
        return Err(non_finite("policy parameters"));
    }
    Ok((model, stats))
}
