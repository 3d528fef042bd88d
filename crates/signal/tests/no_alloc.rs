//! The per-sample loops allocate nothing: after a warm-up call has sized the buffers,
//! filtering another channel of the same length, and evaluating splines, make no allocation.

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
fn hot_loops_do_not_allocate() {
    let x: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.05).sin()).collect();
    let mut out = vec![0.0; x.len()];
    let mut f = exodyn_signal::ZeroLag::lowpass(4, 6.0, 100.0).unwrap();
    f.filter(&x, &mut out).unwrap(); // warm-up sizes the internal buffer
    let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
    let s = exodyn_signal::SmoothingSpline::interpolate(&t, &x[..200], 3).unwrap();
    let c = exodyn_signal::CubicSpline::new(&t, &x[..200], exodyn_signal::EndCondition::Natural)
        .unwrap();
    let mut d = vec![0.0; x.len()];
    let before = ALLOCS.load(Ordering::SeqCst);
    for _ in 0..10 {
        f.filter(&x, &mut out).unwrap();
        exodyn_signal::central_difference(&out, 0.01, &mut d).unwrap();
    }
    let mut acc = 0.0;
    for i in 0..100 {
        acc += s.eval_derivatives(0.1 + i as f64 * 0.001)[2] + c.eval_all(0.2 + i as f64 * 0.01)[1];
    }
    let after = ALLOCS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "allocations in the hot loops");
    assert!(acc.is_finite());
}
