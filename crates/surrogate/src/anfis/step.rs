//! Jang's step-size rule for the premise update (seed 000 Eq. 14; Jang 1993 §V):
//! Δα = −η ∂E/∂α with η = k / ‖∂E/∂α‖, so every step moves the premise vector a distance k.
//! k grows by `increase` after 4 consecutive decreases of the error and shrinks by
//! `decrease` after 2 consecutive combinations of an increase followed by a decrease.

/// State of the step-size rule: the current k and the recent training errors.
#[derive(Debug, Clone)]
pub struct StepSize {
    k: f64,
    increase: f64,
    decrease: f64,
    /// The last up to 5 errors, oldest first.
    recent: [f64; 5],
    len: usize,
}

impl StepSize {
    /// Starts with step size `k0` (distance in parameter space per epoch, input units) and
    /// the rates by which k is multiplied (MATLAB's defaults: 0.01, 1.1, 0.9).
    pub fn new(k0: f64, increase: f64, decrease: f64) -> Self {
        StepSize { k: k0, increase, decrease, recent: [0.0; 5], len: 0 }
    }

    /// The current step size k.
    pub fn k(&self) -> f64 {
        self.k
    }

    /// Records this epoch's training error and adapts k. After a change the window starts
    /// afresh, so one pattern changes k once.
    pub fn record(&mut self, error: f64) {
        if self.len < 5 {
            self.recent[self.len] = error; // ok: len < 5
            self.len += 1;
        } else {
            self.recent.rotate_left(1);
            self.recent[4] = error;
        }
        if self.len < 5 {
            return;
        }
        let e = self.recent;
        let down = |i: usize| e[i + 1] < e[i]; // ok: i ≤ 3
        let up = |i: usize| e[i + 1] > e[i]; // ok: i ≤ 3
        if down(0) && down(1) && down(2) && down(3) {
            self.k *= self.increase;
            self.restart();
        } else if up(0) && down(1) && up(2) && down(3) {
            self.k *= self.decrease;
            self.restart();
        }
    }

    fn restart(&mut self) {
        // keep the newest error as the first of the next window
        self.recent[0] = self.recent[4];
        self.len = 1;
    }
}

#[cfg(test)]
mod tests {
    use super::StepSize;

    #[test]
    fn grows_after_four_decreases_and_shrinks_after_two_oscillations() {
        let mut s = StepSize::new(0.01, 1.1, 0.9);
        for e in [5.0, 4.0, 3.0, 2.0] {
            s.record(e);
            assert_eq!(s.k(), 0.01);
        }
        s.record(1.0); // fourth decrease
        assert!((s.k() - 0.011).abs() < 1e-15);
        // up, down, up, down after the restart at 1.0
        for e in [1.5, 1.2, 1.4, 1.1] {
            s.record(e);
        }
        assert!((s.k() - 0.0099).abs() < 1e-15);
        // mixed pattern: no change
        for e in [1.0, 1.3, 1.35, 1.2] {
            s.record(e);
        }
        assert!((s.k() - 0.0099).abs() < 1e-15);
    }
}
