//! `dyn_table` as a library call on the pendulum sample, against its closed forms:
//! τ = (I + m lc²) a + m g lc sin q (rnea), the tip at (2 lc sin q, −2 lc cos q) (fk), the
//! kinetic energy ½ (I + m lc²) v² (energy); and a non-finite result named by file and line.

use exodyn_dynamics::ReactionFrame;
use exodyn_model::samples::{G, PENDULUM_IZZ, PENDULUM_LC, PENDULUM_MASS};
use exodyn_pipeline::dyn_table::{Algorithm, DynOptions, dyn_table};

fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect()
}

#[test]
fn pendulum_rnea_fk_and_energy_are_the_closed_forms() {
    let d = std::env::temp_dir().join(format!("exodyn-pipeline-dyn-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("states.csv");
    let mut s = String::from("time,q:hinge,v:hinge,a:hinge\n");
    let state = |k: usize| {
        (0.1 * k as f64, -1.0 + 0.3 * k as f64, 0.7 - 0.2 * k as f64, 2.0 - 0.5 * k as f64)
    };
    for k in 0..8 {
        let (t, q, v, a) = state(k);
        s.push_str(&format!("{t},{q},{v},{a}\n"));
    }
    std::fs::write(&p, s).unwrap();
    let model = exodyn_model::samples::pendulum();
    let run = |algorithm| {
        dyn_table(&DynOptions {
            algorithm,
            model: &model,
            couplings: &[],
            model_label: "sample:pendulum".into(),
            input: p.clone(),
            frame: ReactionFrame::Child,
            allow_nonfinite: false,
        })
        .unwrap()
    };
    let (m, lc, i) = (PENDULUM_MASS, PENDULUM_LC, PENDULUM_IZZ);
    let j = i + m * lc * lc;
    let id = run(Algorithm::Rnea);
    assert_eq!(id.header, vec!["time", "tau:hinge"]);
    assert!(id.has_time);
    let fk = run(Algorithm::Fk);
    let tip = fk.header.iter().position(|h| h == "frame:tip:x").unwrap();
    let en = run(Algorithm::Energy);
    for (k, ((r, f), e)) in rows(&id.csv).iter().zip(rows(&fk.csv)).zip(rows(&en.csv)).enumerate() {
        let (t, q, v, a) = state(k);
        assert!((r[0] - t).abs() < 1e-12);
        let tau = j * a + m * G * lc * q.sin();
        assert!((r[1] - tau).abs() < 1e-9, "row {k}: {} vs {tau}", r[1]);
        assert!((f[tip] - 2.0 * lc * q.sin()).abs() < 1e-12);
        assert!((f[tip + 1] + 2.0 * lc * q.cos()).abs() < 1e-12);
        assert!((e[1] - 0.5 * j * v * v).abs() < 1e-12, "kinetic");
        assert!((e[3] - e[1] - e[2]).abs() < 1e-12, "total");
    }
    assert_eq!(id.rows, 8);
    assert!(
        (id.peak[1]
            - (0..8)
                .map(|k| {
                    let (_, q, _, a) = state(k);
                    (j * a + m * G * lc * q.sin()).abs()
                })
                .fold(0.0, f64::max))
        .abs()
            < 1e-9
    );

    // a value beyond double precision's range: the error names the file and line
    std::fs::write(&p, "q:hinge,v:hinge,a:hinge\n0,0,1e308\n0,0,1e309\n").unwrap();
    let e = dyn_table(&DynOptions {
        algorithm: Algorithm::Rnea,
        model: &model,
        couplings: &[],
        model_label: "sample:pendulum".into(),
        input: p.clone(),
        frame: ReactionFrame::Child,
        allow_nonfinite: false,
    })
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("states.csv: line 3"), "{e}");
}
