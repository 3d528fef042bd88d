//! One module per subcommand; each has `Args` (clap) and `run(args) -> anyhow::Result<()>`.

pub mod compare;
pub mod convert;
pub mod demo;
pub mod grf;
pub mod inspect;
pub mod demo_signal;
