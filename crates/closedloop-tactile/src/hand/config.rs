//! The grasp-trial protocol of Sec. 4.5.1 as one typed configuration: the objects and
//! where they sit, the pose noise of a random top grasp, the phase durations, the
//! recorded window around the lift and the shake.

use closedloop_core::seed::{Rng, standard_normal};
use serde::{Deserialize, Serialize};

/// The objects of `hand3_tactile_v1` (Fig. 4.3), each in its own bowl.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GraspObject {
    /// Upright cylinder.
    Cylinder,
    /// Box.
    Box,
    /// Ball.
    Ball,
    /// The novel object: a box with a round lid (never trained on in Table 4.1).
    Novel,
}

impl GraspObject {
    /// All objects, in scene order.
    pub const ALL: [GraspObject; 4] = [Self::Cylinder, Self::Box, Self::Ball, Self::Novel];

    /// The object's body (and free joint) name in the scene.
    pub fn name(self) -> &'static str {
        match self {
            Self::Cylinder => "cylinder",
            Self::Box => "box",
            Self::Ball => "ball",
            Self::Novel => "novel",
        }
    }

    /// Parses a name of [`GraspObject::name`].
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|o| o.name() == s)
    }

    /// x of the object's bowl (m).
    pub fn bowl_x(self) -> f64 {
        match self {
            Self::Cylinder => 0.0,
            Self::Box => 0.45,
            Self::Ball => 0.90,
            Self::Novel => 1.35,
        }
    }

    /// Height of the object's top at rest in its bowl (m), where a top grasp aims.
    pub fn top_z(self) -> f64 {
        match self {
            Self::Cylinder => 0.14,
            Self::Box => 0.12,
            Self::Ball => 0.10,
            Self::Novel => 0.10,
        }
    }
}

/// A mount pose: the six position-servo targets (x, y, z in m; roll, pitch, yaw in rad).
/// z is the mount's slide, 0 at the lifted height.
pub type MountPose = [f64; 6];

/// The grasp-trial protocol (defaults: the thesis' noise, our durations; the scripted
/// check `scripts/scenes/hand3_grasp_check.py` uses the same numbers).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialConfig {
    /// Standard deviation of the random grasp's offset from the nominal top grasp:
    /// x, y, z (m), roll, pitch, yaw (rad) — 1 cm, 10°, 10°, 60° (Sec. 4.5.1).
    pub pose_noise: MountPose,
    /// How far above the object's top the palm's underside stops (m).
    pub palm_clearance_m: f64,
    /// Largest adjustment a regrasp may make per dimension (the mount's safe range).
    pub max_adjustment: MountPose,
    /// Hand-open finger torque command (negative opens).
    pub open_command: f64,
    /// Grip finger torque command (the force grip).
    pub grip_command: f64,
    /// Settling time at the start of a trial (s): the object comes to rest.
    pub settle_s: f64,
    /// Descent to the grasp pose (s).
    pub approach_s: f64,
    /// Closing the fingers (s).
    pub close_s: f64,
    /// The lift to z = 0 (s); the recorded window's second half.
    pub lift_s: f64,
    /// A regrasp's phases (s): opening the hand after lowering the object, rising clear
    /// of it, moving to the adjusted pose, descending to it.
    pub regrasp_phases_s: [f64; 4],
    /// Recorded frames per second (the BioTac's 100 Hz).
    pub frame_rate_hz: f64,
    /// Recorded window on each side of the lift's start (s): 650 ms.
    pub window_s: f64,
    /// The shake (s), its period (s), amplitudes (m, rad) and the hold after it (s).
    pub shake_s: f64,
    /// Period of the shake's sinusoids (s).
    pub shake_period_s: f64,
    /// Shake amplitude in x, y, z (m).
    pub shake_amplitude_m: f64,
    /// Shake amplitude in roll and pitch (rad): ±15°.
    pub shake_amplitude_rad: f64,
    /// Hold after the shake before success is judged (s).
    pub hold_s: f64,
    /// The object counts as held when its centre is above this height (m) after the hold.
    pub held_above_m: f64,
    /// Width (m) over which one contact's pressure spreads to neighbouring electrodes
    /// (the BioTac's fluid; `hand::electrodes`).
    pub spread_m: f64,
}

impl Default for TrialConfig {
    fn default() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Self {
            pose_noise: [0.01, 0.01, 0.01, 10.0 * deg, 10.0 * deg, 60.0 * deg],
            palm_clearance_m: 0.045,
            max_adjustment: [0.04, 0.04, 0.03, 0.35, 0.35, 1.6],
            open_command: -0.3,
            grip_command: 1.0,
            settle_s: 0.6,
            approach_s: 0.8,
            close_s: 0.6,
            lift_s: 0.65,
            regrasp_phases_s: [0.4, 0.3, 0.4, 0.3],
            frame_rate_hz: 100.0,
            window_s: 0.65,
            shake_s: 2.0,
            shake_period_s: 0.5,
            shake_amplitude_m: 0.03,
            shake_amplitude_rad: 15.0 * deg,
            hold_s: 0.5,
            held_above_m: 0.2,
            spread_m: 0.005,
        }
    }
}

impl TrialConfig {
    /// The nominal (noise-free) top grasp of `object`.
    pub fn nominal_pose(&self, object: GraspObject) -> MountPose {
        // The palm's underside is 0.41 m below the mount's zero: z = top + clearance − 0.41.
        [
            object.bowl_x(),
            0.0,
            object.top_z() + self.palm_clearance_m - PALM_DROP_M,
            0.0,
            0.0,
            0.0,
        ]
    }

    /// A random top grasp of `object`: the nominal pose plus Gaussian noise of
    /// `pose_noise × scale` (scale 1 is the thesis' noise, 0 the nominal grasp).
    pub fn random_pose(&self, object: GraspObject, scale: f64, rng: &mut Rng) -> MountPose {
        let nominal = self.nominal_pose(object);
        std::array::from_fn(|k| nominal[k] + scale * self.pose_noise[k] * standard_normal(rng))
    }

    /// Simulated time of a fresh grasp up to the end of its lift (s).
    pub fn grasp_s(&self) -> f64 {
        self.settle_s + self.approach_s + self.close_s + self.lift_s
    }

    /// Simulated time of a regrasp from a lifted grasp to the end of its lift (s).
    pub fn regrasp_s(&self) -> f64 {
        2.0 * self.lift_s + self.regrasp_phases_s.iter().sum::<f64>() + self.close_s
    }

    /// Simulated time of the shake and the hold after it (s).
    pub fn shake_total_s(&self) -> f64 {
        self.shake_s + self.hold_s
    }

    /// Frames of the recorded window: as many before the lift as during it.
    pub fn window_frames(&self) -> usize {
        (self.window_s * self.frame_rate_hz).round() as usize
    }
}

/// Height of the mount's zero above the palm's underside (m), fixed by the scene (the
/// mount at 0.45 m, the palm 0.04 m thick below it).
pub const PALM_DROP_M: f64 = 0.41;
