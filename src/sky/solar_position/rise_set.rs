//! Sunrise and sunset on a local date: the instants the sun's upper limb crosses the
//! horizon, its centre's topocentric elevation (without refraction) at −(0.26667° + 0.5667°)
//! = −0.8334°, the standard refraction at the horizon (as Reda & Andreas 2004, Appendix A.2,
//! define them). Found from the position itself rather than A.2's interpolation: the day is
//! scanned every ten minutes and each crossing bisected to 0.01 s, so a day with the sun
//! grazing the horizon (high latitudes) is handled by the same code.

use super::{HORIZON_REFRACTION_DEG, Instant, Observer, SUN_RADIUS_DEG, solar_position};

/// Seconds between the scan's samples.
const SCAN_STEP_S: f64 = 600.0;

/// The sun's crossings of the horizon on one local date, in seconds after local midnight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiseSet {
    /// The first rising of the date, if the sun rises on it.
    pub sunrise_s: Option<f64>,
    /// The last setting of the date, if the sun sets on it.
    pub sunset_s: Option<f64>,
    /// With neither: whether the sun stays up (polar day) or down (polar night) all day.
    pub up_all_day: bool,
}

/// The elevation sunrise and sunset are defined by [°].
pub const RISE_SET_ELEVATION_DEG: f64 = -(SUN_RADIUS_DEG + HORIZON_REFRACTION_DEG);

/// Sunrise and sunset for `observer` on the local date whose midnight is `local_midnight`
/// (the instant of 00:00 local time).
pub fn rise_and_set(observer: &Observer, local_midnight: Instant) -> RiseSet {
    let above = |s: f64| {
        solar_position(observer, local_midnight.plus_seconds(s)).true_elevation_deg
            - RISE_SET_ELEVATION_DEG
    };
    let crossing = |mut low: f64, mut high: f64| {
        let rising = above(low) < 0.0;
        while high - low > 0.01 {
            let middle = 0.5 * (low + high);
            if (above(middle) < 0.0) == rising {
                low = middle;
            } else {
                high = middle;
            }
        }
        0.5 * (low + high)
    };
    let (mut sunrise_s, mut sunset_s) = (None, None);
    let steps = (86_400.0 / SCAN_STEP_S) as usize;
    let mut previous = above(0.0);
    let start_up = previous >= 0.0;
    for step in 1..=steps {
        let t = step as f64 * SCAN_STEP_S;
        let now = above(t);
        if previous < 0.0 && now >= 0.0 && sunrise_s.is_none() {
            sunrise_s = Some(crossing(t - SCAN_STEP_S, t));
        }
        if previous >= 0.0 && now < 0.0 {
            sunset_s = Some(crossing(t - SCAN_STEP_S, t));
        }
        previous = now;
    }
    RiseSet {
        sunrise_s,
        sunset_s,
        up_all_day: sunrise_s.is_none() && sunset_s.is_none() && start_up,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn golden() -> Observer {
        Observer {
            latitude_deg: 39.742476,
            longitude_deg: -105.1786,
            elevation_m: 1830.14,
            pressure_hpa: 820.0,
            temperature_c: 11.0,
        }
    }

    /// The paper's example date: its implementation gives sunrise 06:12:43 local time
    /// (−07:00) by Appendix A.2 (stated to ±30 s); the scan agrees within 10 s. (The sunset
    /// is checked against a second algorithm in tests/solar_position.rs.)
    #[test]
    fn the_papers_sunrise() {
        let midnight = Instant::from_utc(2003, 10, 17, 7.0 * 3600.0, 67.0);
        let day = rise_and_set(&golden(), midnight);
        let rise = day.sunrise_s.expect("a sunrise");
        let set = day.sunset_s.expect("a sunset");
        assert!(
            (rise - (6.0 * 3600.0 + 12.0 * 60.0 + 43.0)).abs() < 10.0,
            "rise {rise}"
        );
        let noon = solar_position(&golden(), midnight.plus_seconds(0.5 * (rise + set)));
        assert!(noon.true_elevation_deg > 30.0);
    }

    /// Beyond the polar circles: Tromsø (69.65° N) has midnight sun at the June solstice and
    /// polar night at the December one.
    #[test]
    fn polar_day_and_polar_night() {
        let tromso = Observer {
            latitude_deg: 69.65,
            longitude_deg: 18.96,
            elevation_m: 0.0,
            pressure_hpa: 1013.25,
            temperature_c: 5.0,
        };
        let june = rise_and_set(&tromso, Instant::from_utc(2026, 6, 20, 22.0 * 3600.0, 69.0));
        assert_eq!(
            (june.sunrise_s, june.sunset_s, june.up_all_day),
            (None, None, true)
        );
        let december = rise_and_set(
            &tromso,
            Instant::from_utc(2026, 12, 20, 23.0 * 3600.0, 69.0),
        );
        assert_eq!(
            (december.sunrise_s, december.sunset_s, december.up_all_day),
            (None, None, false)
        );
    }
}
