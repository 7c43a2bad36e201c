//! What `walk` writes.

pub mod csv;
