//! Model files: TOML round trips, DH against the textbook matrices, URDF structure and errors.

use exodyn_model::format::dh::{Convention, DhRow};
use exodyn_model::format::{toml as mtoml, urdf};
use exodyn_model::{JointKind, LoadError, ModelSpec, Pose, samples};
use std::path::Path;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

fn pose_close(a: &Pose, b: &Pose, tol: f64) -> bool {
    (a.rot.m - b.rot.m).abs().max() < tol && (a.trans - b.trans).abs().max() < tol
}

/// Two specs describe the same model (names, tree, masses, joints, frames), to `tol`.
fn assert_same_spec(a: &ModelSpec, b: &ModelSpec, tol: f64) {
    assert_eq!(a.name, b.name);
    assert!((a.gravity - b.gravity).abs().max() < tol);
    assert_eq!(a.segments.len(), b.segments.len());
    for (x, y) in a.segments.iter().zip(&b.segments) {
        assert_eq!(x.name, y.name);
        assert_eq!(x.parent, y.parent);
        assert!(close(x.mass, y.mass, tol), "{}: mass", x.name);
        assert!((x.com - y.com).abs().max() < tol, "{}: com", x.name);
        assert!((x.inertia - y.inertia).abs().max() < tol, "{}: inertia", x.name);
        assert_eq!(x.joint.name, y.joint.name);
        assert_eq!(x.joint.coordinates, y.joint.coordinates);
        assert!(pose_close(&x.joint.parent_to_joint, &y.joint.parent_to_joint, tol));
        assert!(pose_close(&x.joint.child_to_joint, &y.joint.child_to_joint, tol));
        match (&x.joint.kind, &y.joint.kind) {
            (JointKind::Custom(c), JointKind::Custom(d)) => {
                for (p, q) in c
                    .rotations
                    .iter()
                    .chain(&c.translations)
                    .zip(d.rotations.iter().chain(&d.translations))
                {
                    assert!((p.axis - q.axis).abs().max() < tol);
                    assert_eq!(p.coordinate, q.coordinate);
                    for t in [-1.0, -0.2, 0.0, 0.3, 1.7] {
                        let (f, g) = (p.function.eval(t), q.function.eval(t));
                        assert!(
                            close(f.0, g.0, tol) && close(f.1, g.1, tol) && close(f.2, g.2, tol)
                        );
                    }
                }
            }
            (k, l) => assert_eq!(k, l, "joint {}", x.joint.name),
        }
    }
    assert_eq!(a.frames.len(), b.frames.len());
    for (x, y) in a.frames.iter().zip(&b.frames) {
        assert_eq!((&x.name, &x.segment, x.kind), (&y.name, &y.segment, y.kind));
        assert!(pose_close(&x.pose, &y.pose, tol));
    }
}

#[test]
fn toml_round_trip_of_every_sample_model() {
    let specs = [
        samples::pendulum_spec(),
        samples::double_pendulum_spec(),
        samples::seven_segment_spec(false),
        samples::seven_segment_spec(true),
        samples::lower_body_3d_spec(),
        samples::planar7_spec(),
        samples::spatial21_spec(),
    ];
    for spec in specs {
        let text = mtoml::write(&spec);
        let back = mtoml::parse(&text, Path::new("roundtrip.toml"))
            .unwrap_or_else(|e| panic!("{}: {e}\n{text}", spec.name))
            .spec;
        assert_same_spec(&spec, &back, 1e-12);
        // And the compiled models agree on their DOFs and mass.
        let (m1, m2) = (spec.compile().unwrap(), back.compile().unwrap());
        assert_eq!(m1.dof_names(), m2.dof_names());
        assert!(close(m1.total_mass(), m2.total_mass(), 1e-12));
    }
}

#[test]
fn every_shipped_example_model_loads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/models");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let p = entry.unwrap().path();
        if matches!(p.extension().and_then(|e| e.to_str()), Some("toml" | "urdf")) {
            let f = exodyn_model::load(&p).unwrap_or_else(|e| panic!("{e}"));
            assert!(f.spec.compile().unwrap().n_segments() > 0);
            n += 1;
        }
    }
    assert!(n >= 3, "examples/models should hold the documented examples, found {n}");
}

#[test]
fn custom_joint_with_spline_and_multiplier_round_trips() {
    let text = r#"
name = "knee"
[[segment]]
name = "thigh"
mass = 7.0
com = [0, -0.17, 0]
inertia = [0.1, 0.02, 0.1]
[segment.joint]
name = "hip"
type = "revolute"
axis = [0, 0, 1]

[[segment]]
name = "tibia"
parent = "thigh"
mass = 3.0
com = [0, -0.18, 0]
inertia = [0.04, 0.004, 0.04, 0.001, 0, 0]
[segment.joint]
name = "knee"
type = "custom"
coordinates = ["knee_angle"]
origin = { xyz = [0, -0.4, 0] }
[[segment.joint.rotation]]
axis = [0, 0, 1]
coordinate = "knee_angle"
[[segment.joint.translation]]
axis = [1, 0, 0]
coordinate = "knee_angle"
function = { type = "spline", x = [-2.0, -1.0, 0.0, 0.5], y = [-0.003, 0.001, 0.004, 0.002] }
[[segment.joint.translation]]
axis = [0, 1, 0]
coordinate = "knee_angle"
function = { type = "multiplier", scale = 1.1, function = { type = "linear", slope = 0.01, intercept = -0.39 } }
"#;
    let spec = mtoml::parse(text, Path::new("knee.toml")).unwrap().spec;
    let JointKind::Custom(c) = &spec.segments[1].joint.kind else { panic!("not custom") };
    assert_eq!(c.translations[0].coordinate, Some(0));
    // Unused rotation axes default to fixed y and z.
    assert!(c.rotations[1].function.is_constant() && c.rotations[2].function.is_constant());
    let (f, _, _) = c.translations[1].function.eval(0.0);
    assert!(close(f, 1.1 * -0.39, 1e-15));
    let back = mtoml::parse(&mtoml::write(&spec), Path::new("x.toml")).unwrap().spec;
    assert_same_spec(&spec, &back, 1e-12);
    assert_eq!(spec.compile().unwrap().dof_names(), ["hip", "knee_angle"]);
}

/// The segment's pose in its parent as the joint spec defines it:
/// `parent_to_joint · X_J(q) · child_to_joint⁻¹`, with `X_J = Rz(q)` or `Tz(q)`.
fn dh_pose(spec: &ModelSpec, i: usize, q: f64) -> Pose {
    let j = &spec.segments[i].joint;
    let xj = match j.kind {
        JointKind::Revolute { .. } => Pose::from_rotation(exodyn_model::Rot3::rot_z(q)),
        JointKind::Prismatic { .. } => Pose::from_translation(exodyn_model::Vec3::new(0.0, 0.0, q)),
        _ => panic!("DH joints are revolute or prismatic"),
    };
    j.parent_to_joint.compose(&xj).compose(&j.child_to_joint.inverse())
}

#[test]
fn dh_rows_match_the_textbook_matrices_in_both_conventions() {
    let rows = [
        DhRow { a: 0.4, alpha: 0.0, d: 0.0, theta: 0.0, prismatic: false },
        DhRow { a: 0.1, alpha: std::f64::consts::FRAC_PI_2, d: 0.2, theta: 0.3, prismatic: false },
        DhRow { a: -0.05, alpha: -0.7, d: 0.15, theta: -1.1, prismatic: true },
        DhRow { a: 0.0, alpha: 1.3, d: -0.3, theta: 2.0, prismatic: false },
    ];
    for conv in [Convention::Standard, Convention::Modified] {
        let mut text = format!(
            "name = \"dh\"\n[dh]\nconvention = \"{}\"\n",
            if conv == Convention::Standard { "standard" } else { "modified" }
        );
        for (i, r) in rows.iter().enumerate() {
            text += &format!(
                "[[dh.link]]\nname = \"l{i}\"\ntype = \"{}\"\na = {:?}\nalpha = {:?}\nd = {:?}\ntheta = {:?}\nmass = 1.0\ninertia = [0.01, 0.01, 0.01]\n",
                if r.prismatic { "prismatic" } else { "revolute" },
                r.a,
                r.alpha,
                r.d,
                r.theta
            );
        }
        let spec = mtoml::parse(&text, Path::new("dh.toml")).unwrap().spec;
        assert_eq!(spec.segments.len(), rows.len());
        for (i, r) in rows.iter().enumerate() {
            for q in [-0.9, 0.0, 0.37, 1.6] {
                let p = dh_pose(&spec, i, q);
                let t = r.matrix(conv, q);
                for a in 0..3 {
                    for b in 0..3 {
                        assert!(
                            (p.rot.m[(a, b)] - t[(a, b)]).abs() < 1e-14,
                            "{conv:?} row {i} q {q}"
                        );
                    }
                    assert!((p.trans[a] - t[(a, 3)]).abs() < 1e-14, "{conv:?} row {i} q {q}");
                }
            }
        }
        spec.compile().unwrap();
    }
}

#[test]
fn urdf_leg_reads_structure_masses_and_rotated_inertias() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/leg.urdf");
    let f = exodyn_model::load(&p).unwrap();
    let m = f.spec.compile().unwrap();
    // floating (6) + hip + knee + sleeve_slide + ankle; toe_fix is welded.
    assert_eq!(m.nv(), 10);
    assert_eq!(m.nq(), 11);
    assert!(m.dof_names().iter().any(|d| d == "knee"));
    assert!(close(m.total_mass(), 11.0 + 7.0 + 3.2 + 0.6 + 1.1, 1e-12));
    assert_eq!(f.spec.gravity, exodyn_model::Vec3::new(0.0, 0.0, -9.81));
    // The pelvis inertia was given in a frame turned by rpy (0.1, −0.2, 0.3): I = R I' Rᵀ keeps
    // the trace and the eigenvalues.
    let pelvis = f.spec.segments.iter().find(|s| s.name == "pelvis").unwrap();
    let local =
        exodyn_model::Mat3::new(0.10, 0.001, -0.002, 0.001, 0.09, 0.003, -0.002, 0.003, 0.08);
    assert!(close(pelvis.inertia.trace(), local.trace(), 1e-14));
    let mut e1: Vec<f64> = pelvis.inertia.symmetric_eigenvalues().iter().copied().collect();
    let mut e2: Vec<f64> = local.symmetric_eigenvalues().iter().copied().collect();
    e1.sort_by(f64::total_cmp);
    e2.sort_by(f64::total_cmp);
    for (a, b) in e1.iter().zip(&e2) {
        assert!(close(*a, *b, 1e-12));
    }
    assert!(pelvis.inertia[(0, 1)] != 0.001, "inertia should be rotated into the link frame");
    // The knee axis is normalised at compile time; the URDF gives (0, 0.6, 0.8).
    assert!(f.notes.iter().any(|n| n.contains("<link><visual>") && n.contains("<joint><limit>")));
}

#[test]
fn urdf_planar_joint_moves_in_the_plane_normal_to_its_axis() {
    let text = r#"<robot name="p">
  <link name="base"/>
  <link name="sled"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="slide" type="planar"><parent link="base"/><child link="sled"/><axis xyz="1 0 0"/></joint>
</robot>"#;
    let spec = urdf::parse(text, Path::new("p.urdf")).unwrap().spec;
    let j = &spec.segments.iter().find(|s| s.name == "sled").unwrap().joint;
    assert_eq!(j.kind, JointKind::Planar);
    // The joint frame's z is the URDF axis, and the child side undoes the turn at q = 0.
    let z = j.parent_to_joint.rot.m.column(2).into_owned();
    assert!((z - exodyn_model::Vec3::x()).abs().max() < 1e-15);
    let at_zero = j.parent_to_joint.compose(&j.child_to_joint.inverse());
    assert!(pose_close(&at_zero, &Pose::identity(), 1e-15));
}

fn syntax_error(r: Result<exodyn_model::ModelFile, LoadError>) -> (usize, String) {
    match r {
        Err(LoadError::Syntax { line, message, .. }) => (line, message),
        Err(e) => panic!("expected a syntax error, got {e}"),
        Ok(_) => panic!("expected an error"),
    }
}

#[test]
fn toml_errors_name_the_line_and_the_field() {
    let bad_type = "name = \"x\"\n[[segment]]\nname = \"a\"\nmass = 1.0\n[segment.joint]\nname = \"j\"\ntype = \"hinge\"\n";
    let (line, msg) = syntax_error(mtoml::parse(bad_type, Path::new("bad.toml")));
    assert_eq!(line, 7);
    assert!(msg.contains("unknown joint type `hinge`"), "{msg}");

    let no_mass = "[[segment]]\nname = \"a\"\n[segment.joint]\nname = \"j\"\ntype = \"fixed\"\n";
    let (_, msg) = syntax_error(mtoml::parse(no_mass, Path::new("bad.toml")));
    assert!(msg.contains("mass"), "{msg}");

    let bad_inertia = "[[segment]]\nname = \"a\"\nmass = 1.0\ninertia = [1, 2]\n[segment.joint]\nname = \"j\"\ntype = \"fixed\"\n";
    let (line, msg) = syntax_error(mtoml::parse(bad_inertia, Path::new("bad.toml")));
    assert_eq!(line, 2);
    assert!(msg.contains("inertia has 2 values"), "{msg}");

    let typo = "[[segment]]\nname = \"a\"\nmas = 1.0\n";
    let (line, msg) = syntax_error(mtoml::parse(typo, Path::new("bad.toml")));
    assert_eq!(line, 3);
    assert!(msg.contains("mas"), "{msg}");

    let nan = "[[segment]]\nname = \"a\"\nmass = nan\n[segment.joint]\nname = \"j\"\ntype = \"revolute\"\n";
    assert!(
        mtoml::parse(nan, Path::new("bad.toml")).is_err() || {
            // NaN parses as a float in TOML; the model validation must then reject it.
            let spec = mtoml::parse(nan, Path::new("bad.toml")).unwrap().spec;
            spec.compile().is_err()
        }
    );
}

#[test]
fn load_reports_model_errors_with_the_file() {
    let dir = std::env::temp_dir().join(format!("exodyn-fmt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("neg.toml");
    std::fs::write(&p, "[[segment]]\nname = \"a\"\nmass = -1.0\n[segment.joint]\nname = \"j\"\ntype = \"revolute\"\naxis = [0, 0, 1]\n").unwrap();
    let e = exodyn_model::load(&p).unwrap_err();
    let text = e.to_string();
    assert!(matches!(e, LoadError::Model { .. }));
    assert!(
        text.contains("neg.toml") && text.contains("`a`") && text.contains("negative"),
        "{text}"
    );
    let q = dir.join("model.obj");
    std::fs::write(&q, "x").unwrap();
    assert!(matches!(exodyn_model::load(&q), Err(LoadError::UnknownFormat { .. })));
    assert!(matches!(exodyn_model::load(&dir.join("missing.toml")), Err(LoadError::Io { .. })));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn urdf_errors_name_the_line_and_the_element() {
    let cases = [
        ("<robot name=\"r\"><link name=\"a\"", 1, "not well-formed"),
        (
            "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<joint name=\"j\" type=\"screw\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>",
            4,
            "unknown URDF joint type `screw`",
        ),
        (
            "<robot name=\"r\">\n<link name=\"a\"><inertial><mass value=\"heavy\"/></inertial></link></robot>",
            2,
            "not a finite number",
        ),
        (
            "<robot name=\"r\">\n<link name=\"a\"/>\n<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/></joint></robot>",
            3,
            "<child link",
        ),
        (
            "<robot name=\"r\">\n<link name=\"a\"/>\n<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 1\"/></joint></robot>",
            3,
            "expected 3 finite numbers",
        ),
        ("<model/>", 1, "<robot>"),
    ];
    for (text, line, needle) in cases {
        let (l, msg) = syntax_error(urdf::parse(text, Path::new("bad.urdf")));
        assert_eq!(l, line, "{msg}");
        assert!(msg.contains(needle), "{msg}");
    }
    let missing_link = "<robot name=\"r\"><link name=\"a\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>";
    let (_, msg) = syntax_error(urdf::parse(missing_link, Path::new("bad.urdf")));
    assert!(msg.contains("`b`"), "{msg}");
}
