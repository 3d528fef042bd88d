//! Spatial (6D) vector algebra after Featherstone (2008), *Rigid Body Dynamics Algorithms*, ch. 2:
//! poses (SE3), rotations, motion and force vectors, spatial inertias. No heap allocation.
