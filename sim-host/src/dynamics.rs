//! The full model of the paper (Eqs 4–8, 16–19): two end masses on a rigid massless tether
//! of prescribed length around a point-mass Earth, integrated with DOP853.
//!
//! Data flows one way: [`params`] and [`state`] describe the system, [`gravity`] and
//! [`equations`] give its right-hand side, [`integrator`] advances it, [`length`] prescribes
//! l(t), [`plant`] ties them together for a runner, [`diagnostics`] and [`elements`] read it,
//! and [`winch`] turns the controller's commands into l(t).

/// The documented default case (400 km orbit, λ1 = 0.5, spin 0.051 rad/s, 20–180 km).
pub mod default_case;
/// Angular momentum, energy, spin momentum, tension.
pub mod diagnostics;
/// Osculating elements of the mass center.
pub mod elements;
/// Right-hand side of the full model (Eqs 4–6) and of the winch work.
mod equations;
/// Exact gravity on the end masses (right-hand sides of Eqs 4–6, 17).
pub mod gravity;
/// DOP853 with exact stops.
pub mod integrator;
/// Tether length profiles l(t) with their break times.
pub mod length;
/// Physical parameters, validated into a trusted type.
pub mod params;
/// The plant a runner advances tick by tick.
pub mod plant;
/// Plant state (ρ, ρ̇, φ, φ̇, α, α̇) and angle conventions.
pub mod state;
/// Rate- and acceleration-limited winch.
pub mod winch;
