//! Small numerical tools shared by the physics: quadrature rules.

pub mod quadrature;
