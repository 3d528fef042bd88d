//! The anthropometry constants against the published tables as distributed in
//! `shared/data/bsp-tables` (BMClab/BMC transcriptions of Winter 2009 Table 4.1 and de Leva
//! 1996 Table 4). Every numeric cell of a matching row must agree.

use exodyn_model::anthropometry::{BspTable, Sex};

fn norm(name: &str) -> String {
    name.chars().filter(|c| !c.is_whitespace()).collect::<String>().to_ascii_lowercase()
}

fn num(cell: &str) -> f64 {
    let t = cell.trim();
    if t.eq_ignore_ascii_case("nan") {
        f64::NAN
    } else {
        t.parse().unwrap_or_else(|_| panic!("not a number: {t:?}"))
    }
}

fn same(a: f64, b: f64) -> bool {
    (a.is_nan() && b.is_nan()) || (a - b).abs() < 1e-9
}

fn find(table: BspTable, name: &str) -> Option<&'static exodyn_model::anthropometry::SegmentBsp> {
    table.segments().iter().find(|s| norm(s.name) == norm(name))
}

#[test]
fn dempster_winter_matches_file() {
    let Some(path) = exodyn_testdata::require("bsp-tables/BSP_DempsterWinter.txt") else { return };
    let text = std::fs::read_to_string(path).unwrap();
    let mut rows = 0;
    for line in text.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let c: Vec<&str> = line.split('\t').collect();
        let s =
            find(BspTable::DempsterWinter, c[0]).unwrap_or_else(|| panic!("missing row {}", c[0]));
        assert_eq!(format!("{}-{}", s.proximal, s.distal), c[1].trim(), "{}", c[0]);
        assert!(same(s.mass_fraction, num(c[2])), "{} mass", c[0]);
        assert!(same(s.com_fraction, num(c[3])), "{} cm prox", c[0]);
        assert!(same(1.0 - s.com_fraction, num(c[4])), "{} cm dist", c[0]);
        let rg = s.gyration.map_or(f64::NAN, |g| g.sagittal);
        assert!(same(rg, num(c[5])), "{} rg cm", c[0]);
        assert!(same(s.gyration_proximal.unwrap_or(f64::NAN), num(c[6])), "{} rg prox", c[0]);
        assert!(same(s.gyration_distal.unwrap_or(f64::NAN), num(c[7])), "{} rg dist", c[0]);
        rows += 1;
    }
    assert_eq!(rows, BspTable::DempsterWinter.segments().len());
}

fn check_de_leva_fractions(file: &str, sex: Sex) {
    let Some(path) = exodyn_testdata::require(file) else { return };
    let text = std::fs::read_to_string(path).unwrap();
    let table = BspTable::DeLeva(sex);
    let mut rows = 0;
    for line in text.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let c: Vec<&str> = line.split('\t').collect();
        let s = find(table, c[0]).unwrap_or_else(|| panic!("missing row {}", c[0]));
        assert_eq!(format!("{}-{}", s.proximal, s.distal), c[1].trim(), "{}", c[0]);
        let g = s.gyration.unwrap();
        let mine =
            [s.mass_fraction, s.com_fraction, g.sagittal, g.transverse, g.longitudinal.unwrap()];
        for (k, v) in mine.iter().enumerate() {
            assert!(same(*v, num(c[2 + k])), "{} column {}", c[0], k + 2);
        }
        rows += 1;
    }
    assert_eq!(rows, table.segments().len());
}

#[test]
fn de_leva_male_matches_file() {
    check_de_leva_fractions("bsp-tables/BSPmale_ZdeLeva.txt", Sex::Male);
}

#[test]
fn de_leva_female_matches_file() {
    check_de_leva_fractions("bsp-tables/BSPfemale_ZdeLeva.txt", Sex::Female);
}

/// The combined percentage table (two header rows, F and M columns side by side); rows that
/// exodyn does not carry (Torso, Pelvis: alternative trunk splits) are skipped.
#[test]
fn de_leva_percent_table_agrees() {
    let Some(path) = exodyn_testdata::require("bsp-tables/BSP_ZdeLeva.txt") else { return };
    let text = std::fs::read_to_string(path).unwrap();
    let mut matched = 0;
    for line in text.lines().skip(2).filter(|l| !l.trim().is_empty()) {
        let c: Vec<&str> = line.split('\t').collect();
        for (sex, off) in [(Sex::Female, 0), (Sex::Male, 1)] {
            let Some(s) = find(BspTable::DeLeva(sex), c[0]) else { continue };
            if s.proximal != c[1].trim() || s.distal != c[2].trim() {
                continue; // same name, other endpoints (e.g. "Trunk" SUPR-MIDH vs the file's)
            }
            let g = s.gyration.unwrap();
            let mine = [
                s.mass_fraction,
                s.com_fraction,
                g.sagittal,
                g.transverse,
                g.longitudinal.unwrap(),
            ];
            for (k, v) in mine.iter().enumerate() {
                let file = num(c[3 + 2 * k + off]) / 100.0;
                assert!(
                    (v - file).abs() < 1e-9,
                    "{} {:?} column {}: {} vs {}",
                    c[0],
                    sex,
                    k,
                    v,
                    file
                );
            }
            matched += 1;
        }
    }
    assert!(matched >= 30, "only {matched} rows matched");
}
