//! What one chunk of photons adds up (physics.md §8.1), per unit weight of the photons that
//! entered just below the surface. Chunks are summed in chunk order, never by thread.

/// Sums over the photons of one chunk.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Tally {
    /// Photons launched (each with weight 1: this is E_d,beam(0⁻) in photon units).
    pub photons: u64,
    /// Weight arriving at the surface from below: E_u(0⁻).
    pub upwelling: f64,
    /// Weight reflected back down by the surface; adds to E_d(0⁻).
    pub internally_reflected: f64,
    /// Weight transmitted into the air.
    pub escaped: f64,
    /// Σ local estimates from collisions, per view: L_u,column(0⁻) × area.
    pub column: Vec<f64>,
    /// Σ local estimates from the bottom, per view.
    pub bottom: Vec<f64>,
    /// Photons stopped by the event cap before the walk ended (should stay 0).
    pub truncated: u64,
}

impl Tally {
    pub fn new(views: usize) -> Tally {
        Tally {
            photons: 0,
            upwelling: 0.0,
            internally_reflected: 0.0,
            escaped: 0.0,
            column: vec![0.0; views],
            bottom: vec![0.0; views],
            truncated: 0,
        }
    }

    /// E_d(0⁻) in photon units: the beam plus what the surface sends back down.
    pub fn downwelling(&self) -> f64 {
        self.photons as f64 + self.internally_reflected
    }
}
