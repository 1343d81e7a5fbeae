//! Which equations compute the light from inside the water.

use std::str::FromStr;

/// The water model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum WaterModel {
    /// Quasi-single scattering with every correction of physics.md applied (the default).
    #[default]
    Qss,
    /// The paper's eqs. 8, 9, 11, 12, 14 and 15 exactly as printed, for comparison only.
    Paper,
}

impl WaterModel {
    pub const NAMES: &'static [&'static str] = &["qss", "paper"];

    pub fn name(self) -> &'static str {
        match self {
            WaterModel::Qss => "qss",
            WaterModel::Paper => "paper",
        }
    }
}

impl FromStr for WaterModel {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "qss" => Ok(WaterModel::Qss),
            "paper" => Ok(WaterModel::Paper),
            other => Err(format!(
                "unknown water model \"{other}\"; expected one of {}",
                WaterModel::NAMES.join(", ")
            )),
        }
    }
}
