//! The C3D decoder allocates once per array, never per frame or value: the number of
//! allocations of a read does not grow with the number of frames.

use exodyn_mocap::c3d::{read_c3d_bytes, write_c3d_bytes};
use exodyn_mocap::{Analogs, LengthUnit, Markers, Trial};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static A: Counting = Counting;

fn file(n_frames: usize) -> Vec<u8> {
    let (nm, nch, spf) = (20, 8, 10);
    let t = Trial {
        rate_hz: 100.0,
        first_frame: 1,
        point_units: LengthUnit::Millimetre,
        markers: Markers {
            labels: (0..nm).map(|i| format!("M{i}")).collect(),
            xyz: (0..n_frames * nm * 3).map(|i| i as f64).collect(),
            residuals: vec![1.0; n_frames * nm],
            n_frames,
        },
        analogs: Some(Analogs {
            labels: (0..nch).map(|i| format!("A{i}")).collect(),
            units: vec!["V".into(); nch],
            rate_hz: 1000.0,
            values: (0..n_frames * spf * nch).map(|i| i as f64 * 0.5).collect(),
            n_samples: n_frames * spf,
        }),
        force_plates: vec![],
        events: vec![],
        subject: vec![],
    };
    write_c3d_bytes(&t, None).unwrap()
}

/// Allocations of one read: the fewest over three reads, because the counter is global and the
/// test harness's own thread may allocate while a read runs (seen once as a flaky failure).
fn allocations_of_read(bytes: &[u8]) -> usize {
    (0..3)
        .map(|_| {
            let before = ALLOCS.load(Ordering::Relaxed);
            let f = read_c3d_bytes(bytes).unwrap();
            let after = ALLOCS.load(Ordering::Relaxed);
            drop(f);
            after - before
        })
        .min()
        .unwrap_or(usize::MAX)
}

#[test]
fn allocations_do_not_grow_with_frames() {
    let (small, large) = (file(10), file(2000));
    let a = allocations_of_read(&small);
    let b = allocations_of_read(&large);
    assert_eq!(a, b, "10 frames: {a} allocations, 2000 frames: {b}");
}
