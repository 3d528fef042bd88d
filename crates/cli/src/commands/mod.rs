//! One module per subcommand; each has `Args` (clap) and `run(args) -> anyhow::Result<()>`.

pub mod analyze;
pub mod bench;
pub mod demo;
pub mod r#dyn;
pub mod gait;
pub mod id;
pub mod ik;
pub mod model;
