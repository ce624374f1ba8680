//! Crate-level tests of the `swing_peg_v1` presets: the robot-and-rope space binds to the
//! scene (wildcards included), and a reactive policy's rollouts in a "real" scene with
//! perturbed rope and robot are reproduced at its true parameters and not at the nominal.

use crate::policy::BatchPolicy;
use crate::presets::{swing_peg_initial_std, swing_peg_observed, swing_peg_robot_and_rope};
use crate::reality::{Reality, SceneReality};
use crate::simopt::{SimOpt, SimOptConfig};
use crate::{ParamDistribution, ParamSpace};
use closedloop_core::Env;
use closedloop_sim::{MujocoEnv, Scene};

/// Joint 2 follows the peg's forward offset and joint 4 bends slowly: the arm's motion, and
/// with it the rope's swing, depends on the parameters. `peg_y` indexes the env's full
/// observation (what policies see).
struct Follow {
    peg_y: usize,
}

impl BatchPolicy for Follow {
    fn act(&mut self, obs: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, crate::Sim2RealError> {
        Ok(obs
            .iter()
            .map(|o| {
                let mut a = vec![0.0; 7];
                a[1] = 3.0 * (0.6 - o[self.peg_y]);
                a[3] = -0.4;
                a
            })
            .collect())
    }
}

#[test]
fn the_robot_and_rope_space_binds_and_identifies_a_perturbed_reality() {
    let scene = Scene::load("swing_peg_v1").expect("scene");
    let space = ParamSpace::new(swing_peg_robot_and_rope(), &scene).expect("space");
    assert_eq!(space.dim(), swing_peg_initial_std().len());
    let nominal = space.nominal();
    let expect = [
        (-0.301, 0),
        (20.0, 1),
        (-2.0, 2),
        (-3.0, 3),
        (-1.699, 4),
        (0.25, 6),
    ];
    for (v, i) in expect {
        assert!(
            (nominal[i] - v).abs() < 1e-3,
            "{}: {}",
            space.names()[i],
            nominal[i]
        );
    }
    // Every observed name is one of the task's observations.
    let env = MujocoEnv::new(&scene, &[]).expect("env");
    let obs_names = env.spec().observation.names.clone();
    for (n, _) in swing_peg_observed() {
        assert!(obs_names.contains(&n), "{n} not observed by swing_peg_v1");
    }
    // The "real" scene: slower servos, a stiffer and more damped rope, a heavier peg.
    let mut truth = nominal.clone();
    truth[1] = 14.0;
    truth[2] = -1.5;
    truth[3] = -2.4;
    truth[7] = 0.025;
    let hidden = space.overrides(&truth).expect("overrides");
    let mut real = SceneReality::new(scene.clone(), hidden).expect("reality");
    let names: Vec<String> = swing_peg_observed().into_iter().map(|(n, _)| n).collect();
    let peg_y = obs_names
        .iter()
        .position(|n| n == "site:peg:y")
        .expect("peg y");
    let mut policy = Follow { peg_y };
    let eps = real.rollouts(&mut policy, &names, 1, 3).expect("real");
    let cfg = SimOptConfig {
        observed: swing_peg_observed(),
        ..Default::default()
    };
    let init = ParamDistribution::diagonal(&nominal, &swing_peg_initial_std()).expect("p0");
    let opt = SimOpt::new(cfg, scene, space, Vec::new(), init).expect("simopt");
    let c = opt
        .costs(&[truth, nominal], &eps, &mut policy)
        .expect("costs");
    assert!(c[0] < 1e-9, "{c:?}");
    assert!(c[1] > 0.1, "{c:?}");
}
