//! Rigid-body dynamics algorithms on a preallocated `Workspace`, one file per algorithm.
