//! Prints a one-line summary of each C3D file given (development aid).
fn main() {
    for a in std::env::args().skip(1) {
        match exodyn_mocap::c3d::read_c3d(std::path::Path::new(&a)) {
            Ok(f) => {
                let t = &f.trial;
                println!(
                    "OK {a}: {} {} frames={} pts={} rate={} an={:?} plates={:?} ev={} warn={:?}",
                    f.processor.name(),
                    if f.float_data { "real" } else { "int" },
                    t.markers.n_frames,
                    t.markers.labels.len(),
                    t.rate_hz,
                    t.analogs.as_ref().map(|x| (x.labels.len(), x.rate_hz)),
                    t.force_plates.iter().map(|p| p.plate_type).collect::<Vec<_>>(),
                    t.events.len(),
                    f.warnings
                );
            }
            Err(e) => println!("ERR {a}: {e}"),
        }
    }
}
