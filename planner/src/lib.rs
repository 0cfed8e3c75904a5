//! The planner shared by `ladfn` and `ours` (paper section IV): Bernstein
//! polynomial trajectories in an ego-centred Frenet frame, a batch
//! non-convex optimizer, and CEM around it. Pure maths: it knows nothing of
//! the simulator (the agents turn a plan into a control).

#![warn(missing_docs)]

pub mod batch;
pub mod bernstein;
pub mod cem;
mod gemm;
mod lane_product;
mod projection;
mod simd;

pub use batch::{Obstacle, Problem, Weights};
pub use cem::{CemPlanner, Plan, PlannerConfig, TracePoint, Trajectory};
