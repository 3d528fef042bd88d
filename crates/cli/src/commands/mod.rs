//! One module per subcommand; each has `Args` (clap) and `run(args) -> anyhow::Result<()>`.

pub mod bench;
pub mod anfis;
pub mod demo;
pub mod r#dyn;
pub mod model;
pub mod compare;
pub mod convert;
pub mod demo;
pub mod demo_signal;
pub mod grf;
pub mod inspect;
pub mod analyze;
pub mod demo;
pub mod gait;
pub mod doe;
pub mod optimize;
pub mod rsm;
pub mod linkage;
pub mod linkage_synth;
