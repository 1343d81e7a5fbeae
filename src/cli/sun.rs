//! `aquatint sun`: where the sun is for a place and a local time (NREL's SPA,
//! `sky::solar_position`), and the date's sunrise and sunset.

use aquatint::scene::date_time::{DateTime, parse_date_time};
use aquatint::sky::solar_position::{
    DEFAULT_DELTA_T_S, Instant, Observer, rise_and_set, solar_position, standard_pressure_hpa,
};
use clap::Args;
use serde_json::json;

#[derive(Args, Debug)]
pub struct SunArgs {
    /// Latitude [°], north positive.
    #[arg(long, allow_hyphen_values = true)]
    latitude: f64,
    /// Longitude [°], east positive.
    #[arg(long, allow_hyphen_values = true)]
    longitude: f64,
    /// Height above sea level [m].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    elevation_m: f64,
    /// Local date and time with its UTC offset (RFC 3339), e.g. 2026-06-21T18:30:00+01:00.
    #[arg(long)]
    date_time: String,
    /// Annual mean pressure [hPa] for the refraction (default: the standard atmosphere's at
    /// the elevation).
    #[arg(long)]
    pressure_hpa: Option<f64>,
    /// Annual mean temperature [°C] for the refraction.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    temperature_c: f64,
    /// TT − UT [s].
    #[arg(long, default_value_t = DEFAULT_DELTA_T_S, allow_hyphen_values = true)]
    delta_t_s: f64,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// A local time of day on `date` as RFC 3339 (to the second, in the date's own offset).
fn local_time(date: &DateTime, seconds_of_day: f64) -> String {
    let s = seconds_of_day.round().clamp(0.0, 86_399.0) as u32;
    let offset = date.offset_s.unsigned_abs();
    let sign = if date.offset_s < 0 { '-' } else { '+' };
    format!(
        "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}{sign}{:02}:{:02}",
        date.year,
        date.month,
        date.day,
        s / 3600,
        s / 60 % 60,
        s % 60,
        offset / 3600,
        offset / 60 % 60
    )
}

pub fn run(args: SunArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        (-90.0..=90.0).contains(&args.latitude),
        "--latitude {}: not within −90…90°",
        args.latitude
    );
    anyhow::ensure!(
        (-180.0..=180.0).contains(&args.longitude),
        "--longitude {}: not within −180…180°",
        args.longitude
    );
    anyhow::ensure!(
        (-500.0..=9000.0).contains(&args.elevation_m),
        "--elevation-m {}: not within −500…9000 m",
        args.elevation_m
    );
    anyhow::ensure!(
        (-90.0..=60.0).contains(&args.temperature_c),
        "--temperature-c {}: not within −90…60 °C",
        args.temperature_c
    );
    anyhow::ensure!(
        (-100.0..=200.0).contains(&args.delta_t_s),
        "--delta-t-s {}: not within −100…200 s",
        args.delta_t_s
    );
    let pressure_hpa = args
        .pressure_hpa
        .unwrap_or_else(|| standard_pressure_hpa(args.elevation_m));
    anyhow::ensure!(
        (100.0..=1100.0).contains(&pressure_hpa),
        "--pressure-hpa {pressure_hpa}: not within 100…1100 hPa"
    );
    let date = parse_date_time(&args.date_time).map_err(|e| anyhow::anyhow!("--date-time {e}"))?;
    anyhow::ensure!(
        date.year <= 6000,
        "--date-time: the solar position algorithm covers the years −2000 to 6000"
    );
    let observer = Observer {
        latitude_deg: args.latitude,
        longitude_deg: args.longitude,
        elevation_m: args.elevation_m,
        pressure_hpa,
        temperature_c: args.temperature_c,
    };
    let instant = Instant::from_utc(
        date.year,
        date.month,
        date.day,
        date.utc_seconds_of_day(),
        args.delta_t_s,
    );
    let sun = solar_position(&observer, instant);
    let midnight = Instant::from_utc(
        date.year,
        date.month,
        date.day,
        -f64::from(date.offset_s),
        args.delta_t_s,
    );
    let day = rise_and_set(&observer, midnight);
    let sunrise = day.sunrise_s.map(|s| local_time(&date, s));
    let sunset = day.sunset_s.map(|s| local_time(&date, s));
    let polar = match (sunrise.is_none() && sunset.is_none(), day.up_all_day) {
        (false, _) => None,
        (true, true) => Some("the sun stays above the horizon all day"),
        (true, false) => Some("the sun stays below the horizon all day"),
    };
    let not_yet = "need the physical sky model (issue #19 item 2), not built yet";
    if args.json {
        let report = json!({
            "date_time": args.date_time,
            "latitude_deg": args.latitude,
            "longitude_deg": args.longitude,
            "elevation_m": args.elevation_m,
            "pressure_hpa": pressure_hpa,
            "temperature_c": args.temperature_c,
            "delta_t_s": args.delta_t_s,
            "algorithm": "NREL SPA (Reda & Andreas 2004)",
            "zenith_deg": sun.zenith_deg,
            "azimuth_deg": sun.azimuth_deg,
            "elevation_deg": 90.0 - sun.zenith_deg,
            "true_elevation_deg": sun.true_elevation_deg,
            "distance_au": sun.distance_au,
            "sunrise": sunrise,
            "sunset": sunset,
            "polar": polar,
            "direct_normal_illuminance_lux": null,
            "diffuse_horizontal_illuminance_lux": null,
            "sun_cct_k": null,
            "notes": [format!("direct_normal_illuminance_lux, diffuse_horizontal_illuminance_lux and sun_cct_k {not_yet}")],
        });
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "{} at {:.6}°, {:.6}°, {} m ({pressure_hpa:.1} hPa, {} °C, ΔT {} s):",
            args.date_time,
            args.latitude,
            args.longitude,
            args.elevation_m,
            args.temperature_c,
            args.delta_t_s
        );
        println!(
            "  zenith {:.5}° (elevation {:.5}°, refraction included), azimuth {:.5}° from north",
            sun.zenith_deg,
            90.0 - sun.zenith_deg,
            sun.azimuth_deg
        );
        match polar {
            Some(text) => println!("  {text}"),
            None => println!(
                "  sunrise {}, sunset {}",
                sunrise.as_deref().unwrap_or("none this date"),
                sunset.as_deref().unwrap_or("none this date")
            ),
        }
        println!("  illuminance and the sun's colour {not_yet}");
    }
    Ok(())
}
