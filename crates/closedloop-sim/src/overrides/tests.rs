//! Override parsing, application and read-back.

use super::*;
use crate::Scene;

#[test]
fn text_round_trip_and_errors() {
    let o: Override = "geom.friction:block=0.5,0.01".parse().expect("parses");
    assert_eq!(o.to_string(), "geom.friction:block=0.5,0.01");
    assert!(
        "joint.viscosity:j1=1"
            .parse::<Override>()
            .expect_err("must be rejected")
            .to_string()
            .contains("joint.damping")
    );
    assert!("joint.damping:j1=abc".parse::<Override>().is_err());
    assert!(
        "body.mass:block=-1"
            .parse::<Override>()
            .expect("parses")
            .validate()
            .is_err()
    );
}

#[test]
fn applies_to_the_model_and_reads_back() {
    let scene = Scene::load("gripper_pusher_v1").expect("scene");
    let mut model = (*scene.model).clone();
    let ovs: Vec<Override> = [
        "joint.damping:j2=1.5",
        "body.mass:block=0.4",
        "actuator.gain:gripper=80",
        "geom.solref:block=0.02,1",
        "actuator.forcelimit:j1=0.5",
    ]
    .iter()
    .map(|s| s.parse().expect("parses"))
    .collect();
    let inertia0 = model.body_inertia()[lookup(&model, ObjKind::Body, "block").expect("block")];
    apply_all(&mut model, &ovs).expect("applies");
    for o in &ovs {
        assert_eq!(o.current(&model).expect("reads"), o.value, "{o}");
    }
    let b = lookup(&model, ObjKind::Body, "block").expect("block");
    assert!((model.body_inertia()[b][0] - 2.0 * inertia0[0]).abs() < 1e-12);
    let g = lookup(&model, ObjKind::Actuator, "gripper").expect("gripper");
    assert_eq!(
        model.actuator_biasprm()[g][1],
        -80.0,
        "servo bias follows the gain"
    );
    // The saturated motor delivers at most its limit for a full command.
    let j1 = lookup(&model, ObjKind::Actuator, "j1").expect("j1");
    let model = std::sync::Arc::new(model);
    let mut data = MjData::new(std::sync::Arc::clone(&model));
    data.ctrl_mut()[j1] = 1.0;
    data.forward();
    assert_eq!(data.actuator_force()[j1], 0.5);
    let mut model = (*model).clone();
    assert!(
        "actuator.forcelimit:j1=0"
            .parse::<Override>()
            .expect("parses")
            .validate()
            .is_err()
    );
    let unknown: Override = "joint.damping:nope=1".parse().expect("parses");
    let e = unknown
        .apply(&mut model)
        .expect_err("must be rejected")
        .to_string();
    assert!(e.contains("nope") && e.contains("j1"), "{e}");
}
