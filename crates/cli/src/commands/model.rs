//! `exodyn model show FILE`: the tree, the DOF names in order, segment masses, total mass.
//! The model is read by `exodyn_pipeline::model_input`; this file prints it.

use exodyn_model::ModelSpec;
pub use exodyn_pipeline::model_input::{LoadedModel, load_model};
use std::fmt::Write;

/// Arguments of `exodyn model`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub action: Action,
}

/// What to do with a model.
#[derive(clap::Subcommand)]
pub enum Action {
    /// Print the segment tree, the DOF names in order, masses [kg] and the total mass.
    Show {
        /// Model file (.toml, .urdf, .osim) or a built-in sample as `sample:NAME`
        /// (pendulum, double_pendulum, seven_segment, seven_segment_swing, lower_body_3d,
        /// planar7, spatial21, argo).
        model: String,
    },
}

/// Runs `exodyn model`.
pub fn run(args: Args) -> anyhow::Result<()> {
    match args.action {
        Action::Show { model } => {
            let m = load_model(&model)?;
            print!("{}", describe(&m));
            Ok(())
        }
    }
}

/// The text `model show` prints.
pub fn describe(m: &LoadedModel) -> String {
    let spec = &m.spec;
    let mut s = String::new();
    let g = m.model.gravity();
    let _ = writeln!(s, "model: {}", spec.name);
    let _ = writeln!(s, "gravity: ({}, {}, {}) m/s²", g.x, g.y, g.z);
    let _ = writeln!(
        s,
        "segments: {} in the file, {} after welding fixed joints",
        spec.segments.len(),
        m.model.n_segments()
    );
    let _ = writeln!(s, "\ntree (segment  [joint: kind]  mass):");
    fn walk(spec: &ModelSpec, parent: Option<&str>, depth: usize, s: &mut String) {
        for seg in spec.segments.iter().filter(|x| x.parent.as_deref() == parent) {
            let _ = writeln!(
                s,
                "{}{}  [{}: {}]  {:.4} kg",
                "  ".repeat(depth + 1),
                seg.name,
                seg.joint.name,
                seg.joint.kind.name(),
                seg.mass
            );
            walk(spec, Some(&seg.name), depth + 1, s);
        }
    }
    let _ = writeln!(s, "  world");
    walk(spec, None, 0, &mut s);
    let _ = writeln!(s, "\nDOFs ({}, velocity order; nq = {}):", m.model.nv(), m.model.nq());
    for (i, d) in m.model.dof_names().iter().enumerate() {
        let _ = writeln!(s, "  {i:>3}  {d}");
    }
    if m.model.nq() != m.model.nv() {
        let _ =
            writeln!(s, "configuration coordinates (q order): {}", m.model.q_names().join(", "));
    }
    if !m.couplings.is_empty() {
        let _ = writeln!(
            s,
            "\ncouplings ({}; {} independent coordinates):",
            m.couplings.len(),
            m.model.nv() - m.couplings.len()
        );
        for c in &m.couplings {
            let _ = writeln!(s, "  {}", c.describe());
        }
    }
    if !spec.frames.is_empty() {
        let _ = writeln!(s, "\nframes: {}", spec.frames.len());
        for f in &spec.frames {
            let p = f.pose.trans;
            let _ = writeln!(
                s,
                "  {} on {} at ({:.4}, {:.4}, {:.4}) m [{:?}]",
                f.name, f.segment, p.x, p.y, p.z, f.kind
            );
        }
    }
    let _ = writeln!(s, "\ntotal mass: {:.4} kg", m.model.total_mass());
    for n in &m.notes {
        let _ = writeln!(s, "note: {n}");
    }
    s
}
