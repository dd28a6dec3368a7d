//! Integration tests of the plant (paper Eqs 4–8, 16–19) and of the averaged model
//! (Eqs 9–15, 22–29): one module per topic.

/// The averaged model against integrations of the averaged and full equations.
mod averaged;
/// Refusal of bad parameters; the surface event.
mod bad_input;
/// The polar equations against inertial Cartesian two-mass equations.
mod cartesian;
/// Conservation of M and E with a fixed tether; bookkeeping of the winch work.
mod conservation;
/// The plant driven tick by tick through the winch.
mod lockstep;
/// Table 3 on the full model and the mean-element propagator.
mod table3;
/// The averaged force against the spin average of the exact force.
mod tidal;
