//! The per-call algorithms allocate nothing: a counting global allocator (this test binary only)
//! counts heap allocations during repeated calls on every sample model.

use exodyn_dynamics::*;
use exodyn_model::{FrameId, samples};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // only the measuring thread counts (the test harness's own threads may allocate meanwhile)
    static COUNTING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn counted() {
    if COUNTING.with(|c| c.get()) {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        counted();
        // SAFETY: forwards to the system allocator with the caller's layout.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` with `layout` (see `alloc`).
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        counted();
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    let r = f();
    COUNTING.with(|c| c.set(false));
    (ALLOCATIONS.load(Ordering::SeqCst) - before, r)
}

#[test]
fn per_call_algorithms_do_not_allocate() {
    for name in samples::NAMES {
        let m = samples::by_name(name).unwrap();
        let mut ws = Workspace::new(&m);
        let mut int = Integrator::new(&m);
        let mut q = m.neutral_q();
        for (k, x) in q.iter_mut().enumerate() {
            *x += 0.1 * k as f64;
        }
        m.normalize_q(&mut q);
        let v: Vec<f64> = (0..m.nv()).map(|k| 0.2 - 0.03 * k as f64).collect();
        let a: Vec<f64> = (0..m.nv()).map(|k| 0.1 * k as f64).collect();
        let fext =
            vec![Force::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(-1.0, 0.5, 2.0)); m.n_segments()];
        let mut qn = q.clone();
        let mut qs = q.clone();
        let mut vs = v.clone();
        let mut links = vec![LinkState::zero(); m.n_segments()];
        let (n, ()) = count(|| {
            for _ in 0..10 {
                rnea(&m, &mut ws, &q, &v, &a, None).unwrap();
                rnea(&m, &mut ws, &q, &v, &a, Some(&fext)).unwrap();
                rnea_general(&m, &mut ws, &q, &v, &a, None).unwrap();
                crba(&m, &mut ws, &q).unwrap();
                aba(&m, &mut ws, &q, &v, &a, Some(&fext)).unwrap();
                bias_forces(&m, &mut ws, &q, &v).unwrap();
                gravity_forces(&m, &mut ws, &q).unwrap();
                coriolis_forces(&m, &mut ws, &q, &v).unwrap();
                fk(&m, &mut ws, &q, &v, &a).unwrap();
                fk_positions(&m, &mut ws, &q).unwrap();
                for frame in [ReactionFrame::Child, ReactionFrame::Parent, ReactionFrame::World] {
                    joint_reactions(&m, &mut ws, &q, &v, &a, Some(&fext), frame).unwrap();
                }
                link_kinematics(&m, &mut ws, &q, &v, &a, &mut links).unwrap();
                if !m.frames().is_empty() {
                    frame_jacobian(&m, &mut ws, FrameId(0)).unwrap();
                    frame_jdot_v(&m, &mut ws, &q, &v, FrameId(0)).unwrap();
                }
                com_jacobian(&m, &mut ws).unwrap();
                regressor(&m, &mut ws, &q, &v, &a).unwrap();
                integrate_configuration(&m, &q, &v, 1e-3, &mut qn).unwrap();
                int.rk4_step(&m, &mut ws, 0.0, 1e-3, &mut qs, &mut vs, |_, _, _, t| t.fill(0.0))
                    .unwrap();
                int.semi_implicit_euler_step(
                    &m,
                    &mut ws,
                    0.0,
                    1e-3,
                    &mut qs,
                    &mut vs,
                    |_, _, _, t| t.fill(0.0),
                )
                .unwrap();
            }
        });
        assert_eq!(n, 0, "{name}: {n} allocations in 10 rounds of calls");
    }
    // the counter works: a Vec allocates
    let (n, v) = count(|| vec![1.0f64; 16]);
    assert!(n >= 1 && v.len() == 16);
}
