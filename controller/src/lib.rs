//! # controller
//!
//! The walking controller of Kondak & Hommel, "Control Algorithm for Stable Walking of Biped
//! Robots" (Fig. 2), on model functions generated at build time from `models/*.toml`, and the
//! simulated robot.

#![deny(missing_docs)]

pub mod model;
pub mod models;
