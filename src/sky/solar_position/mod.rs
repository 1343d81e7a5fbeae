//! Where the sun is, for a place and an instant: NREL's Solar Position Algorithm (Reda &
//! Andreas 2004, "Solar position algorithm for solar radiation applications", Solar Energy
//! 76, 577–589; revised 2008), written from the paper's equations (§3.1–3.14, cited per step
//! below). Its stated uncertainty is ±0.0003° for the years −2000 to 6000; the paper's own
//! example (2003-10-17 12:30:30 −07:00, Golden, Colorado) is this module's test to 10⁻⁵°.
//!
//! The topocentric zenith includes the atmospheric refraction of the paper's eq. 42 (Bennett's
//! formula scaled by pressure and temperature), applied only while the sun's upper limb can be
//! above the horizon (e₀ ≥ −(0.26667° + the refraction at the horizon)), as the paper's
//! implementation does.
//!
//! `rise_set` finds sunrise and sunset on a local date from the same position.

mod rise_set;
mod terms;

pub use rise_set::{RiseSet, rise_and_set};

/// The sun's apparent radius [°] the refraction cut-off and sunrise use (the paper's 0.26667°).
pub const SUN_RADIUS_DEG: f64 = 0.26667;
/// The refraction at the horizon [°] (the paper's 0.5667°, 34′).
pub const HORIZON_REFRACTION_DEG: f64 = 0.5667;
/// TT − UT [s] when a scene does not give it: its value in 2024–2026 (IERS Bulletin A: 69.2 s
/// in 2024). A 10 s error moves the sun by under 0.0002°: ΔT enters only through the sun's
/// motion along the ecliptic (about 1° a day), not through the Earth's rotation.
pub const DEFAULT_DELTA_T_S: f64 = 69.0;

/// Where the sun is seen from and under what air.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observer {
    /// Geodetic latitude [°], north positive.
    pub latitude_deg: f64,
    /// Longitude [°], east positive.
    pub longitude_deg: f64,
    /// Height above the ellipsoid [m] (mean sea level is close enough: 100 m moves the sun by
    /// under 0.00001° through the parallax).
    pub elevation_m: f64,
    /// Annual mean local pressure [hPa], for the refraction.
    pub pressure_hpa: f64,
    /// Annual mean local temperature [°C], for the refraction.
    pub temperature_c: f64,
}

/// An instant, as the Julian day in UT and the TT − UT the ephemeris needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instant {
    /// The Julian day in UT (UTC to within 0.9 s).
    pub julian_day_ut: f64,
    /// TT − UT [s].
    pub delta_t_s: f64,
}

impl Instant {
    /// The instant of a civil UTC date and time (Gregorian calendar; eq. 4).
    pub fn from_utc(year: i32, month: u32, day: u32, seconds_of_day: f64, delta_t_s: f64) -> Self {
        let (mut y, mut m) = (f64::from(year), f64::from(month));
        if month < 3 {
            y -= 1.0;
            m += 12.0;
        }
        let day = f64::from(day) + seconds_of_day / 86_400.0;
        let mut jd = (365.25 * (y + 4716.0)).floor() + (30.6001 * (m + 1.0)).floor() + day - 1524.5;
        if jd > 2_299_160.0 {
            let a = (y / 100.0).floor();
            jd += 2.0 - a + (a / 4.0).floor();
        }
        Instant {
            julian_day_ut: jd,
            delta_t_s,
        }
    }

    /// The same clock `seconds` later.
    pub fn plus_seconds(self, seconds: f64) -> Self {
        Instant {
            julian_day_ut: self.julian_day_ut + seconds / 86_400.0,
            ..self
        }
    }
}

/// The sun as the observer sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolarPosition {
    /// Topocentric zenith angle [°], refraction included.
    pub zenith_deg: f64,
    /// Topocentric azimuth [°], from north, clockwise (eastward): the scene's convention.
    pub azimuth_deg: f64,
    /// Topocentric elevation without refraction [°] (e₀, eq. 41).
    pub true_elevation_deg: f64,
    /// Earth–sun distance [AU] (R, eq. 9–11): the sun's irradiance scales as 1/R².
    pub distance_au: f64,
}

fn limit_degrees(degrees: f64) -> f64 {
    degrees.rem_euclid(360.0)
}

fn polynomial(coefficients: &[f64], x: f64) -> f64 {
    coefficients.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

/// Σᵢ (Σ A cos(B + C·JME)) JMEⁱ / 10⁸ (eqs. 9–11): an Earth heliocentric coordinate.
fn earth_series(series: &[&[terms::Term]], jme: f64) -> f64 {
    let sums: Vec<f64> = series
        .iter()
        .map(|terms| terms.iter().map(|[a, b, c]| a * (b + c * jme).cos()).sum())
        .collect();
    polynomial(&sums, jme) / 1e8
}

/// The sun's position for `observer` at `instant` (eqs. 4–47).
pub fn solar_position(observer: &Observer, instant: Instant) -> SolarPosition {
    let jd = instant.julian_day_ut;
    // Eqs. 5–7: the Julian ephemeris day, century and millennium.
    let jc = (jd - 2_451_545.0) / 36_525.0;
    let jde = jd + instant.delta_t_s / 86_400.0;
    let jce = (jde - 2_451_545.0) / 36_525.0;
    let jme = jce / 10.0;

    // §3.2: the Earth's heliocentric longitude, latitude [°] and radius vector [AU].
    let l = limit_degrees(earth_series(&terms::L_SERIES, jme).to_degrees());
    let b = earth_series(&terms::B_SERIES, jme).to_degrees();
    let r = earth_series(&terms::R_SERIES, jme);

    // §3.3: geocentric longitude and latitude.
    let theta = limit_degrees(l + 180.0);
    let beta = -b;

    // §3.4: nutation in longitude and obliquity (eqs. 15–23).
    let x = [
        polynomial(
            &[297.85036, 445_267.111480, -0.0019142, 1.0 / 189_474.0],
            jce,
        ),
        polynomial(
            &[357.52772, 35_999.050340, -0.0001603, -1.0 / 300_000.0],
            jce,
        ),
        polynomial(&[134.96298, 477_198.867398, 0.0086972, 1.0 / 56_250.0], jce),
        polynomial(
            &[93.27191, 483_202.017538, -0.0036825, 1.0 / 327_270.0],
            jce,
        ),
        polynomial(&[125.04452, -1934.136261, 0.0020708, 1.0 / 450_000.0], jce),
    ];
    let (mut delta_psi, mut delta_epsilon) = (0.0, 0.0);
    for (multiples, [a, bb, c, d]) in terms::NUTATION.iter() {
        let argument: f64 = multiples
            .iter()
            .zip(&x)
            .map(|(&k, x)| f64::from(k) * x)
            .sum::<f64>()
            .to_radians();
        delta_psi += (a + bb * jce) * argument.sin();
        delta_epsilon += (c + d * jce) * argument.cos();
    }
    let (delta_psi, delta_epsilon) = (delta_psi / 36e6, delta_epsilon / 36e6);

    // §3.5: the true obliquity of the ecliptic (eqs. 24–25), ε₀ in arcseconds.
    let u = jme / 10.0;
    let epsilon0 = polynomial(
        &[
            84_381.448, -4680.93, -1.55, 1999.25, -51.38, -249.67, -39.05, 7.12, 27.87, 5.79, 2.45,
        ],
        u,
    );
    let epsilon = epsilon0 / 3600.0 + delta_epsilon;

    // §3.6–3.7: aberration and the apparent sun longitude (eqs. 26–27).
    let delta_tau = -20.4898 / (3600.0 * r);
    let lambda = theta + delta_psi + delta_tau;

    // §3.8: apparent sidereal time at Greenwich (eqs. 28–29).
    let nu0 = limit_degrees(
        280.46061837 + 360.98564736629 * (jd - 2_451_545.0) + 0.000387933 * jc * jc
            - jc * jc * jc / 38_710_000.0,
    );
    let nu = nu0 + delta_psi * epsilon.to_radians().cos();

    // §3.9–3.10: geocentric right ascension and declination (eqs. 30–31).
    let (lambda_r, epsilon_r, beta_r) =
        (lambda.to_radians(), epsilon.to_radians(), beta.to_radians());
    let alpha = limit_degrees(
        (lambda_r.sin() * epsilon_r.cos() - beta_r.tan() * epsilon_r.sin())
            .atan2(lambda_r.cos())
            .to_degrees(),
    );
    let delta =
        (beta_r.sin() * epsilon_r.cos() + beta_r.cos() * epsilon_r.sin() * lambda_r.sin()).asin();

    // §3.11: the observer's local hour angle (eq. 32).
    let h = limit_degrees(nu + observer.longitude_deg - alpha).to_radians();

    // §3.12: topocentric right ascension and declination, the parallax (eqs. 33–38).
    let xi = (8.794 / (3600.0 * r)).to_radians();
    let phi = observer.latitude_deg.to_radians();
    let u = (0.99664719 * phi.tan()).atan();
    let height = observer.elevation_m / 6_378_140.0;
    let x_term = u.cos() + height * phi.cos();
    let y_term = 0.99664719 * u.sin() + height * phi.sin();
    let delta_alpha =
        (-x_term * xi.sin() * h.sin()).atan2(delta.cos() - x_term * xi.sin() * h.cos());
    let delta_prime = ((delta.sin() - y_term * xi.sin()) * delta_alpha.cos())
        .atan2(delta.cos() - x_term * xi.sin() * h.cos());

    // §3.13: the topocentric local hour angle (eq. 39).
    let h_prime = h - delta_alpha;

    // §3.14: topocentric elevation, refraction and zenith (eqs. 40–44).
    let e0 = (phi.sin() * delta_prime.sin() + phi.cos() * delta_prime.cos() * h_prime.cos())
        .asin()
        .to_degrees();
    let refraction = if e0 >= -(SUN_RADIUS_DEG + HORIZON_REFRACTION_DEG) {
        (observer.pressure_hpa / 1010.0) * (283.0 / (273.0 + observer.temperature_c)) * 1.02
            / (60.0 * (e0 + 10.3 / (e0 + 5.11)).to_radians().tan())
    } else {
        0.0
    };
    let zenith = 90.0 - (e0 + refraction);

    // §3.15: the topocentric azimuth, from north eastward (eqs. 45–47).
    let gamma = h_prime
        .sin()
        .atan2(h_prime.cos() * phi.sin() - delta_prime.tan() * phi.cos())
        .to_degrees();
    SolarPosition {
        zenith_deg: zenith,
        azimuth_deg: limit_degrees(gamma + 180.0),
        true_elevation_deg: e0,
        distance_au: r,
    }
}

/// The annual mean pressure at `elevation_m` in the standard atmosphere [hPa] (ISO 2533,
/// the troposphere's lapse of 6.5 K/km from 1013.25 hPa): the default where a site gives
/// no pressure.
pub fn standard_pressure_hpa(elevation_m: f64) -> f64 {
    1013.25 * (1.0 - 2.25577e-5 * elevation_m.clamp(-500.0, 11_000.0)).powf(5.25588)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's example (its Table A5.1 inputs; its §4 results): 2003-10-17 12:30:30
    /// −07:00, 39.742476° N, 105.1786° W, 1830.14 m, 820 mbar, 11 °C, ΔT = 67 s →
    /// topocentric zenith 50.11162°, azimuth 194.34024°; JD 2452930.312847, L 24.0182616917°,
    /// R 0.9965422974 AU.
    #[test]
    fn the_papers_example() {
        let observer = Observer {
            latitude_deg: 39.742476,
            longitude_deg: -105.1786,
            elevation_m: 1830.14,
            pressure_hpa: 820.0,
            temperature_c: 11.0,
        };
        let instant = Instant::from_utc(2003, 10, 17, (19.0 * 60.0 + 30.0) * 60.0 + 30.0, 67.0);
        assert!(
            (instant.julian_day_ut - 2_452_930.312847).abs() < 1e-6,
            "{}",
            instant.julian_day_ut
        );
        let sun = solar_position(&observer, instant);
        assert!(
            (sun.zenith_deg - 50.11162).abs() < 1e-5,
            "zenith {}",
            sun.zenith_deg
        );
        assert!(
            (sun.azimuth_deg - 194.34024).abs() < 1e-5,
            "azimuth {}",
            sun.azimuth_deg
        );
        assert!(
            (sun.distance_au - 0.9965422974).abs() < 1e-9,
            "R {}",
            sun.distance_au
        );
    }

    /// The Julian day of the paper's Table 4 dates (eq. 4, Gregorian and Julian calendars).
    #[test]
    fn julian_days_of_the_papers_table() {
        for (year, month, day, expected) in [
            (2000, 1, 1.5f64, 2_451_545.0),
            (1999, 1, 1.0, 2_451_179.5),
            (1987, 1, 27.0, 2_446_822.5),
            (1987, 6, 19.5, 2_446_966.0),
            (1988, 1, 27.0, 2_447_187.5),
            (1988, 6, 19.5, 2_447_332.0),
            (1900, 1, 1.0, 2_415_020.5),
            (1600, 1, 1.0, 2_305_447.5),
            (1600, 12, 31.0, 2_305_812.5),
            (837, 4, 10.3, 2_026_871.8),
            (-1000, 7, 12.5, 1_356_001.0),
            (-4712, 1, 1.5, 0.0),
        ] {
            let whole = day.floor();
            let instant =
                Instant::from_utc(year, month, whole as u32, (day - whole) * 86_400.0, 0.0);
            assert!(
                (instant.julian_day_ut - expected).abs() < 1e-6,
                "{year}-{month}-{day}: {} against {expected}",
                instant.julian_day_ut
            );
        }
    }

    #[test]
    fn the_standard_atmosphere_at_sea_level_and_at_a_kilometre() {
        assert!((standard_pressure_hpa(0.0) - 1013.25).abs() < 1e-9);
        // ISO 2533: 898.76 hPa at 1000 m.
        assert!((standard_pressure_hpa(1000.0) - 898.76).abs() < 0.05);
    }
}
