//! One module per subcommand; each has `Args` (clap) and `run(args) -> anyhow::Result<()>`.

pub mod compare;
pub mod convert;
pub mod demo;
pub mod demo_c3d;
pub mod demo_signal;
pub mod grf;
pub mod inspect;
