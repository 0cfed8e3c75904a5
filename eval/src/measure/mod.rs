//! What an episode's numbers are, and the statistics over episodes.

pub mod comparison;
pub mod drift;
pub mod feature_classes;
pub mod groups;
pub mod metrics;
pub mod stats;
pub mod summary;
pub mod tally;
