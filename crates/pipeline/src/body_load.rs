//! A load on one body at a moving point (seed 002's `f_body` on the top of the hip bone: the
//! `--upper-body-*` options of `exodyn id` and `exodyn device balance`), built into an
//! [`exodyn_kinetics::body_load::BodyLoad`] for a trial's frames. Forces in N, moments in N m,
//! points in m (lab frame), masses in kg, times in s.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use exodyn_kinetics::body_load::{BodyLoad, LoadForce, LoadPoint, point_accelerations};
use exodyn_model::{Model, Vec3};
use exodyn_signal::ZeroLag;

use crate::UsageError;

/// Options of an upper-body (or any carried or applied) load; the command line's
/// `--upper-body-*` options, which the messages name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UpperBodyOptions {
    /// Carried mass [kg] (e.g. the upper body on the hip): it pushes on the body with
    /// F = m (g − a), a the acceleration of the point (--upper-body-at from the model's
    /// kinematics, or --upper-body-trajectory measured).
    pub upper_body_mass: Option<f64>,
    /// A constant force fx,fy,fz [N] in the lab frame (instead of --upper-body-mass).
    pub upper_body_force: Option<Vec3>,
    /// With --upper-body-force: a constant free moment mx,my,mz [N m], lab frame.
    pub upper_body_moment: Option<Vec3>,
    /// The load over time from a file (.mot/.sto/.csv): columns fx, fy, fz [N], optional mx, my,
    /// mz [N m] and px, py, pz [m] (the point, lab frame), interpolated linearly at the trial's
    /// times.
    pub upper_body_load: Option<PathBuf>,
    /// Where the load acts: a frame or marker of the model (it moves with its segment).
    pub upper_body_at: Option<String>,
    /// Where the load acts: a marker trajectory file (.trc or .c3d) with --upper-body-marker;
    /// filtered like the coordinates, accelerations by central differences.
    pub upper_body_trajectory: Option<PathBuf>,
    /// The marker of --upper-body-trajectory.
    pub upper_body_marker: Option<String>,
    /// The segment the load acts on (default: the segment of --upper-body-at).
    pub upper_body_segment: Option<String>,
}

impl UpperBodyOptions {
    /// True when any load option is given.
    pub fn is_given(&self) -> bool {
        self.upper_body_mass.is_some()
            || self.upper_body_force.is_some()
            || self.upper_body_load.is_some()
    }

    /// A short description for the provenance.
    pub fn describe(&self) -> String {
        let what = match (&self.upper_body_mass, &self.upper_body_force, &self.upper_body_load) {
            (Some(m), _, _) => format!("carried mass {m} kg, F = m (g - a_P)"),
            (_, Some(f), _) => format!(
                "constant force ({}, {}, {}) N, moment {:?} N m",
                f.x,
                f.y,
                f.z,
                self.upper_body_moment.map(|m| [m.x, m.y, m.z]).unwrap_or_default()
            ),
            (_, _, Some(p)) => format!("from {}", p.display()),
            _ => return "none".into(),
        };
        let at = match (&self.upper_body_at, &self.upper_body_trajectory) {
            (Some(f), _) => format!("at model frame {f}"),
            (_, Some(p)) => format!(
                "at marker {} of {}",
                self.upper_body_marker.as_deref().unwrap_or("?"),
                p.display()
            ),
            _ => "at the file's px, py, pz".into(),
        };
        format!(
            "{what}, {at}, on segment {}",
            self.upper_body_segment.as_deref().unwrap_or("of the point")
        )
    }

    /// The load at the trial `times` [s] (uniform rate for a trajectory), or `None` when no
    /// load option is given. `lowpass_hz` filters a measured trajectory (as the coordinates).
    /// A missing body, frame, marker or column, a NaN in the file, or a time outside the file
    /// is an error naming it.
    pub fn build(
        &self,
        model: &Model,
        times: &[f64],
        lowpass_hz: Option<f64>,
        digests: &mut Vec<(String, String)>,
    ) -> anyhow::Result<Option<BodyLoad>> {
        let sources = [
            self.upper_body_mass.is_some(),
            self.upper_body_force.is_some(),
            self.upper_body_load.is_some(),
        ];
        match sources.iter().filter(|&&s| s).count() {
            0 => {
                if self.upper_body_at.is_some()
                    || self.upper_body_trajectory.is_some()
                    || self.upper_body_segment.is_some()
                    || self.upper_body_moment.is_some()
                {
                    return Err(UsageError(
                        "--upper-body-at/-trajectory/-segment/-moment need --upper-body-mass, --upper-body-force or --upper-body-load".into(),
                    )
                    .into());
                }
                return Ok(None);
            }
            1 => {}
            _ => {
                return Err(UsageError(
                    "give one of --upper-body-mass, --upper-body-force, --upper-body-load".into(),
                )
                .into());
            }
        }
        if self.upper_body_moment.is_some() && self.upper_body_force.is_none() {
            return Err(
                UsageError("--upper-body-moment goes with --upper-body-force".into()).into()
            );
        }
        if self.upper_body_at.is_some() && self.upper_body_trajectory.is_some() {
            return Err(UsageError(
                "give the point once: --upper-body-at FRAME or --upper-body-trajectory FILE".into(),
            )
            .into());
        }
        if let Some(m) = self.upper_body_mass
            && !(m.is_finite() && m >= 0.0)
        {
            return Err(UsageError(format!("--upper-body-mass {m}: give a mass >= 0 kg")).into());
        }
        let n = times.len();
        // the force file, read first: it may carry the point
        let mut file_points: Option<Vec<Vec3>> = None;
        let force = if let Some(m) = self.upper_body_mass {
            LoadForce::CarriedMass(m)
        } else if let Some(f) = self.upper_body_force {
            LoadForce::Constant { force: f, moment: self.upper_body_moment.unwrap_or_default() }
        } else {
            let path = self.upper_body_load.as_ref().context("load file")?;
            let (force, moment, point) = read_load_file(path, times, digests)?;
            file_points = point;
            LoadForce::Series { force, moment }
        };
        // the point
        let (point, point_segment) = if let Some(name) = &self.upper_body_at {
            let id = model.frame_id(name).with_context(|| {
                format!(
                    "--upper-body-at {name}: the model {} has no frame or marker {name} (frames: {})",
                    model.name(),
                    model.frames().iter().map(|f| f.name.as_str()).collect::<Vec<_>>().join(", ")
                )
            })?;
            (LoadPoint::Frame(id), Some(model.frames()[id.0].segment))
        } else if let Some(path) = &self.upper_body_trajectory {
            let marker = self.upper_body_marker.as_deref().ok_or_else(|| {
                UsageError("--upper-body-trajectory needs --upper-body-marker NAME".into())
            })?;
            let position = read_marker(path, marker, times, digests)?;
            let h = if n > 1 { (times[n - 1] - times[0]) / (n - 1) as f64 } else { 1.0 };
            let mut filtered = position.clone();
            if let Some(fc) = lowpass_hz {
                let mut f = ZeroLag::lowpass(4, fc, 1.0 / h)
                    .map_err(|e| UsageError(format!("low-pass {fc} Hz: {e}")))?;
                let mut x = vec![0.0; n];
                for c in 0..3 {
                    for (xi, p) in x.iter_mut().zip(&position) {
                        *xi = p[c];
                    }
                    f.filter_in_place(&mut x)
                        .with_context(|| format!("filtering marker {marker}"))?;
                    for (p, xi) in filtered.iter_mut().zip(&x) {
                        p[c] = *xi;
                    }
                }
            }
            let acceleration = point_accelerations(&filtered, h);
            (LoadPoint::Trajectory { position: filtered, acceleration }, None)
        } else if let Some(p) = file_points {
            let acceleration = vec![Vec3::zeros(); p.len()];
            if self.upper_body_mass.is_some() {
                bail!(
                    "--upper-body-mass needs the point's motion: --upper-body-at or --upper-body-trajectory"
                );
            }
            (LoadPoint::Trajectory { position: p, acceleration }, None)
        } else {
            return Err(UsageError(
                "where does the load act? give --upper-body-at FRAME, --upper-body-trajectory FILE --upper-body-marker NAME, or px,py,pz columns in --upper-body-load".into(),
            )
            .into());
        };
        let segment = match (&self.upper_body_segment, point_segment) {
            (Some(name), _) => model.segment_id(name).with_context(|| {
                format!(
                    "--upper-body-segment {name}: the model {} has no segment {name} (segments: {})",
                    model.name(),
                    model.segments().iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ")
                )
            })?,
            (None, Some(s)) => s,
            (None, None) => {
                return Err(UsageError(
                    "--upper-body-segment SEGMENT: which segment does the load act on?".into(),
                )
                .into());
            }
        };
        let load = BodyLoad { segment, point, force };
        load.check(n).context("upper-body load")?;
        Ok(Some(load))
    }
}

/// Linear interpolation of `(t, x)` at `at`; `None` outside `t`'s span.
fn interpolate(t: &[f64], x: &[f64], at: f64) -> Option<f64> {
    let n = t.len();
    if n == 0 || at < t[0] - 1e-9 || at > t[n - 1] + 1e-9 {
        return None;
    }
    let k = t.partition_point(|&v| v < at);
    if k == 0 {
        return Some(x[0]);
    }
    if k >= n {
        return Some(x[n - 1]);
    }
    let (t0, t1) = (t[k - 1], t[k]);
    let w = if t1 > t0 { (at - t0) / (t1 - t0) } else { 0.0 };
    Some(x[k - 1] + w * (x[k] - x[k - 1]))
}

type LoadSeries = (Vec<Vec3>, Vec<Vec3>, Option<Vec<Vec3>>);

fn read_load_file(
    path: &Path,
    times: &[f64],
    digests: &mut Vec<(String, String)>,
) -> anyhow::Result<LoadSeries> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    digests.push((path.display().to_string(), exodyn_report::provenance::sha256_hex(&bytes)));
    let text = exodyn_mocap::io::text_from_bytes(bytes);
    let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let table = if is_csv {
        exodyn_mocap::csv::parse_csv(&text, path)?
    } else {
        exodyn_mocap::sto::parse_sto(&text, path)?
    };
    let col = |name: &str, required: bool| -> anyhow::Result<Option<Vec<f64>>> {
        match table.column_by_name(name) {
            Some(c) => {
                if let Some(k) = c.iter().position(|x| !x.is_finite()) {
                    bail!(
                        "{}: column {name}, row {} (time {} s): not a finite number (hint: fill or remove the gap)",
                        path.display(),
                        k + 1,
                        table.time[k]
                    );
                }
                Ok(Some(c))
            }
            None if required => bail!(
                "{}: no column {name} (hint: the load file needs fx, fy, fz [N]; optional mx, my, mz [N m], px, py, pz [m])",
                path.display()
            ),
            None => Ok(None),
        }
    };
    let (fx, fy, fz) = (col("fx", true)?, col("fy", true)?, col("fz", true)?);
    let (mx, my, mz) = (col("mx", false)?, col("my", false)?, col("mz", false)?);
    let (px, py, pz) = (col("px", false)?, col("py", false)?, col("pz", false)?);
    let at = |c: &Option<Vec<f64>>, t: f64| -> anyhow::Result<f64> {
        match c {
            None => Ok(0.0),
            Some(x) => interpolate(&table.time, x, t).with_context(|| {
                format!(
                    "{}: time {t} s of the trial is outside the file ({} s to {} s)",
                    path.display(),
                    table.time.first().copied().unwrap_or(f64::NAN),
                    table.time.last().copied().unwrap_or(f64::NAN)
                )
            }),
        }
    };
    let mut force = Vec::with_capacity(times.len());
    let mut moment = Vec::with_capacity(times.len());
    let has_point = px.is_some() || py.is_some() || pz.is_some();
    let mut point = Vec::with_capacity(if has_point { times.len() } else { 0 });
    for &t in times {
        force.push(Vec3::new(at(&fx, t)?, at(&fy, t)?, at(&fz, t)?));
        moment.push(Vec3::new(at(&mx, t)?, at(&my, t)?, at(&mz, t)?));
        if has_point {
            point.push(Vec3::new(at(&px, t)?, at(&py, t)?, at(&pz, t)?));
        }
    }
    Ok((force, moment, has_point.then_some(point)))
}

fn read_marker(
    path: &Path,
    marker: &str,
    times: &[f64],
    digests: &mut Vec<(String, String)>,
) -> anyhow::Result<Vec<Vec3>> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    digests.push((path.display().to_string(), exodyn_report::provenance::sha256_hex(&bytes)));
    let trial = exodyn_mocap::read_trial(path)?;
    let m = trial.markers.index_of(marker).with_context(|| {
        format!(
            "{}: no marker {marker} (markers: {})",
            path.display(),
            trial.markers.labels.join(", ")
        )
    })?;
    let scale = trial.point_units.to_metres();
    let nf = trial.markers.n_frames;
    let tm: Vec<f64> =
        (0..nf).map(|f| (trial.first_frame.saturating_sub(1) + f) as f64 / trial.rate_hz).collect();
    let mut out = Vec::with_capacity(times.len());
    let comp: Vec<Vec<f64>> =
        (0..3).map(|c| (0..nf).map(|f| trial.markers.get(f, m)[c] * scale).collect()).collect();
    for (c, x) in comp.iter().enumerate() {
        if let Some(f) = x.iter().position(|v| !v.is_finite()) {
            bail!(
                "{}: marker {marker} has a gap at frame {} (axis {c}) (hint: fill the gap first)",
                path.display(),
                f + trial.first_frame
            );
        }
    }
    for &t in times {
        let p: Option<Vec<f64>> = comp.iter().map(|x| interpolate(&tm, x, t)).collect();
        let p = p.with_context(|| {
            format!("{}: time {t} s is outside the marker trajectory", path.display())
        })?;
        out.push(Vec3::new(p[0], p[1], p[2]));
    }
    Ok(out)
}
