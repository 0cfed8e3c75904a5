//! The planner shared by `ladfn` and `ours` (paper section IV): Bernstein
//! polynomial trajectories in the Frenet frame, a batch non-convex optimizer,
//! CEM around it, and tracking of the chosen trajectory.

pub mod batch;
pub mod bernstein;
pub mod cem;
pub mod tracking;

pub use batch::{Obstacle, Problem, Weights};
pub use cem::{CemPlanner, Plan, PlannerConfig, Trajectory};
