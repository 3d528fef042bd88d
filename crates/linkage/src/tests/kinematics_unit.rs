//! Unit tests of `kinematics` that need its private items (kept beside the crate's sources).

use super::*;
use crate::presets::{LegGeometry, LegMasses, seed003_leg};

/// The dyad blocks read straight from the equations equal those read from the assembled
/// dense 6 × 6 blocks, bit for bit, over a turn of the seed 003 leg.
#[test]
fn direct_dyad_blocks_equal_the_assembled_ones() {
    let spec = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap();
    let mech = spec.build().unwrap();
    let mut an = Analysis::new(&mech).unwrap();
    let mut dyads = 0;
    for k in 0..36 {
        an.solve_position(std::f64::consts::TAU * k as f64 / 36.0).unwrap();
        for g in 0..an.plan.groups.len() {
            if !matches!(an.plan.groups[g].kind, GroupKind::Rrr { .. }) {
                continue;
            }
            let direct = an.dyad_blocks[g];
            an.assemble_group(g, an.phi);
            let dense = DyadBlock::from_matrix(&an.lu[g]).map(FastBlock::Dyad);
            assert!(direct.is_some());
            assert_eq!(direct, dense, "group {g} at step {k}");
            dyads += 1;
        }
    }
    assert_eq!(dyads, 36 * 3, "the leg has three RRR dyads");
}
