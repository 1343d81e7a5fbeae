//! Fresnel reflection and transmission at a flat air–water interface (paper eqs. 9 and 11).
//!
//! Departures from the paper:
//! - eq. 11 (reflectance) is evaluated in the cosine form, not the tan/sin angle form, which is
//!   0/0 at normal incidence (physics.md §1.3, hard case #1);
//! - eq. 9 (transmittance) is *not* used as printed: its prefactor n cosθi/cosθj is upside down
//!   (erratum E1; T + R = 0.70 at 45°). Transmittance is T = 1 − R, which is the textbook
//!   power transmittance and conserves energy at every angle.
//!
//! Directions: `cos_incident` is the cosine between the incident ray and the surface normal on
//! the incident side, and `eta` = n_transmitted / n_incident (air → water: η = n; water → air:
//! η = 1/n). Reciprocity holds by construction: the pair (θi in air, θj in water) gives the
//! same R from either side.

/// Unpolarised Fresnel reflectance R for light arriving at `cos_incident` (clamped to [0, 1])
/// on an interface of relative index `eta`. Returns exactly 1 for total internal reflection
/// and for grazing incidence (hard cases #2, #3).
pub fn reflectance(cos_incident: f64, eta: f64) -> f64 {
    let ci = cos_incident.clamp(0.0, 1.0);
    let sin2_t = (1.0 - ci * ci) / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let ct = (1.0 - sin2_t).sqrt();
    let rs = (ci - eta * ct) / (ci + eta * ct);
    let rp = (eta * ci - ct) / (eta * ci + ct);
    let r = 0.5 * (rs * rs + rp * rp);
    // At ci = 0 the two ratios are exactly ±1, so r = 1; elsewhere r < 1 already.
    r.min(1.0)
}

/// Transmittance T = 1 − R (replaces the printed eq. 9, erratum E1).
pub fn transmittance(cos_incident: f64, eta: f64) -> f64 {
    1.0 - reflectance(cos_incident, eta)
}

/// Cosine of the transmitted angle by Snell's law, or `None` under total internal reflection.
pub fn refracted_cosine(cos_incident: f64, eta: f64) -> Option<f64> {
    let ci = cos_incident.clamp(0.0, 1.0);
    let sin2_t = (1.0 - ci * ci) / (eta * eta);
    (sin2_t < 1.0).then(|| (1.0 - sin2_t).sqrt())
}

/// Diffuse (cosine-weighted hemispherical) reflectance ∫₀¹ R(μ) 2μ dμ: 0.0664 from air and
/// 0.4746 from water (η = 1/1.333), physics.md §1.3. Adaptive quadrature: from water the
/// integrand has a kink at the critical angle.
pub fn diffuse_reflectance(eta: f64) -> f64 {
    crate::numeric::quadrature::integrate_adaptive(0.0, 1.0, 1e-12, &|mu: f64| {
        2.0 * mu * reflectance(mu, eta)
    })
}

/// The refracted direction of propagation for a ray travelling along `incident` (unit) into
/// a surface of unit normal `normal` (on the incident side), relative index η = n_t/n_i;
/// `None` under total internal reflection.
pub fn refract(incident: glam::DVec3, normal: glam::DVec3, eta: f64) -> Option<glam::DVec3> {
    let cos_incident = (-incident.dot(normal)).clamp(0.0, 1.0);
    let cos_transmitted = refracted_cosine(cos_incident, eta)?;
    let ratio = 1.0 / eta;
    Some(incident * ratio + normal * (ratio * cos_incident - cos_transmitted))
}

/// Normal-incidence reflectance ((η − 1)/(η + 1))².
pub fn normal_reflectance(eta: f64) -> f64 {
    let r = (eta - 1.0) / (eta + 1.0);
    r * r
}

#[cfg(test)]
mod tests {
    use super::*;

    const N: f64 = 1.333;

    fn cos_deg(deg: f64) -> f64 {
        deg.to_radians().cos()
    }

    #[test]
    fn normal_incidence_matches_closed_form_both_directions() {
        // Hard case #1: R = ((n−1)/(n+1))², T = 4n/(n+1)², no NaN.
        let r0 = ((N - 1.0) / (N + 1.0)).powi(2);
        assert!((reflectance(1.0, N) - r0).abs() < 1e-15);
        assert!((reflectance(1.0, 1.0 / N) - r0).abs() < 1e-15);
        assert!((transmittance(1.0, N) - 4.0 * N / (N + 1.0).powi(2)).abs() < 1e-15);
        assert!((reflectance(1.0, N) - 0.020373).abs() < 5e-7);
    }

    #[test]
    fn forty_five_degrees_from_air() {
        // physics.md §1.2 table: R(45°) = 0.027898, and the E1 regression T = 0.972102.
        assert!((reflectance(cos_deg(45.0), N) - 0.027898).abs() < 5e-7);
        assert!((transmittance(cos_deg(45.0), N) - 0.972102).abs() < 5e-7);
    }

    #[test]
    fn table_values_of_physics_md() {
        for (deg, r) in [
            (10.0, 0.020384),
            (30.0, 0.021436),
            (60.0, 0.059691),
            (70.0, 0.133475),
            (80.0, 0.347917),
            (89.0, 0.896276),
        ] {
            assert!(
                (reflectance(cos_deg(deg), N) - r).abs() < 5e-7,
                "{deg}°: {}",
                reflectance(cos_deg(deg), N)
            );
        }
    }

    #[test]
    fn diffuse_reflectances_of_physics_md() {
        assert!((diffuse_reflectance(N) - 0.0664).abs() < 5e-5);
        assert!((diffuse_reflectance(1.0 / N) - 0.4746).abs() < 5e-5);
    }

    #[test]
    fn refraction_obeys_snell_and_stays_in_the_plane_of_incidence() {
        let incident = glam::DVec3::new(0.6, 0.0, -0.8);
        let t = refract(incident, glam::DVec3::Z, N).unwrap();
        assert!((t.length() - 1.0).abs() < 1e-12);
        assert!((0.6 - N * t.x).abs() < 1e-12, "sinθi = n sinθj");
        assert_eq!(t.y, 0.0);
        assert!(t.z < 0.0);
        // From below, past the critical angle: total internal reflection.
        assert!(
            refract(
                glam::DVec3::new(0.9, 0.0, 0.43589).normalize(),
                -glam::DVec3::Z,
                1.0 / N
            )
            .is_none()
        );
    }

    #[test]
    fn grazing_incidence_reflects_everything() {
        // Hard case #2.
        assert_eq!(reflectance(0.0, N), 1.0);
        assert_eq!(transmittance(0.0, N), 0.0);
        assert_eq!(reflectance(0.0, 1.0 / N), 1.0);
        assert_eq!(
            reflectance(-0.3, N),
            1.0,
            "cosines below 0 clamp to grazing"
        );
    }

    #[test]
    fn total_internal_reflection_from_below() {
        // Hard case #3: the critical angle asin(1/n) = 48.61°; continuous approach to R = 1.
        let critical = (1.0 / N).asin();
        assert!((critical.to_degrees() - 48.61).abs() < 0.01);
        for delta in [1e-9, 1e-6, 1e-3] {
            let beyond = reflectance((critical + delta).cos(), 1.0 / N);
            assert_eq!(beyond, 1.0);
            let before = reflectance((critical - delta).cos(), 1.0 / N);
            assert!(before < 1.0 && before.is_finite());
        }
        let near = reflectance((critical - 1e-9).cos(), 1.0 / N);
        assert!(near > 0.99, "R approaches 1 continuously: {near}");
        assert!(refracted_cosine((critical + 1e-6).cos(), 1.0 / N).is_none());
    }

    #[test]
    fn energy_and_reciprocity_over_a_sweep() {
        // Hard case #4: T + R = 1 in both directions; T_aw(θi) = T_wa(θj).
        for i in 0..=900 {
            let theta_i = (i as f64 * 0.1).to_radians();
            let ci = theta_i.cos();
            let r_air = reflectance(ci, N);
            assert!((0.0..=1.0).contains(&r_air));
            assert!((r_air + transmittance(ci, N) - 1.0).abs() <= 1e-15);
            let cj = refracted_cosine(ci, N).expect("air to water never reflects totally");
            let t_water_to_air = transmittance(cj, 1.0 / N);
            assert!(
                (transmittance(ci, N) - t_water_to_air).abs() < 1e-12,
                "reciprocity at {}°",
                i as f64 * 0.1
            );
            let r_water = reflectance(ci, 1.0 / N);
            assert!((r_water + transmittance(ci, 1.0 / N) - 1.0).abs() <= 1e-15);
        }
    }
}
