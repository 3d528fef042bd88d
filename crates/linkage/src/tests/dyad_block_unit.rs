//! Unit tests of `dyad_block` that need its private items (kept beside the crate's sources).

use super::*;

#[test]
fn elimination_matches_the_dense_solve() {
    #[rustfmt::skip]
    let j = [
        1.0, 0.0, -0.3, 0.0, 0.0, 0.0,
        0.0, 1.0, 0.7, 0.0, 0.0, 0.0,
        -1.0, 0.0, 0.2, 1.0, 0.0, -0.4,
        0.0, -1.0, -0.5, 0.0, 1.0, 0.1,
        0.0, 0.0, 0.0, -1.0, 0.0, 0.6,
        0.0, 0.0, 0.0, 0.0, -1.0, 0.25,
    ];
    let blk = DyadBlock::from_matrix(&j).unwrap();
    let m = nalgebra::DMatrix::from_row_slice(6, 6, &j);
    let b = [0.3, -1.0, 0.5, 2.0, -0.7, 0.1];
    let mut x = b;
    blk.solve(&mut x);
    let r =
        &m * nalgebra::DVector::from_column_slice(&x) - nalgebra::DVector::from_column_slice(&b);
    assert!(r.norm() < 1e-14, "{r}");
    let mut y = b;
    blk.solve_transposed(&mut y);
    let r = m.transpose() * nalgebra::DVector::from_column_slice(&y)
        - nalgebra::DVector::from_column_slice(&b);
    assert!(r.norm() < 1e-14, "{r}");
    assert!(blk.clearly_above(1e-10) && blk.conditioning() > 1e-10);
    // a dead-centre block (k₁ ∥ k₂) is never "clearly above", and its conditioning is ~0
    let mut dead = blk;
    dead.k2 = [2.0 * dead.k1[0], 2.0 * dead.k1[1]];
    dead.det = dead.k1[0] * dead.k2[1] - dead.k1[1] * dead.k2[0];
    assert!(!dead.clearly_above(1e-10) && dead.conditioning() < 1e-10);
    let mut other = j;
    other[1] = 0.5;
    assert!(DyadBlock::from_matrix(&other).is_none());
}

#[test]
fn crank_block_matches_the_dense_solve() {
    let j = [-1.0, 0.0, 0.02, 0.0, -1.0, -0.01, 0.0, 0.0, 1.0];
    let blk = CrankBlock::from_matrix(&j).unwrap();
    let m = nalgebra::DMatrix::from_row_slice(3, 3, &j);
    let b = [0.3, -1.0, 2.0];
    let mut x = b;
    blk.solve(&mut x);
    let r =
        &m * nalgebra::DVector::from_column_slice(&x) - nalgebra::DVector::from_column_slice(&b);
    assert!(r.norm() < 1e-15);
    let mut y = b;
    blk.solve_transposed(&mut y);
    let r = m.transpose() * nalgebra::DVector::from_column_slice(&y)
        - nalgebra::DVector::from_column_slice(&b);
    assert!(r.norm() < 1e-15);
}
