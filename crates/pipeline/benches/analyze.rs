//! `analyze` in process (placeholder replaced below).
fn main() {}
