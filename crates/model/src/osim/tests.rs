use super::*;
use crate::JointKind;

/// A two-body OpenSim 4 model: a pelvis on a planar-like custom joint and a thigh on a pin.
fn model_text(hip_kind: &str, thigh_parent: &str, function: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
  <Model name="tiny">
    <Ground name="ground"/>
    <gravity>0 -9.80665 0</gravity>
    <BodySet name="bodyset"><objects>
      <Body name="pelvis">
        <mass>10</mass><mass_center>-0.07 0 0</mass_center>
        <inertia>0.1 0.08 0.06 0 0 0</inertia>
      </Body>
      <Body name="thigh">
        <mass>8</mass><mass_center>0 -0.17 0</mass_center>
        <inertia>0.11 0.03 0.12 0 0 0</inertia>
      </Body>
    </objects></BodySet>
    <JointSet name="jointset"><objects>
      <CustomJoint name="ground_pelvis">
        <socket_parent_frame>ground_offset</socket_parent_frame>
        <socket_child_frame>pelvis_offset</socket_child_frame>
        <coordinates>
          <Coordinate name="pelvis_tilt"><default_value>0.1</default_value>
            <range>-1.5 1.5</range><clamped>true</clamped><locked>false</locked></Coordinate>
          <Coordinate name="pelvis_tx"><range>-5 5</range></Coordinate>
        </coordinates>
        <frames>
          <PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent>
            <translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
          <PhysicalOffsetFrame name="pelvis_offset"><socket_parent>/bodyset/pelvis</socket_parent>
            <translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
        </frames>
        <SpatialTransform>
          <TransformAxis name="rotation1"><coordinates>pelvis_tilt</coordinates><axis>0 0 1</axis>
            <LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction></TransformAxis>
          <TransformAxis name="rotation2"><coordinates></coordinates><axis>1 0 0</axis>
            <Constant name="function"><value>0</value></Constant></TransformAxis>
          <TransformAxis name="rotation3"><coordinates></coordinates><axis>0 1 0</axis>
            <Constant name="function"><value>0</value></Constant></TransformAxis>
          <TransformAxis name="translation1"><coordinates>pelvis_tx</coordinates><axis>1 0 0</axis>
            {function}</TransformAxis>
          <TransformAxis name="translation2"><coordinates></coordinates><axis>0 1 0</axis>
            <Constant name="function"><value>0.9</value></Constant></TransformAxis>
          <TransformAxis name="translation3"><coordinates></coordinates><axis>0 0 1</axis>
            <Constant name="function"><value>0</value></Constant></TransformAxis>
        </SpatialTransform>
      </CustomJoint>
      <{hip_kind} name="hip">
        <socket_parent_frame>pelvis_offset</socket_parent_frame>
        <socket_child_frame>thigh_offset</socket_child_frame>
        <coordinates><Coordinate name="hip_flexion"><default_value>0</default_value></Coordinate></coordinates>
        <frames>
          <PhysicalOffsetFrame name="pelvis_offset"><socket_parent>/bodyset/{thigh_parent}</socket_parent>
            <translation>-0.07 -0.07 0.08</translation><orientation>0 0 1.5707963267948966</orientation></PhysicalOffsetFrame>
          <PhysicalOffsetFrame name="thigh_offset"><socket_parent>/bodyset/thigh</socket_parent>
            <translation>0 0.01 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
        </frames>
      </{hip_kind}>
    </objects></JointSet>
    <ForceSet name="forceset"><objects>
      <Thelen2003Muscle name="m1"/><Thelen2003Muscle name="m2"/><CoordinateActuator name="a"/>
    </objects></ForceSet>
    <MarkerSet name="markerset"><objects>
      <Marker name="KNEE"><socket_parent_frame>/bodyset/thigh</socket_parent_frame>
        <location>0 -0.4 0.05</location></Marker>
    </objects></MarkerSet>
  </Model>
</OpenSimDocument>
"#
    )
}

const LINEAR: &str =
    r#"<LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction>"#;

#[test]
fn reads_bodies_joints_coordinates_markers() {
    let m = parse(&model_text("PinJoint", "pelvis", LINEAR), "tiny.osim").unwrap();
    assert_eq!(m.version, 40000);
    let names: Vec<&str> = m.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["pelvis_tilt", "pelvis_tx", "hip_flexion"]);
    let tilt = &m.coordinates[0];
    assert_eq!(tilt.motion, MotionType::Rotational);
    assert_eq!(
        (tilt.default_value, tilt.range, tilt.clamped, tilt.locked),
        (0.1, [-1.5, 1.5], true, false)
    );
    assert_eq!(m.coordinates[1].motion, MotionType::Translational);
    assert_eq!(m.coordinates[2].motion, MotionType::Rotational);
    assert_eq!(
        m.skipped,
        vec![("Thelen2003Muscle".to_string(), 2), ("CoordinateActuator".to_string(), 1)]
    );
    assert!(m.skipped_note().unwrap().contains("2 Thelen2003Muscle"));
    let model = m.spec.compile().unwrap();
    assert_eq!(model.nv(), 3);
    assert_eq!(model.dof_names(), ["pelvis_tilt", "pelvis_tx", "hip_flexion"]);
    assert!((model.total_mass() - 18.0).abs() < 1e-12);
    // the hip frame: translation in the pelvis, body-fixed XYZ orientation (90° about z)
    let hip = &m.spec.segments[1].joint;
    assert!((hip.parent_to_joint.trans - Vec3::new(-0.07, -0.07, 0.08)).norm() < 1e-15);
    let xin = hip.parent_to_joint.rot.apply(&Vec3::x());
    assert!((xin - Vec3::y()).norm() < 1e-12, "{xin:?}");
    assert!((hip.child_to_joint.trans - Vec3::new(0.0, 0.01, 0.0)).norm() < 1e-15);
    assert_eq!(m.spec.frames.len(), 1);
    assert_eq!(m.spec.frames[0].segment, "thigh");
}

#[test]
fn non_identity_function_makes_a_coupled_coordinate() {
    let simm = r#"<SimmSpline name="function"><x>-1 0 1 2</x><y>-0.5 0 0.4 1.0</y></SimmSpline>"#;
    let m = parse(&model_text("PinJoint", "pelvis", simm), "tiny.osim").unwrap();
    assert_eq!(m.coordinates[1].motion, MotionType::Coupled);
    let mult = r#"<MultiplierFunction name="function"><function><LinearFunction><coefficients>1 0</coefficients></LinearFunction></function><scale>1.1</scale></MultiplierFunction>"#;
    let m = parse(&model_text("PinJoint", "pelvis", mult), "tiny.osim").unwrap();
    assert_eq!(m.coordinates[1].motion, MotionType::Coupled);
    match &m.spec.segments[0].joint.kind {
        JointKind::Custom(c) => assert_eq!(c.translations[0].function.eval(2.0).0, 2.2),
        k => panic!("{k:?}"),
    }
}

fn element_error(text: &str) -> (u32, String, String) {
    match parse(text, "bad.osim") {
        Err(OsimError::Element { line, element, reason, .. }) => (line, element, reason),
        other => panic!("expected an element error, got {other:?}"),
    }
}

#[test]
fn unknown_joint_type_names_element_and_line() {
    let text = model_text("HingeJoint", "pelvis", LINEAR);
    let line = text.lines().position(|l| l.contains("<HingeJoint")).unwrap() as u32 + 1;
    let (l, element, reason) = element_error(&text);
    assert_eq!(l, line);
    assert_eq!(element, "HingeJoint name=\"hip\"");
    assert!(reason.contains("unsupported joint type"), "{reason}");
}

#[test]
fn missing_body_names_element_and_line() {
    let text = model_text("PinJoint", "pelvisss", LINEAR);
    let line = text.lines().position(|l| l.contains("/bodyset/pelvisss")).unwrap() as u32 + 1;
    let (l, element, reason) = element_error(&text);
    assert_eq!((l, element.as_str()), (line, "socket_parent"));
    assert!(reason.contains("`pelvisss` is not in the BodySet"), "{reason}");
}

#[test]
fn bad_function_names_element_and_line() {
    let bad = r#"<SimmSpline name="function"><x>0 1 1</x><y>0 1 2</y></SimmSpline>"#;
    let text = model_text("PinJoint", "pelvis", bad);
    let line = text.lines().position(|l| l.contains("<SimmSpline")).unwrap() as u32 + 1;
    let (l, element, reason) = element_error(&text);
    assert_eq!((l, element.as_str()), (line, "SimmSpline name=\"function\""));
    assert!(reason.contains("strictly increasing"), "{reason}");

    let unknown = r#"<Polynomial name="function"><coefficients>1 0 0</coefficients></Polynomial>"#;
    let (_, element, reason) = element_error(&model_text("PinJoint", "pelvis", unknown));
    assert_eq!(element, "Polynomial name=\"function\"");
    assert!(reason.contains("unsupported function type"), "{reason}");

    let nan =
        r#"<LinearFunction name="function"><coefficients>1 abc</coefficients></LinearFunction>"#;
    let (_, element, reason) = element_error(&model_text("PinJoint", "pelvis", nan));
    assert_eq!(element, "coefficients");
    assert!(reason.contains("`abc` is not a finite number"), "{reason}");
}

#[test]
fn not_xml_is_an_error() {
    assert!(matches!(parse("<OpenSimDocument><Model>", "x.osim"), Err(OsimError::Xml { .. })));
    assert!(matches!(parse("<Foo/>", "x.osim"), Err(OsimError::Element { .. })));
}
