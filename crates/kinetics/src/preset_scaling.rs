//! The `lower_body_3d` preset ([`crate::presets::lower_body_3d`]) built for one subject: segment
//! lengths, joint centres and marker placement measured on the subject's markers (a static
//! calibration trial when there is one, otherwise the walking trial itself), segment masses,
//! centres of mass and inertias from body mass and those lengths by a body-segment-parameter
//! table. Theory: `docs/theory/preset-scaling.md`, Eqs. PS1–PS9.
//!
//! The model keeps the preset's topology, joint types, frame conventions and marker names;
//! only numbers change:
//!
//! - **Pelvis** (Eq. PS1–PS2): pelvic width `PW = |RASI − LASI|` and depth `PD` (mid-ASIS to
//!   mid-PSIS, or to `SACR`) are medians over the frames that have the markers; the hip
//!   centres come from the chosen regression (Harrington et al. 2007 by default) in the ISB
//!   pelvis frame. The model's pelvis frame has its origin midway between the two hip centres
//!   and the preset's orientation relative to the ISB frame (the preset's pelvic tilt
//!   convention is kept); the pelvis markers are placed at their median positions in it.
//! - **Knee and ankle centres** (Eq. PS3, Plug-in Gait's rule, Vicon *Plug-in Gait Reference
//!   Guide*; Davis et al. 1991): the joint centre lies medial of the lateral marker (`KNE`,
//!   `ANK`) by `d = (joint width + marker diameter) / 2`, along the joint axis and
//!   perpendicular to the segment's long axis. With a medial marker (`RMKNE`/`RKNM`,
//!   `RMMA`/`RMED`, left alike) `d` is half the median lateral–medial distance instead; without
//!   a measured width the width is an anthropometric fraction of stature
//!   ([`DEFAULT_KNEE_WIDTH_PER_HEIGHT`], [`DEFAULT_ANKLE_WIDTH_PER_HEIGHT`]).
//! - **Lengths** (Eqs. PS4–PS6), from distances that are rigid within a segment, medians over
//!   the frames where both markers are present: thigh `L_t = √(med|HJC − KNE|² − d_k²)`, shank
//!   `L_s = √(med|KNE − ANK|² − (d_k − d_a)²)`, foot `L_f = med|HEE − TOE|`.
//! - **Geometry**: thigh, shank and foot are scaled uniformly by `L/L_preset`
//!   ([`exodyn_model::scale::scale_model`]): joint offsets, contact points and markers. `KNE`
//!   and `ANK` are then put exactly where the rule says, `(0, −L, ±d)` in the thigh and shank.
//! - **Marker placement** (Eq. PS7, OpenSim's marker placer over several frames): with the
//!   scaled model, IK is solved on up to [`PresetScalingOptions::placement_frames`] frames, and
//!   each tracking marker (`THI TIB HEE TOE MT5`) is moved to the component-wise median of its
//!   measured positions expressed in its segment's frame; repeated
//!   [`PresetScalingOptions::placement_iterations`] times.
//! - **Mass properties** (Eqs. PS8–PS9): thigh, shank and foot by the table (de Leva 1996 male
//!   by default) from body mass and the measured lengths, `m = p_m M`, centre of mass at
//!   `p_c L` from the proximal end (foot: from `HEE` towards `TOE`), `I = m (ρ L)²`; the pelvis
//!   carries the rest of the body (head, arms and trunk, "HAT"), `m_HAT = M − Σ legs`, so that
//!   the masses sum to the body mass, with Winter's (2009, Table 4.1) HAT centre of mass
//!   `0.626 · 0.288 H` above the hip centres and radius of gyration `0.496 · 0.288 H`.

use exodyn_dynamics::{Workspace, fk_positions};
use exodyn_model::anthropometry::{AnthropometryError, BspTable, DEMPSTER_WINTER, Sex, Subject};
use exodyn_model::scale::{ScaleError, ScaleOptions, SegmentScale, scale_model};
use exodyn_model::{Mat3, ModelError, ModelSpec, Rot3, Vec3};
use nalgebra::{Matrix3, Vector3};

use crate::KineticsError;
use crate::ik::{IkOptions, MarkerIk};
use crate::joint_centres::{HipRegression, Pelvis, hip_centre_local};
use crate::presets::{lower_body_3d, lower_body_3d_markers};

/// Knee width (femoral epicondyles) as a fraction of stature when none is given: 0.055
/// (≈ 96 mm at 1.75 m, an adult mean bicondylar femur breadth; Plug-in Gait trials carry the
/// measured `KneeWidth`, e.g. 102 mm at 1.76 m in BTK's PiG_Motion3_FF).
pub const DEFAULT_KNEE_WIDTH_PER_HEIGHT: f64 = 0.055;
/// Ankle width (malleoli) as a fraction of stature when none is given: 0.040 (≈ 70 mm at
/// 1.75 m; Plug-in Gait's `AnkleWidth` of BTK's PiG_Motion3_FF is 70 mm at 1.76 m).
pub const DEFAULT_ANKLE_WIDTH_PER_HEIGHT: f64 = 0.040;
/// Plug-in Gait's default marker diameter [m] (14 mm).
pub const DEFAULT_MARKER_DIAMETER: f64 = 0.014;
/// Winter (2009) Table 4.1 HAT length (greater trochanter to glenohumeral joint) as a fraction
/// of stature (Drillis & Contini: 0.818 H − 0.530 H).
pub const HAT_LENGTH_PER_HEIGHT: f64 = 0.288;

/// A marker's trajectory [m] in the model's frame (y up), one point per frame, NaN where
/// missing.
pub type NamedTrajectory = (String, Vec<Vector3<f64>>);

/// Why the preset could not be built for the subject.
#[derive(Debug, thiserror::Error)]
pub enum PresetScalingError {
    /// A marker the measurement needs is absent (or has no valid frame).
    #[error(
        "marker {marker} ({role}) is not in the {source_name} trial or has no valid frame; label it in the trial, or use --model sagittal or a model file"
    )]
    MissingMarker {
        /// The marker label, e.g. `RKNE`.
        marker: String,
        /// What it is used for.
        role: String,
        /// Which trial ("static" or "walking").
        source_name: String,
    },
    /// Two markers are never present in the same frame, or their geometry is impossible.
    #[error("{what}; {hint}")]
    Geometry {
        /// What was measured and what was wrong.
        what: String,
        /// What to do.
        hint: String,
    },
    /// A subject or option value is invalid.
    #[error("{field} = {value} is not valid: {hint}")]
    InvalidValue {
        /// The quantity and its unit.
        field: String,
        /// Its value.
        value: f64,
        /// What is expected.
        hint: String,
    },
    /// Body-segment parameter scaling failed.
    #[error("body-segment parameters: {0}")]
    Anthropometry(#[from] AnthropometryError),
    /// Scaling the preset's geometry failed.
    #[error("scaling the preset: {0}")]
    Scale(#[from] ScaleError),
    /// The scaled model does not compile.
    #[error("the scaled preset does not compile: {0}")]
    Model(#[from] ModelError),
    /// Joint-centre regression or IK failed.
    #[error(transparent)]
    Kinetics(#[from] KineticsError),
}

/// Settings of [`scale_lower_body_3d`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PresetScalingOptions {
    /// Body-segment parameter table for thigh, shank and foot (default de Leva 1996 male).
    pub table: BspTable,
    /// Hip joint centre regression (default Harrington et al. 2007).
    pub hip: HipRegression,
    /// Marker diameter [m] (default 0.014).
    pub marker_diameter: f64,
    /// Measured knee width [m] (`None`: [`DEFAULT_KNEE_WIDTH_PER_HEIGHT`] × stature).
    pub knee_width: Option<f64>,
    /// Measured ankle width [m] (`None`: [`DEFAULT_ANKLE_WIDTH_PER_HEIGHT`] × stature).
    pub ankle_width: Option<f64>,
    /// Move the tracking markers to the subject's placement (Eq. PS7). `false` keeps the
    /// preset's placement scaled with the segments.
    pub place_markers: bool,
    /// Largest number of frames, evenly spread, solved for marker placement.
    pub placement_frames: usize,
    /// Largest number of placement passes (IK then move markers); the passes stop earlier when
    /// one lowers the mean marker RMS by less than 0.5 %.
    pub placement_iterations: usize,
}

impl Default for PresetScalingOptions {
    fn default() -> Self {
        PresetScalingOptions {
            table: BspTable::DeLeva(Sex::Male),
            hip: HipRegression::Harrington,
            marker_diameter: DEFAULT_MARKER_DIAMETER,
            knee_width: None,
            ankle_width: None,
            place_markers: true,
            placement_frames: 40,
            placement_iterations: 30,
        }
    }
}

/// What was measured on the markers, per side where it applies (index 0 left, 1 right).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredGeometry {
    /// Inter-ASIS distance [m].
    pub pelvis_width: f64,
    /// Mid-ASIS to mid-PSIS (or sacrum) distance [m].
    pub pelvis_depth: f64,
    /// Distance between the two hip centres [m].
    pub hip_width: f64,
    /// Hip centre to knee centre [m].
    pub thigh: [f64; 2],
    /// Knee centre to ankle centre [m].
    pub shank: [f64; 2],
    /// Heel marker to toe marker [m].
    pub foot: [f64; 2],
    /// Lateral knee marker to knee centre, `d_k` [m].
    pub knee_offset: [f64; 2],
    /// Lateral ankle marker to ankle centre, `d_a` [m].
    pub ankle_offset: [f64; 2],
}

/// The preset built for a subject.
#[derive(Debug, Clone)]
pub struct ScaledPreset {
    /// The model (same segments, joints, frames and marker names as the preset).
    pub spec: ModelSpec,
    /// The measured geometry.
    pub geometry: MeasuredGeometry,
    /// Segment masses [kg] by segment name, in the spec's order (they sum to the body mass).
    pub masses: Vec<(String, f64)>,
    /// Marker RMS error [m] (mean over the placement frames) of the first and the last
    /// placement pass; `None` when markers were not placed.
    pub placement_rms: Option<(f64, f64)>,
    /// Notes for the user (defaults taken, markers left at the preset's placement).
    pub notes: Vec<String>,
}

/// Median of the finite values (NaN when there is none). Sorts `v` in place.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.iter().take_while(|x| x.is_finite()).count();
    let at = |i: usize| v.get(i).copied().unwrap_or(f64::NAN);
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => at(n / 2),
        _ => 0.5 * (at(n / 2 - 1) + at(n / 2)),
    }
}

fn finite(p: &Vector3<f64>) -> bool {
    p.iter().all(|v| v.is_finite())
}

/// Looks markers up by label in the trajectories.
struct Markers<'a> {
    tracks: &'a [NamedTrajectory],
    source: &'a str,
    frames: usize,
}

impl<'a> Markers<'a> {
    fn new(tracks: &'a [NamedTrajectory], source: &'a str) -> Self {
        let frames = tracks.iter().map(|t| t.1.len()).max().unwrap_or(0);
        Markers { tracks, source, frames }
    }
    fn find(&self, name: &str) -> Option<&'a [Vector3<f64>]> {
        self.tracks
            .iter()
            .find(|t| t.0.eq_ignore_ascii_case(name) && t.1.iter().any(finite))
            .map(|t| t.1.as_slice())
    }
    fn require(&self, name: &str, role: &str) -> Result<&'a [Vector3<f64>], PresetScalingError> {
        self.find(name).ok_or_else(|| PresetScalingError::MissingMarker {
            marker: name.to_string(),
            role: role.to_string(),
            source_name: self.source.to_string(),
        })
    }
    fn at(track: &[Vector3<f64>], f: usize) -> Vector3<f64> {
        track.get(f).copied().unwrap_or_else(|| Vector3::repeat(f64::NAN))
    }
}

/// The pelvis markers of one trial and the posterior reference.
struct PelvisTracks<'a> {
    rasi: &'a [Vector3<f64>],
    lasi: &'a [Vector3<f64>],
    /// RPSI and LPSI, or SACR alone.
    posterior: Posterior<'a>,
}

enum Posterior<'a> {
    Psis(&'a [Vector3<f64>], &'a [Vector3<f64>]),
    Sacrum(&'a [Vector3<f64>]),
}

impl<'a> PelvisTracks<'a> {
    fn new(m: &Markers<'a>) -> Result<Self, PresetScalingError> {
        let rasi = m.require("RASI", "right anterior superior iliac spine, pelvis frame")?;
        let lasi = m.require("LASI", "left anterior superior iliac spine, pelvis frame")?;
        let posterior = match (m.find("RPSI"), m.find("LPSI"), m.find("SACR")) {
            (Some(r), Some(l), _) => Posterior::Psis(r, l),
            (_, _, Some(s)) => Posterior::Sacrum(s),
            (r, _, None) => {
                let (name, side) = if r.is_none() { ("RPSI", "right") } else { ("LPSI", "left") };
                return Err(PresetScalingError::MissingMarker {
                    marker: name.into(),
                    role: format!("{side} posterior superior iliac spine (or SACR), pelvic depth"),
                    source_name: m.source.to_string(),
                });
            }
        };
        Ok(PelvisTracks { rasi, lasi, posterior })
    }
    /// The pelvic landmarks of frame `f` (NaN where missing).
    fn at(&self, f: usize) -> Pelvis {
        let posterior = match self.posterior {
            Posterior::Psis(r, l) => 0.5 * (Markers::at(r, f) + Markers::at(l, f)),
            Posterior::Sacrum(s) => Markers::at(s, f),
        };
        Pelvis {
            right_asis: Markers::at(self.rasi, f),
            left_asis: Markers::at(self.lasi, f),
            posterior,
        }
    }
}

fn positive(field: &str, value: f64, hint: &str) -> Result<f64, PresetScalingError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(PresetScalingError::InvalidValue { field: field.into(), value, hint: hint.into() })
    }
}

/// Side prefix and mirror sign of the model's z (right +z lateral, left −z lateral).
const SIDES: [(&str, &str, f64); 2] = [("L", "l", -1.0), ("R", "r", 1.0)];

/// The preset's rotation from the ISB pelvis frame (built from its own pelvis markers) to its
/// pelvis segment frame, so the scaled model keeps the preset's pelvic tilt convention.
fn preset_pelvis_rotation(preset: &ModelSpec) -> Result<Matrix3<f64>, PresetScalingError> {
    let local = |name: &str| {
        preset.frames.iter().find(|f| f.name == name).map(|f| f.pose.trans).ok_or_else(|| {
            PresetScalingError::Geometry {
                what: format!("the preset has no marker {name}"),
                hint: "report this as a bug".into(),
            }
        })
    };
    let pelvis = Pelvis {
        right_asis: local("RASI")?,
        left_asis: local("LASI")?,
        posterior: 0.5 * (local("RPSI")? + local("LPSI")?),
    };
    Ok(pelvis.frame()?.rotation)
}

/// Measures the subject's geometry on `markers` (model frame, y up, metres; `source`
/// "static" or "walking" names the trial in messages) for a subject of stature `height` [m].
/// Errors name the first missing marker.
pub fn measure_geometry(
    markers: &[NamedTrajectory],
    source: &str,
    height: f64,
    options: &PresetScalingOptions,
) -> Result<MeasuredGeometry, PresetScalingError> {
    let height = positive("height [m]", height, "give the stature in metres")?;
    let m = Markers::new(markers, source);
    let pelvis = PelvisTracks::new(&m)?;
    let n = m.frames;
    // (PS1) pelvic width and depth: medians over the frames with all pelvic markers.
    let (mut widths, mut depths) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for f in 0..n {
        let p = pelvis.at(f);
        if finite(&p.right_asis) && finite(&p.left_asis) && finite(&p.posterior) {
            widths.push(p.width());
            depths.push(p.depth());
        }
    }
    let (pw, pd) = (median(&mut widths), median(&mut depths));
    if !(pw.is_finite() && pd.is_finite()) {
        return Err(PresetScalingError::Geometry {
            what: format!("no frame of the {source} trial has all pelvic markers"),
            hint: "fill the pelvic marker gaps".into(),
        });
    }
    // (PS2) hip centres in the ISB pelvis frame by regression.
    let hip_r = hip_centre_local(options.hip, pw, pd)?;
    let hip_width = 2.0 * hip_r.z;
    let widths_of = |given: Option<f64>, per_h: f64| given.unwrap_or(per_h * height);
    let knee_w = positive(
        "knee width [m]",
        widths_of(options.knee_width, DEFAULT_KNEE_WIDTH_PER_HEIGHT),
        "give a width in metres",
    )?;
    let ankle_w = positive(
        "ankle width [m]",
        widths_of(options.ankle_width, DEFAULT_ANKLE_WIDTH_PER_HEIGHT),
        "give a width in metres",
    )?;
    if !(options.marker_diameter.is_finite() && options.marker_diameter >= 0.0) {
        return Err(PresetScalingError::InvalidValue {
            field: "marker diameter [m]".into(),
            value: options.marker_diameter,
            hint: "give a diameter >= 0 in metres".into(),
        });
    }
    let mut g = MeasuredGeometry {
        pelvis_width: pw,
        pelvis_depth: pd,
        hip_width,
        thigh: [0.0; 2],
        shank: [0.0; 2],
        foot: [0.0; 2],
        knee_offset: [0.0; 2],
        ankle_offset: [0.0; 2],
    };
    let mut buf = Vec::with_capacity(n);
    for (k, (s, _, mirror)) in SIDES.iter().enumerate() {
        let side = if k == 0 { "left" } else { "right" };
        let kne = m.require(&format!("{s}KNE"), &format!("{side} lateral knee, thigh length"))?;
        let ank = m.require(&format!("{s}ANK"), &format!("{side} lateral ankle, shank length"))?;
        let hee = m.require(&format!("{s}HEE"), &format!("{side} heel, foot length"))?;
        let toe = m.require(&format!("{s}TOE"), &format!("{side} toe, foot length"))?;
        // (PS3) lateral marker to joint centre: half the medial-lateral distance when a medial
        // marker exists, else (width + marker diameter) / 2.
        let offset = |medial: &[&str], width: f64, lateral: &[Vector3<f64>]| {
            let med = medial.iter().find_map(|name| m.find(&format!("{s}{name}")));
            let mut d: Vec<f64> = match med {
                Some(t) => (0..n)
                    .map(|f| 0.5 * (Markers::at(lateral, f) - Markers::at(t, f)).norm())
                    .collect(),
                None => Vec::new(),
            };
            let v = median(&mut d);
            if v.is_finite() && v > 0.0 { v } else { 0.5 * (width + options.marker_diameter) }
        };
        let dk = offset(&["MKNE", "KNM", "MFC"], knee_w, kne);
        let da = offset(&["MMA", "MED", "MMAL"], ankle_w, ank);
        // (PS4) thigh: √(med |HJC − KNE|² − d_k²), HJC from the pelvis frame of each frame.
        let hip_local = Vector3::new(hip_r.x, hip_r.y, mirror * hip_r.z);
        buf.clear();
        for f in 0..n {
            let kp = Markers::at(kne, f);
            if !finite(&kp) {
                continue;
            }
            if let Ok(frame) = pelvis.at(f).frame() {
                buf.push((frame.to_lab(&hip_local) - kp).norm_squared());
            }
        }
        let thigh = median(&mut buf) - dk * dk;
        // (PS5) shank: √(med |KNE − ANK|² − (d_k − d_a)²)
        buf.clear();
        buf.extend((0..n).map(|f| (Markers::at(kne, f) - Markers::at(ank, f)).norm_squared()));
        let shank = median(&mut buf) - (dk - da).powi(2);
        // (PS6) foot: med |HEE − TOE|
        buf.clear();
        buf.extend((0..n).map(|f| (Markers::at(hee, f) - Markers::at(toe, f)).norm()));
        let foot = median(&mut buf);
        for (what, value, a, b) in [
            ("thigh length (hip centre to knee centre)", thigh, "hip centre", "KNE"),
            ("shank length (knee centre to ankle centre)", shank, "KNE", "ANK"),
            ("foot length (heel to toe marker)", foot, "HEE", "TOE"),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(PresetScalingError::Geometry {
                    what: format!(
                        "{side} {what}: {a} and {b} are never in the same frame of the {source} trial, or closer than the joint offset"
                    ),
                    hint: "check the marker labels and gaps, or give the joint widths".into(),
                });
            }
        }
        g.thigh[k] = thigh.sqrt();
        g.shank[k] = shank.sqrt();
        g.foot[k] = foot;
        g.knee_offset[k] = dk;
        g.ankle_offset[k] = da;
    }
    Ok(g)
}

/// Position of a named frame of `spec` [m] in its segment.
fn frame_position(spec: &ModelSpec, name: &str) -> Result<Vec3, PresetScalingError> {
    spec.frames.iter().find(|f| f.name == name).map(|f| f.pose.trans).ok_or_else(|| {
        PresetScalingError::Geometry {
            what: format!("model {} has no frame {name}", spec.name),
            hint: "report this as a bug".into(),
        }
    })
}

fn set_frame(spec: &mut ModelSpec, name: &str, p: Vec3) {
    if let Some(f) = spec.frames.iter_mut().find(|f| f.name == name) {
        f.pose.trans = p;
    }
}

fn segment_mut<'s>(
    spec: &'s mut ModelSpec,
    name: &str,
) -> Result<&'s mut exodyn_model::SegmentSpec, PresetScalingError> {
    spec.segments.iter_mut().find(|s| s.name == name).ok_or_else(|| PresetScalingError::Geometry {
        what: format!("the preset has no segment {name}"),
        hint: "report this as a bug".into(),
    })
}

/// Preset lengths: thigh (hip to knee joint), shank (knee to ankle joint), foot (HEE to TOE).
fn preset_lengths(preset: &ModelSpec) -> Result<[f64; 3], PresetScalingError> {
    let offset = |seg: &str| {
        preset
            .segments
            .iter()
            .find(|s| s.name == seg)
            .map(|s| -s.joint.parent_to_joint.trans.y)
            .ok_or_else(|| PresetScalingError::Geometry {
                what: format!("the preset has no segment {seg}"),
                hint: "report this as a bug".into(),
            })
    };
    let foot = (frame_position(preset, "RHEE")? - frame_position(preset, "RTOE")?).norm();
    Ok([offset("shank_r")?, offset("foot_r")?, foot])
}

/// Mass, centre of mass distance from the proximal end [m] and principal inertias about the
/// centre of mass [kg m²] (sagittal, transverse, longitudinal) of a table segment of length
/// `length`. A table without a longitudinal radius (Dempster/Winter) borrows de Leva's (male).
fn bsp(
    table: BspTable,
    segment: &str,
    mass: f64,
    height: f64,
    length: f64,
    notes: &mut Vec<String>,
) -> Result<(f64, f64, [f64; 3]), PresetScalingError> {
    let name = match (table, segment) {
        (BspTable::DempsterWinter, "Shank") => "Leg",
        (_, s) => s,
    };
    let s = Subject::new(mass, height)?.with_length(name, length)?.scale(table, name)?;
    let long = match s.inertia_com[2] {
        Some(v) => v,
        None => {
            let dl = Subject::new(mass, height)?
                .with_length(segment, length)?
                .scale(BspTable::DeLeva(Sex::Male), segment)?;
            let note = format!(
                "{table} gives no longitudinal radius of gyration: {segment} uses de Leva's (male)"
            );
            if !notes.contains(&note) {
                notes.push(note);
            }
            // Same mass fraction basis: rescale de Leva's inertia to this table's mass.
            dl.inertia_com[2].unwrap_or(0.0) * s.mass / dl.mass
        }
    };
    let sag = s.inertia_com[0].unwrap_or(0.0);
    let trans = s.inertia_com[1].unwrap_or(0.0);
    Ok((s.mass, s.com_from_proximal, [sag, trans, long]))
}

/// The `lower_body_3d` preset built for a subject of body mass `mass` [kg] and stature
/// `height` [m] from the subject's markers `markers` (model frame: y up, x forward, z right;
/// metres; a static trial when there is one, otherwise the walking trial; `source` names it in
/// messages). See the module docs for what is measured and how (Eqs. PS1–PS9).
pub fn scale_lower_body_3d(
    markers: &[NamedTrajectory],
    source: &str,
    mass: f64,
    height: f64,
    options: &PresetScalingOptions,
) -> Result<ScaledPreset, PresetScalingError> {
    let mass = positive("body mass [kg]", mass, "give the body mass in kg")?;
    let g = measure_geometry(markers, source, height, options)?;
    let mut notes = Vec::new();
    let preset = lower_body_3d();
    let [thigh0, shank0, foot0] = preset_lengths(&preset)?;
    let r_off = preset_pelvis_rotation(&preset)?;

    // Geometry: thigh, shank and foot scaled uniformly by L / L_preset.
    let mut scales = Vec::with_capacity(6);
    for (k, (_, s, _)) in SIDES.iter().enumerate() {
        for (seg, f) in [
            ("thigh", g.thigh[k] / thigh0),
            ("shank", g.shank[k] / shank0),
            ("foot", g.foot[k] / foot0),
        ] {
            scales.push(SegmentScale { segment: format!("{seg}_{s}"), factors: Vec3::repeat(f) });
        }
    }
    let opts = ScaleOptions { preserve_mass_distribution: true, subject_mass: None };
    let mut spec = scale_model(&preset, &scales, &opts)?;

    // Pelvis: origin midway between the hip centres, axes the preset's relative to ISB.
    let m = Markers::new(markers, source);
    let pelvis = PelvisTracks::new(&m)?;
    let hip_r = hip_centre_local(options.hip, g.pelvis_width, g.pelvis_depth)?;
    let mid = Vector3::new(hip_r.x, hip_r.y, 0.0);
    for (_, s, mirror) in SIDES {
        let hip = r_off * Vector3::new(0.0, 0.0, mirror * hip_r.z);
        segment_mut(&mut spec, &format!("thigh_{s}"))?.joint.parent_to_joint.trans = hip;
    }
    let pelvis_names: Vec<&str> = match pelvis.posterior {
        Posterior::Psis(..) => vec!["RASI", "LASI", "RPSI", "LPSI"],
        Posterior::Sacrum(_) => vec!["RASI", "LASI"],
    };
    for name in pelvis_names {
        let track = m.require(name, "pelvis marker placement")?;
        let mut local: [Vec<f64>; 3] = std::array::from_fn(|_| Vec::with_capacity(m.frames));
        for f in 0..m.frames {
            let p = Markers::at(track, f);
            if let (true, Ok(frame)) = (finite(&p), pelvis.at(f).frame()) {
                let v = r_off * (frame.to_local(&p) - mid);
                for a in 0..3 {
                    local[a].push(v[a]);
                }
            }
        }
        let [x, y, z] = local.map(|mut c| median(&mut c));
        set_frame(&mut spec, name, Vec3::new(x, y, z));
    }
    // KNE and ANK where the rule puts them: d_k, d_a lateral of the joint centres.
    for (k, (s, _, mirror)) in SIDES.iter().enumerate() {
        set_frame(
            &mut spec,
            &format!("{s}KNE"),
            Vec3::new(0.0, -g.thigh[k], mirror * g.knee_offset[k]),
        );
        set_frame(
            &mut spec,
            &format!("{s}ANK"),
            Vec3::new(0.0, -g.shank[k], mirror * g.ankle_offset[k]),
        );
    }

    // Tracking markers at the subject's placement.
    let placement_rms = if options.place_markers {
        Some(place_tracking_markers(&mut spec, &m, &pelvis, r_off, mid, options)?)
    } else {
        None
    };

    // Mass properties.
    let masses = assign_mass_properties(&mut spec, &g, mass, height, options.table, &mut notes)?;
    Ok(ScaledPreset { spec, geometry: g, masses, placement_rms, notes })
}

/// Eqs. PS8–PS9: thigh, shank and foot by the table, the pelvis (HAT) the rest.
fn assign_mass_properties(
    spec: &mut ModelSpec,
    g: &MeasuredGeometry,
    mass: f64,
    height: f64,
    table: BspTable,
    notes: &mut Vec<String>,
) -> Result<Vec<(String, f64)>, PresetScalingError> {
    let mut legs = 0.0;
    for (k, (s, lower, _)) in SIDES.iter().enumerate() {
        // Long axis y (down the segment); flexion axis z; antero-posterior x.
        for (seg, row, length) in [("thigh", "Thigh", g.thigh[k]), ("shank", "Shank", g.shank[k])] {
            let (m, c, [sag, trans, long]) = bsp(table, row, mass, height, length, notes)?;
            let spec_seg = segment_mut(spec, &format!("{seg}_{lower}"))?;
            spec_seg.mass = m;
            spec_seg.com = Vec3::new(0.0, -c, 0.0);
            spec_seg.inertia = Mat3::from_diagonal(&Vec3::new(trans, long, sag));
            legs += m;
        }
        // Foot: long axis from heel to toe marker (≈ x), flexion axis z, vertical y.
        let (m, c, [sag, trans, long]) = bsp(table, "Foot", mass, height, g.foot[k], notes)?;
        let hee = frame_position(spec, &format!("{s}HEE"))?;
        let toe = frame_position(spec, &format!("{s}TOE"))?;
        let dir = (toe - hee).normalize();
        let foot = segment_mut(spec, &format!("foot_{lower}"))?;
        foot.mass = m;
        foot.com = hee + dir * c;
        foot.inertia = Mat3::from_diagonal(&Vec3::new(long, trans, sag));
        legs += m;
    }
    // The pelvis carries head, arms and trunk: the rest of the body mass, Winter's HAT.
    let hat = DEMPSTER_WINTER
        .iter()
        .find(|r| r.name == "HAT")
        .map_or((0.626, 0.496), |r| (r.com_fraction, r.gyration.map_or(0.496, |g| g.sagittal)));
    let m_hat = mass - legs;
    if m_hat <= 0.0 {
        return Err(PresetScalingError::InvalidValue {
            field: "pelvis (HAT) mass [kg]".into(),
            value: m_hat,
            hint: format!("the {table} leg segments take the whole body mass; check the table"),
        });
    }
    let l_hat = HAT_LENGTH_PER_HEIGHT * height;
    let i_hat = m_hat * (hat.1 * l_hat).powi(2);
    let pelvis = segment_mut(spec, "pelvis")?;
    pelvis.mass = m_hat;
    pelvis.com = Vec3::new(0.0, hat.0 * l_hat, 0.0);
    // Longitudinal: 0.3 of the others, the preset's ratio (Winter gives none).
    pelvis.inertia = Mat3::from_diagonal(&Vec3::new(i_hat, 0.3 * i_hat, i_hat));
    Ok(spec.segments.iter().map(|s| (s.name.clone(), s.mass)).collect())
}

/// Eq. PS7: IK on up to `placement_frames` frames, tracking markers moved to the median of
/// their measured positions in their segment's frame; returns the mean marker RMS [m] of the
/// first and last pass.
fn place_tracking_markers(
    spec: &mut ModelSpec,
    m: &Markers,
    pelvis: &PelvisTracks,
    r_off: Matrix3<f64>,
    mid: Vector3<f64>,
    options: &PresetScalingOptions,
) -> Result<(f64, f64), PresetScalingError> {
    let names = lower_body_3d_markers();
    let tracking: Vec<usize> = names
        .iter()
        .enumerate()
        .filter(|(_, n)| ["THI", "TIB", "HEE", "TOE", "MT5"].iter().any(|s| n.ends_with(s)))
        .map(|(i, _)| i)
        .collect();
    let tracks: Vec<Option<&[Vector3<f64>]>> = names.iter().map(|n| m.find(n)).collect();
    // Frames with the whole pelvis, evenly spread.
    let usable: Vec<usize> = (0..m.frames)
        .filter(|&f| {
            let p = pelvis.at(f);
            finite(&p.right_asis) && finite(&p.left_asis) && finite(&p.posterior)
        })
        .collect();
    let k = options.placement_frames.max(1).min(usable.len());
    if k == 0 {
        return Err(PresetScalingError::Geometry {
            what: "no frame with all pelvic markers for marker placement".into(),
            hint: "fill the pelvic marker gaps".into(),
        });
    }
    let frames: Vec<usize> = (0..k).map(|i| usable[i * usable.len() / k]).collect();
    let mut targets = vec![Vector3::zeros(); names.len()];
    let mut local: Vec<[Vec<f64>; 3]> = tracking
        .iter()
        .map(|_| std::array::from_fn(|_| Vec::with_capacity(frames.len())))
        .collect();
    let (mut first, mut last) = (f64::NAN, f64::NAN);
    for pass in 0..options.placement_iterations.max(1) {
        let model = spec.compile()?;
        let mut ik = MarkerIk::new(&model, &names, &vec![1.0; names.len()])?;
        let mut ws = Workspace::new(&model);
        let mut q = model.neutral_q();
        let pelvis_joint = model.joints().first().map(|j| j.q_offset).unwrap_or(0);
        let segment_of: Vec<usize> = names
            .iter()
            .map(|n| {
                model.frame_id(n).and_then(|f| model.frames().get(f.0)).map_or(0, |f| f.segment.0)
            })
            .collect();
        for l in local.iter_mut().flatten() {
            l.clear();
        }
        let (mut sum, mut count) = (0.0, 0usize);
        for &f in &frames {
            for (t, track) in targets.iter_mut().zip(&tracks) {
                *t = track.map_or(Vector3::repeat(f64::NAN), |tr| Markers::at(tr, f));
            }
            // Start the pelvis at its pose from the pelvis markers (Eq. PS1-PS2 frame).
            if let Ok(isb) = pelvis.at(f).frame() {
                let rot = isb.rotation * r_off.transpose();
                let origin = isb.to_lab(&mid);
                let quat = Rot3::from_matrix_unchecked(rot).to_quaternion();
                if let Some(s) = q.get_mut(pelvis_joint..pelvis_joint + 7) {
                    s[..3].copy_from_slice(origin.as_slice());
                    s[3..].copy_from_slice(&quat);
                }
            }
            let Ok(r) = ik.solve(&model, &mut q, &targets, &IkOptions::default()) else {
                continue;
            };
            if !r.rms.is_finite() {
                continue;
            }
            sum += r.rms;
            count += 1;
            fk_positions(&model, &mut ws, &q).map_err(|e| KineticsError::InvalidInput {
                what: format!("engine: {e}"),
                hint: "check the model".into(),
            })?;
            for (slot, &i) in tracking.iter().enumerate() {
                let (Some(t), Some(&seg)) = (targets.get(i), segment_of.get(i)) else { continue };
                if !finite(t) {
                    continue;
                }
                let Some(pose) = ws.pose_world().get(seg) else { continue };
                let p = pose.inv_transform_point(t);
                for a in 0..3 {
                    local[slot][a].push(p[a]);
                }
            }
        }
        if count == 0 {
            return Err(PresetScalingError::Geometry {
                what: "IK failed on every frame chosen for marker placement".into(),
                hint: "check the marker labels (swapped sides?) and the vertical axis".into(),
            });
        }
        let mean = sum / count as f64;
        if pass == 0 {
            first = mean;
        }
        // Block coordinate descent: stop when a pass no longer helps.
        let converged = pass > 0 && last - mean < 0.005 * last;
        last = mean;
        for (slot, &i) in tracking.iter().enumerate() {
            let [x, y, z] = local[slot].clone().map(|mut c| median(&mut c));
            let p = Vec3::new(x, y, z);
            // A marker the trial lacks keeps the preset's (scaled) placement.
            if let (true, Some(name)) = (finite(&p), names.get(i)) {
                set_frame(spec, name, p);
            }
        }
        if converged {
            break;
        }
    }
    Ok((first, last))
}
