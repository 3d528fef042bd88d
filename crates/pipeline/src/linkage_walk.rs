//! The seed 003 walking scenarios of a leg mechanism (`exodyn linkage simulate --scenario …`):
//! fixed frame, level ground, ramp, stairs, inclined plane, by floating-frame forward dynamics
//! with ground contact ([`exodyn_linkage::walker`]), optionally with an articulated mannequin
//! strapped to the legs. The run's tables are returned in memory ([`Walk::files`]): motion.csv
//! (frame, crank, drive, point M paths, angles, monitors), joints.csv (joint reactions),
//! contacts.csv, cuffs.csv (with a mannequin), summary.csv (peak and cycle statistics),
//! loadcases_<link>.csv (FE-ready load cases) and provenance.json.

// Leg loops index several per-leg buffers at once.
#![allow(clippy::needless_range_loop)]

use std::fmt::Write as _;

use anyhow::{Context, bail};
use exodyn_linkage::contact::ContactModel;
use exodyn_linkage::mechanism::{LinkId, Mechanism};
use exodyn_linkage::ode::Tolerance;
use exodyn_linkage::terrain::Terrain;
use exodyn_linkage::vec2::Vec2;
use exodyn_linkage::walker::{
    Attach, ContactPoint, Cuff, FrameBody, FrameMotion, HumanLeg, HumanSegment, LegLoads, Motor,
    Walker, WalkerSpec,
};
use exodyn_model::anthropometry::{BspTable, Subject};
use exodyn_report::Provenance;

use crate::UsageError;

/// Standard gravity [m/s²].
const G: f64 = 9.80665;

/// A walking scenario of seed 003 §5.2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scenario {
    /// The frame fixed in space, the legs swinging free.
    Fixed,
    /// Level ground.
    Level,
    /// Level ground, then a ramp of this slope [rad] from 0.3 m ahead.
    Ramp(f64),
    /// Stairs of a rise and a tread [m] from 0.3 m ahead.
    Stairs(f64, f64),
    /// An inclined plane of this slope [rad] under the whole walk.
    Incline(f64),
}

impl Scenario {
    /// Parses `fixed|level|ramp:DEG|stairs:RISE,TREAD|incline:DEG` (rise and tread in metres).
    pub fn parse(s: &str) -> Result<Scenario, UsageError> {
        let num = |v: &str, what: &str| -> Result<f64, UsageError> {
            v.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                UsageError(format!("--scenario {s}: {what} \"{v}\" is not a number"))
            })
        };
        let deg = |v: &str| -> Result<f64, UsageError> {
            let d = num(v, "slope [°]")?;
            if !(d > -45.0 && d < 45.0) {
                return Err(UsageError(format!("--scenario {s}: slope {d}° must be within ±45°")));
            }
            Ok(d.to_radians())
        };
        match s.split_once(':') {
            None if s == "fixed" => Ok(Scenario::Fixed),
            None if s == "level" => Ok(Scenario::Level),
            Some(("ramp", v)) => Ok(Scenario::Ramp(deg(v)?)),
            Some(("incline", v)) => Ok(Scenario::Incline(deg(v)?)),
            Some(("stairs", v)) => {
                let Some((r, t)) = v.split_once(',') else {
                    return Err(UsageError(format!(
                        "--scenario {s}: stairs needs RISE,TREAD in metres, e.g. stairs:0.05,0.30"
                    )));
                };
                let (r, t) = (num(r, "rise [m]")?, num(t, "tread [m]")?);
                if !(r > 0.0 && r < 0.5 && t > 0.05 && t < 5.0) {
                    return Err(UsageError(format!(
                        "--scenario {s}: rise must be within 0…0.5 m and tread 0.05…5 m"
                    )));
                }
                Ok(Scenario::Stairs(r, t))
            }
            _ => Err(UsageError(format!(
                "--scenario {s}: expected fixed, level, ramp:DEG, stairs:RISE,TREAD or incline:DEG"
            ))),
        }
    }

    /// The scenario as `--scenario` writes it (slopes in degrees).
    pub fn label(&self) -> String {
        match *self {
            Scenario::Fixed => "fixed".into(),
            Scenario::Level => "level".into(),
            Scenario::Ramp(a) => format!("ramp:{}", a.to_degrees()),
            Scenario::Stairs(r, t) => format!("stairs:{r},{t}"),
            Scenario::Incline(a) => format!("incline:{}", a.to_degrees()),
        }
    }
}

/// Options of a walking scenario (`exodyn linkage simulate --scenario`'s options).
#[derive(Clone, Debug)]
pub struct WalkSettings {
    /// fixed, level, ramp:DEG, stairs:RISE,TREAD (m) or incline:DEG (default level).
    pub scenario: Option<String>,
    /// Legs on the frame (1 or 2; the second half a crank turn out of phase).
    pub legs: usize,
    /// Crank speed of the servo law [rad/s].
    pub omega: f64,
    /// Drive: `servo` or `dc:STALL,NOLOAD` (stall torque [N m], no-load speed [rad/s]).
    pub motor: String,
    /// Frame mass [kg].
    pub frame_mass: f64,
    /// Frame motion: fixed, upright or free (default: fixed for the fixed scenario, else
    /// upright).
    pub frame: Option<String>,
    /// Friction coefficient of the feet on the ground.
    pub friction: f64,
    /// Output interval [s].
    pub out_dt: f64,
    /// Relative tolerance of the error-controlled integrator.
    pub rtol: f64,
    /// Link whose joint loads form the FE load cases.
    pub fe_link: String,
    /// Sole length [m] (0: point contact at M only).
    pub sole: f64,
    /// Mannequin: body mass [kg] and height [m].
    pub mannequin: Option<(f64, f64)>,
    /// Simulated time [s].
    pub duration: f64,
}

/// A scenario's run.
pub struct Walk {
    /// The output tables in the order written: (file name, contents).
    pub files: Vec<(String, String)>,
    /// The scenario, labelled.
    pub label: String,
    /// Legs simulated.
    pub legs: usize,
    /// Total mass [kg].
    pub total_mass_kg: f64,
    /// Wall time of the simulation [s].
    pub cpu_s: f64,
    /// Steps accepted by the integrator.
    pub accepted: usize,
    /// Steps rejected.
    pub rejected: usize,
    /// The mannequin's description (empty without one).
    pub notes: String,
    /// Frame progression (x, elevation) [m].
    pub progression_m: (f64, f64),
    /// Crank period [s].
    pub crank_period_s: f64,
    /// Per joint of leg 1: name, overall peak force [N], smallest and largest per-cycle peak [N].
    pub peaks: Vec<(String, f64, (f64, f64))>,
}

fn point(mech: &Mechanism, name: &str) -> anyhow::Result<usize> {
    mech.point_id(name).with_context(|| {
        format!(
            "{}: the walking scenarios need a point \"{name}\" (hip F, knee H, foot M)",
            mech.name
        )
    })
}

fn link(mech: &Mechanism, name: &str) -> anyhow::Result<LinkId> {
    mech.link_id(name)
        .with_context(|| format!("{}: no link \"{name}\" (links: {})", mech.name, link_names(mech)))
}

fn link_names(mech: &Mechanism) -> String {
    mech.links.iter().skip(1).map(|l| l.name.as_str()).collect::<Vec<_>>().join(", ")
}

/// The mannequin's leg segments (Dempster/Winter) and trunk (HAT) for `mass` [kg], `height` [m],
/// the thigh |FH| long; returns the human legs and the HAT mass, COM height above the hip and
/// inertia.
fn mannequin_legs(
    mech: &Mechanism,
    an_q: &[f64],
    mass: f64,
    height: f64,
) -> anyhow::Result<(HumanLeg, (f64, f64, f64), String)> {
    let (f, h, m) = (point(mech, "F")?, point(mech, "H")?, point(mech, "M")?);
    let (femur, tibia) = (link(mech, "femur")?, link(mech, "tibia")?);
    let pf = mech.point_position(an_q, f);
    let ph = mech.point_position(an_q, h);
    let subject = Subject::new(mass, height)?
        .with_length("Thigh", (ph - pf).norm())?
        .with_length("Foot", 0.152 * height)?;
    let scale = |n: &str| subject.scale(BspTable::DempsterWinter, n);
    let (th, sh, ft, hat) = (scale("Thigh")?, scale("Leg")?, scale("Foot")?, scale("HAT")?);
    let seg = |s: &exodyn_model::anthropometry::SegmentInertia| HumanSegment {
        length: s.length,
        mass: s.mass,
        com: s.com_from_proximal,
        inertia: s.inertia_com[0].unwrap_or(0.0),
    };
    let segments = [seg(&th), seg(&sh), seg(&ft)];
    let cuff = |segment: usize, along: f64, link: LinkId| Cuff {
        segment,
        along,
        link,
        stiffness: 2e4,
        damping: 200.0,
    };
    let hm = (mech.point_position(an_q, m) - ph).norm();
    let leg = HumanLeg {
        hip: pf,
        segments,
        thigh_line: (f, h),
        shank_line: (h, m),
        foot_angle: -std::f64::consts::FRAC_PI_2,
        cuffs: vec![cuff(0, 0.6 * th.length, femur), cuff(1, 0.7 * hm, tibia)],
        ankle_stiffness: 50.0,
        ankle_damping: 1.0,
    };
    let note = format!(
        "mannequin (Dempster/Winter, {mass} kg, {height} m): per leg thigh {:.2} kg ({:.3} m), \
         shank {:.2} kg ({:.3} m), foot {:.2} kg ({:.3} m); HAT {:.2} kg on the frame; cuffs \
         2e4 N/m, 200 N s/m at 60 % of the thigh and 70 % of H-M on the tibia; ankle 50 N m/rad",
        th.mass, th.length, sh.mass, sh.length, ft.mass, ft.length, hat.mass
    );
    let hat_inertia = hat.inertia_com[0].unwrap_or(0.0);
    Ok((leg, (hat.mass, hat.com_from_proximal, hat_inertia), note))
}

/// Column-wise table builder (rows pushed into pre-reserved columns).
struct Table {
    names: Vec<String>,
    cols: Vec<Vec<f64>>,
}

impl Table {
    fn new(names: Vec<String>, rows: usize) -> Table {
        let cols = names.iter().map(|_| Vec::with_capacity(rows)).collect();
        Table { names, cols }
    }
    fn push(&mut self, row: &[f64]) {
        for (c, v) in self.cols.iter_mut().zip(row) {
            c.push(*v);
        }
    }
    fn col(&self, name: &str) -> Option<&[f64]> {
        self.names.iter().position(|n| n == name).map(|i| self.cols[i].as_slice())
    }
    fn csv(&self) -> String {
        let mut s = self.names.join(",");
        s.push('\n');
        let n = self.cols.first().map(|c| c.len()).unwrap_or(0);
        for r in 0..n {
            for (i, c) in self.cols.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                let _ = write!(s, "{}", c[r]);
            }
            s.push('\n');
        }
        s
    }
}

/// Angle of link `l`'s u axis (first → second point) in its own link frame [rad].
fn link_axis(mech: &Mechanism, l: LinkId) -> (f64, Vec2) {
    let pts = &mech.links[l].points;
    match (pts.first(), pts.get(1)) {
        (Some(a), Some(b)) => ((b.1 - a.1).angle(), a.1),
        (Some(a), None) => (0.0, a.1),
        _ => (0.0, Vec2::ZERO),
    }
}

/// Runs one scenario on `mech`; `inputs` is the provenance of the mechanism's files (its
/// inputs are carried into the run's provenance).
pub fn walk(mech: &Mechanism, o: &WalkSettings, inputs: Provenance) -> anyhow::Result<Walk> {
    let r = o;
    let scenario = Scenario::parse(o.scenario.as_deref().unwrap_or("level"))?;
    if !(1..=2).contains(&o.legs) {
        return Err(UsageError("--legs must be 1 or 2".into()).into());
    }
    let pos = |v: f64| v.is_finite() && v > 0.0;
    if !(pos(o.omega.abs()) && pos(o.out_dt) && pos(o.rtol) && o.rtol < 0.1) {
        return Err(UsageError("--omega, --out-dt and --rtol must be positive".into()).into());
    }
    if !(r.duration > 0.0 && r.duration <= 600.0 && r.duration / o.out_dt <= 1e6) {
        return Err(UsageError(
            "--duration must be within 0…600 s and at most 1e6 output rows (--out-dt)".into(),
        )
        .into());
    }
    if !(o.frame_mass >= 0.0 && o.frame_mass.is_finite()) {
        return Err(UsageError("--frame-mass must be ≥ 0 [kg]".into()).into());
    }
    if !(o.sole >= 0.0 && o.sole < 0.5) {
        return Err(UsageError("--sole must be within 0…0.5 m".into()).into());
    }
    let frame_motion = match o.frame.as_deref() {
        None if scenario == Scenario::Fixed => FrameMotion::Fixed,
        None => FrameMotion::Upright,
        Some("fixed") => FrameMotion::Fixed,
        Some("upright") => FrameMotion::Upright,
        Some("free") => FrameMotion::Free,
        Some(other) => {
            return Err(
                UsageError(format!("--frame {other}: expected fixed, upright or free")).into()
            );
        }
    };
    let fe_link = link(mech, &o.fe_link)?;
    let (f, m) = (point(mech, "F")?, point(mech, "M")?);
    let an0 = {
        let mut a = exodyn_linkage::Analysis::new(mech)?;
        a.solve_position(mech.driver.phi0)?;
        a
    };
    let pf = mech.point_position(&an0.q, f);
    let pa = mech.point_position(&an0.q, mech.joints[mech.driver.joint].point);
    // frame: its mass at the middle of crank pivot and hip, inertia of a 0.5 m square plate
    let mut frame = FrameBody {
        mass: o.frame_mass,
        inertia: o.frame_mass * 0.5 * 0.5 / 6.0,
        com: (pf + pa) * 0.5,
    };
    let mut notes = String::new();
    let mut humans = Vec::new();
    if let Some((bm, h)) = r.mannequin {
        let (leg, (hat_m, hat_c, hat_j), note) = mannequin_legs(mech, &an0.q, bm, h)?;
        // HAT rides on the frame, its COM above the hip
        let c_hat = pf + Vec2::new(0.0, hat_c);
        let mt = frame.mass + hat_m;
        let com = if mt > 0.0 {
            (frame.com * frame.mass + c_hat * hat_m) * (1.0 / mt)
        } else {
            frame.com
        };
        let j = frame.inertia
            + frame.mass * (frame.com - com).norm_sq()
            + hat_j
            + hat_m * (c_hat - com).norm_sq();
        frame = FrameBody { mass: mt, inertia: j, com };
        humans = vec![leg; o.legs];
        notes = note;
    }
    let motor = if o.motor == "servo" {
        Motor::Servo { omega: o.omega, kp: 2000.0, kd: 20.0, max_torque: 1e4 }
    } else if let Some(v) = o.motor.strip_prefix("dc:") {
        let parts: Vec<f64> = v.split(',').filter_map(|x| x.trim().parse().ok()).collect();
        match parts[..] {
            [s, w] if s.is_finite() && w.is_finite() && s != 0.0 && w != 0.0 => {
                Motor::TorqueSpeed { stall_torque: s, no_load_speed: w }
            }
            _ => {
                return Err(UsageError(format!(
                    "--motor {}: dc needs STALL,NOLOAD (non-zero N m and rad/s), e.g. dc:80,4.5",
                    o.motor
                ))
                .into());
            }
        }
    } else {
        return Err(
            UsageError(format!("--motor {}: expected servo or dc:STALL,NOLOAD", o.motor)).into()
        );
    };
    let np = &mech.points[m];
    let mut contacts = Vec::new();
    let offsets: Vec<f64> = (0..o.legs).map(|k| k as f64 * std::f64::consts::PI).collect();
    if scenario != Scenario::Fixed {
        for k in 0..o.legs {
            let at = |name: String, local: Vec2| ContactPoint {
                name,
                attach: Attach::Link { leg: k, link: np.link },
                local,
            };
            if o.sole > 0.0 {
                // across H→M at the reference pose, in the tibia's frame
                let h = point(mech, "H")?;
                let pose = mech.pose(&an0.q, np.link);
                let dir = (mech.point_position(&an0.q, m) - mech.point_position(&an0.q, h))
                    .rotated(-pose.angle);
                let t = dir.perp() * (0.5 * o.sole / dir.norm().max(1e-12));
                contacts.push(at(format!("heel{}", k + 1), np.local - t));
                contacts.push(at(format!("toe{}", k + 1), np.local + t));
            } else {
                contacts.push(at(format!("M{}", k + 1), np.local));
            }
        }
    }
    let contact = ContactModel { friction: o.friction, ..ContactModel::default() };
    // which way does the machine walk? against the stance foot's motion relative to the frame:
    // the foot moves backward while low, so the frame goes the other way.
    let dir = walking_direction(mech, m, o.omega.signum())?;
    // the foot's lowest point relative to the frame origin, for placing the terrain
    let foot_low = lowest_foot(mech, m)?;
    let x_start = 0.3 * dir;
    let ground_y = 0.0;
    let terrain = match scenario {
        Scenario::Fixed | Scenario::Level => Terrain::level(ground_y),
        Scenario::Ramp(a) => Terrain::ramp(ground_y, x_start, a, dir),
        Scenario::Stairs(rise, tread) => Terrain::stairs(ground_y, x_start, rise, tread, 200, dir),
        Scenario::Incline(a) => Terrain::incline(ground_y, a * dir),
    };
    let spec = WalkerSpec {
        legs: offsets,
        frame,
        frame_motion,
        motor,
        contact,
        contacts,
        terrain,
        humans,
        gravity: mech.gravity,
        max_pitch: 45f64.to_radians(),
        max_tracking_error: 0.5,
    };
    let mut w = Walker::new(mech, spec, mech.driver.phi0)?;
    let weight = w.total_mass() * G;
    let y0 = if frame_motion == FrameMotion::Fixed { -foot_low + 0.15 } else { 0.0 };
    let mut y = w.initial_state(0.0, y0, weight / o.legs as f64);
    let n = w.n_dof();
    if let Motor::Servo { omega, .. } = motor {
        y[n + 3] = omega; // start on the law's speed (no step in the servo's demand)
    }
    let tol = Tolerance { rtol: o.rtol, atol: o.rtol * 1e-2, max_step: 0.005, min_step: 1e-11 };
    let rows = (r.duration / o.out_dt).round() as usize + 1;
    // column layout
    let legs = o.legs;
    let mut mnames: Vec<String> = [
        "time",
        "frame_x",
        "frame_y",
        "frame_pitch",
        "frame_vx",
        "frame_vy",
        "frame_speed",
        "crank_angle",
        "crank_rate",
        "motor_torque",
        "motor_power",
        "energy",
        "work",
        "energy_residual",
        "closure_residual",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for k in 1..=legs {
        for c in ["M_x", "M_y", "M_rel_x", "M_rel_y"] {
            mnames.push(format!("{c}{k}"));
        }
        for a in &mech.angles {
            mnames.push(format!("{}{k}", a.name));
        }
        mnames.push(format!("drive_torque{k}"));
    }
    let mut jnames = vec!["time".to_string()];
    for k in 1..=legs {
        for jt in &mech.joints {
            let j = format!("{}{k}", jt.name);
            jnames.push(format!("{j}_Fx"));
            jnames.push(format!("{j}_Fy"));
            jnames.push(format!("{j}_F"));
            for l in [jt.a, jt.b] {
                if l != 0 {
                    let ln = &mech.links[l].name;
                    jnames.push(format!("{j}_on_{ln}_u"));
                    jnames.push(format!("{j}_on_{ln}_v"));
                }
            }
        }
    }
    let mut cnames = vec!["time".to_string()];
    for c in &w.spec.contacts {
        for s in ["Fn", "Ft", "Fx", "Fy"] {
            cnames.push(format!("{}_{s}", c.name));
        }
    }
    cnames.push("total_Fy".into());
    let mut unames = vec!["time".to_string()];
    for k in 1..=w.spec.humans.len() {
        for (ci, c) in w.spec.humans[k - 1].cuffs.iter().enumerate() {
            let seg = ["thigh", "shank", "foot"][c.segment.min(2)];
            let nm = format!("cuff{}_{seg}{k}", ci + 1);
            for s in ["Fx", "Fy", "F", "stretch"] {
                unames.push(format!("{nm}_{s}"));
            }
        }
    }
    let (mut mt, mut jt_t, mut ct, mut ut) = (
        Table::new(mnames, rows),
        Table::new(jnames, rows),
        Table::new(cnames, rows),
        Table::new(unames, rows),
    );
    let mut loads = vec![LegLoads::default(); legs];
    let mut mrow = vec![0.0; mt.names.len()];
    let mut jrow = vec![0.0; jt_t.names.len()];
    let mut crow = vec![0.0; ct.names.len()];
    let mut urow = vec![0.0; ut.names.len()];
    let axes: Vec<(f64, Vec2)> = (0..mech.links.len()).map(|l| link_axis(mech, l)).collect();
    // the FE link's joints: (joint, name, position in the link frame); per sample the time,
    // crank angle and the force on the link at each, in the link frame
    let fe_joints: Vec<(usize, String, Vec2)> = mech
        .joints
        .iter()
        .enumerate()
        .filter(|(_, jt)| jt.a == fe_link || jt.b == fe_link)
        .map(|(j, jt)| {
            let s = if jt.a == fe_link { jt.s_a } else { jt.s_b };
            (j, jt.name.clone(), (s - axes[fe_link].1).rotated(-axes[fe_link].0))
        })
        .collect();
    let m_fe = fe_joints.len();
    let mut fe_times: Vec<(f64, f64)> = Vec::with_capacity(rows);
    let mut fe_flat: Vec<Vec2> = Vec::with_capacity(rows * m_fe);
    let mut fe_body: Vec<(Vec2, f64)> = Vec::with_capacity(rows);
    let com_at = (Vec2::ZERO - axes[fe_link].1).rotated(-axes[fe_link].0);
    let mut energy0 = None;
    let cpu0 = std::time::Instant::now();
    let stats = w.simulate(&mut y, r.duration, o.out_dt, &tol, |w, t, y| {
        w.leg_loads(y, &mut loads);
        let e = w.energy();
        let e0 = *energy0.get_or_insert(e);
        let work = y[2 * n];
        let th = y[2];
        let mut i = 0;
        let mut put = |row: &mut Vec<f64>, v: f64| {
            row[i] = v;
            i += 1;
        };
        for v in [
            t,
            y[0],
            y[1],
            th,
            y[n],
            y[n + 1],
            y[n].hypot(y[n + 1]),
            y[3],
            y[n + 3],
            w.motor_torque(),
            w.motor_torque() * y[n + 3],
            e,
            work,
            e - e0 - work,
            w.closure(),
        ] {
            put(&mut mrow, v);
        }
        let origin = Vec2::new(y[0], y[1]);
        for k in 0..legs {
            let an = &w.legs()[k];
            let rel = an.point_position(m);
            let wp = origin + rel.rotated(th);
            for v in [wp.x, wp.y, rel.x, rel.y] {
                put(&mut mrow, v);
            }
            for a in 0..mech.angles.len() {
                put(&mut mrow, an.angle(a));
            }
            put(&mut mrow, loads[k].drive_torque);
        }
        mt.push(&mrow);
        // joints
        let mut i = 0;
        jrow[i] = t;
        i += 1;
        for k in 0..legs {
            let an = &w.legs()[k];
            for (j, jt) in mech.joints.iter().enumerate() {
                let lam = loads[k].reactions[j];
                let world = lam.rotated(th);
                for v in [world.x, world.y, lam.norm()] {
                    jrow[i] = v;
                    i += 1;
                }
                for (l, sign) in [(jt.a, -1.0), (jt.b, 1.0)] {
                    if l == 0 {
                        continue;
                    }
                    let ang = mech.pose(&an.q, l).angle + axes[l].0;
                    let on = (lam * sign).rotated(-ang);
                    jrow[i] = on.x;
                    jrow[i + 1] = on.y;
                    i += 2;
                    if k == 0 && l == fe_link {
                        fe_flat.push(on);
                    }
                }
            }
        }
        jt_t.push(&jrow);
        fe_times.push((t, y[3]));
        {
            let (bf, bm) = w.body_load(0, fe_link);
            let ang = mech.pose(&w.legs()[0].q, fe_link).angle + axes[fe_link].0;
            fe_body.push((bf.rotated(-ang), bm));
        }
        let mut i = 0;
        crow[i] = t;
        i += 1;
        let mut fy = 0.0;
        for c in &w.contact_forces {
            for v in [c.normal, c.tangential, c.force.x, c.force.y] {
                crow[i] = v;
                i += 1;
            }
            fy += c.force.y;
        }
        crow[i] = fy;
        ct.push(&crow);
        let mut i = 0;
        urow[i] = t;
        i += 1;
        for c in &w.cuff_forces {
            for v in [c.force.x, c.force.y, c.force.norm(), c.stretch] {
                urow[i] = v;
                i += 1;
            }
        }
        ut.push(&urow);
    })?;
    let cpu = cpu0.elapsed().as_secs_f64();
    // statistics
    // the crank period from the mean crank rate (the servo's ω, or what a DC motor reaches)
    let period = {
        let ca = mt.col("crank_angle").unwrap_or(&[]);
        let turned = match (ca.first(), ca.last()) {
            (Some(a), Some(b)) => (b - a).abs(),
            _ => 0.0,
        };
        if turned > 1e-6 {
            std::f64::consts::TAU * r.duration / turned
        } else {
            std::f64::consts::TAU / o.omega.abs()
        }
    };
    let time = mt.col("time").unwrap_or(&[]).to_vec();
    let after = |t: f64| t >= period.min(0.5 * r.duration);
    let mut summary = String::from("quantity,value,unit\n");
    let mut add = |q: &str, v: f64, u: &str| {
        let _ = writeln!(summary, "{q},{v},{u}");
    };
    add("duration", r.duration, "s");
    add("legs", legs as f64, "");
    add("total_mass", w.total_mass(), "kg");
    add("frame_mass_incl_trunk", w.spec.frame.mass, "kg");
    let leg_mass: f64 = mech.links.iter().skip(1).map(|l| l.mass).sum();
    add("leg_mechanism_mass", leg_mass, "kg");
    add("crank_period", period, "s");
    let fx = mt.col("frame_x").unwrap_or(&[]);
    let fyc = mt.col("frame_y").unwrap_or(&[]);
    let (dx, dy) = match (fx.first(), fx.last(), fyc.first(), fyc.last()) {
        (Some(a), Some(b), Some(c), Some(d)) => (b - a, d - c),
        _ => (0.0, 0.0),
    };
    add("frame_progression_x", dx, "m");
    add("frame_elevation_gain", dy, "m");
    add("mean_progression_speed", dx.hypot(dy) / r.duration, "m/s");
    let mut peaks = Vec::new();
    for jt in &mech.joints {
        let name = format!("{}1_F", jt.name);
        if let Some(c) = jt_t.col(&name) {
            let (pk, cyc) = peak_stats(&time, c, period, &after);
            add(&format!("peak_{}_force", jt.name), pk, "N");
            add(&format!("cycle_peak_min_{}_force", jt.name), cyc.0, "N");
            add(&format!("cycle_peak_max_{}_force", jt.name), cyc.1, "N");
            peaks.push((jt.name.clone(), pk, cyc));
        }
    }
    for col in ["motor_torque", "motor_power"] {
        if let Some(c) = mt.col(col) {
            let (pk, _) = peak_stats(&time, c, period, &after);
            add(&format!("peak_abs_{col}"), pk, if col == "motor_torque" { "N m" } else { "W" });
        }
    }
    if let Some(c) = mt.col("motor_power") {
        let sel: Vec<f64> =
            time.iter().zip(c).filter(|(t, _)| after(**t)).map(|(_, v)| *v).collect();
        add("mean_motor_power", sel.iter().sum::<f64>() / sel.len().max(1) as f64, "W");
    }
    if let Some(c) = ct.col("total_Fy") {
        let t1 = (r.duration / period).floor() * period;
        let sel: Vec<f64> = time
            .iter()
            .zip(c)
            .filter(|(t, _)| **t >= period && **t < t1)
            .map(|(_, v)| *v)
            .collect();
        if !sel.is_empty() && scenario != Scenario::Fixed {
            add(
                "mean_vertical_contact_over_weight",
                sel.iter().sum::<f64>() / sel.len() as f64 / weight,
                "",
            );
        }
    }
    let max_abs = |c: Option<&[f64]>| c.unwrap_or(&[]).iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    add("max_closure_residual", max_abs(mt.col("closure_residual")), "m");
    add("max_energy_residual", max_abs(mt.col("energy_residual")), "J");
    add("max_abs_work", max_abs(mt.col("work")), "J");
    add("steps_accepted", stats.accepted as f64, "");
    add("steps_rejected", stats.rejected as f64, "");
    add("rhs_evaluations", stats.evaluations as f64, "");
    add("wall_time", cpu, "s");
    // FE load cases: the instants where each joint of the link peaks (after the first cycle)
    let mut cases: Vec<(String, usize)> = Vec::new();
    for (ji, (_, jn, _)) in fe_joints.iter().enumerate() {
        let best = (0..fe_times.len()).filter(|&i| after(fe_times[i].0)).max_by(|&a, &b| {
            fe_flat[a * m_fe + ji].norm().total_cmp(&fe_flat[b * m_fe + ji].norm())
        });
        if let Some(idx) = best
            && !cases.iter().any(|c| c.1 == idx)
        {
            cases.push((format!("peak_{jn}"), idx));
        }
    }
    let lname = &mech.links[fe_link].name;
    let mut fe = String::from("case,time,crank_angle,link,joint,u,v,Fu,Fv,F,M\n");
    for (ci, (cname, idx)) in cases.iter().enumerate() {
        let (t, phi) = fe_times[*idx];
        for (ji, (_, jn, at)) in fe_joints.iter().enumerate() {
            let on = fe_flat[idx * m_fe + ji];
            let _ = writeln!(
                fe,
                "{}_{cname},{t},{phi},{lname},{jn},{},{},{},{},{},0",
                ci + 1,
                at.x,
                at.y,
                on.x,
                on.y,
                on.norm()
            );
        }
        // gravity, inertia and contact/cuff loads at the COM: the case is self-equilibrated
        let (bf, bm) = fe_body[*idx];
        let _ = writeln!(
            fe,
            "{}_{cname},{t},{phi},{lname},body,{},{},{},{},{},{bm}",
            ci + 1,
            com_at.x,
            com_at.y,
            bf.x,
            bf.y,
            bf.norm()
        );
    }
    // outputs
    let mut prov = Provenance::for_this_run()
        .unit("time", "s")
        .unit("frame_x, frame_y, M_x, M_y, M_rel_x, M_rel_y, u, v, stretch", "m")
        .unit("frame_pitch, crank_angle, angles", "rad")
        .unit("frame_vx, frame_vy, frame_speed", "m/s")
        .unit("crank_rate", "rad/s")
        .unit("*_F*, Fn, Ft, forces", "N")
        .unit("motor_torque, drive_torque", "N m")
        .unit("motor_power", "W")
        .unit("energy, work, energy_residual", "J")
        .setting("mechanism", &mech.name)
        .setting("scenario", scenario.label())
        .setting("legs", legs)
        .setting("frame_motion", format!("{frame_motion:?}"))
        .setting("frame_mass_kg", w.spec.frame.mass)
        .setting("motor", format!("{:?}", w.spec.motor))
        .setting("contact", format!("{:?}", w.spec.contact))
        .setting("rtol", o.rtol)
        .setting("mannequin", if notes.is_empty() { "none" } else { notes.as_str() })
        .setting("integrator", "Dormand-Prince 5(4), error-controlled; coordinates (X, Y, pitch, crank, human angles)")
        .convention("world: x horizontal, y up; frame_x/frame_y: world position of the mechanism's ground origin (crank pivot)")
        .convention("<joint><leg>_Fx/_Fy: force of the joint's first link on its second, world axes; _F its magnitude; _on_<link>_u/_v: the force on that link in its frame (u from its first to its second point, v 90 deg counter-clockwise)")
        .convention("loadcases: forces on the link at its joints in the link frame (origin at its first point), at the instants where each joint's force peaks (leg 1, after the first crank turn)");
    prov.inputs = inputs.inputs;
    let lname = lname.clone();
    let mut files =
        vec![("motion.csv".to_string(), mt.csv()), ("joints.csv".to_string(), jt_t.csv())];
    if scenario != Scenario::Fixed {
        files.push(("contacts.csv".to_string(), ct.csv()));
    }
    if !w.spec.humans.is_empty() {
        files.push(("cuffs.csv".to_string(), ut.csv()));
    }
    files.push(("summary.csv".to_string(), summary.clone()));
    files.push((format!("loadcases_{lname}.csv"), fe));
    files.push(("provenance.json".to_string(), prov.to_json()));
    Ok(Walk {
        files,
        label: scenario.label(),
        legs,
        total_mass_kg: w.total_mass(),
        cpu_s: cpu,
        accepted: stats.accepted,
        rejected: stats.rejected,
        notes,
        progression_m: (dx, dy),
        crank_period_s: period,
        peaks,
    })
}

/// Overall peak of |c| after the first cycle, and the smallest and largest per-cycle peaks.
fn peak_stats(
    time: &[f64],
    c: &[f64],
    period: f64,
    after: &impl Fn(f64) -> bool,
) -> (f64, (f64, f64)) {
    let mut pk: f64 = 0.0;
    let mut per: Vec<f64> = Vec::new();
    for (t, v) in time.iter().zip(c) {
        if !after(*t) {
            continue;
        }
        pk = pk.max(v.abs());
        let k = (t / period).floor() as usize;
        let first =
            (time.iter().find(|t| after(**t)).copied().unwrap_or(0.0) / period).floor() as usize;
        let idx = k.saturating_sub(first);
        if per.len() <= idx {
            per.resize(idx + 1, 0.0);
        }
        per[idx] = per[idx].max(v.abs());
    }
    // drop an incomplete last cycle
    let last_t = time.last().copied().unwrap_or(0.0);
    if per.len() > 1 && (last_t / period).fract() > 1e-9 {
        per.pop();
    }
    let lo = per.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = per.iter().copied().fold(0.0, f64::max);
    (pk, (if lo.is_finite() { lo } else { 0.0 }, hi))
}

/// +1 when the machine walks towards +x: the foot moves backward relative to the frame while it
/// is at its lowest (stance).
fn walking_direction(mech: &Mechanism, m: usize, sense: f64) -> anyhow::Result<f64> {
    let mut an = exodyn_linkage::Analysis::new(mech)?;
    let phi0 = mech.driver.phi0;
    let n = 72;
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..n {
        let phi = phi0 + std::f64::consts::TAU * k as f64 / n as f64;
        an.solve_position(phi)?;
        an.set_crank_motion(sense, 0.0);
        an.solve_velocity()?;
        let p = an.point_position(m);
        if p.y < best.0 {
            best = (p.y, an.point_velocity(m).x);
        }
    }
    if best.1 == 0.0 {
        bail!("{}: point M does not move horizontally at its lowest; cannot walk", mech.name);
    }
    Ok(if best.1 < 0.0 { 1.0 } else { -1.0 })
}

/// Lowest height of point M over a crank turn, relative to the frame origin [m].
fn lowest_foot(mech: &Mechanism, m: usize) -> anyhow::Result<f64> {
    let mut an = exodyn_linkage::Analysis::new(mech)?;
    let mut lo = f64::INFINITY;
    for k in 0..72 {
        an.solve_position(mech.driver.phi0 + std::f64::consts::TAU * k as f64 / 72.0)?;
        lo = lo.min(an.point_position(m).y);
    }
    Ok(lo)
}
