//! Multi-objective optimisation: NSGA-II (Deb et al. 2002) with constraints; Pareto utilities.
