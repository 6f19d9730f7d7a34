pub mod equilibrium;
pub mod pressure;
pub mod study;
