//! Multi-objective optimisation: NSGA-II (Deb et al. 2002) with constraint domination;
//! Pareto utilities (non-dominated sorting, crowding distance, hypervolume); exhaustive
//! enumeration of small level grids; candidate selection with goals and importance.
//!
//! The crate knows nothing of the body model or of surrogates: a caller describes its
//! design problem through the [`Problem`] trait (variables with bounds or levels, objectives
//! to minimise, constraints `g(x) ≤ 0`) and gets back a [`Population`].
//!
//! ```
//! use exodyn_optim::{nsga2, Nsga2Settings, test_problems::Zdt1};
//! let result = nsga2(&Zdt1::new(10), &Nsga2Settings { pop_size: 40, generations: 20, ..Default::default() })?;
//! assert_eq!(result.members.len(), 40);
//! # Ok::<(), exodyn_optim::error::OptimError>(())
//! ```

pub mod candidates;
pub mod enumerate;
pub mod error;
pub mod hypervolume;
pub mod nsga2;
pub mod polynomial_mutation;
pub mod population;
pub mod problem;
pub mod sbx;
pub mod sorting;
pub mod test_problems;

pub use candidates::{Goal, Importance, ObjectiveKind, Ranked, select_candidates};
pub use enumerate::{enumerate_levels, grid_size};
pub use error::OptimError;
pub use hypervolume::hypervolume;
pub use nsga2::{Nsga2Settings, nsga2};
pub use population::{Individual, Population};
pub use problem::{Problem, VarKind, Variable};
pub use sorting::{constrained_dominates, crowding_distance, dominates, non_dominated_sort};
