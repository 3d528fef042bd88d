//! Unit tests of `external_loads` that need its private items (kept beside the crate's sources).

use super::*;

const XML: &str = r#"<?xml version="1.0"?>
<OpenSimDocument Version="20302">
  <ExternalLoads name="Ex2">
<objects>
  <ExternalForce name="right">
    <isDisabled> false </isDisabled>
    <applied_to_body> calcn_r </applied_to_body>
    <force_expressed_in_body> ground </force_expressed_in_body>
    <point_expressed_in_body> ground </point_expressed_in_body>
    <force_identifier> ground_force_v </force_identifier>
    <point_identifier> ground_force_p </point_identifier>
    <torque_identifier> ground_torque_ </torque_identifier>
    <data_source_name> Unassigned </data_source_name>
  </ExternalForce>
  <ExternalForce name="off">
    <isDisabled>true</isDisabled>
    <applied_to_body>calcn_l</applied_to_body>
    <force_identifier>x</force_identifier>
  </ExternalForce>
</objects>
<datafile> grf.mot </datafile>
  </ExternalLoads>
</OpenSimDocument>"#;

fn table(cols: &[&str]) -> Table {
    Table::new("grf", cols.iter().map(|s| s.to_string()).collect(), false)
}

#[test]
fn reads_and_binds_columns() {
    let s = ExternalLoadsSpec::parse(XML, "grf.xml").unwrap();
    assert_eq!(s.forces.len(), 1);
    assert_eq!(s.disabled, ["off"]);
    assert_eq!(s.datafile.as_deref(), Some(Path::new("grf.mot")));
    let f = &s.forces[0];
    assert_eq!((f.applied_to_body.as_str(), f.line), ("calcn_r", 5));
    // columns out of order and a left-foot set sharing a suffix
    let t = table(&[
        "ground_force_vy",
        "ground_force_vx",
        "ground_force_vz",
        "ground_force_px",
        "ground_force_py",
        "ground_force_pz",
        "1_ground_force_vx",
        "ground_torque_x",
        "ground_torque_y",
        "ground_torque_z",
    ]);
    let b = s.bind(&t).unwrap();
    assert_eq!(b[0].force, Some([1, 0, 2]));
    assert_eq!(b[0].point, Some([3, 4, 5]));
    assert_eq!(b[0].torque, Some([7, 8, 9]));
}

#[test]
fn missing_columns_and_bad_xml_are_errors() {
    let s = ExternalLoadsSpec::parse(XML, "grf.xml").unwrap();
    let e = s.bind(&table(&["ground_force_vx", "ground_force_vy"])).unwrap_err();
    assert!(e.to_string().contains("matches 2 columns"), "{e}");
    let bad = XML.replace("<applied_to_body> calcn_r </applied_to_body>", "");
    let e = ExternalLoadsSpec::parse(&bad, "grf.xml").unwrap_err();
    assert!(e.to_string().starts_with("grf.xml:5: <ExternalForce>"), "{e}");
    assert!(ExternalLoadsSpec::parse("<a>", "grf.xml").is_err());
}

/// exodyn_mocap's ExternalLoads writer is read back by this reader as written.
#[test]
fn the_mocap_writer_reads_back() {
    use exodyn_mocap::external_loads_xml::{ExternalForceSpec as W, write_external_loads};
    let forces = [
        W { name: "plate1".into(), body: "calcn_r".into(), prefix: "plate1_".into() },
        W { name: "plate2".into(), body: "calcn_l".into(), prefix: "plate2_".into() },
    ];
    let text = write_external_loads(&forces, "walk grf.mot", &["made -- by a test".into()]);
    let s = ExternalLoadsSpec::parse(&text, "w.xml").unwrap();
    assert_eq!(s.forces.len(), 2);
    for (f, w) in s.forces.iter().zip(&forces) {
        assert_eq!(f.name, w.name);
        assert_eq!(f.applied_to_body, w.body);
        assert_eq!(f.force_expressed_in_body, "ground");
        assert_eq!(f.point_expressed_in_body, "ground");
        assert_eq!(f.force_identifier, format!("{}force_v", w.prefix));
        assert_eq!(f.point_identifier, format!("{}force_p", w.prefix));
        assert_eq!(f.torque_identifier, format!("{}torque_", w.prefix));
    }
    assert_eq!(s.datafile, Some(std::path::PathBuf::from("walk grf.mot")));
    assert!(s.disabled.is_empty());
}
