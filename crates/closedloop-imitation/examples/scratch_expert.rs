use closedloop_core::{Env, EnvSpec, BoxSpace, CoreError, EnvState, Step};
use closedloop_imitation::expert::{ExpertTraining, train_expert};
use closedloop_imitation::tasks::{MultiReacher, MultiReacherConfig};
use closedloop_sim::Scene;
struct Rel { e: MultiReacher, spec: EnvSpec, rel: bool }
impl Rel { fn f(&self, x: Vec<f64>) -> Vec<f64> { if !self.rel { return x; } let mut y = x.clone(); y.push(x[6]-x[4]); y.push(x[7]-x[5]); y } }
impl Env for Rel {
    fn spec(&self) -> &EnvSpec { &self.spec }
    fn reset(&mut self, s: u64) -> Result<Vec<f64>, CoreError> { let x = self.e.reset(s)?; Ok(self.f(x)) }
    fn step(&mut self, a: &[f64]) -> Result<Step, CoreError> { let mut s = self.e.step(a)?; s.obs = self.f(s.obs); Ok(s) }
    fn get_state(&self) -> EnvState { self.e.get_state() }
    fn set_state(&mut self, s: &EnvState) -> Result<(), CoreError> { self.e.set_state(s) }
    fn observe(&self) -> Vec<f64> { self.f(self.e.observe()) }
}
fn main() {
    let scene = Scene::load("reacher_v1").unwrap();
    let k: usize = std::env::args().nth(1).map_or(2, |s| s.parse().unwrap());
    let it: usize = std::env::args().nth(2).map_or(100, |s| s.parse().unwrap());
    let v = |k: &str, d: f64| std::env::var(k).ok().and_then(|x| x.parse().ok()).unwrap_or(d);
    let rel = v("REL", 0.0) > 0.0;
    let cfg = MultiReacherConfig { targets: k, skill: Some(0), ..Default::default() };
    let mk = || { let e = MultiReacher::new(&scene, cfg.clone()).unwrap(); let mut spec = e.spec().clone(); if rel { let mut n = spec.observation.names.clone(); n.push("rx".into()); n.push("ry".into()); spec.observation = BoxSpace::unbounded(n);} Rel { e, spec, rel } };
    let tasks: Vec<_> = (0..8).map(|_| mk()).collect();
    let t0 = std::time::Instant::now();
    let ppo = closedloop_rl::PpoConfig { steps_per_agent: 250, learning_rate: v("LR", 1e-3), target_kl: (v("TKL", 0.01) > 0.0).then(|| v("TKL", 0.01)), init_log_std: v("STD", -0.5), epochs: v("EP", 10.0) as usize, entropy_coef: v("ENT", 0.0), gamma: v("G", 0.99), ..Default::default() };
    let (pol, _) = train_expert(tasks, &ExpertTraining { iterations: it, optimiser: closedloop_rl::OnPolicyConfig::Ppo(ppo) }, &mut |s| {
        if s.iteration % 20 == 0 { eprintln!("{} {:.3} {:.1}s", s.iteration, s.mean_return, t0.elapsed().as_secs_f64()); }
    }).unwrap();
    let mut env = mk();
    let mut ok = 0; let mut dsum = 0.0;
    for seed in 1000..1050 {
        let mut x = env.reset(seed).unwrap();
        for _ in 0..50 { x = env.step(&pol.act(&x).unwrap()).unwrap().obs; }
        let d = env.e.distance(0); dsum += d; if d < 0.05 { ok += 1; }
    }
    println!("k={k} it={it} reached {ok}/50 mean final dist {:.3} in {:.1}s", dsum / 50.0, t0.elapsed().as_secs_f64());
}
