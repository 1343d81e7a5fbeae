//! The sun's position (issue #19) against a second published algorithm: Meeus (1998),
//! "Astronomical Algorithms", ch. 25's low-accuracy solar coordinates (about 0.01°), over a
//! year of hours at sites from the tropics to the Arctic; and the sunrise/sunset instants
//! found by the scan, at which the second algorithm must put the sun's centre at the
//! defining elevation.

use aquatint::sky::solar_position::{Instant, Observer, RiseSet, rise_and_set, solar_position};

/// The sun's geocentric elevation and azimuth (from north, eastward) [°], by Meeus ch. 25.
fn meeus(observer: &Observer, julian_day: f64) -> (f64, f64) {
    let t = (julian_day - 2_451_545.0) / 36_525.0;
    let l0 = 280.46646 + 36000.76983 * t + 0.0003032 * t * t;
    let m = (357.52911 + 35999.05029 * t - 0.0001537 * t * t).to_radians();
    let c = (1.914602 - 0.004817 * t - 0.000014 * t * t) * m.sin()
        + (0.019993 - 0.000101 * t) * (2.0 * m).sin()
        + 0.000289 * (3.0 * m).sin();
    let omega = (125.04 - 1934.136 * t).to_radians();
    let lambda = (l0 + c - 0.00569 - 0.00478 * omega.sin()).to_radians();
    let epsilon0 =
        23.0 + (26.0 + (21.448 - t * (46.815 + t * (0.00059 - 0.001813 * t))) / 60.0) / 60.0;
    let epsilon = (epsilon0 + 0.00256 * omega.cos()).to_radians();
    let declination = (epsilon.sin() * lambda.sin()).asin();
    let right_ascension = (epsilon.cos() * lambda.sin()).atan2(lambda.cos());
    let sidereal = 280.46061837 + 360.98564736629 * (julian_day - 2_451_545.0);
    let hour = (sidereal + observer.longitude_deg).to_radians() - right_ascension;
    let phi = observer.latitude_deg.to_radians();
    let elevation =
        (phi.sin() * declination.sin() + phi.cos() * declination.cos() * hour.cos()).asin();
    let azimuth = hour
        .sin()
        .atan2(hour.cos() * phi.sin() - declination.tan() * phi.cos())
        .to_degrees()
        + 180.0;
    (elevation.to_degrees(), azimuth.rem_euclid(360.0))
}

fn sites() -> Vec<Observer> {
    [
        (39.742476, -105.1786, 1830.14), // Golden, Colorado (the SPA paper's)
        (51.4779, -0.0015, 46.0),        // Greenwich
        (-33.8688, 151.2093, 0.0),       // Sydney
        (1.29, 103.85, 15.0),            // Singapore
        (69.65, 18.96, 0.0),             // Tromsø
    ]
    .into_iter()
    .map(|(latitude_deg, longitude_deg, elevation_m)| Observer {
        latitude_deg,
        longitude_deg,
        elevation_m,
        pressure_hpa: 1013.25,
        temperature_c: 10.0,
    })
    .collect()
}

/// Every 7 hours through 2026 (1 252 instants a site, all hours of the day reached): the
/// true (unrefracted) elevation within 0.02° and, with the sun more than 1° from the
/// zenith, the azimuth within 0.02°/cos(elevation), of Meeus's. The topocentric parallax
/// (at most 0.0024°) is inside that.
#[test]
fn a_year_agrees_with_a_second_algorithm() {
    let mut worst = (0.0f64, 0.0f64);
    for site in sites() {
        let start = Instant::from_utc(2026, 1, 1, 0.0, 69.0);
        for step in 0..1252 {
            let instant = start.plus_seconds(step as f64 * 7.0 * 3600.0);
            let sun = solar_position(&site, instant);
            let (elevation, azimuth) = meeus(&site, instant.julian_day_ut);
            let de = (sun.true_elevation_deg - elevation).abs();
            assert!(
                de < 0.02,
                "{site:?} at JD {}: elevation {} against {elevation}",
                instant.julian_day_ut,
                sun.true_elevation_deg
            );
            worst.0 = worst.0.max(de);
            if elevation < 89.0 {
                let mut da = (sun.azimuth_deg - azimuth).abs();
                da = da.min(360.0 - da) * elevation.to_radians().cos();
                assert!(
                    da < 0.02,
                    "{site:?} at JD {}: azimuth {} against {azimuth}",
                    instant.julian_day_ut,
                    sun.azimuth_deg
                );
                worst.1 = worst.1.max(da);
            }
        }
    }
    eprintln!(
        "worst differences: elevation {:.4}°, azimuth (× cos e) {:.4}°",
        worst.0, worst.1
    );
}

/// At each sunrise and sunset the scan finds (every 13th day of 2026 at the sites with a
/// day and a night), Meeus's algorithm puts the sun's centre at −0.8334° within 0.02°.
#[test]
fn sunrise_and_sunset_are_where_a_second_algorithm_puts_the_limb_on_the_horizon() {
    let mut checked = 0;
    for site in sites() {
        for day in (0..365).step_by(13) {
            // Local midnight in the site's mean solar time (longitude/15 h from UTC).
            let midnight = Instant::from_utc(2026, 1, 1, -site.longitude_deg / 15.0 * 3600.0, 69.0)
                .plus_seconds(day as f64 * 86_400.0);
            let RiseSet {
                sunrise_s,
                sunset_s,
                ..
            } = rise_and_set(&site, midnight);
            for s in [sunrise_s, sunset_s].into_iter().flatten() {
                let (elevation, _) = meeus(&site, midnight.plus_seconds(s).julian_day_ut);
                assert!(
                    (elevation + 0.83337).abs() < 0.02,
                    "{site:?}, day {day}: at {s} s the sun is {elevation}° high"
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 200, "{checked} crossings");
}

const CAMERA: &str = "[camera]\nposition_m = [0.0, 0.0, 2.0]\nlook_at_m = [0.0, 10.0, 0.0]\n";

/// A scene given a place and a local time gets the SPA's sun: the paper's example through
/// the scene file (`[site]` + `[sun] date_time`).
#[test]
fn a_scene_with_a_date_and_a_site_gets_the_papers_sun() {
    let text = format!(
        "{CAMERA}[site]\nlatitude_deg = 39.742476\nlongitude_deg = -105.1786\nelevation_m = 1830.14\n\
         pressure_hpa = 820.0\ntemperature_c = 11.0\n\
         [sun]\ndate_time = \"2003-10-17T12:30:30-07:00\"\ndelta_t_s = 67.0\n"
    );
    let scene = aquatint::scene::parse_scene(&text, std::path::Path::new("golden.toml")).unwrap();
    assert!(
        (scene.sun.zenith_deg - 50.11162).abs() < 1e-5,
        "{}",
        scene.sun.zenith_deg
    );
    assert!(
        (scene.sun.azimuth_deg - 194.34024).abs() < 1e-5,
        "{}",
        scene.sun.azimuth_deg
    );
    let time = scene.sun.time.as_ref().expect("the time is kept");
    assert_eq!(time.text, "2003-10-17T12:30:30-07:00");
    // Without pressure the standard atmosphere's at the elevation is used.
    let text = format!(
        "{CAMERA}[site]\nlatitude_deg = 51.5\nlongitude_deg = -0.12\nelevation_m = 1000.0\n\
         [sun]\ndate_time = \"2026-06-21T13:00:00+01:00\"\n"
    );
    let scene = aquatint::scene::parse_scene(&text, std::path::Path::new("london.toml")).unwrap();
    assert!((scene.site.unwrap().pressure_hpa - 898.76).abs() < 0.05);
    // Near noon at midsummer in London the sun is 62° high in the south.
    assert!(
        (scene.sun.zenith_deg - 28.0).abs() < 0.5,
        "{}",
        scene.sun.zenith_deg
    );
    assert!(
        (scene.sun.azimuth_deg - 180.0).abs() < 10.0,
        "{}",
        scene.sun.azimuth_deg
    );
}

/// Bad input names the field and its line.
#[test]
fn a_date_without_a_site_or_with_angles_or_without_a_zone_is_refused_by_name() {
    for (extra, field, line, says) in [
        (
            "[sun]\ndate_time = \"2026-06-21T18:30:00+01:00\"\n",
            "sun.date_time",
            5,
            "needs [site]",
        ),
        (
            "[site]\nlatitude_deg = 51.5\nlongitude_deg = 0.0\n[sun]\ndate_time = \"2026-06-21T18:30:00\"\n",
            "sun.date_time",
            8,
            "no zone",
        ),
        (
            "[site]\nlatitude_deg = 51.5\nlongitude_deg = 0.0\n[sun]\ndate_time = \"2026-06-21T18:30:00Z\"\nzenith_deg = 40.0\n",
            "sun.zenith_deg",
            9,
            "not both",
        ),
        (
            "[site]\nlatitude_deg = 51.5\n",
            "site.longitude_deg",
            4,
            "needs longitude_deg",
        ),
        (
            "[site]\nlatitude_deg = 95.0\nlongitude_deg = 0.0\n",
            "site.latitude_deg",
            5,
            "",
        ),
        (
            "[sun]\nzenith_deg = 40.0\ndelta_t_s = 60.0\n",
            "sun.delta_t_s",
            6,
            "only with date_time",
        ),
    ] {
        let text = format!("{CAMERA}{extra}");
        let error =
            aquatint::scene::parse_scene(&text, std::path::Path::new("bad.toml")).expect_err(extra);
        assert_eq!(error.field.as_deref(), Some(field), "{extra}: {error}");
        assert_eq!(error.line, Some(line), "{extra}: {error}");
        assert!(error.message.contains(says), "{extra}: {error}");
    }
}

/// `aquatint sun --json` answers the paper's case with the field names; a bad date
/// exits with 1 and says what is wrong.
#[test]
fn the_sun_command_answers_the_papers_case() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_aquatint"))
        .args([
            "sun",
            "--latitude",
            "39.742476",
            "--longitude",
            "-105.1786",
            "--elevation-m",
            "1830.14",
            "--date-time",
            "2003-10-17T12:30:30-07:00",
            "--pressure-hpa",
            "820",
            "--temperature-c",
            "11",
            "--delta-t-s",
            "67",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let number = |key: &str| {
        report[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{key}: {report}"))
    };
    assert!((number("zenith_deg") - 50.11162).abs() < 1e-5);
    assert!((number("azimuth_deg") - 194.34024).abs() < 1e-5);
    let sunrise = report["sunrise"].as_str().unwrap();
    assert!(
        sunrise.starts_with("2003-10-17T06:12:") && sunrise.ends_with("-07:00"),
        "{sunrise}"
    );
    assert!(
        report["sunset"]
            .as_str()
            .unwrap()
            .starts_with("2003-10-17T17:")
    );
    for key in [
        "direct_normal_illuminance_lux",
        "diffuse_horizontal_illuminance_lux",
        "sun_cct_k",
    ] {
        assert!(
            report.get(key).is_some(),
            "{key} is reported (null until the sky model)"
        );
    }

    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_aquatint"))
        .args([
            "sun",
            "--latitude",
            "51.5",
            "--longitude",
            "0",
            "--date-time",
            "2026-06-21T18:30",
        ])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.contains("--date-time") && stderr.contains("HH:MM:SS"),
        "{stderr}"
    );
}
