//! Small numerical tools shared by the physics: quadrature rules, the Bessel function J₀ and
//! a radix-2 FFT.

pub mod bessel;
pub mod fft;
pub mod gauss_rule;
pub mod quadrature;
