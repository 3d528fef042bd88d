//! `exodyn demo`: runs the main job of each capability on built-in data and prints a summary.
//! Each capability adds one part here (a function `fn(&Path) -> anyhow::Result<String>` that
//! writes its outputs into the folder and returns its summary lines).

use std::path::{Path, PathBuf};

/// Arguments of `exodyn demo`.
#[derive(clap::Args)]
pub struct Args {
    /// Folder for the demo's output files (created; existing files are overwritten).
    #[arg(short, long, default_value = "exodyn-demo")]
    pub output: PathBuf,
}

type Part = (&'static str, fn(&Path) -> anyhow::Result<String>);

/// The demo parts, in order.
const PARTS: &[Part] = &[
    ("dynamics", super::r#dyn::demo_part),
    ("signal processing and motion files", exodyn_pipeline::demo_signal::run),
    ("C3D and force plates", exodyn_pipeline::demo_c3d::run),
    ("gait", exodyn_pipeline::demo_walk::demo_part),
    ("gait report", super::report::demo_part),
    ("opensim id", super::id::demo_part),
    ("subject scaling", super::scale::demo_part),
    ("device", super::device::demo),
    ("exoskeleton study (seed 000)", super::exo::demo),
    ("anfis", super::anfis::demo),
    ("optimisation", optimisation),
    ("linkage", crate::commands::linkage::demo),
];

/// Runs every part; stops at the first failure.
pub fn run(args: Args) -> anyhow::Result<()> {
    std::fs::create_dir_all(&args.output)?;
    println!("exodyn {} demo; outputs in {}", env!("CARGO_PKG_VERSION"), args.output.display());
    for (name, part) in PARTS {
        println!("\n== {name} ==");
        println!("{}", part(&args.output)?);
    }
    Ok(())
}

/// Seed 003 §4: fits quadratic response surfaces to the 45 design points (Tables A1/A2),
/// runs the discrete two-level mode (2⁶ = 64 permutations) and the continuous NSGA-II search
/// (minimise P9 with P7 ≤ 0.2 mm and P8 ≤ 55 MPa), and writes both candidate tables.
fn optimisation(dir: &Path) -> anyhow::Result<String> {
    use super::optimize::{Study, candidates_csv, parse_constraint, search, variables};
    use exodyn_optim::{Goal, Importance, Nsga2Settings, ObjectiveKind};
    const DATA: &str = include_str!("../../../../examples/seed003/design_points.csv");
    let names = |s: &str| s.split(',').map(String::from).collect::<Vec<_>>();
    let file = super::rsm::fit_all(
        DATA,
        "examples/seed003/design_points.csv",
        &names("P1,P5,P6,P10,P11,P12"),
        &names("P7,P8,P9"),
        "quadratic",
        None,
    )?;
    let mut out = super::rsm::describe(&file, true);
    std::fs::write(dir.join("seed003_rsm.json"), file.to_json())?;
    let bounds = names("P1=27:33,P5=4.5:5.5,P6=2.7:3.3,P10=13.5:16.5,P11=4.5:5.5,P12=18:22");
    let constraints = vec![parse_constraint(&file, "P7<=0.2")?, parse_constraint(&file, "P8<=55")?];
    let goals =
        vec![Goal { column: 2, kind: ObjectiveKind::Minimize, importance: Importance::Default }];
    let table3 = [
        [27.0, 4.5, 3.3, 16.5, 5.5, 18.0],
        [27.0, 5.5, 3.3, 16.5, 5.5, 18.0],
        [33.0, 4.5, 2.7, 16.5, 4.5, 22.0],
    ];
    for (label, levels, file_name, n) in [
        (
            "discrete two-level mode (every input at one of its bounds)",
            vec!["bounds".to_string()],
            "seed003_candidates_discrete.csv",
            5,
        ),
        ("continuous NSGA-II search", vec![], "seed003_candidates_continuous.csv", 3),
    ] {
        let study = Study {
            goals: goals.clone(),
            constraints: constraints.clone(),
            variables: variables(&file, &bounds, &levels)?,
            nsga2: Nsga2Settings { pop_size: 100, generations: 200, seed: 1, ..Default::default() },
            n_candidates: n,
            interval: 0.95,
            separation: 0.05,
        };
        let outcome = search(&file, &study)?;
        std::fs::write(dir.join(file_name), candidates_csv(&file, &outcome))?;
        out.push_str(&format!("-- {label}: minimise P9, P7 <= 0.2 mm, P8 <= 55 MPa\n"));
        for (i, c) in outcome.candidates.iter().enumerate() {
            let x: Vec<String> =
                file.inputs.iter().zip(&c.x).map(|(n, v)| format!("{n}={v:.3}")).collect();
            let paper = table3.iter().position(|t| t.as_slice() == c.x.as_slice());
            out.push_str(&format!(
                "  #{} {}  P7={:.4} mm P8={:.2} MPa P9={:.4} kg{}{}\n",
                i + 1,
                x.join(" "),
                c.y[0],
                c.y[1],
                c.y[2],
                paper.map_or(String::new(), |k| format!("  = paper's Candidate Point {}", k + 1)),
                if c.inside_hull { "" } else { "  (outside the sampled region: verify by FE)" }
            ));
        }
    }
    out.push_str("paper (Table 3): Candidate Points 1-3 with P9 = 0.5421, 0.5430, 0.5536 kg (docs/validation.md explains the ranks)");
    Ok(out)
}
