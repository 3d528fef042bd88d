//! Rigid multibody models: an editable, named `ModelSpec` compiled to an immutable, indexed `Model`.
pub mod anthropometry;
