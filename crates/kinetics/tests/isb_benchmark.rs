//! ISB 2-D inverse-dynamics benchmark (A.J. van den Bogert, isbweb.org/data/invdyn): a
//! simulated running stance with exact joint moments. Kinematics at 10 kHz (`all.kin`: hip,
//! knee, ankle, toe x/y [m]), ground reaction (`all.frc`: Fx, Fy [N], COP x [m]), exact moments
//! (`all.mom`: hip, knee, ankle [N·m]), segment parameters from `inertial_properties.csv`.
//!
//! exodyn differentiates the positions itself (central differences) and runs the bottom-up
//! Newton–Euler recursion foot → shank → thigh. Target: RMS error ≤ 0.5 % of the RMS exact
//! moment at each joint, over all samples but the two at each end (no central difference there).

use exodyn_kinetics::load_matching::match_to_central_differences;
use exodyn_kinetics::newton_euler::{JointLoad, SegmentState, Wrench, solve_chain};
use exodyn_kinetics::segment_kinematics::differentiate;
use nalgebra::{Matrix3, Vector3};

fn table(path: &std::path::Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect()
}

struct Segment {
    mass: f64,
    inertia: f64,
    com_fraction: f64,
}

fn inertial(path: &std::path::Path) -> Vec<(String, Segment)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            let v = |i: usize| c[i].trim().parse::<f64>().unwrap();
            (c[0].trim().to_string(), Segment { mass: v(1), inertia: v(2), com_fraction: v(3) })
        })
        .collect()
}

#[test]
fn isb_benchmark_moments_within_half_a_percent() {
    let Some(dir) = exodyn_testdata::require("isb-invdyn-vandenbogert") else { return };
    let kin = table(&dir.join("all.kin"));
    let frc = table(&dir.join("all.frc"));
    let mom = table(&dir.join("all.mom"));
    let props = inertial(&dir.join("inertial_properties.csv"));
    let seg = |name: &str| &props.iter().find(|(n, _)| n == name).unwrap().1;
    let n = kin.len();
    assert_eq!(n, 6001);
    let dt = 1e-4; // 10 kHz
    let point = |row: &Vec<f64>, j: usize| Vector3::new(row[2 * j], row[2 * j + 1], 0.0);
    // Chain in recursion order: foot (ankle → toe), shank (knee → ankle), thigh (hip → knee);
    // (proximal, distal) marker index, segment name.
    let chain = [(2usize, 3usize, "foot"), (1, 2, "shank"), (0, 1, "thigh")];
    let mut states: Vec<Vec<SegmentState>> = vec![Vec::with_capacity(3); n];
    for &(p, d, name) in &chain {
        let s = seg(name);
        let com: Vec<_> = kin
            .iter()
            .map(|r| point(r, p) + s.com_fraction * (point(r, d) - point(r, p)))
            .collect();
        let rot: Vec<_> = kin
            .iter()
            .map(|r| {
                let v = point(r, d) - point(r, p);
                *nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), v.y.atan2(v.x)).matrix()
            })
            .collect();
        let k = differentiate(&com, &rot, dt).unwrap();
        for f in 0..n {
            states[f].push(SegmentState {
                mass: s.mass,
                // planar: only I_zz acts; the other two are irrelevant for rotation about z.
                inertia: Matrix3::from_diagonal(&Vector3::new(s.inertia, s.inertia, s.inertia)),
                com: com[f],
                com_acceleration: k.com_acceleration[f],
                angular_velocity: k.angular_velocity[f],
                angular_acceleration: k.angular_acceleration[f],
                joint: point(&kin[f], p),
            });
        }
    }
    let raw: Vec<Wrench> = frc
        .iter()
        .map(|r| Wrench {
            force: Vector3::new(r[0], r[1], 0.0),
            moment: Vector3::zeros(),
            point: Vector3::new(r[2], 0.0, 0.0),
        })
        .collect();
    let mut matched = raw.clone();
    match_to_central_differences(&mut matched);
    let unmatched = errors(&states, &raw, &mom);
    let errs = errors(&states, &matched, &mom);
    for (j, name) in ["ankle", "knee", "hip"].iter().enumerate() {
        eprintln!(
            "ISB benchmark {name}: RMS error {:.4} % of RMS moment {:.2} N m (loads not matched: {:.4} %)",
            100.0 * errs[j].0,
            errs[j].1,
            100.0 * unmatched[j].0
        );
        assert!(errs[j].0 < 0.005, "{name}: {:.3} %", 100.0 * errs[j].0);
        // Without matching, only the hip (the end of the chain) sees the stick-slip spike.
        assert!(unmatched[j].0 < 0.006, "{name} unmatched: {:.3} %", 100.0 * unmatched[j].0);
    }
}

/// Relative RMS error and RMS exact moment per joint (ankle, knee, hip), samples 2..n−2.
fn errors(states: &[Vec<SegmentState>], grf: &[Wrench], mom: &[Vec<f64>]) -> [(f64, f64); 3] {
    let n = states.len();
    let g = Vector3::new(0.0, -9.81, 0.0);
    let mut out = [JointLoad::default(); 3];
    let (mut se, mut sr) = ([0.0f64; 3], [0.0f64; 3]);
    for f in 2..n - 2 {
        solve_chain(&states[f], &grf[f], &g, &mut out).unwrap();
        // all.mom columns: hip, knee, ankle; out: ankle (foot), knee (shank), hip (thigh).
        for (j, col) in [(0usize, 2usize), (1, 1), (2, 0)] {
            let e = out[j].moment.z - mom[f][col];
            se[j] += e * e;
            sr[j] += mom[f][col] * mom[f][col];
        }
    }
    std::array::from_fn(|j| ((se[j] / sr[j]).sqrt(), (sr[j] / (n - 4) as f64).sqrt()))
}
