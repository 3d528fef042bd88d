//! Error-controlled explicit integration: the Dormand–Prince 5(4) pair with first-same-as-last
//! stages and the standard step-size controller (Hairer, Nørsett & Wanner, *Solving ODEs I*,
//! §II.4–II.5; docs/theory/walking.md §4). Buffers are allocated once; a step allocates nothing.

/// Tolerances and step limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (state units).
    pub atol: f64,
    /// Largest step [s].
    pub max_step: f64,
    /// Smallest step before giving up [s].
    pub min_step: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance { rtol: 1e-6, atol: 1e-8, max_step: 0.01, min_step: 1e-10 }
    }
}

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// Fifth-order weights (= last row of A).
const B5: [f64; 7] =
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];
/// Fourth-order weights.
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Integrator state and buffers.
#[derive(Debug, Clone)]
pub struct DormandPrince {
    k: [Vec<f64>; 7],
    tmp: Vec<f64>,
    y5: Vec<f64>,
    /// Step size proposed for the next step [s].
    pub h: f64,
    /// Whether `k[0]` holds f(t, y) of the current state.
    fresh: bool,
    /// Accepted and rejected steps so far.
    pub accepted: usize,
    /// Rejected steps so far.
    pub rejected: usize,
    /// Right-hand side evaluations so far.
    pub evaluations: usize,
}

/// Why a step failed.
#[derive(Debug)]
pub enum StepError<E> {
    /// The right-hand side failed.
    Rhs(E),
    /// The step fell below the minimum [s] at time t [s].
    StepTooSmall {
        /// Time [s].
        t: f64,
        /// The step [s].
        h: f64,
    },
}

impl DormandPrince {
    /// Buffers for `n` states and a first step `h0` [s].
    pub fn new(n: usize, h0: f64) -> Self {
        DormandPrince {
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
            y5: vec![0.0; n],
            h: h0,
            fresh: false,
            accepted: 0,
            rejected: 0,
            evaluations: 0,
        }
    }

    /// Forget the stored derivative (call after changing `y` from outside).
    pub fn reset(&mut self) {
        self.fresh = false;
    }

    /// Advances `y` from `t` by one accepted step of at most `h_max` [s]; returns the step taken.
    pub fn step<E>(
        &mut self,
        f: &mut impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        y: &mut [f64],
        h_max: f64,
        tol: &Tolerance,
    ) -> Result<f64, StepError<E>> {
        let n = y.len();
        if !self.fresh {
            f(t, y, &mut self.k[0]).map_err(StepError::Rhs)?;
            self.evaluations += 1;
            self.fresh = true;
        }
        loop {
            let h = self.h.min(h_max).min(tol.max_step);
            if h < tol.min_step && h < h_max {
                return Err(StepError::StepTooSmall { t, h });
            }
            for s in 1..7 {
                for i in 0..n {
                    let mut acc = 0.0;
                    for j in 0..s {
                        acc += A[s][j] * self.k[j][i];
                    }
                    self.tmp[i] = y[i] + h * acc;
                }
                let (head, tail) = self.k.split_at_mut(s);
                let _ = head;
                f(t + C[s] * h, &self.tmp, &mut tail[0]).map_err(StepError::Rhs)?;
                self.evaluations += 1;
            }
            // y5 = tmp (the last stage's argument is the 5th-order solution, FSAL)
            let mut err: f64 = 0.0;
            for i in 0..n {
                let mut e = 0.0;
                for s in 0..7 {
                    e += (B5[s] - B4[s]) * self.k[s][i];
                }
                self.y5[i] = self.tmp[i];
                let sc = tol.atol + tol.rtol * y[i].abs().max(self.y5[i].abs());
                err = err.max((h * e / sc).abs());
            }
            let factor = if err > 0.0 { 0.9 * err.powf(-0.2) } else { 5.0 };
            if err <= 1.0 {
                y.copy_from_slice(&self.y5);
                let (k0, rest) = self.k.split_at_mut(1);
                k0[0].copy_from_slice(&rest[5]);
                self.h = h * factor.clamp(0.2, 5.0);
                self.accepted += 1;
                return Ok(h);
            }
            self.rejected += 1;
            self.h = h * factor.clamp(0.1, 0.9);
            if !err.is_finite() {
                self.h = h * 0.1;
            }
        }
    }
}

#[cfg(test)]
#[path = "tests/ode_unit.rs"]
mod tests;
