//! `linkage_walk::walk` as a library call on the seed 003 leg: on level ground the feet carry
//! the machine's weight on average over whole crank turns (Newton), the total mass is the
//! frame's plus the legs' links (plus a Dempster/Winter mannequin, whose segment fractions sum
//! to the body mass), and the energy balance holds.

use exodyn_pipeline::linkage_walk::{WalkSettings, walk};
use exodyn_report::Provenance;

fn settings(scenario: &str, duration: f64) -> WalkSettings {
    WalkSettings {
        scenario: Some(scenario.into()),
        legs: 2,
        omega: 3.7,
        motor: "servo".into(),
        frame_mass: 10.0,
        frame: None,
        friction: 0.8,
        out_dt: 0.005,
        rtol: 1e-6,
        fe_link: "coupler".into(),
        sole: 0.0,
        mannequin: None,
        duration,
    }
}

fn summary(w: &exodyn_pipeline::linkage_walk::Walk, q: &str) -> f64 {
    let s = &w.files.iter().find(|f| f.0 == "summary.csv").unwrap().1;
    s.lines()
        .find_map(|l| l.strip_prefix(&format!("{q},")))
        .and_then(|v| v.split(',').next())
        .unwrap_or_else(|| panic!("no {q} in {s}"))
        .parse()
        .unwrap()
}

#[test]
fn level_walk_carries_the_weight_and_masses_add_up() {
    let mut prov = Provenance::for_this_run();
    let spec = exodyn_pipeline::linkage_input::mechanism_spec(
        None,
        Some("seed003-leg"),
        1.2, // kg/m, the CLI's default
        360,
        &mut prov,
    )
    .unwrap();
    let mech = exodyn_pipeline::linkage_input::build(None, &spec).unwrap();
    let links: f64 = mech.links.iter().skip(1).map(|l| l.mass).sum();
    let w = walk(&mech, &settings("level", 4.0), prov.clone()).unwrap();
    assert!((w.total_mass_kg - (10.0 + 2.0 * links)).abs() < 1e-9);
    let names: Vec<&str> = w.files.iter().map(|f| f.0.as_str()).collect();
    assert_eq!(
        names,
        [
            "motion.csv",
            "joints.csv",
            "contacts.csv",
            "summary.csv",
            "loadcases_coupler.csv",
            "provenance.json"
        ]
    );
    let carried = summary(&w, "mean_vertical_contact_over_weight");
    assert!((carried - 1.0).abs() < 0.03, "mean contact / weight {carried}");
    assert!(summary(&w, "max_energy_residual") < 1e-3);
    assert!(w.progression_m.0.abs() > 0.3, "it walks: {:?}", w.progression_m);
    // the mannequin adds its whole body mass (legs on the legs, HAT on the frame)
    let mut s = settings("fixed", 0.5);
    s.mannequin = Some((75.0, 1.75));
    let m = walk(&mech, &s, prov).unwrap();
    assert!((m.total_mass_kg - (10.0 + 2.0 * links + 75.0)).abs() < 0.1, "{}", m.total_mass_kg);
    assert!(m.files.iter().any(|f| f.0 == "cuffs.csv"));
    assert!(m.notes.contains("Dempster/Winter"));
}
