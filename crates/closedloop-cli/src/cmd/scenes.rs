//! `closedloop scenes list`: the versioned scenes with their sizes, cameras and task.

use crate::Global;
use anyhow::Result;
use clap::Subcommand;
use closedloop_sim::probe::{ObjKind, names};
use closedloop_sim::{Scene, TaskKind};

/// Scene subcommands.
#[derive(Subcommand, Debug)]
pub enum ScenesCmd {
    /// List scenes/ with DoF, actuators, cameras and their task.
    List,
}

/// Runs a scenes subcommand.
pub fn run(_g: Global, c: ScenesCmd) -> Result<()> {
    let ScenesCmd::List = c;
    println!(
        "{:<20} {:>3} {:>3} {:>9} {:<16} {:<14} description",
        "scene", "nq", "nu", "dt_s", "cameras", "task"
    );
    for entry in closedloop_sim::scene::list_scenes() {
        match Scene::load_path(&entry.path) {
            Ok(s) => {
                let f = s.model.ffi();
                println!(
                    "{:<20} {:>3} {:>3} {:>9} {:<16} {:<14} {}",
                    entry.name,
                    f.nq,
                    f.nu,
                    s.timestep_s(),
                    names(&s.model, ObjKind::Camera).join(","),
                    format!("{:?}", TaskKind::for_scene(&entry.name)),
                    entry.description
                );
            }
            Err(e) => println!("{:<20} (does not load: {e})", entry.name),
        }
    }
    Ok(())
}
