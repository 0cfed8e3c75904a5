//! Small pieces every drbench crate may use without depending on another:
//! a content hash and keyed random numbers, the two things that make runs
//! reproducible byte for byte.

#![warn(missing_docs)]

pub mod hash;
pub mod rng;

pub use hash::{fnv1a, fnv1a_continue};
pub use rng::KeyedRng;
