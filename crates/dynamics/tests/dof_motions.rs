//! `dof_motions_world` against `point_jacobian`: shifting each DOF's world motion to a point
//! gives that point's Jacobian column (every joint kind, custom joints included).

mod common;

use common::*;
use exodyn_dynamics::*;
use exodyn_model::SegmentId;

#[test]
fn dof_motions_shifted_to_a_point_are_its_jacobian_columns() {
    for seed in 0..8 {
        let m = every_kind_model(seed);
        let mut ws = Workspace::new(&m);
        let (q, _, _) = random_state(&m, seed);
        fk_positions(&m, &mut ws, &q).unwrap();
        let mut cols = vec![Motion::zero(); m.nv()];
        dof_motions_world(&m, &ws, &mut cols).unwrap();
        let mut g = Gen::new(seed);
        for seg in 0..m.n_segments() {
            let local = g.vec3(0.3);
            let p = segment_pose(&ws, SegmentId(seg)).unwrap().transform_point(&local);
            let j = point_jacobian(&m, &mut ws, SegmentId(seg), &local).unwrap().clone();
            for (k, c) in cols.iter().enumerate() {
                let moved = j.column(k).iter().any(|v| *v != 0.0);
                if !moved {
                    continue; // not an ancestor DOF of this segment
                }
                let lin = c.lin + c.ang.cross(&p);
                for r in 0..3 {
                    assert!((j[(r, k)] - c.ang[r]).abs() < 1e-12, "seed {seed} seg {seg} dof {k}");
                    assert!(
                        (j[(r + 3, k)] - lin[r]).abs() < 1e-12,
                        "seed {seed} seg {seg} dof {k}"
                    );
                }
            }
        }
        assert!(dof_motions_world(&m, &ws, &mut cols[1..]).is_err());
    }
}
