//! One module per subcommand.

pub mod bench;
pub mod checkpoint;
pub mod dataset;
pub mod render;
pub mod scenes;
