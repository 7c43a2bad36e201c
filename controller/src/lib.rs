//! # controller
//!
//! The walking controller of Kondak & Hommel, "Control Algorithm for Stable Walking of Biped
//! Robots" (Fig. 2), on model functions generated at build time from `models/*.toml`, and the
//! simulated robot.
//!
//! Data flow: `models/*.toml` → `build.rs` (biped-codegen, Symbolica) → [`models`] (generated
//! functions behind [`model::BipedModel`]) → [`blocks`] (one file per block of Fig. 2) →
//! [`controller::Controller`] (one tick) → [`robot`] (the simulated biped) →
//! [`simulation`] (scenario, run, summary).

#![deny(missing_docs)]
// Index loops read like the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is meant: it is true for NaN, which must count as "not positive".
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod blocks;
pub mod controller;
pub mod error;
pub mod model;
pub mod models;
pub mod robot;
pub mod simulation;
pub mod trig;
