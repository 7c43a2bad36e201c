//! Block *robot*: the simulated biped — forward dynamics of eq. (1), a fixed-step integrator,
//! and the exchange of the legs at touch-down.

pub mod ldlt;
pub mod plant;
pub mod touch_down;
