//! Small numerical tools shared by the physics: quadrature rules.

pub mod gauss_rule;
pub mod quadrature;
