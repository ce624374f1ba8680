//! The seed alone fixes a module's parameters (`closedloop_nets::device::seeded`).
//!
//! An integration test, so it runs in a process of its own: within one test binary, other
//! tests draw from the backend's shared generator without the seeding lock (unseeded
//! `init` / `Tensor::random` in their set-up), which would perturb the draws compared here.

use closedloop_nets::device::{Backend, seeded, seeded_draws, try_seeded};
use closedloop_nets::{Mlp, MlpConfig};

fn first_weight(net: &Mlp) -> Vec<f32> {
    let w = net.layers[0].weight.val();
    w.into_data().try_to_vec::<f32>().unwrap_or_default()
}

/// Reseeding the shared generator between building a module and its first use (another
/// learner starting on another thread) changes nothing; Burn's lazy initialisers would
/// otherwise draw at that first use.
#[test]
fn a_seeded_module_does_not_draw_at_its_first_use() {
    let device = Backend::Flex.device().expect("flex device");
    let build = || MlpConfig::new(3, vec![4], 2).init(&device);
    let a = seeded(&device, 11, build);
    let b = seeded(&device, 11, build);
    seeded_draws(&device, 99, || ());
    let c = seeded(&device, 12, build);
    assert_eq!(first_weight(&a), first_weight(&b));
    assert_ne!(first_weight(&a), first_weight(&c));
    let d = try_seeded(&device, 11, || Ok::<_, ()>(build())).expect("infallible init");
    assert_eq!(first_weight(&a), first_weight(&d));
}
