//! Integration tests of the plant (paper Eqs 4–8, 16–19), of the averaged model
//! (Eqs 9–15, 22–29) and of the flight controller's laws flown closed-loop on the full
//! dynamics (Tables 2–4, Section V.B): one module per topic.

/// The averaged model against integrations of the averaged and full equations.
mod averaged;
/// Refusal of bad parameters; the surface event.
mod bad_input;
/// The polar equations against inertial Cartesian two-mass equations.
mod cartesian;
/// Conservation of M and E with a fixed tether; bookkeeping of the winch work.
mod conservation;
/// The winch encoder silent, NaN or late in closed loop: limits kept, reaction logged.
mod encoder_faults;
/// Every fault kind in every mode ends in its documented, logged state (docs/fault-matrix.md).
mod fault_matrix;
/// The plant driven tick by tick through the winch.
mod lockstep;
/// Each law moves its target the right way at the averaged-model rate, in closed loop.
mod maneuvers;
/// No import cycle between the modules of a crate.
mod module_graph;
/// The README's built-in table against the runs it quotes.
mod readme;
/// The reset fault: power lost at any tick, mid-write; the controller rebuilt from flash.
mod reset;
/// The energy jump of a retrieval equals the winch's work and grows with the spin.
mod retrieval;
/// Faults end in their documented reaction and are logged; runs repeat bit for bit.
mod safety;
/// Table 3 on the full model and the mean-element propagator.
mod table3;
/// The averaged force against the spin average of the exact force.
mod tidal;
/// The scenario refuses exactly what the controller or the plant refuses; the winch
/// range flies Table 2.
mod validation;
