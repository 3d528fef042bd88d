//! The in-memory trial: markers, analog channels, force platforms, events, metadata.

/// Unit of marker coordinates as stored in a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthUnit {
    /// Millimetres (most C3D and TRC files).
    Millimetre,
    /// Metres.
    Metre,
    /// Centimetres (rare; some TRC files).
    Centimetre,
}

impl LengthUnit {
    /// Factor that converts a value in this unit to metres.
    pub fn to_metres(self) -> f64 {
        match self {
            LengthUnit::Millimetre => 1e-3,
            LengthUnit::Centimetre => 1e-2,
            LengthUnit::Metre => 1.0,
        }
    }
    /// Unit symbol as written in files: "mm", "cm" or "m".
    pub fn symbol(self) -> &'static str {
        match self {
            LengthUnit::Millimetre => "mm",
            LengthUnit::Centimetre => "cm",
            LengthUnit::Metre => "m",
        }
    }
}

/// Marker trajectories: `frames × markers × 3`, row-major, gaps as NaN.
#[derive(Debug, Clone, PartialEq)]
pub struct Markers {
    /// Marker labels in file order.
    pub labels: Vec<String>,
    /// Coordinates, `[(frame * n_markers + marker) * 3 + axis]`, in [`Trial::point_units`].
    pub xyz: Vec<f64>,
    /// Residual per frame and marker, `[frame * n_markers + marker]`; negative or NaN marks an
    /// invalid point (C3D convention). Empty when the file carries none.
    pub residuals: Vec<f64>,
    /// Number of frames.
    pub n_frames: usize,
}

impl Markers {
    /// Number of markers.
    pub fn n_markers(&self) -> usize {
        self.labels.len()
    }
    /// Position of marker `m` at frame `f` (file units); NaN in a gap.
    pub fn get(&self, f: usize, m: usize) -> [f64; 3] {
        let i = (f * self.labels.len() + m) * 3;
        [self.xyz[i], self.xyz[i + 1], self.xyz[i + 2]]
    }
    /// Index of the marker called `label`, if present.
    pub fn index_of(&self, label: &str) -> Option<usize> {
        self.labels.iter().position(|l| l == label)
    }
}

/// Analog channels: `samples × channels`, row-major, in physical units (offset and scales applied).
#[derive(Debug, Clone, PartialEq)]
pub struct Analogs {
    /// Channel labels in file order.
    pub labels: Vec<String>,
    /// Physical unit of each channel (e.g. "N", "Nmm", "V").
    pub units: Vec<String>,
    /// Sampling rate in Hz.
    pub rate_hz: f64,
    /// Values, `[sample * n_channels + channel]`.
    pub values: Vec<f64>,
    /// Number of samples per channel.
    pub n_samples: usize,
}

/// A force platform as described by the C3D FORCE_PLATFORM group.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcePlate {
    /// Platform type 1–4 (C3D specification).
    pub plate_type: u16,
    /// Four corners in the lab frame, in [`Trial::point_units`], in file order.
    pub corners: [[f64; 3]; 4],
    /// Origin parameter (plate-frame vector from the surface centre to the sensor origin, or
    /// type-specific), in [`Trial::point_units`].
    pub origin: [f64; 3],
    /// Analog channel indices (0-based) used by the plate, in the order the type defines.
    pub channels: Vec<usize>,
    /// Calibration matrix (type 4), row-major, `channels.len()²` values; empty otherwise.
    pub cal_matrix: Vec<f64>,
    /// FORCE_PLATFORM:ZERO: first and last frame (1-based, as the file counts) of the baseline
    /// to subtract from the plate's channels; `None` when the file gives none or `[0, 0]`.
    pub zero: Option<[usize; 2]>,
}

/// A labelled instant, e.g. a foot strike.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Event label, e.g. "Foot Strike".
    pub label: String,
    /// Context, e.g. "Left" or "Right"; empty when none.
    pub context: String,
    /// Time in seconds from the start of the recording.
    pub time_s: f64,
}

/// A motion-capture trial.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Point (marker) frame rate in Hz.
    pub rate_hz: f64,
    /// Number of the first frame as the file states it (C3D counts from 1).
    pub first_frame: usize,
    /// Unit of marker coordinates.
    pub point_units: LengthUnit,
    /// Marker trajectories.
    pub markers: Markers,
    /// Analog channels, if any.
    pub analogs: Option<Analogs>,
    /// Force platforms, in file order.
    pub force_plates: Vec<ForcePlate>,
    /// Events, in time order.
    pub events: Vec<Event>,
    /// Subject metadata as key/value pairs (name, mass, height when the file has them).
    pub subject: Vec<(String, String)>,
}

impl Trial {
    /// The median distance between markers [m], over the pairs of up to 40 markers in the first
    /// frame where at least 4 of them are present, in the declared unit; `None` without such a
    /// frame. A human body's markers are 0.05–2 m apart.
    pub fn median_marker_spacing_m(&self) -> Option<f64> {
        let m = &self.markers;
        let n = m.n_markers().min(40);
        let k = self.to_metres();
        for f in 0..m.n_frames {
            let pts: Vec<[f64; 3]> =
                (0..n).map(|i| m.get(f, i)).filter(|p| p.iter().all(|v| v.is_finite())).collect();
            if pts.len() < 4 {
                continue;
            }
            let mut d = Vec::with_capacity(pts.len() * pts.len() / 2);
            for a in 0..pts.len() {
                for b in a + 1..pts.len() {
                    let s: f64 = (0..3).map(|c| (pts[a][c] - pts[b][c]).powi(2)).sum();
                    d.push(s.sqrt() * k);
                }
            }
            d.sort_by(f64::total_cmp);
            return Some(d[d.len() / 2]);
        }
        None
    }

    /// Whether the markers' spacing fits a human body in the declared unit: `Some(message)` when
    /// the median spacing ([`Trial::median_marker_spacing_m`]) is outside 0.01–5 m, suggesting
    /// the unit that brings it to 0.05–2 m (a TRC in mm labelled m: spacings of hundreds of m).
    pub fn implausible_units(&self) -> Option<String> {
        let med = self.median_marker_spacing_m()?;
        if (0.01..=5.0).contains(&med) || med == 0.0 {
            return None;
        }
        let declared = self.point_units;
        let likely = [LengthUnit::Millimetre, LengthUnit::Centimetre, LengthUnit::Metre]
            .into_iter()
            .find(|u| {
                let m = med / declared.to_metres() * u.to_metres();
                (0.05..=2.0).contains(&m)
            });
        Some(format!(
            "the markers are a median {med:.4} m apart in the declared unit {} (a body's markers are 0.05-2 m apart){}",
            declared.symbol(),
            match likely {
                Some(u) =>
                    format!(": the coordinates are likely in {}; fix the file's unit", u.symbol()),
                None => ": check the file's unit and coordinates".into(),
            }
        ))
    }

    /// Factor converting marker coordinates to metres.
    pub fn to_metres(&self) -> f64 {
        self.point_units.to_metres()
    }
}
