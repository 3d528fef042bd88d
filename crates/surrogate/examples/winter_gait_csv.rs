//! Converts Winter's normal-gait stride tables (Winter 2009, Appendix A, Tables A.4 and A.5, as
//! CSV in shared/data/winter/csv) into one CSV for `exodyn anfis train`, with columns
//!
//! `frame,time,ankle_angle,ankle_velocity,ankle_acceleration,ankle_moment,knee_…,hip_…`
//!
//! in SI units: angles rad (Table A.4 gives degrees), velocities rad/s, accelerations rad/s²,
//! moments N·m. The moments are Table A.5's as tabulated: ankle = moment on the foot at the
//! ankle, knee = on the leg at the knee, hip = on the thigh at the hip, in Winter's sign
//! convention (counter-clockwise positive with the subject progressing in +x), for the
//! 56.7 kg subject; the angles are Winter's relative joint angles. 106 frames at 69.9 Hz.
//!
//! Run: `cargo run -p exodyn-surrogate --example winter_gait_csv -- <winter/csv folder> out.csv`.
//! Until `exodyn id` exists this stands in for its result; the same columns of an
//! `exodyn id` output converted to CSV train the same way.

use std::path::Path;

/// Splits one CSV line (no quoted commas in the numeric rows of these tables).
fn cells(line: &str) -> Vec<&str> {
    line.split(',').map(str::trim).collect()
}

/// Numeric rows (those whose FRAME cell is an integer) as (frame, cells).
fn rows(text: &str) -> Vec<(u32, Vec<&str>)> {
    text.lines()
        .filter_map(|l| {
            let c = cells(l);
            c.get(1).and_then(|f| f.parse::<u32>().ok()).map(|f| (f, c))
        })
        .collect()
}

fn num(c: &[&str], k: usize, table: &str, frame: u32) -> Result<f64, String> {
    c.get(k)
        .and_then(|s| s.parse::<f64>().ok())
        .ok_or_else(|| format!("{table} frame {frame}: column {} is not a number", k + 1))
}

/// Builds the CSV text from the contents of A4 and A5.
pub fn convert(a4: &str, a5: &str) -> Result<String, String> {
    let kin = rows(a4);
    let kinetics = rows(a5);
    if kin.len() != kinetics.len() || kin.is_empty() {
        return Err(format!("A4 has {} frames, A5 {}", kin.len(), kinetics.len()));
    }
    let deg = std::f64::consts::PI / 180.0;
    let mut out = String::from(
        "frame,time,ankle_angle,ankle_velocity,ankle_acceleration,ankle_moment,\
         knee_angle,knee_velocity,knee_acceleration,knee_moment,\
         hip_angle,hip_velocity,hip_acceleration,hip_moment\n",
    );
    for ((f4, k), (f5, m)) in kin.iter().zip(&kinetics) {
        if f4 != f5 {
            return Err(format!("frame {f4} of A4 meets frame {f5} of A5"));
        }
        let t = num(k, 2, "A4", *f4)?;
        // A4: THETA [deg], OMEGA [rad/s], ALPHA [rad/s²] for ankle (3–5), knee (6–8), hip (9–11)
        // A5: foot ankle moment (8), leg knee moment (15), thigh hip moment (23) [N m]
        let mut line = format!("{f4},{t}");
        for (base, mcol) in [(3, 8), (6, 15), (9, 23)] {
            let th = num(k, base, "A4", *f4)? * deg;
            let om = num(k, base + 1, "A4", *f4)?;
            let al = num(k, base + 2, "A4", *f4)?;
            let mo = num(m, mcol, "A5", *f5)?;
            line.push_str(&format!(",{th},{om},{al},{mo}"));
        }
        out.push_str(&line);
        out.push('\n');
    }
    Ok(out)
}

/// Reads A4 and A5 from `dir` and converts them.
pub fn convert_dir(dir: &Path) -> Result<String, String> {
    let read = |name: &str| {
        std::fs::read_to_string(dir.join(name))
            .map_err(|e| format!("{}: {e}", dir.join(name).display()))
    };
    convert(&read("A4.RelJointAngularKinematics.csv")?, &read("A5.ReactionForces_Moments.csv")?)
}

#[allow(dead_code)] // the tests include this file for `convert_dir` only
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(dir), Some(out)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: winter_gait_csv <shared/data/winter/csv> <out.csv>");
        std::process::exit(2);
    };
    match convert_dir(Path::new(dir))
        .and_then(|s| std::fs::write(out, s).map_err(|e| e.to_string()))
    {
        Ok(()) => println!("wrote {out}"),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
