//! How well a ranker orders a dataset's offsets, and what the labels allow.

pub mod by_place;
pub mod ceiling;
pub mod choice;
pub mod deletion;
