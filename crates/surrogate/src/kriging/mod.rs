//! Kriging (Gaussian-process regression with a constant mean, "ordinary kriging"): Gaussian
//! correlation with one length scale per input, fitted by maximum likelihood.
//! (Sacks, Welch, Mitchell & Wynn 1989; Jones, Schonlau & Welch 1998; Forrester, Sóbester &
//! Keane 2008, ch. 2.) docs/theory/rsm-nsga2.md §4, Eqs. (17)–(20).

pub mod fit;
pub mod nelder_mead;

pub use fit::{Kriging, KrigingSettings, fit_kriging};
pub use nelder_mead::nelder_mead;
