//! The averaged model of the paper (Eqs 9–15, 22–29): the tidal force averaged over the
//! spin, the reduced radial motion it leaves, the mean-element rates under a length schedule,
//! and the prediction of a scenario that a run's report sets beside the full model.

/// Mean-element rates under a length schedule l(f) and their propagator (Eqs 27–29).
pub mod mean_elements;
/// The averaged model's prediction of a scenario's mean elements and spin momentum.
pub mod prediction;
/// Reduced radial motion: V(ρ), turning points, apsidal angle, perigee drift (Eqs 11–15).
pub mod radial;
/// Averaged tidal force F_C, F_r and potential U (Eqs 9, 11, 22).
pub mod tidal;
