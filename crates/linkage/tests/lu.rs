//! Tests of `exodyn_linkage::lu` (moved from the unit-test module of `src/lu.rs`).

use exodyn_linkage::lu::*;

#[test]
fn solves_and_transposed_solves_match_nalgebra() {
    let n = 5;
    let a: Vec<f64> =
        (0..n * n).map(|i| ((i * 7 + 3) % 11) as f64 - 5.0 + (i % 6) as f64 * 0.1).collect();
    let m = nalgebra::DMatrix::from_row_slice(n, n, &a);
    let b: Vec<f64> = (0..n).map(|i| i as f64 - 1.5).collect();
    let mut lu = a.clone();
    let mut piv = vec![0; n];
    factor(&mut lu, n, &mut piv, 1e-14).unwrap();
    let mut x = b.clone();
    solve(&lu, n, &piv, &mut x);
    let r =
        &m * nalgebra::DVector::from_column_slice(&x) - nalgebra::DVector::from_column_slice(&b);
    assert!(r.norm() < 1e-12, "{r}");
    let mut y = b.clone();
    solve_transposed(&lu, n, &piv, &mut y);
    let r = m.transpose() * nalgebra::DVector::from_column_slice(&y)
        - nalgebra::DVector::from_column_slice(&b);
    assert!(r.norm() < 1e-12, "{r}");
}

#[test]
fn general_path_for_larger_orders() {
    let n = 9;
    let a: Vec<f64> = (0..n * n)
        .map(|i| ((i * 5 + 1) % 13) as f64 - 6.0 + if i % (n + 1) == 0 { 9.0 } else { 0.0 })
        .collect();
    let m = nalgebra::DMatrix::from_row_slice(n, n, &a);
    let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
    let mut lu = a.clone();
    let mut piv = vec![0; n];
    factor(&mut lu, n, &mut piv, 1e-14).unwrap();
    let mut x = b.clone();
    solve(&lu, n, &piv, &mut x);
    let r =
        &m * nalgebra::DVector::from_column_slice(&x) - nalgebra::DVector::from_column_slice(&b);
    assert!(r.norm() < 1e-11, "{r}");
    let mut y = b.clone();
    solve_transposed(&lu, n, &piv, &mut y);
    let r = m.transpose() * nalgebra::DVector::from_column_slice(&y)
        - nalgebra::DVector::from_column_slice(&b);
    assert!(r.norm() < 1e-11, "{r}");
}

#[test]
fn singular_is_reported() {
    let mut a = vec![1.0, 2.0, 2.0, 4.0];
    let mut piv = vec![0; 2];
    assert!(factor(&mut a, 2, &mut piv, 1e-12).is_err());
}
