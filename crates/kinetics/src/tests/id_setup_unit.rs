//! Unit tests of `id_setup`.

use super::*;

#[test]
fn reads_the_gait2354_setup_layout() {
    let t = r#"<?xml version="1.0"?>
<OpenSimDocument Version="20302">
  <InverseDynamicsTool name="subject01_walk1">
    <results_directory> ResultsInverseDynamics </results_directory>
    <input_directory>  </input_directory>
    <model_file> subject01_simbody.osim </model_file>
    <time_range>       0.40000000       1.60000000 </time_range>
    <forces_to_exclude> Muscles </forces_to_exclude>
    <external_loads_file> subject01_walk1_grf.xml </external_loads_file>
    <coordinates_file> subject01_walk1_ik.mot </coordinates_file>
    <lowpass_cutoff_frequency_for_coordinates>       6.00000000 </lowpass_cutoff_frequency_for_coordinates>
    <output_gen_force_file> inverse_dynamics.sto </output_gen_force_file>
  </InverseDynamicsTool>
</OpenSimDocument>"#;
    let s = IdSetup::parse(t, "setup.xml").unwrap();
    assert_eq!(s.model_file, Some("subject01_simbody.osim".into()));
    assert_eq!(s.coordinates_file, Some("subject01_walk1_ik.mot".into()));
    assert_eq!(s.external_loads_file, Some("subject01_walk1_grf.xml".into()));
    assert_eq!(s.time_range, Some([0.4, 1.6]));
    assert_eq!(s.lowpass_hz, Some(6.0));
    assert_eq!(s.output_file, PathBuf::from("ResultsInverseDynamics/inverse_dynamics.sto"));
    assert_eq!(s.forces_to_exclude, vec!["Muscles"]);
    let none = t.replace("6.00000000", "-1");
    assert_eq!(IdSetup::parse(&none, "s").unwrap().lowpass_hz, None);
    let e = IdSetup::parse("<OpenSimDocument><ScaleTool/></OpenSimDocument>", "s.xml").unwrap_err();
    assert!(
        e.to_string().contains("s.xml:1") && e.to_string().contains("InverseDynamicsTool"),
        "{e}"
    );
    let bad = t.replace("0.40000000       1.60000000", "2 1");
    assert!(IdSetup::parse(&bad, "s").unwrap_err().to_string().contains("start time"));
}
