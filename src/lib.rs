//! aquatint: shore scenes for visual environmental assessment, with the colour of the water
//! computed from radiative transfer (Kaneda et al. 1991, corrected; see docs/physics.md).
//!
//! The stages follow the data flow of docs/design.md: `scene` → `load` → `camera` → `raster`
//! → `shade` (asking `optics` and `sky`) → `composite` → `output`.

pub mod bathymetry;
pub mod budget;
pub mod camera;
pub mod composite;
pub mod depthmap;
pub mod diff;
pub mod geometry;
pub mod layers;
pub mod load;
pub mod map;
pub mod messages;
pub mod montage;
pub mod numeric;
pub mod optics;
pub mod output;
pub mod radiance;
pub mod radiometry;
pub mod raster;
pub mod reference;
pub mod render;
pub mod scene;
pub mod shade;
pub mod sky;
pub mod srgb;
pub mod waves;
