//! Unit tests of `terrain` (private items).

use super::*;

#[test]
fn level_and_ramp_depths() {
    let t = Terrain::level(0.0);
    assert!(t.penetration(Vec2::new(0.3, 0.01), 0.1).is_none());
    let p = t.penetration(Vec2::new(0.3, -0.02), 0.1).unwrap();
    assert!((p.depth - 0.02).abs() < 1e-15 && (p.normal.y - 1.0).abs() < 1e-15);
    let s = 10f64.to_radians();
    let r = Terrain::incline(0.0, s);
    // a point at depth d below the plane along its normal
    let n = Vec2::new(-s.sin(), s.cos());
    let q = Vec2::new(2.0, 2.0 * s.tan()) - n * 0.003;
    let p = r.penetration(q, 0.1).unwrap();
    assert!((p.depth - 0.003).abs() < 1e-12);
    assert!((p.normal - n).norm() < 1e-12);
}

#[test]
fn stairs_heights_and_riser() {
    let t = Terrain::stairs(0.0, 1.0, 0.15, 0.3, 3, 1.0);
    assert_eq!(t.height_at(0.5), 0.0);
    assert!((t.height_at(1.1) - 0.15).abs() < 1e-15);
    assert!((t.height_at(1.5) - 0.30).abs() < 1e-15);
    assert!((t.height_at(5.0) - 0.45).abs() < 1e-15);
    // just behind the first riser, below the tread: pushed back out of the riser (−x)
    let p = t.penetration(Vec2::new(1.002, 0.10), 0.1).unwrap();
    assert!((p.depth - 0.002).abs() < 1e-12 && (p.normal.x + 1.0).abs() < 1e-12);
    let down = Terrain::stairs(0.0, -1.0, 0.15, 0.3, 3, -1.0);
    assert!((down.height_at(-1.1) - 0.15).abs() < 1e-15);
    assert!(Terrain::new(down.vertices.clone()).is_ok());
}
