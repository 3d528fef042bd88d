//! Gait events (force plate and kinematic), cycles and spatio-temporal parameters.
