//! The per-frame loop of `coordinate_inverse_dynamics` allocates nothing: counted with a
//! global allocator, a run over 73 frames allocates no more than a run over 10 frames plus the
//! few reallocations of vectors that grow with the frame count during setup (a per-frame
//! allocation would add at least 63).

use exodyn_kinetics::coordinate_id::{
    CoordinateIdSettings, DerivativeMode, LoadData, coordinate_inverse_dynamics,
};
use exodyn_kinetics::external_loads::ExternalLoadsSpec;
use exodyn_mocap::read_sto;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn per_frame_loop_allocates_nothing() {
    let Some(dir) = exodyn_testdata::require("opensim-gait2354") else { return };
    let m = exodyn_model::osim::read(dir.join("OutputReference/subject01_simbody.osim")).unwrap();
    let model = m.spec.compile().unwrap();
    let coords = read_sto(&dir.join("OutputReference/subject01_walk1_ik.mot")).unwrap();
    let loads = ExternalLoadsSpec::read(&dir.join("subject01_walk1_grf.xml")).unwrap();
    let table = read_sto(loads.datafile.as_deref().unwrap()).unwrap();
    let bound = loads.bind(&table).unwrap();
    for mode in [DerivativeMode::OpenSimCompat, DerivativeMode::Exodyn] {
        let run = |end: f64| {
            let settings = CoordinateIdSettings {
                lowpass_hz: Some(6.0),
                start: Some(0.4),
                end: Some(end),
                mode,
                loads_lowpass_hz: None,
            };
            let load = Some(LoadData { forces: &bound, table: &table });
            let before = ALLOCS.load(Ordering::Relaxed);
            let r = coordinate_inverse_dynamics(&m, &model, &coords, load, &settings).unwrap();
            let n = ALLOCS.load(Ordering::Relaxed) - before;
            (r.time.len(), n)
        };
        let (few, a_few) = run(0.55);
        let (many, a_many) = run(1.6);
        eprintln!("{mode:?}: {few} frames {a_few} allocations, {many} frames {a_many}");
        assert!(many >= few + 60, "{few} and {many} frames");
        assert!(
            a_many <= a_few + 8,
            "{mode:?}: {few} frames {a_few} allocations, {many} frames {a_many}"
        );
    }
}
