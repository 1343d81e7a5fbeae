//! What a run makes of the prepared scene, beside the plain render (`render::render`): each
//! product is a consumer of the pipeline, not a stage of it.
//!
//! - `layers`: the frame's samples sorted into the montage's layers and the EXR's G-buffer
//!   channels (a `render::Film`);
//! - `montage`: the photo, its masks and the layers composited (docs/montage.md);
//! - `depthmap`: the plan-view map of the water's colour over depth (`aquatint depthmap`);
//! - `radiance`: the water model for one view, any model including the Monte Carlo
//!   reference (`aquatint radiance`).
//!
//! Frame sequences are the CLI's loop over `render`'s frame time; the validation table is
//! `reference::validation`, beside the ground truth it compares with.

pub mod depthmap;
pub mod layers;
pub mod montage;
pub mod radiance;
