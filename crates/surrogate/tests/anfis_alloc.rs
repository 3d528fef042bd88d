//! `Anfis::eval` (and so `Surrogate::predict`) must not allocate: a counting allocator
//! guards it (ARCHITECTURE.md, "Nothing allocates per frame").

use exodyn_surrogate::Surrogate;
use exodyn_surrogate::anfis::{Dataset, GridOptions, TrainOptions, grid_partition, train};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static A: Counting = Counting;

#[test]
fn predict_does_not_allocate() {
    let (mut x, mut y) = (vec![], vec![]);
    for i in 0..400 {
        let t = i as f64 * 0.01;
        let row = [t.sin(), t.cos(), (2.0 * t).sin()];
        y.push(row[0] * row[1] + row[2]);
        x.extend(row);
    }
    let names = vec!["angle".into(), "velocity".into(), "acceleration".into()];
    let data = Dataset::new(names, "torque".into(), x, y).unwrap();
    let mut m = grid_partition(&data, &[3], &GridOptions::default()).unwrap();
    train(&mut m, &data, None, &TrainOptions { epochs: 2, ..Default::default() }).unwrap();
    let s: &dyn Surrogate = &m;
    let rows: Vec<&[f64]> = data.x().chunks(3).collect();
    let before = ALLOCS.load(Ordering::SeqCst);
    let mut acc = 0.0;
    for r in &rows {
        acc += s.predict(r);
    }
    let after = ALLOCS.load(Ordering::SeqCst);
    assert!(acc.is_finite());
    assert_eq!(after - before, 0, "predict allocated {} times for 400 samples", after - before);
}
