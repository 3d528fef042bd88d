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

#[test]
fn walking_steps_do_not_allocate() {
    use exodyn_linkage::ode::{DormandPrince, Tolerance};
    use exodyn_linkage::presets::seed003_walk;
    use exodyn_linkage::walker::{LegLoads, Walker};
    let mech = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap().build().unwrap();
    let mut w = Walker::new(&mech, seed003_walk(&mech, 2, 3.7).unwrap(), 0.0).unwrap();
    let weight = w.total_mass() * 9.80665;
    let mut y = w.initial_state(0.0, 0.0, weight / 2.0);
    let n = w.n_dof();
    y[n + 3] = 3.7;
    let tol = Tolerance { rtol: 1e-6, atol: 1e-8, max_step: 0.005, min_step: 1e-11 };
    let mut dp = DormandPrince::new(y.len(), 1e-3);
    let mut loads = vec![LegLoads::default(); 2];
    let mut t = 0.0;
    let mut dy = vec![0.0; y.len()];
    w.derivative(0.0, &y, &mut dy).unwrap();
    w.leg_loads(&y, &mut loads); // sizes the reaction buffers
    WATCH.with(|x| x.set(true));
    let before = ALLOCS.load(Ordering::SeqCst);
    while t < 1.0 {
        let mut f = |tt: f64, yy: &[f64], d: &mut [f64]| w.derivative(tt, yy, d);
        t += dp.step(&mut f, t, &mut y, 1.0 - t, &tol).unwrap();
        w.leg_loads(&y, &mut loads);
    }
    let count = ALLOCS.load(Ordering::SeqCst) - before;
    WATCH.with(|x| x.set(false));
    assert_eq!(count, 0, "{count} allocations in 1 s of walking steps");
    assert!(y[0].abs() > 0.1, "the frame moved {} m", y[0]);
}
