//! Meshes, materials and the transforms between frames. Nothing here knows about light.

pub mod material;
pub mod mesh;
pub mod transform;

pub use material::{Material, Texture, Wrap};
pub use mesh::{Mesh, Model, ModelStats};
