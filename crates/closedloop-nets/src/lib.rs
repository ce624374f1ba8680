//! Burn networks of the thesis (modules only — no training loops, no file I/O):
//!
//! - [`spatial_softmax`]: per-channel spatial soft-argmax (Levine et al. 2016);
//! - [`visuomotor`]: the Fig. 2.2 visuomotor policy with pose and torque heads (Sec. 2.4.4);
//! - [`tcn`]: the Inception-v3 (to Mixed_5d) Time-Contrastive Network, with torchvision
//!   weight loading (Sec. 5.4.1);
//! - [`losses`]: triplet (semi-hard), npairs and lifted-structured metric losses (Sec. 5.3);
//! - [`mlp`]: MLPs, diagonal-Gaussian policies and value nets (PPO/TRPO, Sec. 7.4, 6.4);
//! - [`intention`]: intention-GAN discriminator, intention predictor, multi-modal policy
//!   (Sec. 6.4–6.5);
//! - [`checkpoint`]: parameters as PyTorch-named tensors and back, with strict checks;
//! - [`device`]: backend choice at run time (`flex` default, `ndarray`, `wgpu` features).
//!
//! Every `forward` documents its tensor shapes. Burn 0.22: tensors carry their backend in
//! their `Device`, so nothing here is generic over a backend.

#[cfg(test)]
mod backends;
pub mod checkpoint;
pub mod convert;
pub mod device;
mod error;
pub mod intention;
pub mod losses;
pub mod mlp;
pub mod spatial_softmax;
pub mod tcn;
pub mod train_state;
pub mod visuomotor;

pub use checkpoint::{NamedTensors, load_named, named_tensors};
pub use device::Backend;
pub use error::NetsError;
pub use intention::{
    Discriminator, DiscriminatorConfig, IntentionPredictor, IntentionPredictorConfig, Latent,
    MultimodalPolicy, MultimodalPolicyConfig,
};
pub use mlp::{
    Activation, GaussianPolicy, GaussianPolicyConfig, Mlp, MlpConfig, ValueNet, ValueNetConfig,
};
pub use spatial_softmax::{SpatialSoftArgmax, SpatialSoftArgmaxConfig};
pub use tcn::{OrderClassifier, OrderClassifierConfig, Tcn, TcnConfig};
pub use visuomotor::{VisuomotorConfig, VisuomotorNet};
