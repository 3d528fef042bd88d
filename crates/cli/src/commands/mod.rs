//! One module per subcommand; each has `Args` (clap) and `run(args) -> anyhow::Result<()>`.

pub mod analyze;
pub mod demo;
pub mod gait;
