pub mod equilibrium;
pub mod pressure;
pub mod simulate;
pub mod stability;
pub mod study;
