//! What `walk` writes: trajectory.csv, the figures of sec. 6, walk.html; and `sweep`'s
//! stability map.

pub mod animation;
pub mod csv;
pub mod figures;
pub mod map;
