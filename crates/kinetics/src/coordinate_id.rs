//! Inverse dynamics on a table of generalized coordinates (an OpenSim IK `.mot`), as OpenSim's
//! Inverse Dynamics Tool does it: q(t) → filter → q, q̇, q̈ → external loads at their points →
//! RNEA per frame → one generalized force per coordinate (docs/theory/opensim-id.md).
//!
//! Two derivative modes:
//! - [`DerivativeMode::Exodyn`] (default, CONVENTIONS.md): 4th-order zero-lag Butterworth at the
//!   cut-off (cut-off corrected for the double pass) on q, central differences for q̇ and q̈;
//!   the external loads are filtered at the same cut-off (as wrenches about the ground origin
//!   when given in ground, so a jumping centre of pressure is never filtered).
//! - [`DerivativeMode::OpenSimCompat`]: what `InverseDynamicsTool::run` does: pad by n/2
//!   samples of odd reflection, resample linearly at the smallest time step if the steps are not
//!   uniform (`Storage::lowpassIIR`), 3rd-order IIR Butterworth forward and backward
//!   ([`exodyn_signal::opensim_iir`]), degrees → radians for rotational coordinates, then
//!   interpolating degree-5 GCV splines ([`GcvSpline`], m = 3) give q, q̇, q̈ at the padded
//!   storage's time stamps; the loads are interpolated by degree-3 GCV splines of the raw data
//!   (`ExternalForce`), unfiltered.

use crate::external_loads::BoundForce;
use exodyn_dynamics::{DynamicsError, Workspace, fk_positions, rnea, segment_pose};
use exodyn_mocap::Table;
use exodyn_model::osim::{MotionType, OsimModel};
use exodyn_model::{Model, Pose, SegmentId};
use exodyn_signal::{GcvBasis, GcvSpline, SignalError, ZeroLag, opensim_lowpass_iir};
use exodyn_spatial::{Force, Vec3};

/// How q̇ and q̈ are obtained (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DerivativeMode {
    /// exodyn's default: zero-lag 4th-order Butterworth, central differences.
    #[default]
    Exodyn,
    /// OpenSim's ID tool: padding, 3rd-order IIR, degree-5 GCV splines.
    OpenSimCompat,
}

/// Settings of [`coordinate_inverse_dynamics`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoordinateIdSettings {
    /// Low-pass cut-off for the coordinates (and, in the default mode, the loads) [Hz];
    /// `None`: no filtering.
    pub lowpass_hz: Option<f64>,
    /// First time to report [s] (default: the first sample of the coordinates).
    pub start: Option<f64>,
    /// Last time to report [s] (default: the last sample).
    pub end: Option<f64>,
    /// Derivative mode.
    pub mode: DerivativeMode,
    /// Default mode only: low-pass cut-off for the external loads [Hz]. `None`: the same as
    /// `lowpass_hz` (CONVENTIONS.md: plates filtered like the kinematics); `Some(f64::INFINITY)`
    /// or any non-finite value: unfiltered. (OpenSim's tool never filters the loads.)
    pub loads_lowpass_hz: Option<f64>,
}

/// External loads bound to their data table.
#[derive(Debug, Clone)]
pub struct LoadData<'a> {
    /// The forces and their columns in `table`.
    pub forces: &'a [BoundForce],
    /// The data (forces [N], points [m], torques [N m]).
    pub table: &'a Table,
}

/// Generalized forces per frame, in OpenSim's coordinate order.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateIdResult {
    /// Frame times [s].
    pub time: Vec<f64>,
    /// Column labels: `<coordinate>_moment` [N m] (rotational) or `<coordinate>_force` [N].
    pub labels: Vec<String>,
    /// Row-major values, `time.len() × labels.len()`.
    pub values: Vec<f64>,
    /// Coordinates not in the coordinates table (held at their default value).
    pub missing: Vec<String>,
}

impl CoordinateIdResult {
    /// The column of a label.
    pub fn column(&self, label: &str) -> Option<Vec<f64>> {
        let j = self.labels.iter().position(|l| l == label)?;
        let w = self.labels.len();
        Some(self.values.chunks(w).map(|r| r[j]).collect())
    }
}

/// Why the inverse dynamics could not be run.
#[derive(Debug, thiserror::Error)]
pub enum CoordinateIdError {
    /// Too few frames in the coordinates table.
    #[error("the coordinates table has {found} rows, at least {needed} needed")]
    TooFewFrames {
        /// Rows found.
        found: usize,
        /// Rows needed.
        needed: usize,
    },
    /// The sampling of the coordinates is not (nearly) uniform, as the default mode needs.
    #[error(
        "the coordinates are not uniformly sampled (steps {min} to {max} s) (hint: resample them, or use --opensim-compat)"
    )]
    NonUniform {
        /// Smallest step [s].
        min: f64,
        /// Largest step [s].
        max: f64,
    },
    /// No frame between start and end.
    #[error(
        "no frame between {start} s and {end} s (hint: check --start/--end against the file's times)"
    )]
    NoFrames {
        /// Start [s].
        start: f64,
        /// End [s].
        end: f64,
    },
    /// An external force acts on, or is expressed in, a body the model does not have.
    #[error(
        "external force `{force}`: body `{body}` is not in the model (hint: check applied_to_body / *_expressed_in_body)"
    )]
    UnknownBody {
        /// The force.
        force: String,
        /// The body.
        body: String,
    },
    /// A coordinate of the OpenSim model is not a DOF of the compiled model.
    #[error("coordinate `{0}` is not a DOF of the compiled model")]
    UnknownCoordinate(String),
    /// The system refused a thread for the loads' splines (message of the OS error).
    #[error("cannot start a thread for the external loads' splines: {0}")]
    Thread(String),
    /// A signal-processing step failed.
    #[error("{what}: {source}")]
    Signal {
        /// Which column or step.
        what: String,
        /// The error.
        source: SignalError,
    },
    /// The dynamics failed.
    #[error("frame at t = {time} s: {source}")]
    Dynamics {
        /// Frame time [s].
        time: f64,
        /// The error.
        source: DynamicsError,
    },
}

fn sig(what: impl Into<String>) -> impl FnOnce(SignalError) -> CoordinateIdError {
    let what = what.into();
    move |source| CoordinateIdError::Signal { what, source }
}

/// The coordinate a table column holds: its label, or `<name>` of an OpenSim 4 state path
/// `/jointset/<joint>/<name>/value`.
fn column_coordinate(label: &str) -> &str {
    let l = label.trim();
    match l.strip_suffix("/value") {
        Some(p) => p.rsplit('/').next().unwrap_or(p),
        None => l,
    }
}

/// Where one OpenSim coordinate is in a coordinates table and in the compiled model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoordinateColumn {
    /// The coordinate's DOF index in the compiled model (= its index in `q`: every joint the
    /// `.osim` reader makes has scalar coordinates).
    pub dof: usize,
    /// Its column in the table (the label, or an OpenSim 4 state path
    /// `/jointset/<joint>/<name>/value`); `None`: not in the table.
    pub column: Option<usize>,
    /// Factor from the table's unit to the model's (π/180 for a rotational coordinate of a
    /// table with `inDegrees=yes`, else 1).
    pub to_model: f64,
}

/// The table column and unit factor of every coordinate of `osim`, in OpenSim's coordinate
/// order; `model` must be `osim.spec.compile()`.
pub fn coordinate_columns(
    osim: &OsimModel,
    model: &Model,
    table: &Table,
) -> Result<Vec<CoordinateColumn>, CoordinateIdError> {
    osim.coordinates
        .iter()
        .map(|c| {
            let dof = model
                .dof_id(&c.name)
                .ok_or_else(|| CoordinateIdError::UnknownCoordinate(c.name.clone()))?;
            let column = table.columns.iter().position(|l| column_coordinate(l) == c.name);
            let to_model = if table.in_degrees && c.motion == MotionType::Rotational {
                std::f64::consts::PI / 180.0
            } else {
                1.0
            };
            Ok(CoordinateColumn { dof: dof.index(), column, to_model })
        })
        .collect()
}

/// Where a body is in the compiled model: its segment and the body frame in that segment.
fn body_frame(
    model: &Model,
    force: &str,
    body: &str,
) -> Result<Option<(SegmentId, Pose)>, CoordinateIdError> {
    if body == "ground" {
        return Ok(None);
    }
    model.segment_frame(body).map(Some).ok_or_else(|| CoordinateIdError::UnknownBody {
        force: force.to_string(),
        body: body.to_string(),
    })
}

/// A time series of one quantity at the frames, evaluated by the chosen method.
enum Series {
    /// Interpolating GCV spline (OpenSim).
    Spline(GcvSpline),
    /// Samples on a grid (default mode), linearly interpolated.
    Grid { t0: f64, dt: f64, y: Vec<f64> },
    /// A constant.
    Constant(f64),
}

impl Series {
    fn at(&self, t: f64) -> f64 {
        match self {
            Series::Spline(s) => s.derivative(0, t),
            Series::Constant(c) => *c,
            Series::Grid { t0, dt, y } => {
                let n = y.len();
                let u = ((t - t0) / dt).clamp(0.0, (n - 1) as f64);
                let k = (u.floor() as usize).min(n.saturating_sub(2));
                let w = u - k as f64;
                match (y.get(k), y.get(k + 1)) {
                    (Some(a), Some(b)) => a + w * (b - a),
                    (Some(a), None) => *a,
                    _ => 0.0,
                }
            }
        }
    }
}

/// One external force ready for evaluation at any time.
struct Load {
    applied: Option<(SegmentId, Pose)>,
    force_frame: Option<(SegmentId, Pose)>,
    point_frame: Option<(SegmentId, Pose)>,
    /// Force [N] (or, `wrench_in_ground`, its ground components).
    force: Option<[Series; 3]>,
    point: Option<[Series; 3]>,
    torque: Option<[Series; 3]>,
    /// Default mode with force and point in ground: `torque` holds the moment about the ground
    /// origin of the whole load, `point` is unused.
    wrench_in_ground: bool,
}

/// Runs inverse dynamics on every frame of `coordinates` between `settings.start` and
/// `settings.end`. `model` must be `osim.spec.compile()` (possibly with another gravity).
pub fn coordinate_inverse_dynamics(
    osim: &OsimModel,
    model: &Model,
    coordinates: &Table,
    loads: Option<LoadData>,
    settings: &CoordinateIdSettings,
) -> Result<CoordinateIdResult, CoordinateIdError> {
    run_frames(osim, model, coordinates, loads, settings, None)
}

/// [`coordinate_inverse_dynamics`] and, at the same frames with the same q, q̇, q̈ and loads,
/// the joint reactions of every joint in `frame` axes
/// ([`crate::joint_reactions::ReactionTable`]).
pub fn coordinate_inverse_dynamics_with_reactions(
    osim: &OsimModel,
    model: &Model,
    coordinates: &Table,
    loads: Option<LoadData>,
    settings: &CoordinateIdSettings,
    frame: crate::joint_reactions::ReactionFrame,
) -> Result<(CoordinateIdResult, crate::joint_reactions::ReactionTable), CoordinateIdError> {
    let mut table = crate::joint_reactions::ReactionTable::new(model, frame);
    let r = run_frames(osim, model, coordinates, loads, settings, Some(&mut table))?;
    Ok((r, table))
}

fn run_frames(
    osim: &OsimModel,
    model: &Model,
    coordinates: &Table,
    loads: Option<LoadData>,
    settings: &CoordinateIdSettings,
    mut reactions: Option<&mut crate::joint_reactions::ReactionTable>,
) -> Result<CoordinateIdResult, CoordinateIdError> {
    let n = coordinates.n_rows();
    if n < 6 {
        return Err(CoordinateIdError::TooFewFrames { found: n, needed: 6 });
    }
    let width = coordinates.n_columns();
    let raw_col = |j: usize| -> Vec<f64> {
        coordinates.data.iter().skip(j).step_by(width.max(1)).copied().collect()
    };
    // each OpenSim coordinate: its DOF, its column (if any), its degree→radian factor
    let mapped = coordinate_columns(osim, model, coordinates)?;
    let dofs: Vec<usize> = mapped.iter().map(|m| m.dof).collect();
    let missing: Vec<String> = osim
        .coordinates
        .iter()
        .zip(&mapped)
        .filter(|(_, m)| m.column.is_none())
        .map(|(c, _)| c.name.clone())
        .collect();
    let columns: Vec<Option<Vec<f64>>> = mapped.iter().map(|m| m.column.map(raw_col)).collect();
    let to_rad = |c: &exodyn_model::osim::OsimCoordinate| {
        if coordinates.in_degrees && c.motion == MotionType::Rotational {
            std::f64::consts::PI / 180.0
        } else {
            1.0
        }
    };
    let times = &coordinates.time;
    let (first, last) = (times[0], times[n - 1]); // ok: n >= 6
    let start = settings.start.unwrap_or(first).max(first);
    let end = settings.end.unwrap_or(last).min(last);

    // q, q̇, q̈ per coordinate at the frames
    let nc = osim.coordinates.len();
    // The coordinates' splines and the loads' are independent: prepared on two threads.
    let (kinematics, prepared) = std::thread::scope(|scope| {
        let loads_job = std::thread::Builder::new().name("load-splines".into()).spawn_scoped(
            scope,
            || -> Result<Vec<Load>, CoordinateIdError> {
                let mut prepared = Vec::new();
                if let Some(l) = &loads {
                    // OpenSim fits a cubic GCV spline per column; the spline system depends on the
                    // time stamps only, which all forces of one table share: factorised once.
                    let t = &l.table.time;
                    let basis = match settings.mode {
                        DerivativeMode::OpenSimCompat if t.len() >= 4 => {
                            Some(GcvBasis::new(2, t).map_err(sig("external loads time stamps"))?)
                        }
                        _ => None,
                    };
                    for f in l.forces {
                        prepared.push(prepare_load(model, f, l.table, settings, basis.as_ref())?);
                    }
                }
                Ok(prepared)
            },
        );
        let kinematics = match settings.mode {
            DerivativeMode::OpenSimCompat => {
                opensim_kinematics(osim, times, &columns, &to_rad, settings.lowpass_hz, start, end)
            }
            DerivativeMode::Exodyn => {
                exodyn_kinematics(osim, times, &columns, &to_rad, settings.lowpass_hz, start, end)
            }
        };
        // A panic there is a bug, not bad input: passed on as it would be without the thread.
        let prepared = match loads_job {
            Ok(job) => job.join().unwrap_or_else(|e| std::panic::resume_unwind(e)),
            Err(e) => Err(CoordinateIdError::Thread(e.to_string())),
        };
        (kinematics, prepared)
    });
    let (frame_times, q, qd, qdd) = kinematics?;
    let prepared = prepared?;
    let nf = frame_times.len();
    if nf == 0 {
        return Err(CoordinateIdError::NoFrames { start, end });
    }

    let needs_fk = prepared.iter().any(|l| l.force_frame.is_some() || l.point_frame.is_some());

    // per frame: RNEA with the loads as world wrenches on their segments
    let mut ws = Workspace::new(model);
    let mut qv = model.neutral_q();
    let mut vv = vec![0.0; model.nv()];
    let mut av = vec![0.0; model.nv()];
    let mut f_ext = vec![Force::zero(); model.n_segments()];
    let mut values = vec![0.0; nf * nc];
    for (fi, &t) in frame_times.iter().enumerate() {
        for (k, &d) in dofs.iter().enumerate() {
            // nq = nv for every joint the .osim reader makes
            qv[d] = q[fi * nc + k];
            vv[d] = qd[fi * nc + k];
            av[d] = qdd[fi * nc + k];
        }
        f_ext.iter_mut().for_each(|f| *f = Force::zero());
        if needs_fk {
            fk_positions(model, &mut ws, &qv)
                .map_err(|source| CoordinateIdError::Dynamics { time: t, source })?;
        }
        for l in &prepared {
            let (seg, wrench) = load_wrench(l, &ws, t)
                .map_err(|source| CoordinateIdError::Dynamics { time: t, source })?;
            if let Some(s) = seg
                && let Some(slot) = f_ext.get_mut(s.index())
            {
                *slot += wrench;
            }
        }
        let tau = rnea(model, &mut ws, &qv, &vv, &av, Some(&f_ext))
            .map_err(|source| CoordinateIdError::Dynamics { time: t, source })?;
        for (k, &d) in dofs.iter().enumerate() {
            values[fi * nc + k] = tau[d];
        }
        if let Some(table) = reactions.as_deref_mut() {
            let f = exodyn_dynamics::joint_reactions(
                model,
                &mut ws,
                &qv,
                &vv,
                &av,
                Some(&f_ext),
                table.frame,
            )
            .map_err(|source| CoordinateIdError::Dynamics { time: t, source })?;
            table.push(t, f);
        }
    }
    let labels = osim
        .coordinates
        .iter()
        .map(|c| {
            format!(
                "{}_{}",
                c.name,
                if c.motion == MotionType::Rotational { "moment" } else { "force" }
            )
        })
        .collect();
    Ok(CoordinateIdResult { time: frame_times, labels, values, missing })
}

type Kinematics = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// OpenSim's `Storage::findIndex`: the last index whose time is <= t (0 if none).
fn find_index(times: &[f64], t: f64) -> usize {
    times.iter().position(|&ti| t < ti).unwrap_or(times.len()).saturating_sub(1)
}

/// OpenSim ID tool: pad, (resample), IIR, radians, quintic GCV splines.
fn opensim_kinematics(
    osim: &OsimModel,
    times: &[f64],
    columns: &[Option<Vec<f64>>],
    to_rad: &dyn Fn(&exodyn_model::osim::OsimCoordinate) -> f64,
    lowpass_hz: Option<f64>,
    start: f64,
    end: f64,
) -> Result<Kinematics, CoordinateIdError> {
    let n = times.len();
    let mut grid: Vec<f64> = times.to_vec();
    let mut data: Vec<Option<Vec<f64>>> = columns.to_vec();
    if let Some(fc) = lowpass_hz {
        // Storage::pad(n/2): odd reflection of time and data
        let p = n / 2;
        let pad = |x: &[f64]| -> Vec<f64> {
            let (a, b) = (x[0], x[n - 1]); // ok: n >= 6
            let mut out = Vec::with_capacity(n + 2 * p);
            out.extend(x[1..=p].iter().rev().map(|v| 2.0 * a - v));
            out.extend_from_slice(x);
            out.extend(x[n - 1 - p..n - 1].iter().rev().map(|v| 2.0 * b - v));
            out
        };
        grid = pad(times);
        for d in data.iter_mut().flatten() {
            *d = pad(d);
        }
        // Storage::lowpassIIR: resample linearly at the smallest step if steps are not uniform
        let m = grid.len();
        let dtmin = grid.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
        let avg = (grid[m - 1] - grid[0]) / (m - 1) as f64;
        if avg - dtmin > f64::EPSILON * avg {
            let count = exodyn_signal::resample_count(
                "coordinates (uneven times)",
                grid[m - 1] - grid[0],
                dtmin,
                m,
                1e-9,
            )
            .map_err(sig("coordinate time stamps"))?;
            let new_grid: Vec<f64> = (0..count).map(|i| grid[0] + i as f64 * dtmin).collect();
            for d in data.iter_mut().flatten() {
                *d = new_grid.iter().map(|&t| linear_at(&grid, d, t)).collect();
            }
            grid = new_grid;
        }
        let mut out = vec![0.0; grid.len()];
        let mut scratch = Vec::new();
        for (c, d) in osim.coordinates.iter().zip(data.iter_mut()) {
            if let Some(d) = d {
                opensim_lowpass_iir(d, dtmin, fc, &mut out, &mut scratch)
                    .map_err(sig(format!("coordinate `{}`", c.name)))?;
                d.copy_from_slice(&out);
            }
        }
    }
    // one factorisation of the spline system serves every coordinate (same time stamps)
    let basis = GcvBasis::new(3, &grid).map_err(sig("coordinate time stamps"))?;
    let splines: Vec<Series> = osim
        .coordinates
        .iter()
        .zip(&data)
        .map(|(c, d)| match d {
            Some(d) => {
                let r = to_rad(c);
                let y: Vec<f64> = d.iter().map(|v| v * r).collect();
                basis.fit(&y).map(Series::Spline).map_err(sig(format!("coordinate `{}`", c.name)))
            }
            None => Ok(Series::Constant(c.default_value)),
        })
        .collect::<Result<_, _>>()?;
    let i0 = find_index(&grid, start);
    let i1 = find_index(&grid, end);
    let frame_times: Vec<f64> = grid.get(i0..=i1).map(<[f64]>::to_vec).unwrap_or_default();
    let nc = splines.len();
    let mut q = vec![0.0; frame_times.len() * nc];
    let mut qd = q.clone();
    let mut qdd = q.clone();
    for (fi, &t) in frame_times.iter().enumerate() {
        // all coordinates share the knots: one set of weights per derivative and frame
        let w = [basis.weights(0, t), basis.weights(1, t), basis.weights(2, t)];
        for (k, s) in splines.iter().enumerate() {
            let (a, b, c) = match s {
                Series::Spline(s) => (s.apply(&w[0]), s.apply(&w[1]), s.apply(&w[2])),
                other => (other.at(t), 0.0, 0.0),
            };
            q[fi * nc + k] = a;
            qd[fi * nc + k] = b;
            qdd[fi * nc + k] = c;
        }
    }
    Ok((frame_times, q, qd, qdd))
}

/// Linear interpolation of `(x, y)` at `t` (held constant outside).
fn linear_at(x: &[f64], y: &[f64], t: f64) -> f64 {
    let n = x.len();
    if t <= x[0] {
        return y[0];
    }
    if t >= x[n - 1] {
        return y[n - 1];
    }
    let k = x.partition_point(|&v| v <= t).saturating_sub(1).min(n - 2);
    let w = (t - x[k]) / (x[k + 1] - x[k]);
    y[k] + w * (y[k + 1] - y[k])
}

/// exodyn default: zero-lag Butterworth (4th order) and central differences on the samples.
fn exodyn_kinematics(
    osim: &OsimModel,
    times: &[f64],
    columns: &[Option<Vec<f64>>],
    to_rad: &dyn Fn(&exodyn_model::osim::OsimCoordinate) -> f64,
    lowpass_hz: Option<f64>,
    start: f64,
    end: f64,
) -> Result<Kinematics, CoordinateIdError> {
    let n = times.len();
    let dt = (times[n - 1] - times[0]) / (n - 1) as f64;
    let (lo, hi) = times
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold((f64::INFINITY, 0.0f64), |(a, b), d| (a.min(d), b.max(d)));
    if lo.is_nan() || lo <= 0.0 || hi - lo > 0.01 * dt {
        return Err(CoordinateIdError::NonUniform { min: lo, max: hi });
    }
    let mut filter = match lowpass_hz {
        Some(fc) => Some(ZeroLag::lowpass(4, fc, 1.0 / dt).map_err(sig("coordinate filter"))?),
        None => None,
    };
    let sel: Vec<usize> =
        (0..n).filter(|&i| times[i] >= start - 1e-9 && times[i] <= end + 1e-9).collect();
    let nc = osim.coordinates.len();
    let mut q = vec![0.0; sel.len() * nc];
    let mut qd = q.clone();
    let mut qdd = q.clone();
    let mut filt = vec![0.0; n];
    let mut d1 = vec![0.0; n];
    let mut d2 = vec![0.0; n];
    for (k, (c, d)) in osim.coordinates.iter().zip(columns).enumerate() {
        match d {
            Some(d) => {
                let r = to_rad(c);
                let y: Vec<f64> = d.iter().map(|v| v * r).collect();
                match filter.as_mut() {
                    Some(f) => {
                        f.filter(&y, &mut filt).map_err(sig(format!("coordinate `{}`", c.name)))?
                    }
                    None => filt.copy_from_slice(&y),
                }
                exodyn_signal::central_difference(&filt, dt, &mut d1)
                    .map_err(sig(format!("coordinate `{}`", c.name)))?;
                exodyn_signal::second_difference(&filt, dt, &mut d2)
                    .map_err(sig(format!("coordinate `{}`", c.name)))?;
                for (fi, &i) in sel.iter().enumerate() {
                    q[fi * nc + k] = filt[i];
                    qd[fi * nc + k] = d1[i];
                    qdd[fi * nc + k] = d2[i];
                }
            }
            None => {
                for fi in 0..sel.len() {
                    q[fi * nc + k] = c.default_value;
                }
            }
        }
    }
    Ok((sel.iter().map(|&i| times[i]).collect(), q, qd, qdd))
}

/// Builds the time series of one external force for the chosen mode.
fn prepare_load(
    model: &Model,
    f: &BoundForce,
    table: &Table,
    settings: &CoordinateIdSettings,
    basis: Option<&GcvBasis>,
) -> Result<Load, CoordinateIdError> {
    let name = &f.spec.name;
    let applied = body_frame(model, name, &f.spec.applied_to_body)?;
    let force_frame = body_frame(model, name, &f.spec.force_expressed_in_body)?;
    let point_frame = body_frame(model, name, &f.spec.point_expressed_in_body)?;
    let w = table.n_columns().max(1);
    let col = |j: usize| -> Vec<f64> { table.data.iter().skip(j).step_by(w).copied().collect() };
    let t = &table.time;
    let what = |part: &str| format!("external force `{name}` {part}");
    let mut load = Load {
        applied,
        force_frame,
        point_frame,
        force: None,
        point: None,
        torque: None,
        wrench_in_ground: false,
    };
    match settings.mode {
        DerivativeMode::OpenSimCompat => {
            // ExternalForce: constant (1 row), piecewise linear (2–3 rows), cubic GCV spline
            // (on `basis`, the table's factorised spline system).
            let series = |cols: [usize; 3], part: &str| -> Result<[Series; 3], CoordinateIdError> {
                let mk = |j: usize| -> Result<Series, CoordinateIdError> {
                    let y = col(j);
                    match y.len() {
                        0 => Ok(Series::Constant(0.0)),
                        1 => Ok(Series::Constant(y[0])),
                        2 | 3 => Ok(Series::Grid {
                            t0: t[0],
                            dt: (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64,
                            y,
                        }),
                        _ => match basis {
                            Some(b) => b.fit(&y).map(Series::Spline).map_err(sig(what(part))),
                            None => Err(sig(what(part))(SignalError::TooShort {
                                what: "GCV spline",
                                len: y.len(),
                                min: 4,
                            })),
                        },
                    }
                };
                Ok([mk(cols[0])?, mk(cols[1])?, mk(cols[2])?])
            };
            load.force = f.force.map(|c| series(c, "force")).transpose()?;
            load.point = f.point.map(|c| series(c, "point")).transpose()?;
            load.torque = f.torque.map(|c| series(c, "torque")).transpose()?;
        }
        DerivativeMode::Exodyn => {
            let nt = t.len();
            if nt < 2 {
                return Err(CoordinateIdError::TooFewFrames { found: nt, needed: 2 });
            }
            let dt = (t[nt - 1] - t[0]) / (nt - 1) as f64;
            let cutoff =
                settings.loads_lowpass_hz.or(settings.lowpass_hz).filter(|f| f.is_finite());
            let mut filter = match cutoff {
                Some(fc) => Some(ZeroLag::lowpass(4, fc, 1.0 / dt).map_err(sig(what("filter")))?),
                None => None,
            };
            let mut grid = |y: Vec<f64>, part: &str| -> Result<Series, CoordinateIdError> {
                let y = match filter.as_mut() {
                    Some(fl) => exodyn_signal::filtfilt(fl, &y).map_err(sig(what(part)))?,
                    None => y,
                };
                Ok(Series::Grid { t0: t[0], dt, y })
            };
            let get = |c: Option<[usize; 3]>| c.map(|c| [col(c[0]), col(c[1]), col(c[2])]);
            let (fc, pc, tc) = (get(f.force), get(f.point), get(f.torque));
            if force_frame.is_none() && point_frame.is_none() && fc.is_some() {
                // whole wrench about the ground origin: m = p × f + τ (no centre of pressure filtered)
                let fc = fc.unwrap_or_default(); // ok: checked is_some
                let mut m = [vec![0.0; nt], vec![0.0; nt], vec![0.0; nt]];
                for i in 0..nt {
                    let fv = Vec3::new(fc[0][i], fc[1][i], fc[2][i]);
                    let pv =
                        pc.as_ref().map_or(Vec3::zeros(), |p| Vec3::new(p[0][i], p[1][i], p[2][i]));
                    let tv =
                        tc.as_ref().map_or(Vec3::zeros(), |p| Vec3::new(p[0][i], p[1][i], p[2][i]));
                    let mv = pv.cross(&fv) + tv;
                    for a in 0..3 {
                        m[a][i] = mv[a];
                    }
                }
                let [f0, f1, f2] = fc;
                load.force = Some([grid(f0, "force")?, grid(f1, "force")?, grid(f2, "force")?]);
                let [m0, m1, m2] = m;
                load.torque = Some([grid(m0, "moment")?, grid(m1, "moment")?, grid(m2, "moment")?]);
                load.wrench_in_ground = true;
            } else {
                let mut three = |c: Option<[Vec<f64>; 3]>,
                                 part: &str|
                 -> Result<Option<[Series; 3]>, CoordinateIdError> {
                    match c {
                        Some([a, b, cc]) => {
                            Ok(Some([grid(a, part)?, grid(b, part)?, grid(cc, part)?]))
                        }
                        None => Ok(None),
                    }
                };
                load.force = three(fc, "force")?;
                load.point = three(pc, "point")?;
                load.torque = three(tc, "torque")?;
            }
        }
    }
    Ok(load)
}

/// The world wrench (moment about the world origin) of a load at time `t`, and its segment.
fn load_wrench(
    l: &Load,
    ws: &Workspace,
    t: f64,
) -> Result<(Option<SegmentId>, Force), DynamicsError> {
    let eval = |s: &[Series; 3]| Vec3::new(s[0].at(t), s[1].at(t), s[2].at(t));
    let world = |frame: &Option<(SegmentId, Pose)>| -> Result<Pose, DynamicsError> {
        match frame {
            Some((seg, pose)) => Ok(segment_pose(ws, *seg)? * *pose),
            None => Ok(Pose::identity()),
        }
    };
    let seg = l.applied.map(|(s, _)| s);
    let mut w = Force::zero();
    let force_pose = world(&l.force_frame)?;
    if let Some(fs) = &l.force {
        let f = force_pose.rot.apply(&eval(fs));
        if l.wrench_in_ground {
            w.lin = f;
        } else {
            // default point: the applied body's origin
            let p = match &l.point {
                Some(ps) => world(&l.point_frame)?.transform_point(&eval(ps)),
                None => world(&l.applied)?.trans,
            };
            w = Force::at_point(&f, &p);
        }
    }
    if let Some(ts) = &l.torque {
        w.ang += force_pose.rot.apply(&eval(ts));
    }
    Ok((seg, w))
}
