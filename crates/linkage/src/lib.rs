//! Planar linkages: mechanisms, Assur dyads, loop closure, kinetostatics, synthesis.
