//! The paper's single-rigid-body model: rotations, dynamics and parameters.

pub mod friction;
pub mod legs;
pub mod params;
pub mod rotation;
pub mod scale;
pub mod srb;
