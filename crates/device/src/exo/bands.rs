//! Seed 000 Eq. 8 over a trial, phase by phase, its seeded parallel Monte Carlo, and the two
//! actuator correction factors.
//!
//! Eq. 8: `u_τ = [Σ_j (∂τ/∂p_j · u_j)²]^½` with `u_j = f · p_j,human` (f the uncertainty
//! fraction: 0.3, 0.6, 0.9). The torques of a given motion are linear in the inertial
//! parameters under every phase resolution used here, so `∂τ/∂p_j` (from
//! [`super::PhaseSolver::sensitivities`]) is exact and Eq. 8 is the standard deviation of τ when
//! the parameters are independent with standard deviations `u_j`. The Monte Carlo draws
//! `δp_j ~ N(0, u_j²)` (SplitMix64 + Box–Muller, one stream per chunk of samples, seeded) and
//! evaluates `τ = τ₀ + Σ_j δp_j ∂τ/∂p_j` at every frame; an independent check that rebuilds the
//! perturbed model and reruns the constrained inverse dynamics is in the tests.

#![allow(clippy::needless_range_loop, clippy::too_many_arguments)] // index notation of the equations; solver entry points take the state and its options
use rayon::prelude::*;

/// Eq. 8 sensitivities and first-order uncertainty over a trial.
#[derive(Debug, Clone, PartialEq)]
pub struct Bands {
    /// Nominal torques `[frame][joint]` [N m].
    pub nominal: Vec<[f64; 6]>,
    /// Sensitivities times the unit uncertainties: `[frame][param * 6 + joint]` = `∂τ/∂p_j u_j`
    /// at fraction 1 [N m].
    pub scaled_sensitivity: Vec<Vec<f64>>,
    /// Eq. 8 at fraction 1: `[frame][joint]` [N m]; at fraction f the band is `± f u`.
    pub unit_uncertainty: Vec<[f64; 6]>,
}

impl Bands {
    /// From per-frame nominal torques and scaled sensitivities (`n_params * 6` per frame).
    pub fn new(nominal: Vec<[f64; 6]>, scaled_sensitivity: Vec<Vec<f64>>) -> Bands {
        let unit_uncertainty = scaled_sensitivity
            .iter()
            .map(|s| {
                std::array::from_fn(|k| {
                    s.iter().skip(k).step_by(6).map(|x| x * x).sum::<f64>().sqrt()
                })
            })
            .collect();
        Bands { nominal, scaled_sensitivity, unit_uncertainty }
    }

    /// Peak-ratio correction factor of joint `k` at fraction `f`:
    /// `max_t(|τ| + f u) / max_t |τ|` (≥ 1 for any f > 0).
    pub fn peak_ratio(&self, k: usize, f: f64) -> f64 {
        let peak = self.nominal.iter().fold(0.0f64, |m, t| m.max(t[k].abs()));
        let outer = self
            .nominal
            .iter()
            .zip(&self.unit_uncertainty)
            .fold(0.0f64, |m, (t, u)| m.max(t[k].abs() + f * u[k]));
        if peak > 0.0 { outer / peak } else { f64::NAN }
    }

    /// The paper's correction factor of joint `k` at fraction `f` (seed 000 §3, Fig. 3: the
    /// CGA torques plus the torques of the uncertain device segments against the CGA design
    /// envelope, normative mean ± SD): the smallest k ≥ 1 by which the envelope must be scaled to
    /// contain the upper band `|mean| + f u`,
    /// `max(1, (max_t |mean| + f max_t u) / max_t (|mean| + SD))` — with the peaks of mean and
    /// `u` taken apart (conservative: the trial's frames are not aligned with the normative
    /// cycle). `mean_peak` and `envelope_peak` [N m] are the normative `max |mean|` and
    /// `max(|mean| + SD)` times the body mass; 1 when the band stays inside.
    pub fn envelope_factor(&self, k: usize, f: f64, mean_peak: f64, envelope_peak: f64) -> f64 {
        let u = self.unit_uncertainty.iter().fold(0.0f64, |m, x| m.max(x[k]));
        if envelope_peak > 0.0 { ((mean_peak + f * u) / envelope_peak).max(1.0) } else { f64::NAN }
    }
}

/// SplitMix64 stream.
#[derive(Debug, Clone)]
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        ((self.next() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// Two standard normals (Box–Muller).
    fn normals(&mut self) -> (f64, f64) {
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let t = 2.0 * std::f64::consts::PI * u2;
        (r * t.cos(), r * t.sin())
    }
}

/// Monte Carlo standard deviation of the torques at fraction `f`: `n` samples of the parameter
/// deviations, seeded by `seed`, in parallel chunks (rayon; the result depends only on `n`, the
/// seed and the chunk size, not on the thread count). Returns `[frame][joint]` [N m].
pub fn monte_carlo_sd(bands: &Bands, f: f64, n: usize, seed: u64) -> Vec<[f64; 6]> {
    const CHUNK: usize = 1024;
    let frames = bands.nominal.len();
    let np = bands.scaled_sensitivity.first().map_or(0, |s| s.len() / 6);
    // flatten: [frame][param][joint]
    let sens: Vec<f64> = bands.scaled_sensitivity.iter().flatten().copied().collect();
    let chunks = n.div_ceil(CHUNK);
    // per chunk: sums of τ − τ₀ and of its square (the mean deviation is ~0, so this is stable)
    let (s1, s2) = (0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut rng = SplitMix(seed ^ (c as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
            let count = CHUNK.min(n - c * CHUNK);
            let mut s1 = vec![0.0; frames * 6];
            let mut s2 = vec![0.0; frames * 6];
            let mut d = vec![0.0; np];
            for _ in 0..count {
                let mut j = 0;
                while j < np {
                    let (a, b) = rng.normals();
                    d[j] = f * a;
                    if j + 1 < np {
                        d[j + 1] = f * b;
                    }
                    j += 2;
                }
                for fr in 0..frames {
                    let base = fr * np * 6;
                    let mut dt = [0.0f64; 6];
                    for (p, dp) in d.iter().enumerate() {
                        let row = &sens[base + p * 6..base + p * 6 + 6];
                        for k in 0..6 {
                            dt[k] += dp * row[k];
                        }
                    }
                    for k in 0..6 {
                        s1[fr * 6 + k] += dt[k];
                        s2[fr * 6 + k] += dt[k] * dt[k];
                    }
                }
            }
            (s1, s2)
        })
        .reduce(
            || (vec![0.0; frames * 6], vec![0.0; frames * 6]),
            |(mut a1, mut a2), (b1, b2)| {
                for i in 0..a1.len() {
                    a1[i] += b1[i];
                    a2[i] += b2[i];
                }
                (a1, a2)
            },
        );
    let nf = n as f64;
    (0..frames)
        .map(|fr| {
            std::array::from_fn(|k| {
                let m = s1[fr * 6 + k] / nf;
                ((s2[fr * 6 + k] / nf - m * m) * nf / (nf - 1.0).max(1.0)).max(0.0).sqrt()
            })
        })
        .collect()
}
