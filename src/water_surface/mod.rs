//! A pass's water samples made ready for shading, after the raster stage and before the
//! integrator (`shade`): each water sample's normal bumped by the waves its footprint
//! resolves, with the variance of those it does not (`wave_normals`, from the per-pixel
//! expansions of `wave_jets` over the water's row spans, `water_spans`), and the bottom
//! point its refracted view ray reaches (`bottom_hit`). This rewrites the G-buffer; `shade`
//! only reads it.

pub mod bottom_hit;
pub mod water_spans;
pub mod wave_jets;
pub mod wave_normals;
