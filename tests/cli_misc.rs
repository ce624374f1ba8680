//! `scenes list`, the checkpoint round trip through Python's safetensors, and a tiny bench.

use closedloop_e2e::{closedloop, run_python_check};
use predicates::prelude::*;
use predicates::str::contains;

#[test]
fn scenes_are_listed_with_their_tasks() {
    closedloop()
        .args(["scenes", "list"])
        .assert()
        .success()
        .stdout(
            contains("reacher_v1")
                .and(contains("Reacher"))
                .and(contains("gripper_pusher_v1"))
                .and(contains("point_mass_v1")),
        );
}

#[test]
fn checkpoints_load_in_python_safetensors() {
    let dir = tempfile::tempdir().expect("tempdir");
    let ck = dir.path().join("ck");
    let t = std::collections::BTreeMap::from([(
        "net.w".to_string(),
        (vec![2, 2], vec![1.0f32, 2.0, 3.0, 4.0]),
    )]);
    closedloop_data::Checkpoint::save(
        &ck,
        &t,
        &serde_json::json!({"lr": 0.001}),
        &serde_json::json!({}),
    )
    .expect("save");
    let script = "import sys, struct, json\nb=open(sys.argv[1]+'/model.safetensors','rb').read()\nn=struct.unpack('<Q',b[:8])[0]\nh=json.loads(b[8:8+n])\nassert h['net.w']['dtype']=='F32' and h['net.w']['shape']==[2,2], h\nimport numpy as np\ns,e=h['net.w']['data_offsets']\nv=np.frombuffer(b[8+n+s:8+n+e],dtype='<f4')\nassert v.tolist()==[1,2,3,4]\nprint('ok')";
    run_python_check("safetensors layout check", script, &[&ck]);
}

#[test]
fn bench_runs_against_the_python_reference() {
    closedloop()
        .args([
            "bench",
            "sim",
            "--scene",
            "point_mass_v1",
            "--rollouts",
            "4",
            "--steps",
            "200",
            "--threads",
            "1,2",
        ])
        .assert()
        .success()
        .stdout(contains("ratio closedloop/rollout").and(contains("python per-step loop")));
    closedloop()
        .args([
            "bench",
            "render",
            "--scene",
            "point_mass_v1",
            "--camera",
            "top",
            "--size",
            "64x64",
            "--frames",
            "20",
        ])
        .assert()
        .success()
        .stdout(contains("ratio"));
}
