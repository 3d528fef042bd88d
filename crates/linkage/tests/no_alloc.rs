//! The per-position solves allocate nothing (a counting global allocator guards the hot loop).

use exodyn_linkage::Analysis;
use exodyn_linkage::presets::{LegGeometry, LegMasses, seed003_leg};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    // only allocations of the thread that runs the loop count (the harness has its own threads)
    static WATCH: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if WATCH.with(|w| w.get()) {
            ALLOCS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static A: Counting = Counting;

#[test]
fn solve_all_does_not_allocate() {
    let mech = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap().build().unwrap();
    let mut an = Analysis::new(&mech).unwrap();
    an.solve_all(0.1).unwrap();
    WATCH.with(|w| w.set(true));
    let before = ALLOCS.load(Ordering::SeqCst);
    let mut acc = 0.0;
    for k in 0..360 {
        an.solve_all(std::f64::consts::TAU * k as f64 / 360.0).unwrap();
        acc += an.drive_torque() + an.reaction(3).0.x + an.point_position(9).x;
    }
    let after = ALLOCS.load(Ordering::SeqCst);
    WATCH.with(|w| w.set(false));
    assert!(acc.is_finite());
    assert_eq!(after - before, 0, "allocations in the per-position loop");
}
