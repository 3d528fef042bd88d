//! One IK frame solve allocates nothing once the solver exists (CONVENTIONS.md: no allocation
//! in per-frame loops). A counting global allocator counts every allocation made while
//! [`MarkerIk::solve`] runs on a warm-started frame and on a frame from a neutral pose.
//! This binary holds a single test so that no other test thread allocates meanwhile.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use exodyn_kinetics::cardan::{Sequence, compose};
use exodyn_kinetics::ik::{IkOptions, MarkerIk};
use exodyn_kinetics::presets::{lower_body_3d, lower_body_3d_markers};
use exodyn_model::Rot3;
use nalgebra::Vector3;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Only the test's own thread is counted: libtest's main thread may allocate meanwhile
    /// (seen once as a flaky failure).
    static COUNTED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn counted_thread() -> bool {
    COUNTED.try_with(|c| c.get()).unwrap_or(false)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if counted_thread() {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if counted_thread() {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn one_ik_frame_allocates_nothing_after_warm_up() {
    COUNTED.with(|c| c.set(true));
    let model = lower_body_3d().compile().unwrap();
    let names = lower_body_3d_markers();
    let mut ik = MarkerIk::new(&model, &names, &vec![1.0; names.len()]).unwrap();
    let off = |name: &str| model.joints()[model.joint_id(name).unwrap().0].q_offset;
    let pose = |t: f64| {
        let mut q = model.neutral_q();
        let o = off("pelvis");
        q[o..o + 3].copy_from_slice(&[1.2 * t, 0.95, 0.0]);
        let h = off("hip_r");
        q[h..h + 4].copy_from_slice(
            &Rot3::from_matrix_unchecked(compose(
                Sequence::ZXY,
                [0.3 * (6.0 * t).sin(), 0.05, 0.1],
            ))
            .to_quaternion(),
        );
        q[off("knee_r")] = 0.6 + 0.5 * (6.0 * t).cos();
        q
    };
    let opts = IkOptions::default();
    let mut targets = vec![Vector3::zeros(); names.len()];
    let mut q = pose(0.0);
    let mut neutral = model.neutral_q();
    neutral[off("pelvis") + 1] = 0.9;
    // Warm-up frame, then counted frames of a walk at 100 Hz.
    ik.marker_positions(&model, &pose(0.01), &mut targets).unwrap();
    ik.solve(&model, &mut q, &targets, &opts).unwrap();
    for k in 2..6 {
        let truth = pose(k as f64 * 0.01);
        ik.marker_positions(&model, &truth, &mut targets).unwrap();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        let frame = ik.solve(&model, &mut q, &targets, &opts).unwrap();
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(after - before, 0, "frame {k}: {} allocations", after - before);
        // The solve really converged (the count is of a real solve, not an early exit).
        assert!(frame.iterations >= 2 && frame.rms < 1e-9, "{frame:?}");
    }
    // From a neutral pose: more iterations, more rejected steps, still no allocation.
    let mut q0 = neutral.clone();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let frame = ik.solve(&model, &mut q0, &targets, &opts).unwrap();
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "from neutral: {} allocations", after - before);
    assert!(frame.rms < 1e-6, "{frame:?}");
}
