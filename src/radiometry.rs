//! Radiometric value types: radiance and irradiance are different quantities and different
//! types, so the paper's eq. 12/14 mistake of adding an irradiance to a radiance (physics.md
//! E5) cannot compile.
//!
//! Units: every value is linear Rec. 709 RGB, scaled photometrically, so that the luminance
//! Y = 0.2126 R + 0.7152 G + 0.0722 B of a [`Radiance`] is in cd m⁻² and that of an
//! [`Irradiance`] is in lux (lm m⁻²). The physics is linear, so any consistent scale works; this
//! one lets a user state the weather in the units a light meter reads.

use std::ops::{Add, AddAssign, Mul};

/// A linear RGB triple in f64: a spectral factor (albedo, transmittance, coefficient) or the
/// payload of a radiometric quantity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rgb(pub [f64; 3]);

impl Rgb {
    pub const ZERO: Rgb = Rgb([0.0; 3]);
    pub const ONE: Rgb = Rgb([1.0; 3]);

    pub const fn new(r: f64, g: f64, b: f64) -> Rgb {
        Rgb([r, g, b])
    }

    pub const fn splat(v: f64) -> Rgb {
        Rgb([v; 3])
    }

    /// Applies `f` to each channel.
    pub fn map(self, f: impl Fn(f64) -> f64) -> Rgb {
        Rgb(self.0.map(f))
    }

    /// Combines two triples channel by channel.
    pub fn zip(self, other: Rgb, f: impl Fn(f64, f64) -> f64) -> Rgb {
        Rgb([
            f(self.0[0], other.0[0]),
            f(self.0[1], other.0[1]),
            f(self.0[2], other.0[2]),
        ])
    }

    /// Rec. 709 luminance weights (the Y row of the linear sRGB → XYZ matrix).
    pub fn luminance(self) -> f64 {
        0.2126 * self.0[0] + 0.7152 * self.0[1] + 0.0722 * self.0[2]
    }

    pub fn is_finite(self) -> bool {
        self.0.iter().all(|v| v.is_finite())
    }

    pub fn to_f32(self) -> [f32; 3] {
        self.0.map(|v| v as f32)
    }
}

impl Add for Rgb {
    type Output = Rgb;
    fn add(self, o: Rgb) -> Rgb {
        self.zip(o, |a, b| a + b)
    }
}

impl Mul for Rgb {
    type Output = Rgb;
    fn mul(self, o: Rgb) -> Rgb {
        self.zip(o, |a, b| a * b)
    }
}

impl Mul<f64> for Rgb {
    type Output = Rgb;
    fn mul(self, s: f64) -> Rgb {
        self.map(|a| a * s)
    }
}

macro_rules! radiometric_quantity {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct $name(pub Rgb);

        impl $name {
            pub const ZERO: $name = $name(Rgb::ZERO);

            pub fn rgb(self) -> Rgb {
                self.0
            }
        }

        impl Add for $name {
            type Output = $name;
            fn add(self, o: $name) -> $name {
                $name(self.0 + o.0)
            }
        }

        impl AddAssign for $name {
            fn add_assign(&mut self, o: $name) {
                self.0 = self.0 + o.0;
            }
        }

        /// Scaling by a dimensionless factor (a transmittance, a reflectance).
        impl Mul<f64> for $name {
            type Output = $name;
            fn mul(self, s: f64) -> $name {
                $name(self.0 * s)
            }
        }

        /// Scaling by a dimensionless spectral factor, channel by channel.
        impl Mul<Rgb> for $name {
            type Output = $name;
            fn mul(self, s: Rgb) -> $name {
                $name(self.0 * s)
            }
        }
    };
}

radiometric_quantity!(
    /// Radiance L [cd m⁻² per channel; physically W m⁻² sr⁻¹].
    Radiance
);
radiometric_quantity!(
    /// Irradiance E on a stated plane [lux per channel; physically W m⁻²].
    Irradiance
);

impl Irradiance {
    /// Radiance of a Lambertian reflector of albedo ρ under this irradiance: L = ρE/π
    /// (the 1/π the paper's eq. 15 leaves out, physics.md E4).
    pub fn lambertian_radiance(self, albedo: Rgb) -> Radiance {
        Radiance(self.0 * albedo * std::f64::consts::FRAC_1_PI)
    }

    /// Radiance of a uniform source of this normal irradiance spread over `solid_angle_sr`
    /// (the sun disk: L = E⊥/Ω, physics.md §6.1).
    pub fn spread_over(self, solid_angle_sr: f64) -> Radiance {
        Radiance(self.0 * (1.0 / solid_angle_sr))
    }
}

impl Radiance {
    /// Irradiance on a plane from this radiance arriving over a solid angle dω at cosine
    /// `cos_theta` to the plane's normal: dE = L cosθ dω.
    pub fn over_solid_angle(self, cos_theta: f64, solid_angle_sr: f64) -> Irradiance {
        Irradiance(self.0 * (cos_theta * solid_angle_sr))
    }
}
