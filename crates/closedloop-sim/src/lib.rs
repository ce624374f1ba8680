//! `closedloop-sim`: the only closedloop crate that links MuJoCo (through `mujoco-rs`).
//!
//! - [`scene`]: load any MJCF file (or a versioned scene from `scenes/` by name) with
//!   MuJoCo's compiler message on failure.
//! - [`probe`]: named reads of the simulator state (`qpos:<joint>`, `site:<site>:x`, ...),
//!   the same names datasets use for their features.
//! - [`task`]: reset distributions, cost/reward terms and success predicates for the scenes
//!   (`point_mass_v1`, `reacher_v1`, `gripper_pusher_v1`, `gripper_pusher_ref_v1` (the
//!   author's reference model), `door_v1`, `drawer_v1`,
//!   `swing_peg_v1`, `arm7_*`, `pour_v1` with its two embodiments) and a generic task for
//!   any MJCF.
//! - [`env`]: [`MujocoEnv`], the [`closedloop_core::Env`] over a scene and a task, with frame
//!   skip, action clipping and full state get/set.
//! - [`overrides`]: per-instance parameter overrides (joint damping/frictionloss/armature/
//!   stiffness, actuator gain and force limit, body mass and position, geom friction/solref)
//!   — the hooks for domain randomisation and sim-to-real gap diagnosis — and appearance
//!   overrides (geom and material colour, light colour, camera position) for rendered
//!   data with nuisance factors.
//! - [`render`]: EGL offscreen RGB and depth from any named camera, plus the pinhole
//!   projection that tests use to check image content.
//! - [`parallel`]: rollouts over cores with rayon, one `MjData` per worker.
//! - [`shooter`]: a bare simulator for re-simulating recorded data from anchored states;
//!   [`elements`]: the joints, actuators, bodies and colliding geoms an effect can sit on.
//!
//! It does not know about Burn, datasets or files other than MJCF.

pub mod bench;
pub mod elements;
pub mod env;
mod env_blend;
pub mod error;
mod finite_diff;
pub mod overrides;
pub mod parallel;
pub mod probe;
pub mod render;
pub mod scene;
pub mod shooter;
pub mod task;

pub use env::MujocoEnv;
pub use error::SimError;
pub use overrides::Override;
pub use probe::Probe;
pub use render::{CameraImage, CameraSel, OffscreenCamera, render_on_thread};
pub use scene::Scene;
pub use shooter::Shooter;
pub use task::{Task, TaskKind};

/// The MuJoCo version this crate links (`mj_versionString`).
pub fn mujoco_version() -> &'static str {
    mujoco_rs::mujoco_version()
}
