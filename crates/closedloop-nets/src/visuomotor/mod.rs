//! The visuomotor policy of thesis Fig. 2.2 / Sec. 2.4.4: a conv trunk with pooling and
//! skip connections, spatial soft-argmax feature points, a pose head for pre-training and a
//! fully-connected torque head. Modules only: pose pre-training and GPS live elsewhere.

mod config;
mod net;

pub use config::{StageSizes, VisuomotorConfig};
pub use net::VisuomotorNet;

#[cfg(test)]
mod tests;
