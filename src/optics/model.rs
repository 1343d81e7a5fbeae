//! Which equations compute the light from inside the water.

use std::str::FromStr;

/// The water model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum WaterModel {
    /// Quasi-single scattering with every correction of physics.md applied.
    Qss,
    /// QSS times the Monte Carlo-calibrated multiple-scattering correction
    /// (`optics::multiple_scattering`); plain QSS where the correction's calibration does not
    /// cover the water. The default.
    #[default]
    QssMultipleScattering,
    /// The paper's eqs. 8, 9, 11, 12, 14 and 15 exactly as printed, for comparison only.
    Paper,
}

impl WaterModel {
    pub const NAMES: &'static [&'static str] = &["qss-ms", "qss", "paper"];

    pub fn name(self) -> &'static str {
        match self {
            WaterModel::Qss => "qss",
            WaterModel::QssMultipleScattering => "qss-ms",
            WaterModel::Paper => "paper",
        }
    }
}

impl FromStr for WaterModel {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "qss" => Ok(WaterModel::Qss),
            "qss-ms" => Ok(WaterModel::QssMultipleScattering),
            "paper" => Ok(WaterModel::Paper),
            other => Err(format!(
                "unknown water model \"{other}\"; expected one of {}",
                WaterModel::NAMES.join(", ")
            )),
        }
    }
}
