//! The tables of a planar mechanism over one crank turn (`exodyn linkage solve`, `loads`) and
//! of its torque-driven motion (`exodyn linkage simulate --torque`), with their provenance; and
//! the mannequin a leg mechanism carries (`--mannequin`: Dempster/Winter thigh and shank on the
//! femur and tibia links).

use anyhow::bail;
use exodyn_linkage::mannequin::{CarriedSegment, carry_segment};
use exodyn_linkage::sweep::{Sweep, sweep};
use exodyn_linkage::{Mechanism, MechanismSpec};
use exodyn_model::anthropometry::{BspTable, Subject};
use exodyn_report::Provenance;

use crate::UsageError;
use crate::linkage_input::speed_driven;

/// A table over one crank turn and the sweep it was made of.
pub struct TurnTable {
    /// CSV: one row per crank position.
    pub csv: String,
    /// Provenance of the CSV (with the mechanism's inputs).
    pub provenance: Provenance,
    /// The sweep (positions, angles, and for loads the reactions and drive torque).
    pub sweep: Sweep,
}

/// The provenance every linkage table shares.
fn base_provenance(mech: &Mechanism, steps: usize) -> Provenance {
    Provenance::for_this_run()
        .unit("crank_angle", "rad")
        .unit("time", "s")
        .unit("<point>_x, <point>_y", "m")
        .unit("angles", "rad")
        .setting("mechanism", &mech.name)
        .setting("steps", steps)
        .setting("crank_speed_rad_per_s", mech.driver.omega)
        .setting("gravity_m_per_s2", format!("{},{}", mech.gravity.x, mech.gravity.y))
        .convention("x horizontal, y up, in the mechanism file's frame; angles counter-clockwise positive unless the angle's sign is -1")
        .convention("crank_angle: direction of the driven joint -> driver.toward point; one row per crank position over one turn from phi0")
}

/// Positions [m] and joint angles [rad] over `steps` crank positions (with `derivatives`
/// also velocities [m/s], accelerations [m/s²] and angle rates [rad/s]); `inputs` carries the
/// mechanism's files.
pub fn solve(
    mech: &Mechanism,
    steps: usize,
    derivatives: bool,
    inputs: &Provenance,
) -> anyhow::Result<TurnTable> {
    speed_driven(mech)?;
    let s = sweep(mech, steps, false)?;
    let mut text = String::from("crank_angle,time");
    for p in &mech.points {
        text.push_str(&format!(",{0}_x,{0}_y", p.name));
    }
    for ang in &mech.angles {
        text.push_str(&format!(",{}", ang.name));
    }
    if derivatives {
        for p in &mech.points {
            text.push_str(&format!(",{0}_vx,{0}_vy,{0}_ax,{0}_ay", p.name));
        }
        for ang in &mech.angles {
            text.push_str(&format!(",{}_rate", ang.name));
        }
    }
    text.push('\n');
    for k in 0..s.crank_angle.len() {
        text.push_str(&format!("{},{}", s.crank_angle[k], s.time[k]));
        for p in &s.points[k] {
            text.push_str(&format!(",{},{}", p.x, p.y));
        }
        for v in &s.angles[k] {
            text.push_str(&format!(",{v}"));
        }
        if derivatives {
            for (v, acc) in s.point_velocities[k].iter().zip(&s.point_accelerations[k]) {
                text.push_str(&format!(",{},{},{},{}", v.x, v.y, acc.x, acc.y));
            }
            for r in &s.angle_rates[k] {
                text.push_str(&format!(",{r}"));
            }
        }
        text.push('\n');
    }
    let mut p = base_provenance(mech, steps);
    if derivatives {
        p = p
            .unit("<point>_vx, <point>_vy", "m/s")
            .unit("<point>_ax, <point>_ay", "m/s^2")
            .unit("<angle>_rate", "rad/s");
    }
    let p = Provenance { inputs: inputs.inputs.clone(), ..p };
    Ok(TurnTable { csv: text, provenance: p, sweep: s })
}

/// Carries a Dempster/Winter thigh and shank of a subject of `body_mass` [kg] and `height`
/// [m] on the `femur` (F→H) and `tibia` (H→M) links of `spec`; returns the description.
pub fn carry_mannequin(
    spec: &mut MechanismSpec,
    body_mass: f64,
    height: f64,
) -> anyhow::Result<String> {
    let at = |n: &str| {
        spec.points
            .iter()
            .find(|p| p.name == n)
            .map(|p| exodyn_linkage::Vec2::new(p.at[0], p.at[1]))
    };
    let (Some(f), Some(h), Some(_m)) = (at("F"), at("H"), at("M")) else {
        bail!("--mannequin needs points F (hip), H (knee) and M (ankle) and links femur and tibia");
    };
    let subject = Subject::new(body_mass, height)?.with_length("Thigh", (h - f).norm())?;
    let thigh = subject.scale(BspTable::DempsterWinter, "Thigh")?;
    let shank = subject.scale(BspTable::DempsterWinter, "Leg")?;
    let seg = |name: &str, s: &exodyn_model::anthropometry::SegmentInertia| CarriedSegment {
        name: name.into(),
        mass: s.mass,
        com_from_proximal: s.com_from_proximal,
        inertia_com: s.inertia_com[0].unwrap_or(0.0),
    };
    carry_segment(spec, "femur", "F", "H", &seg("thigh", &thigh))?;
    carry_segment(spec, "tibia", "H", "M", &seg("shank", &shank))?;
    Ok(format!(
        "mannequin (Dempster/Winter, {body_mass} kg, {height} m): thigh {:.2} kg, COM {:.3} m from F, I {:.4} kg m²; shank {:.2} kg, length {:.3} m, COM {:.3} m from H along H→M, I {:.4} kg m²\n",
        thigh.mass,
        thigh.com_from_proximal,
        thigh.inertia_com[0].unwrap_or(0.0),
        shank.mass,
        shank.length,
        shank.com_from_proximal,
        shank.inertia_com[0].unwrap_or(0.0)
    ))
}

/// The extremes of a loads sweep.
pub struct LoadPeaks {
    /// Total moving mass [kg].
    pub total_mass_kg: f64,
    /// Smallest and largest drive torque [N m].
    pub torque_range: (f64, f64),
    /// RMS drive torque [N m].
    pub torque_rms: f64,
    /// Peak |drive power| [W].
    pub peak_power_w: f64,
    /// Per joint, its peak reaction magnitude [N].
    pub joint_peaks: Vec<f64>,
    /// Largest relative power-balance residual [-].
    pub worst_power_residual: f64,
}

/// Joint reactions [N] and drive torque [N m] and power [W] over `steps` crank positions
/// (kinetostatics with the crank law prescribed); `density` [kg/m] and the mannequin's
/// description (empty: none) are recorded.
pub fn loads(
    mech: &Mechanism,
    steps: usize,
    density: f64,
    mannequin: &str,
    inputs: &Provenance,
) -> anyhow::Result<(TurnTable, LoadPeaks)> {
    speed_driven(mech)?;
    let s = sweep(mech, steps, true)?;
    let mut text = String::from("crank_angle,time,drive_torque,drive_power");
    for j in &mech.joints {
        text.push_str(&format!(",{0}_fx,{0}_fy,{0}_f", j.name));
    }
    text.push_str(",power_balance_residual\n");
    for k in 0..s.crank_angle.len() {
        let tau = s.drive_torque[k];
        text.push_str(&format!(
            "{},{},{},{}",
            s.crank_angle[k],
            s.time[k],
            tau,
            tau * mech.driver.omega
        ));
        for f in &s.reactions[k] {
            text.push_str(&format!(",{},{},{}", f.x, f.y, f.norm()));
        }
        text.push_str(&format!(",{}\n", s.power_residual[k]));
    }
    let p = base_provenance(mech, steps)
        .unit("drive_torque", "N m")
        .unit("drive_power", "W")
        .unit("<joint>_fx, <joint>_fy, <joint>_f", "N")
        .setting("link_density_kg_per_m", density)
        .setting("mannequin", if mannequin.is_empty() { "none" } else { mannequin.trim() })
        .convention("<joint>_fx/_fy: force of the joint's first link on its second, world axes (for the preset: ground on femur at F, femur on tibia at H)")
        .convention("drive_torque: torque on the crank from the link it is pivoted on, counter-clockwise positive; kinetostatics with the crank law prescribed")
        .convention("power_balance_residual: |tau*omega - (dT/dt + dV/dt - P_ext)| / largest term");
    let p = Provenance { inputs: inputs.inputs.clone(), ..p };
    let torque_range = s
        .drive_torque
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let torque_rms =
        (s.drive_torque.iter().map(|v| v * v).sum::<f64>() / s.drive_torque.len() as f64).sqrt();
    let peak_power_w =
        s.drive_torque.iter().fold(0.0_f64, |m, v| m.max((v * mech.driver.omega).abs()));
    let joint_peaks = (0..mech.joints.len())
        .map(|j| s.reactions.iter().filter_map(|r| r.get(j)).fold(0.0_f64, |m, f| m.max(f.norm())))
        .collect();
    let worst_power_residual = s.power_residual.iter().fold(0.0_f64, |m, v| m.max(*v));
    let peaks = LoadPeaks {
        total_mass_kg: mech.links.iter().map(|l| l.mass).sum(),
        torque_range,
        torque_rms,
        peak_power_w,
        joint_peaks,
        worst_power_residual,
    };
    Ok((TurnTable { csv: text, provenance: p, sweep: s }, peaks))
}

/// A torque-driven motion of the crank.
pub struct Simulation {
    /// CSV: time [s], crank angle [rad], rate [rad/s], acceleration [rad/s²], point positions
    /// [m], angles [rad].
    pub csv: String,
    /// Provenance of the CSV.
    pub provenance: Provenance,
    /// The drive torque used [N m].
    pub torque: f64,
    /// RK4 steps taken.
    pub steps: usize,
    /// The states (one per step and the start).
    pub states: Vec<exodyn_linkage::dynamics::CrankState>,
}

/// Integrates the reduced equation of motion of the crank under a constant drive `torque`
/// [N m] (default: the mechanism's, else 0) by RK4 with step `dt` [s] over `duration` [s].
pub fn simulate_torque(
    mech: &Mechanism,
    torque: Option<f64>,
    dt: f64,
    duration: f64,
    inputs: &Provenance,
) -> anyhow::Result<Simulation> {
    if !(dt > 0.0 && duration > 0.0 && duration / dt <= 1e7) {
        return Err(
            UsageError("--dt and --duration must be positive, at most 1e7 steps".into()).into()
        );
    }
    let torque = torque.or(mech.driver.torque).unwrap_or(0.0);
    let steps = (duration / dt).round() as usize;
    let states = exodyn_linkage::dynamics::simulate(
        mech,
        torque,
        mech.driver.phi0,
        mech.driver.omega,
        dt,
        steps,
    )?;
    let mut an = exodyn_linkage::Analysis::new(mech)?;
    let mut text = String::from("time,crank_angle,crank_rate,crank_accel");
    for p in &mech.points {
        text.push_str(&format!(",{0}_x,{0}_y", p.name));
    }
    for ang in &mech.angles {
        text.push_str(&format!(",{}", ang.name));
    }
    text.push('\n');
    for st in &states {
        an.solve_position(st.phi)?;
        text.push_str(&format!("{},{},{},{}", st.t, st.phi, st.rate, st.accel));
        for p in 0..mech.points.len() {
            let v = an.point_position(p);
            text.push_str(&format!(",{},{}", v.x, v.y));
        }
        for k in 0..mech.angles.len() {
            text.push_str(&format!(",{}", an.angle(k)));
        }
        text.push('\n');
    }
    let p = base_provenance(mech, steps)
        .unit("crank_rate", "rad/s")
        .unit("crank_accel", "rad/s^2")
        .setting("drive_torque_n_m", torque)
        .setting("dt_s", dt)
        .setting("integrator", "RK4 on (crank angle, crank rate), reduced equation (V^T M V) phi'' = tau + V^T (Q - M A)");
    let p = Provenance { inputs: inputs.inputs.clone(), ..p };
    Ok(Simulation { csv: text, provenance: p, torque, steps, states })
}
