//! Shared test helpers.

pub mod seed003;
