//! Body-segment parameters (BSP): segment masses, centre-of-mass positions and radii of gyration
//! as fractions of body mass and segment length, and their scaling to a subject.
//!
//! Two published tables:
//! - **Dempster via Winter**: Winter DA (2009) *Biomechanics and Motor Control of Human
//!   Movement*, 4th ed., Wiley, Table 4.1 (after Dempster WT 1955, WADC TR 55-159). One radius
//!   of gyration about the centre of mass (and about the proximal and distal ends).
//! - **de Leva (adjusted Zatsiorsky–Seluyanov)**: de Leva P (1996) Adjustments to
//!   Zatsiorsky–Seluyanov's segment inertia parameters. *J Biomech* 29:1223–1230, Table 4,
//!   male and female, radii of gyration about sagittal, transverse and longitudinal axes through
//!   the centre of mass.
//!
//! Segment lengths, when not measured, come from stature: Drillis & Contini (1966) proportions
//! as given in Winter (2009) Fig. 4.1 for the Dempster table, and de Leva (1996) Table 1 mean
//! segment lengths over mean stature (male 1741 mm, female 1735 mm) for the de Leva tables.
//!
//! Scaling (the theory is in `docs/theory/gait-kinematics-kinetics.md`, Eqs. A1–A3):
//! `m_s = p_m · M`, `c_s = p_c · L_s` from the proximal end, `I_s = m_s (ρ · L_s)²` about the
//! centre of mass, with `M` the body mass [kg], `L_s` the segment length [m].
//!
//! Device segments (exoskeleton links, orthosis shells) are given as explicit mass and inertia
//! or as a fraction of the human segment's, and combined with it by the parallel-axis theorem
//! ([`combine`]).

use std::fmt;

/// Radii of gyration about axes through the segment's centre of mass, as fractions of the
/// segment length (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gyration {
    /// About the sagittal (flexion/extension, medio-lateral) axis.
    pub sagittal: f64,
    /// About the transverse (ab/adduction, antero-posterior) axis.
    pub transverse: f64,
    /// About the longitudinal axis; `None` where the table gives none (Dempster/Winter).
    pub longitudinal: Option<f64>,
}

/// One row of a body-segment parameter table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentBsp {
    /// Segment name as the table spells it (e.g. "Thigh", "HAT").
    pub name: &'static str,
    /// Proximal (origin) endpoint landmark code, e.g. "GTR", "HJC".
    pub proximal: &'static str,
    /// Distal (other) endpoint landmark code, e.g. "KJC".
    pub distal: &'static str,
    /// Segment mass as a fraction of body mass.
    pub mass_fraction: f64,
    /// Centre of mass distance from the proximal endpoint, fraction of segment length.
    pub com_fraction: f64,
    /// Radii of gyration about the centre of mass; `None` where the table gives none.
    pub gyration: Option<Gyration>,
    /// Radius of gyration about the proximal end (Dempster/Winter only), fraction of length.
    pub gyration_proximal: Option<f64>,
    /// Radius of gyration about the distal end (Dempster/Winter only), fraction of length.
    pub gyration_distal: Option<f64>,
    /// Segment length as a fraction of stature, where a source gives one for these endpoints.
    pub length_fraction_of_height: Option<f64>,
}

/// Sex of a de Leva table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sex {
    /// Male table.
    Male,
    /// Female table.
    Female,
}

/// A body-segment parameter table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BspTable {
    /// Dempster (1955) as tabulated by Winter (2009) Table 4.1.
    DempsterWinter,
    /// de Leva (1996) Table 4, adjusted Zatsiorsky–Seluyanov.
    DeLeva(Sex),
}

impl fmt::Display for BspTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BspTable::DempsterWinter => write!(f, "Dempster/Winter (Winter 2009 Table 4.1)"),
            BspTable::DeLeva(Sex::Male) => write!(f, "de Leva 1996 male"),
            BspTable::DeLeva(Sex::Female) => write!(f, "de Leva 1996 female"),
        }
    }
}

impl BspTable {
    /// The rows of this table.
    pub fn segments(self) -> &'static [SegmentBsp] {
        match self {
            BspTable::DempsterWinter => DEMPSTER_WINTER,
            BspTable::DeLeva(Sex::Male) => DE_LEVA_MALE,
            BspTable::DeLeva(Sex::Female) => DE_LEVA_FEMALE,
        }
    }

    /// The row called `name` (case-insensitive), if the table has it.
    pub fn segment(self, name: &str) -> Option<&'static SegmentBsp> {
        self.segments().iter().find(|s| s.name.eq_ignore_ascii_case(name))
    }

    /// Parses "dempster", "winter", "deleva-male", "deleva-female" (also "de-leva-*").
    pub fn parse(text: &str) -> Option<BspTable> {
        match text.to_ascii_lowercase().replace(['_', ' '], "-").as_str() {
            "dempster" | "winter" | "dempster-winter" => Some(BspTable::DempsterWinter),
            "deleva-male" | "de-leva-male" | "deleva" | "zatsiorsky" => {
                Some(BspTable::DeLeva(Sex::Male))
            }
            "deleva-female" | "de-leva-female" => Some(BspTable::DeLeva(Sex::Female)),
            _ => None,
        }
    }
}

const fn dw(
    name: &'static str,
    proximal: &'static str,
    distal: &'static str,
    mass: f64,
    cm_prox: f64,
    rg: [f64; 3],
    len: Option<f64>,
) -> SegmentBsp {
    // NaN in the source table means "not given".
    let g = if rg[0].is_nan() {
        None
    } else {
        Some(Gyration { sagittal: rg[0], transverse: rg[0], longitudinal: None })
    };
    SegmentBsp {
        name,
        proximal,
        distal,
        mass_fraction: mass,
        com_fraction: cm_prox,
        gyration: g,
        gyration_proximal: if rg[1].is_nan() { None } else { Some(rg[1]) },
        gyration_distal: if rg[2].is_nan() { None } else { Some(rg[2]) },
        length_fraction_of_height: len,
    }
}

const NAN: f64 = f64::NAN;

/// Dempster (1955) segment parameters as tabulated in Winter (2009) *Biomechanics and Motor
/// Control of Human Movement*, 4th ed., Table 4.1: mass fraction of body mass, centre of mass
/// from the proximal end (fraction of length), radius of gyration about the centre of mass,
/// the proximal and the distal end (fractions of length). Lengths as fractions of stature from
/// Drillis & Contini (1966) via Winter Fig. 4.1 (hip 0.530 H, knee 0.285 H, ankle 0.039 H,
/// shoulder 0.818 H; upper arm 0.186 H, forearm 0.146 H, hand 0.108 H), given only where the
/// figure's endpoints are the table's.
pub const DEMPSTER_WINTER: &[SegmentBsp] = &[
    dw("Hand", "WJC", "KNU2", 0.006, 0.506, [0.297, 0.587, 0.577], Some(0.108)),
    dw("Forearm", "EJC", "STYL", 0.016, 0.43, [0.303, 0.526, 0.647], Some(0.146)),
    dw("Upper arm", "SJC", "EJC", 0.028, 0.436, [0.322, 0.542, 0.645], Some(0.186)),
    dw("Forearm hand", "EJC", "STYL", 0.022, 0.682, [0.468, 0.827, 0.565], Some(0.146)),
    dw("Total arm", "SJC", "STYL", 0.05, 0.53, [0.368, 0.645, 0.596], Some(0.332)),
    dw("Foot", "LMAL", "MT2", 0.0145, 0.5, [0.475, 0.69, 0.69], None),
    dw("Leg", "KJC", "MMAL", 0.0465, 0.433, [0.302, 0.528, 0.643], Some(0.246)),
    dw("Thigh", "GTR", "KJC", 0.1, 0.433, [0.323, 0.54, 0.653], Some(0.245)),
    dw("Head neck", "C7T1", "RIB1EAR", 0.081, 1.0, [0.495, 0.116, NAN], None),
    dw("Thorax", "C7T1", "T12L1-DIAP", 0.216, 0.82, [NAN, NAN, NAN], None),
    dw("Abdomen", "T12L1", "GTR", 0.139, 0.44, [NAN, NAN, NAN], None),
    dw("Pelvis", "L4L5", "GTR", 0.142, 0.105, [NAN, NAN, NAN], None),
    dw("Trunk", "GTR", "SJC", 0.497, 0.5, [NAN, NAN, NAN], Some(0.288)),
    dw("Trunk head neck", "GTR", "SJC", 0.578, 0.66, [0.503, 0.83, 0.607], Some(0.288)),
    dw("HAT", "GTR", "SJC", 0.678, 0.626, [0.496, 0.798, 0.621], Some(0.288)),
    dw("Foot leg", "KJC", "MMAL", 0.061, 0.606, [0.416, 0.735, 0.572], Some(0.246)),
    dw("Total leg", "GTR", "MMAL", 0.161, 0.447, [0.326, 0.56, 0.65], Some(0.491)),
    dw("Thorax abdomen", "C7T1", "L4L5", 0.355, 0.63, [NAN, NAN, NAN], None),
    dw("Abdomen pelvis", "T12L1", "GTR", 0.281, 0.27, [NAN, NAN, NAN], None),
];

#[allow(clippy::too_many_arguments)]
const fn dl(
    name: &'static str,
    proximal: &'static str,
    distal: &'static str,
    mass: f64,
    cm: f64,
    sag: f64,
    trans: f64,
    long: f64,
    length_mm: f64,
    stature_mm: f64,
) -> SegmentBsp {
    SegmentBsp {
        name,
        proximal,
        distal,
        mass_fraction: mass,
        com_fraction: cm,
        gyration: Some(Gyration { sagittal: sag, transverse: trans, longitudinal: Some(long) }),
        gyration_proximal: None,
        gyration_distal: None,
        length_fraction_of_height: if length_mm.is_nan() {
            None
        } else {
            Some(length_mm / stature_mm)
        },
    }
}

/// de Leva (1996) mean stature of the male sample [mm] (Table 1).
pub const DE_LEVA_MALE_STATURE_MM: f64 = 1741.0;
/// de Leva (1996) mean stature of the female sample [mm] (Table 1).
pub const DE_LEVA_FEMALE_STATURE_MM: f64 = 1735.0;
const SM: f64 = DE_LEVA_MALE_STATURE_MM;
const SF: f64 = DE_LEVA_FEMALE_STATURE_MM;

/// de Leva (1996) *J Biomech* 29:1223–1230, Table 4, male: adjusted Zatsiorsky–Seluyanov
/// parameters. Mass fraction of body mass; centre of mass from the origin (proximal) endpoint;
/// radii of gyration about the sagittal, transverse and longitudinal axes through the centre
/// of mass; all as fractions of the segment length. Lengths as fractions of stature from the
/// mean segment lengths of de Leva Table 4 over the mean stature 1741 mm (given for the
/// primary definitions only). Landmark codes as in de Leva (HJC hip joint centre, KJC knee,
/// AJC ankle, HEEL pternion, TTIP acropodion, ...).
pub const DE_LEVA_MALE: &[SegmentBsp] = &[
    dl("Head", "VERT", "MIDG", 0.0694, 0.5976, 0.362, 0.376, 0.312, 203.3, SM),
    dl("Trunk", "SUPR", "MIDH", 0.4346, 0.4486, 0.372, 0.347, 0.191, 531.9, SM),
    dl("Upper trunk", "SUPR", "XYPH", 0.1596, 0.2999, 0.716, 0.454, 0.659, 170.7, SM),
    dl("Middle trunk", "XYPH", "OMPH", 0.1633, 0.4502, 0.482, 0.383, 0.468, 215.5, SM),
    dl("Lower trunk", "OMPH", "MIDH", 0.1117, 0.6115, 0.615, 0.551, 0.587, 145.7, SM),
    dl("Upper arm", "SJC", "EJC", 0.0271, 0.5772, 0.285, 0.269, 0.158, 281.7, SM),
    dl("Forearm", "EJC", "WJC", 0.0162, 0.4574, 0.276, 0.265, 0.121, 268.9, SM),
    dl("Hand", "WJC", "MET3", 0.0061, 0.79, 0.628, 0.513, 0.401, 86.2, SM),
    dl("Thigh", "HJC", "KJC", 0.1416, 0.4095, 0.329, 0.329, 0.149, 422.2, SM),
    dl("Shank", "KJC", "AJC", 0.0433, 0.4395, 0.251, 0.246, 0.102, 434.0, SM),
    dl("Foot", "HEEL", "TTIP", 0.0137, 0.4415, 0.257, 0.245, 0.124, 258.1, SM),
    dl("Head 2", "VERT", "CERV", 0.0694, 0.5002, 0.303, 0.315, 0.261, NAN, SM),
    dl("Trunk 2", "CERV", "MIDH", 0.4346, 0.5138, 0.328, 0.306, 0.169, NAN, SM),
    dl("Trunk 3", "MIDS", "MIDH", 0.4346, 0.431, 0.384, 0.358, 0.197, NAN, SM),
    dl("Upper trunk 2", "CERV", "XYPH", 0.1596, 0.5066, 0.505, 0.32, 0.465, NAN, SM),
    dl("Forearm 2", "EJC", "STYL", 0.0162, 0.4608, 0.278, 0.267, 0.122, NAN, SM),
    dl("Hand 2", "WJC", "DAC3", 0.0061, 0.3624, 0.288, 0.235, 0.184, NAN, SM),
    dl("Hand 3", "STYL", "DAC3", 0.0061, 0.3691, 0.285, 0.233, 0.182, NAN, SM),
    dl("Hand 4", "STYL", "MET3", 0.0061, 0.7948, 0.614, 0.502, 0.392, NAN, SM),
    dl("Shank 2", "KJC", "LMAL", 0.0433, 0.4459, 0.255, 0.249, 0.103, NAN, SM),
    dl("Shank 3", "KJC", "SPHY", 0.0433, 0.4524, 0.258, 0.253, 0.105, NAN, SM),
];

/// de Leva (1996) *J Biomech* 29:1223–1230, Table 4, female (same columns as
/// [`DE_LEVA_MALE`]); lengths over the mean female stature 1735 mm.
#[allow(clippy::approx_constant)] // 0.318 is a published radius of gyration, not 1/π
pub const DE_LEVA_FEMALE: &[SegmentBsp] = &[
    dl("Head", "VERT", "MIDG", 0.0668, 0.5894, 0.33, 0.359, 0.318, 200.2, SF),
    dl("Trunk", "SUPR", "MIDH", 0.4257, 0.4151, 0.357, 0.339, 0.171, 529.3, SF),
    dl("Upper trunk", "SUPR", "XYPH", 0.1545, 0.2077, 0.746, 0.502, 0.718, 142.5, SF),
    dl("Middle trunk", "XYPH", "OMPH", 0.1465, 0.4512, 0.433, 0.354, 0.415, 205.3, SF),
    dl("Lower trunk", "OMPH", "MIDH", 0.1247, 0.492, 0.433, 0.402, 0.444, 181.5, SF),
    dl("Upper arm", "SJC", "EJC", 0.0255, 0.5754, 0.278, 0.26, 0.148, 275.1, SF),
    dl("Forearm", "EJC", "WJC", 0.0138, 0.4559, 0.261, 0.257, 0.094, 264.3, SF),
    dl("Hand", "WJC", "MET3", 0.0056, 0.7474, 0.531, 0.454, 0.335, 78.0, SF),
    dl("Thigh", "HJC", "KJC", 0.1478, 0.3612, 0.369, 0.364, 0.162, 368.5, SF),
    dl("Shank", "KJC", "AJC", 0.0481, 0.4352, 0.267, 0.263, 0.092, 432.3, SF),
    dl("Foot", "HEEL", "TTIP", 0.0129, 0.4014, 0.299, 0.279, 0.139, 228.3, SF),
    dl("Head 2", "VERT", "CERV", 0.0668, 0.4841, 0.271, 0.295, 0.261, NAN, SF),
    dl("Trunk 2", "CERV", "MIDH", 0.4257, 0.4964, 0.307, 0.292, 0.147, NAN, SF),
    dl("Trunk 3", "MIDS", "MIDH", 0.4257, 0.3782, 0.379, 0.361, 0.182, NAN, SF),
    dl("Upper trunk 2", "CERV", "XYPH", 0.1545, 0.505, 0.466, 0.314, 0.449, NAN, SF),
    dl("Forearm 2", "EJC", "STYL", 0.0138, 0.4592, 0.263, 0.259, 0.095, NAN, SF),
    dl("Hand 2", "WJC", "DAC3", 0.0056, 0.3427, 0.244, 0.208, 0.154, NAN, SF),
    dl("Hand 3", "STYL", "DAC3", 0.0056, 0.3502, 0.241, 0.206, 0.152, NAN, SF),
    dl("Hand 4", "STYL", "MET3", 0.0056, 0.7534, 0.519, 0.443, 0.327, NAN, SF),
    dl("Shank 2", "KJC", "LMAL", 0.0481, 0.4416, 0.271, 0.267, 0.093, NAN, SF),
    dl("Shank 3", "KJC", "SPHY", 0.0481, 0.4481, 0.275, 0.271, 0.094, NAN, SF),
];

/// Errors of body-segment parameter scaling.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum AnthropometryError {
    /// The table has no segment of that name.
    #[error("segment '{segment}' is not in the {table} table; known segments: {known}")]
    UnknownSegment {
        /// Table searched.
        table: String,
        /// Requested segment name.
        segment: String,
        /// Comma-separated list of the table's segment names.
        known: String,
    },
    /// Neither a measured length nor a length-to-stature ratio exists for the segment.
    #[error(
        "segment '{segment}' of the {table} table has no length-to-height ratio; give its length \
         (e.g. measured on a static trial)"
    )]
    MissingLength {
        /// Table.
        table: String,
        /// Segment.
        segment: String,
    },
    /// The table gives no radius of gyration for the segment.
    #[error(
        "segment '{segment}' of the {table} table has no radius of gyration; give its inertia explicitly"
    )]
    MissingGyration {
        /// Table.
        table: String,
        /// Segment.
        segment: String,
    },
    /// A subject or device quantity is not a positive finite number.
    #[error("{field} = {value} is not valid: {hint}")]
    InvalidValue {
        /// Name of the quantity, with unit.
        field: String,
        /// Its value.
        value: f64,
        /// What is expected.
        hint: String,
    },
    /// No frame of the static trial had both endpoints.
    #[error(
        "segment length of '{segment}': no frame of the static trial has both endpoints (markers missing)"
    )]
    NoStaticFrames {
        /// Segment.
        segment: String,
    },
}

/// Mass and inertia of one scaled segment, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentInertia {
    /// Mass [kg].
    pub mass: f64,
    /// Segment length, proximal to distal endpoint [m].
    pub length: f64,
    /// Centre of mass distance from the proximal endpoint along the long axis [m].
    pub com_from_proximal: f64,
    /// Moments of inertia about the centre of mass [kg·m²]: sagittal (flexion axis),
    /// transverse, longitudinal. The longitudinal one is `None` when the table gives none.
    pub inertia_com: [Option<f64>; 3],
}

fn positive(field: &str, value: f64) -> Result<f64, AnthropometryError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(AnthropometryError::InvalidValue {
            field: field.to_string(),
            value,
            hint: "expected a positive finite number".into(),
        })
    }
}

/// A subject: body mass, stature and any segment lengths measured on the subject.
#[derive(Debug, Clone, PartialEq)]
pub struct Subject {
    /// Body mass [kg].
    pub mass: f64,
    /// Stature [m].
    pub height: f64,
    /// Measured segment lengths [m] by table segment name; they override the stature ratios.
    pub measured_lengths: Vec<(String, f64)>,
}

impl Subject {
    /// A subject of `mass` [kg] and `height` [m]; errors when either is not positive.
    pub fn new(mass: f64, height: f64) -> Result<Self, AnthropometryError> {
        Ok(Subject {
            mass: positive("body mass [kg]", mass)?,
            height: positive("height [m]", height)?,
            measured_lengths: Vec::new(),
        })
    }

    /// Records a measured length [m] of `segment` (replacing an earlier one).
    pub fn with_length(mut self, segment: &str, length: f64) -> Result<Self, AnthropometryError> {
        let length = positive(&format!("length of {segment} [m]"), length)?;
        self.measured_lengths.retain(|(s, _)| !s.eq_ignore_ascii_case(segment));
        self.measured_lengths.push((segment.to_string(), length));
        Ok(self)
    }

    /// Length of `segment` [m]: the measured one, else stature × the table's ratio.
    pub fn segment_length(
        &self,
        table: BspTable,
        segment: &str,
    ) -> Result<f64, AnthropometryError> {
        if let Some((_, l)) =
            self.measured_lengths.iter().find(|(s, _)| s.eq_ignore_ascii_case(segment))
        {
            return Ok(*l);
        }
        let row = lookup(table, segment)?;
        row.length_fraction_of_height.map(|r| r * self.height).ok_or_else(|| {
            AnthropometryError::MissingLength {
                table: table.to_string(),
                segment: segment.to_string(),
            }
        })
    }

    /// Mass, centre of mass and inertia of `segment` for this subject (Eqs. A1–A3).
    pub fn scale(
        &self,
        table: BspTable,
        segment: &str,
    ) -> Result<SegmentInertia, AnthropometryError> {
        let row = lookup(table, segment)?;
        let length = self.segment_length(table, segment)?;
        let g = row.gyration.ok_or_else(|| AnthropometryError::MissingGyration {
            table: table.to_string(),
            segment: segment.to_string(),
        })?;
        let mass = row.mass_fraction * self.mass;
        // I = m (ρ L)²  (Eq. A3)
        let inertia = |rho: f64| mass * (rho * length).powi(2);
        Ok(SegmentInertia {
            mass,
            length,
            com_from_proximal: row.com_fraction * length,
            inertia_com: [
                Some(inertia(g.sagittal)),
                Some(inertia(g.transverse)),
                g.longitudinal.map(inertia),
            ],
        })
    }
}

fn lookup(table: BspTable, segment: &str) -> Result<&'static SegmentBsp, AnthropometryError> {
    table.segment(segment).ok_or_else(|| AnthropometryError::UnknownSegment {
        table: table.to_string(),
        segment: segment.to_string(),
        known: table.segments().iter().map(|s| s.name).collect::<Vec<_>>().join(", "),
    })
}

/// Mean distance [m] between two landmark trajectories of a static calibration trial (e.g. the
/// hip and knee joint centres), over the frames where both are finite. This is the segment
/// length OpenSim's Scale tool measures from marker pairs.
pub fn static_segment_length(
    segment: &str,
    proximal: &[[f64; 3]],
    distal: &[[f64; 3]],
) -> Result<f64, AnthropometryError> {
    let (mut sum, mut n) = (0.0, 0usize);
    for (p, d) in proximal.iter().zip(distal) {
        let dist = ((p[0] - d[0]).powi(2) + (p[1] - d[1]).powi(2) + (p[2] - d[2]).powi(2)).sqrt();
        if dist.is_finite() {
            sum += dist;
            n += 1;
        }
    }
    if n == 0 {
        return Err(AnthropometryError::NoStaticFrames { segment: segment.to_string() });
    }
    positive(&format!("static length of {segment} [m]"), sum / n as f64)
}

/// Mass properties of a device segment (an exoskeleton link, an orthosis shell) attached to a
/// human segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DeviceInertia {
    /// Explicit mass [kg], centre of mass from the human segment's proximal endpoint along its
    /// long axis [m], moments of inertia about the device's own centre of mass [kg·m²]
    /// (sagittal, transverse, longitudinal), axes parallel to the human segment's.
    Explicit {
        /// Mass [kg].
        mass: f64,
        /// Centre of mass from the proximal endpoint [m].
        com_from_proximal: f64,
        /// Inertia about the device centre of mass [kg·m²].
        inertia_com: [f64; 3],
    },
    /// A fraction of the human segment's mass and inertia, with the same centre of mass.
    FractionOfHuman {
        /// Device mass / human segment mass.
        mass_fraction: f64,
        /// Device inertia / human segment inertia (each axis).
        inertia_fraction: f64,
    },
}

/// A device segment attached rigidly to a human segment.
#[derive(Debug, Clone, PartialEq)]
pub struct DeviceSegment {
    /// Device segment name, e.g. "exo_thigh_link".
    pub name: String,
    /// Name of the human segment it is fastened to.
    pub attached_to: String,
    /// Its mass properties.
    pub inertia: DeviceInertia,
}

impl DeviceSegment {
    /// The device's own mass properties, resolved against the human segment's.
    pub fn resolve(&self, human: &SegmentInertia) -> Result<SegmentInertia, AnthropometryError> {
        match self.inertia {
            DeviceInertia::Explicit { mass, com_from_proximal, inertia_com } => {
                positive(&format!("mass of device segment {} [kg]", self.name), mass)?;
                for (axis, i) in inertia_com.iter().enumerate() {
                    if !(i.is_finite() && *i >= 0.0) {
                        return Err(AnthropometryError::InvalidValue {
                            field: format!(
                                "inertia[{axis}] of device segment {} [kg m^2]",
                                self.name
                            ),
                            value: *i,
                            hint: "expected a finite number >= 0".into(),
                        });
                    }
                }
                Ok(SegmentInertia {
                    mass,
                    length: human.length,
                    com_from_proximal,
                    inertia_com: inertia_com.map(Some),
                })
            }
            DeviceInertia::FractionOfHuman { mass_fraction, inertia_fraction } => {
                positive(&format!("mass fraction of device segment {}", self.name), mass_fraction)?;
                positive(
                    &format!("inertia fraction of device segment {}", self.name),
                    inertia_fraction,
                )?;
                Ok(SegmentInertia {
                    mass: human.mass * mass_fraction,
                    length: human.length,
                    com_from_proximal: human.com_from_proximal,
                    inertia_com: human.inertia_com.map(|i| i.map(|v| v * inertia_fraction)),
                })
            }
        }
    }
}

/// The human segment and a device segment as one rigid body: masses add, the centre of mass is
/// the mass-weighted mean along the long axis, and the inertias about the new centre of mass
/// follow the parallel-axis theorem `I = Σ (I_k + m_k d_k²)` for the two axes perpendicular to
/// the long axis (the longitudinal one has no offset). A longitudinal inertia that either part
/// lacks stays `None`.
pub fn combine(human: &SegmentInertia, device: &SegmentInertia) -> SegmentInertia {
    let mass = human.mass + device.mass;
    let com =
        (human.mass * human.com_from_proximal + device.mass * device.com_from_proximal) / mass;
    let dh = human.com_from_proximal - com;
    let dd = device.com_from_proximal - com;
    let mut inertia_com = [None; 3];
    for (axis, out) in inertia_com.iter_mut().enumerate() {
        let shift =
            if axis < 2 { (human.mass * dh * dh, device.mass * dd * dd) } else { (0.0, 0.0) };
        *out = match (human.inertia_com[axis], device.inertia_com[axis]) {
            (Some(a), Some(b)) => Some(a + shift.0 + b + shift.1),
            _ => None,
        };
    }
    SegmentInertia { mass, length: human.length, com_from_proximal: com, inertia_com }
}
