//! Mutated and truncated text files never make the readers panic: they parse or give an error.

use exodyn_mocap::csv::parse_csv;
use exodyn_mocap::sto::parse_sto;
use exodyn_mocap::trc::parse_trc;
use proptest::prelude::*;
use std::path::Path;

const TRC: &str = "PathFileType\t4\t(X/Y/Z)\tsmall.trc\n\
DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n\
100.00\t100.00\t3\t2\tmm\t100.00\t1\t3\n\
Frame#\tTime\tA\t\t\tB\t\t\n\
\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\
\n\
1\t0.000\t1\t2\t3\t4\t5\t6\n\
2\t0.010\t\t\t\t7\t8\t9\n\
3\t0.020\t1.5\t2.5\t3.5\n";

const STO: &str = "test\nversion=1\nnRows=2\nnColumns=3\ninDegrees=yes\nendheader\ntime\ta\tb\n0\t1\t2\n0.1\t3\t4\n";

fn mutate(base: &str, edits: &[(usize, u8)], cut: usize) -> String {
    let mut b = base.as_bytes().to_vec();
    for &(pos, byte) in edits {
        let i = pos % b.len();
        b[i] = byte;
    }
    b.truncate(cut % (b.len() + 1));
    String::from_utf8_lossy(&b).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn mutated_files_never_panic(
        edits in prop::collection::vec((0usize..10_000, prop::sample::select(vec![b'\t', b'\n', b'0', b'9', b'-', b'.', b'e', b'x', b' ', b'=', b',', 0xff])), 0..8),
        cut in 0usize..10_000,
    ) {
        let _ = parse_trc(&mutate(TRC, &edits, cut), Path::new("m.trc"));
        let _ = parse_sto(&mutate(STO, &edits, cut), Path::new("m.sto"));
        let _ = parse_csv(&mutate("time,a,b\n0,1,2\n0.1,,4\n", &edits, cut), Path::new("m.csv"));
    }

    #[test]
    fn huge_counts_do_not_allocate_absurdly(frames in 1u64..u64::MAX, markers in 3u64..1_000_000_000u64) {
        // Absurd NumFrames: an error (the data do not have that many lines).
        let text = TRC.replacen("\t3\t2\tmm", &format!("\t{frames}\t2\tmm"), 1);
        prop_assert!(frames == 3 || parse_trc(&text, Path::new("h.trc")).is_err());
        // Absurd NumMarkers: only the 2 markers the file holds are read, with a warning.
        let text = TRC.replacen("\t3\t2\tmm", &format!("\t3\t{markers}\tmm"), 1);
        let (t, meta) = parse_trc(&text, Path::new("h.trc")).unwrap();
        prop_assert_eq!(t.markers.n_markers(), 2);
        // and the third data line, 3 fields short (marker B missing), named by the other warning
        prop_assert_eq!(meta.warnings.len(), 2);
        prop_assert!(meta.warnings[0].contains("NumMarkers"));
        prop_assert!(meta.warnings[1].contains("line 9 with 5 fields"), "{}", meta.warnings[1]);
    }
}
