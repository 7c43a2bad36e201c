//! Block *robot*: the simulated biped — forward dynamics of eq. (1), a fixed-step integrator,
//! and the exchange of the legs at touch-down.

pub(crate) mod contact;
pub(crate) mod floating;
pub(crate) mod floor;
pub(crate) mod ldlt;
pub(crate) mod perturbed;
pub(crate) mod plant;
pub(crate) mod touch_down;
