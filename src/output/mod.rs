//! What `walk` writes: trajectory.csv, the figures of sec. 6, walk.html.

pub mod animation;
pub mod csv;
pub mod figures;
