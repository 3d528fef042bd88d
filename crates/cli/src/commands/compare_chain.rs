//! The validation chain of `exodyn compare` (CSV with any abscissa, angle-convention maps,
//! cycle cutting, mean cycles, phase alignment) is `exodyn_pipeline::compare::chain`.
