//! The ways a Monte Carlo problem or run can be meaningless, as a typed error: the solver is
//! fed from tables of cases, and a bad row must say which quantity is wrong instead of
//! panicking or quietly returning NaN.

/// A slab problem, run setting or oracle parameter that the reference solver rejects.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReferenceError {
    #[error("{quantity} is not a finite number")]
    NotFinite { quantity: &'static str },
    #[error("{quantity} = {value} must not be negative")]
    Negative { quantity: &'static str, value: f64 },
    #[error("{quantity} = {value} must be a cosine in (0, 1]")]
    CosineOutOfRange { quantity: &'static str, value: f64 },
    #[error("view {index}: cosine μ_v = {value} must be in (0, 1]")]
    ViewCosineOutOfRange { index: usize, value: f64 },
    #[error("view {index}: azimuth is not a finite number")]
    ViewAzimuthNotFinite { index: usize },
    #[error("bottom albedo R_b = {value} must be in [0, 1]")]
    AlbedoOutOfRange { value: f64 },
    #[error("refractive index n = {value} must be finite and > 0")]
    RefractiveIndex { value: f64 },
    #[error(
        "infinitely deep water needs absorption a ≥ {minimum} m⁻¹ (got {absorption}): \
         a conservative semi-infinite medium keeps photons for unbounded times (physics.md §1.6)"
    )]
    DeepWaterNeedsAbsorption { absorption: f64, minimum: f64 },
    #[error("the run needs at least one photon")]
    NoPhotons,
    #[error("standard errors need at least {minimum} batches (got {batches})")]
    TooFewBatches { batches: usize, minimum: usize },
    #[error("{photons} photons cannot fill {batches} batches")]
    FewerPhotonsThanBatches { photons: u64, batches: usize },
    #[error("single-scattering albedo ω0 = {value} must be in [0, 1)")]
    SingleScatteringAlbedo { value: f64 },
    #[error("the bottom return fraction needs a bottom: the depth must be finite")]
    NoBottom,
    #[error("{count} walks reached the event limit: the slab scatters too much to estimate")]
    TruncatedWalks { count: u64 },
}
