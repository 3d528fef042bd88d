//! Sign conventions and human names of the gait variables (docs/conventions.md): the factor
//! from a moment along its coordinate (the OpenSim convention of the time-series files) to the
//! clinical sign, what each sign means, and the joint × plane place and title of a variable
//! in the report.

/// From a moment along the coordinate to the clinical (Plug-in Gait) sign: `−1` for every
/// moment (extensor, plantarflexor, abductor, valgus, external rotator positive) except ankle
/// inversion (`+1`, invertor positive). Checked on the moments Plug-in Gait stored in BTK's
/// PiG_Motion3_FF.c3d (crates/pipeline/tests/cgm1.rs).
pub fn clinical_sign(variable: &str) -> f64 {
    if variable.to_ascii_lowercase().contains("inversion") { 1.0 } else { -1.0 }
}

/// The positive direction of a moment variable's curve, for its axis label
/// ("plantarflexor +"); `clinical` false: the OpenSim convention.
pub fn moment_positive(variable: &str, clinical: bool) -> &'static str {
    let v = variable.to_ascii_lowercase();
    let pick = |c: &'static str, o: &'static str| if clinical { c } else { o };
    if v.starts_with("ankle") && v.contains("dorsiflexion") {
        pick("plantarflexor +", "dorsiflexor +")
    } else if v.contains("flexion") {
        pick("extensor +", "flexor +")
    } else if v.contains("adduction") || v.contains("varus") {
        pick("abductor +", "adductor +")
    } else if v.contains("inversion") {
        "invertor +"
    } else if v.contains("rotation") {
        pick("external rotator +", "internal rotator +")
    } else {
        ""
    }
}

/// Where a variable goes in the report: section, row (joint), column (plane: 0 sagittal,
/// 1 frontal, 2 transverse; for powers and ground reactions the joint or the axis), and its
/// title with unit and sign. `None`: not a known gait variable (it goes under "Other curves").
pub fn place(key: &str, unit: &str, clinical: bool) -> Option<(Section, usize, usize, String)> {
    let u = match unit {
        "deg" => "°",
        "N m/kg" => "N·m/kg",
        other => other,
    };
    let angle = |row, col, name: &str, sign: &str| {
        Some((Section::Angles, row, col, format!("{name} ({u}), {sign}")))
    };
    match key {
        "pelvis_tilt" | "pelvic_tilt" => angle(0, 0, "Pelvic tilt", "anterior +"),
        "pelvis_list" | "pelvis_obliquity" => angle(0, 1, "Pelvic obliquity", "up +"),
        "pelvis_rotation" => angle(0, 2, "Pelvic rotation", "internal +"),
        "hip_flexion" => angle(1, 0, "Hip flexion", "flexion +"),
        "hip_adduction" => angle(1, 1, "Hip adduction", "adduction +"),
        "hip_rotation" => angle(1, 2, "Hip rotation", "internal +"),
        "knee_flexion" => angle(2, 0, "Knee flexion", "flexion +"),
        "knee_varus" | "knee_adduction" => angle(2, 1, "Knee varus", "varus +"),
        "knee_rotation" => angle(2, 2, "Knee rotation", "internal +"),
        "ankle_dorsiflexion" => angle(3, 0, "Ankle dorsiflexion", "dorsiflexion +"),
        "ankle_inversion" => angle(3, 1, "Ankle inversion", "inversion +"),
        "ankle_rotation" => angle(3, 2, "Ankle rotation", "internal +"),
        "foot_progression" => angle(4, 2, "Foot progression", "internal +"),
        "hip_power" | "knee_power" | "ankle_power" => {
            let col = ["hip", "knee", "ankle"].iter().position(|j| key.starts_with(j))?;
            let joint = ["Hip", "Knee", "Ankle"][col];
            Some((Section::Powers, 0, col, format!("{joint} power ({u}), generation +")))
        }
        "grf_anterior" => {
            Some((Section::Ground, 0, 0, format!("Ground reaction, anterior ({u}), forward +")))
        }
        "grf_lateral" => {
            Some((Section::Ground, 0, 1, format!("Ground reaction, lateral ({u}), lateral +")))
        }
        "grf_vertical" => {
            Some((Section::Ground, 0, 2, format!("Ground reaction, vertical ({u}), up +")))
        }
        k if k.ends_with("_moment") => {
            let dof = k.trim_end_matches("_moment");
            let row = ["hip", "knee", "ankle"].iter().position(|j| dof.starts_with(j))?;
            let col = if dof.contains("flexion") {
                0
            } else if ["adduction", "varus", "inversion"].iter().any(|d| dof.contains(d)) {
                1
            } else if dof.contains("rotation") {
                2
            } else {
                return None;
            };
            let joint = ["Hip", "Knee", "Ankle"][row];
            let plane = ["sagittal", "frontal", "transverse"][col];
            Some((
                Section::Moments,
                row,
                col,
                format!("{joint} moment, {plane} ({u}), {}", moment_positive(k, clinical)),
            ))
        }
        _ => None,
    }
}

/// The report's sections of curves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    /// Joint angles: pelvis, hip, knee, ankle, foot progression × sagittal, frontal, transverse.
    Angles,
    /// Joint moments: hip, knee, ankle × the three planes.
    Moments,
    /// Joint powers: hip, knee, ankle.
    Powers,
    /// Ground reaction: anterior, lateral, vertical.
    Ground,
}

impl Section {
    /// All, in page order.
    pub const ALL: [Section; 4] =
        [Section::Angles, Section::Moments, Section::Powers, Section::Ground];
    /// Heading, row names, column names.
    pub fn layout(self) -> (&'static str, &'static [&'static str], [&'static str; 3]) {
        match self {
            Section::Angles => (
                "Joint angles",
                &["Pelvis", "Hip", "Knee", "Ankle", "Foot"],
                ["sagittal", "frontal", "transverse"],
            ),
            Section::Moments => {
                ("Joint moments", &["Hip", "Knee", "Ankle"], ["sagittal", "frontal", "transverse"])
            }
            Section::Powers => ("Joint powers", &["Power"], ["hip", "knee", "ankle"]),
            Section::Ground => ("Ground reaction", &["Force"], ["anterior", "lateral", "vertical"]),
        }
    }
}
