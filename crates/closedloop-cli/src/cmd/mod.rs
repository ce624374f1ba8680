//! One module per subcommand (`traj_run` is what `train traj` and `eval` share).

pub mod bench;
pub mod bench_nets;
pub mod bench_ppo;
pub mod bench_simopt;
pub mod bench_traj;
pub mod checkpoint;
pub mod dataset;
pub mod eval;
pub mod experiment;
pub mod export;
pub mod gap;
pub mod gap_report;
pub mod ppo_run;
pub mod randomize;
pub mod render;
pub mod scenes;
pub mod simopt;
pub mod simopt_io;
pub mod tcn;
pub mod train;
pub mod train_pose;
pub mod train_ppo;
pub mod traj_run;
pub mod visuomotor;
pub mod visuomotor_gps;
