//! One module per subcommand; each has `Args` (clap) and `run(args) -> anyhow::Result<()>`.

#[path = "analyze_command.rs"]
pub mod analyze;
pub mod anfis;
pub mod bench;
pub mod body_load_args;
pub mod compare;
pub mod convert;
pub mod demo;
pub mod demo_c3d;
pub mod demo_signal;
pub mod device;
pub mod device_balance;
pub mod doe;
pub mod r#dyn;
pub mod gait;
pub mod grf;
pub mod id;
pub mod ik;
pub mod inspect;
pub mod linkage;
pub mod linkage_synth;
pub mod model;
pub mod optimize;
pub mod report;
pub mod rsm;
pub mod scale;
