//! Force platforms: calibrated analog channels → force, moment, centre of pressure (COP) and
//! free moment, in the lab frame, SI units. Theory: `docs/theory/force-plates.md`.
//!
//! Plate frame (C3D FORCE_PLATFORM conventions, as in ezc3d):
//! x = c₁ − c₂, y = c₁ − c₄ (made orthogonal), z = x × y, where cₖ are the CORNERS in file
//! order (Eq. FP-1). For the usual corner order z points into the plate (down).
//! The plate measures the force and moment exerted ON it; [`PlateLoads::force_n`] is that
//! action force. The ground reaction on the body is its negative (see `exodyn grf`).
//!
//! Per type (analog channels in the order of FORCE_PLATFORM:CHANNEL):
//! - 1: Fx, Fy, Fz, COPx, COPy, Tz (COP relative to the surface centre);
//! - 2: Fx, Fy, Fz, Mx, My, Mz about the transducer origin;
//! - 3 (Kistler): Fx12, Fx34, Fy14, Fy23, Fz1…Fz4 with ORIGIN = (a, b, az0) (Eq. FP-3);
//! - 4: as 2 after multiplying by the 6×6 CAL_MATRIX.
//!
//! ORIGIN (types 2, 4) is the vector between the transducer origin and the surface centre;
//! files disagree on its sign, so it is taken pointing from the transducer up to the
//! surface (negative z in the plate frame): a positive z flips the whole vector, as ezc3d
//! does. Moments are transferred to the surface centre: M_c = M_o + F × r (Eq. FP-2).
//! COP = (−M_cy/Fz, M_cx/Fz, 0) in the plate frame (Eq. FP-4); free moment
//! T = M_c + F × COP, which has only a z component (Eq. FP-5).

use crate::trial::Trial;

/// Why plate loads could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum PlateError {
    /// The plate index is out of range.
    #[error("force plate {index} does not exist; the trial has {count} plates (numbered from 1)")]
    NoSuchPlate {
        /// 1-based plate number asked for.
        index: usize,
        /// Plates in the trial.
        count: usize,
    },
    /// The trial has plates but no analog data.
    #[error("force plate {plate}: the trial has no analog channels to read the plate from")]
    NoAnalogs {
        /// 1-based plate number.
        plate: usize,
    },
    /// A channel index is not in the analog data.
    #[error("force plate {plate} uses analog channel {channel}, but there are {count} channels")]
    Channel {
        /// 1-based plate number.
        plate: usize,
        /// 1-based channel.
        channel: usize,
        /// Channels in the trial.
        count: usize,
    },
    /// The corners do not span a plane.
    #[error(
        "force plate {plate}: FORCE_PLATFORM:CORNERS {corners:?} do not form a rectangle \
         (two edges are parallel or zero); check the parameter"
    )]
    Corners {
        /// 1-based plate number.
        plate: usize,
        /// The corners.
        corners: [[f64; 3]; 4],
    },
    /// Type not supported.
    #[error("force plate {plate} has type {plate_type}; only types 1–4 are supported")]
    Type {
        /// 1-based plate number.
        plate: usize,
        /// Its type.
        plate_type: u16,
    },
}

/// Settings of the force-plate processing.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateOptions {
    /// Vertical force (N, absolute value in the plate frame) below which the COP and the free
    /// moment are undefined (NaN). Default 20 N (CONVENTIONS.md).
    pub threshold_n: f64,
    /// Subtract the mean of each channel over the FORCE_PLATFORM:ZERO frames. Skipped (with a
    /// warning) when the plate is loaded during that window (baseline |Fz| above the
    /// threshold). Default true.
    pub subtract_zero: bool,
}

impl Default for PlateOptions {
    fn default() -> Self {
        PlateOptions { threshold_n: 20.0, subtract_zero: true }
    }
}

/// Loads of one plate at every analog sample, lab frame, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateLoads {
    /// Plate type 1–4.
    pub plate_type: u16,
    /// Sample rate, Hz (the analog rate).
    pub rate_hz: f64,
    /// Plate axes x, y, z as unit vectors in the lab frame (Eq. FP-1).
    pub axes: [[f64; 3]; 3],
    /// Centre of the plate surface (mean of the corners), lab frame, m.
    pub centre_m: [f64; 3],
    /// Force exerted on the plate, lab axes, N.
    pub force_n: Vec<[f64; 3]>,
    /// Moment exerted on the plate about the surface centre, lab axes, N·m.
    pub moment_nm: Vec<[f64; 3]>,
    /// Centre of pressure, lab frame, m; NaN where |Fz| < threshold.
    pub cop_m: Vec<[f64; 3]>,
    /// Free moment about the COP, lab axes, N·m (along the plate normal); NaN where
    /// |Fz| < threshold.
    pub free_moment_nm: Vec<[f64; 3]>,
    /// Whether the ZERO baseline was subtracted.
    pub zero_applied: bool,
}

/// Plate-frame force, moment about the surface centre, and (type 1) the direct COP and Tz.
type Decoded = ([f64; 3], [f64; 3], Option<([f64; 3], f64)>);

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}
fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = norm(a);
    (n > 1e-12 && n.is_finite()).then(|| [a[0] / n, a[1] / n, a[2] / n])
}
/// Plate → lab: v_lab = x·v₀ + y·v₁ + z·v₂.
fn to_lab(ax: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    let mut o = [0.0; 3];
    for (i, oi) in o.iter_mut().enumerate() {
        *oi = ax[0][i] * v[0] + ax[1][i] * v[1] + ax[2][i] * v[2];
    }
    o
}

/// Factor converting a moment channel unit to N·m ("Nmm", "N.mm", "ntmm" → 0.001, "Nm" → 1).
pub fn moment_unit_to_nm(unit: &str) -> Option<f64> {
    let u: String = unit
        .chars()
        .filter(|c| !matches!(c, '.' | '*' | '·' | ' ' | '-'))
        .collect::<String>()
        .to_ascii_lowercase();
    match u.as_str() {
        "nmm" | "ntmm" => Some(1e-3),
        "ncm" => Some(1e-2),
        "nm" | "ntm" => Some(1.0),
        _ => None,
    }
}

/// Factor converting a length channel unit to m.
fn length_unit_to_m(unit: &str) -> Option<f64> {
    match unit.trim().to_ascii_lowercase().as_str() {
        "mm" => Some(1e-3),
        "cm" => Some(1e-2),
        "m" => Some(1.0),
        _ => None,
    }
}

/// Loads of every plate of `trial`, with warnings about assumed units and skipped baselines.
pub fn all_plate_loads(
    trial: &Trial,
    opts: &PlateOptions,
) -> Result<(Vec<PlateLoads>, Vec<String>), PlateError> {
    let mut warnings = Vec::new();
    let mut out = Vec::with_capacity(trial.force_plates.len());
    for k in 0..trial.force_plates.len() {
        out.push(plate_loads(trial, k, opts, &mut warnings)?);
    }
    Ok((out, warnings))
}

/// Loads of plate `index` (0-based) of `trial`; assumptions are appended to `warnings`.
pub fn plate_loads(
    trial: &Trial,
    index: usize,
    opts: &PlateOptions,
    warnings: &mut Vec<String>,
) -> Result<PlateLoads, PlateError> {
    let count = trial.force_plates.len();
    let plate =
        trial.force_plates.get(index).ok_or(PlateError::NoSuchPlate { index: index + 1, count })?;
    let k1 = index + 1;
    let a = trial.analogs.as_ref().ok_or(PlateError::NoAnalogs { plate: k1 })?;
    let nch = a.labels.len();
    let want = match plate.plate_type {
        1 | 2 | 4 => 6,
        3 => 8,
        t => return Err(PlateError::Type { plate: k1, plate_type: t }),
    };
    if plate.channels.len() < want {
        return Err(PlateError::Channel {
            plate: k1,
            channel: plate.channels.len() + 1,
            count: nch,
        });
    }
    let mut ch = [0usize; 8];
    for (i, &c) in plate.channels.iter().take(want).enumerate() {
        if c >= nch {
            return Err(PlateError::Channel { plate: k1, channel: c + 1, count: nch });
        }
        ch[i] = c; // ok: i < want ≤ 8
    }
    let lf = trial.point_units.to_metres();
    // Eq. FP-1: plate axes from the corners.
    let c = plate.corners;
    let corners_err = || PlateError::Corners { plate: k1, corners: c };
    let x = unit(sub(c[0], c[1])).ok_or_else(corners_err)?;
    let y0 = sub(c[0], c[3]);
    let z = unit(cross(x, y0)).ok_or_else(corners_err)?;
    let y = cross(z, x);
    let axes = [x, y, z];
    let mut centre = [0.0; 3];
    for corner in &c {
        for i in 0..3 {
            centre[i] += corner[i] * lf / 4.0;
        }
    }

    // Units of the channels.
    let unit_of = |i: usize| a.units.get(ch[i]).map(String::as_str).unwrap_or(""); // ok: i < 8
    let default_moment = lf; // N·(point unit) → N·m
    let mut moment_factor = default_moment;
    if matches!(plate.plate_type, 1 | 2 | 4) {
        let idx = if plate.plate_type == 1 { 5 } else { 3 };
        match moment_unit_to_nm(unit_of(idx)) {
            Some(f) => moment_factor = f,
            // Type 4 channels are often volts: the CAL_MATRIX gives N·(point unit).
            None if plate.plate_type == 4 => {}
            None => warnings.push(format!(
                "force plate {k1}: moment channel unit {:?} not recognised; N·{} assumed",
                unit_of(idx),
                trial.point_units.symbol()
            )),
        }
    }
    let cop_factor = if plate.plate_type == 1 {
        match length_unit_to_m(unit_of(3)) {
            Some(f) => f,
            None => {
                warnings.push(format!(
                    "force plate {k1}: COP channel unit {:?} not recognised; {} assumed",
                    unit_of(3),
                    trial.point_units.symbol()
                ));
                lf
            }
        }
    } else {
        lf
    };
    // Origin in m, with the sign that puts the surface above the transducer (z < 0).
    let mut origin = [plate.origin[0] * lf, plate.origin[1] * lf, plate.origin[2] * lf];
    match plate.plate_type {
        2 | 4 if origin[2] > 0.0 => origin = [-origin[0], -origin[1], -origin[2]],
        3 if origin[2] > 0.0 => origin[2] = -origin[2],
        _ => {}
    }
    let cal: Option<[[f64; 6]; 6]> = if plate.plate_type == 4 && plate.cal_matrix.len() == 36 {
        let mut m = [[0.0; 6]; 6];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = plate.cal_matrix[i * 6 + j]; // ok: length 36
            }
        }
        Some(m)
    } else {
        None
    };

    // Plate-frame force (N) and moment about the surface centre (N·m) from one sample's channels.
    let decode = |v: &[f64; 8]| -> Decoded {
        match plate.plate_type {
            1 => {
                let f = [v[0], v[1], v[2]];
                let r = [v[3] * cop_factor, v[4] * cop_factor, 0.0];
                let t = v[5] * moment_factor;
                // M_c = r × F + T ẑ
                let m = cross(r, f);
                (f, [m[0], m[1], m[2] + t], Some((r, t)))
            }
            3 => {
                let (aa, bb, az0) = (origin[0], origin[1], origin[2]);
                let f = [v[0] + v[1], v[2] + v[3], v[4] + v[5] + v[6] + v[7]];
                // Eq. FP-3 (Kistler): moments about the sensor plane centre, then to the surface.
                let mo = [
                    bb * (v[4] + v[5] - v[6] - v[7]),
                    aa * (-v[4] + v[5] + v[6] - v[7]),
                    bb * (-v[0] + v[1]) + aa * (v[2] - v[3]),
                ];
                let t = cross(f, [0.0, 0.0, az0]);
                (f, [mo[0] + t[0], mo[1] + t[1], mo[2] + t[2]], None)
            }
            _ => {
                let mut w = [v[0], v[1], v[2], v[3], v[4], v[5]];
                if let Some(m) = &cal {
                    let mut o = [0.0; 6];
                    for (i, oi) in o.iter_mut().enumerate() {
                        *oi = (0..6).map(|j| m[i][j] * w[j]).sum(); // ok: 6×6
                    }
                    w = o;
                }
                let f = [w[0], w[1], w[2]];
                let mo = [w[3] * moment_factor, w[4] * moment_factor, w[5] * moment_factor];
                // Eq. FP-2: M_c = M_o + F × r
                let t = cross(f, origin);
                (f, [mo[0] + t[0], mo[1] + t[1], mo[2] + t[2]], None)
            }
        }
    };

    // ZERO baseline: mean of each channel over the window (1-based frames of the stored data).
    let n = a.n_samples;
    let spf = n.checked_div(trial.markers.n_frames).unwrap_or(1).max(1);
    let mut baseline = [0.0f64; 8];
    let mut zero_applied = false;
    if opts.subtract_zero
        && let Some([z0, z1]) = plate.zero
    {
        let s0 = (z0 - 1) * spf;
        let s1 = (z1 * spf).min(n);
        if s1 > s0 {
            let mut sum = [0.0f64; 8];
            for s in s0..s1 {
                for i in 0..want {
                    sum[i] += a.values[s * nch + ch[i]]; // ok: s < n, ch < nch
                }
            }
            let mut mean = [0.0; 8];
            for i in 0..want {
                mean[i] = sum[i] / (s1 - s0) as f64;
            }
            let (fz, _, _) = decode(&mean);
            if fz[2].abs() > opts.threshold_n || !fz[2].is_finite() {
                warnings.push(format!(
                    "force plate {k1}: the ZERO window (frames {z0}–{z1}) is loaded \
                         (mean |Fz| {:.1} N above {} N); baseline not subtracted",
                    fz[2].abs(),
                    opts.threshold_n
                ));
            } else {
                baseline = mean;
                zero_applied = true;
            }
        } else {
            warnings.push(format!(
                "force plate {k1}: ZERO window frames {z0}–{z1} is outside the data; not applied"
            ));
        }
    }

    let mut force_n = Vec::with_capacity(n);
    let mut moment_nm = Vec::with_capacity(n);
    let mut cop_m = Vec::with_capacity(n);
    let mut free_moment_nm = Vec::with_capacity(n);
    let mut v = [0.0f64; 8];
    for s in 0..n {
        let row = &a.values[s * nch..(s + 1) * nch]; // ok: values has n·nch entries
        for i in 0..want {
            v[i] = row[ch[i]] - baseline[i]; // ok: ch < nch
        }
        let (f, m, direct) = decode(&v);
        let nan3 = [f64::NAN; 3];
        let (cop_p, tz) = if f[2].abs() >= opts.threshold_n && f[2].is_finite() {
            match direct {
                // Type 1 gives COP and Tz directly.
                Some((r, t)) => (r, [0.0, 0.0, t]),
                None => {
                    // Eq. FP-4 and FP-5.
                    let r = [-m[1] / f[2], m[0] / f[2], 0.0];
                    let fr = cross(f, r);
                    (r, [m[0] + fr[0], m[1] + fr[1], m[2] + fr[2]])
                }
            }
        } else {
            (nan3, nan3)
        };
        force_n.push(to_lab(&axes, f));
        moment_nm.push(to_lab(&axes, m));
        let cl = to_lab(&axes, cop_p);
        cop_m.push([cl[0] + centre[0], cl[1] + centre[1], cl[2] + centre[2]]);
        free_moment_nm.push(to_lab(&axes, tz));
    }
    Ok(PlateLoads {
        plate_type: plate.plate_type,
        rate_hz: a.rate_hz,
        axes,
        centre_m: centre,
        force_n,
        moment_nm,
        cop_m,
        free_moment_nm,
        zero_applied,
    })
}
