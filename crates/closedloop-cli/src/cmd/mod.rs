//! One module per subcommand (`traj_run` is what `train traj` and `eval` share).

pub mod bench;
pub mod bench_traj;
pub mod checkpoint;
pub mod dataset;
pub mod eval;
pub mod experiment;
pub mod render;
pub mod scenes;
pub mod train;
pub mod traj_run;
