//! Camera calibration from surveyed control points (placeholder while the solver is written).
