//! The experiment of paper sec. 6: scenario files, the closed-loop simulation of controller and
//! robot, and the summary of a run.

pub mod run;
pub mod scenario;
pub mod summary;
