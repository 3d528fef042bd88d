//! The known motion of the synthetic trial (the library's closed-form walk).

use exodyn_model::Model;

/// Configuration at time `t` [s].
pub fn known_q(model: &Model, t: f64) -> Vec<f64> {
    exodyn_kinetics::synthetic::walk_configuration(model, t).unwrap()
}
