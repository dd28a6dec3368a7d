//! The full model of the paper (Eqs 4–8, 16–19): two end masses on a rigid massless tether
//! of prescribed length around a point-mass Earth, integrated with DOP853.
//!
//! Data flows one way through its modules:
//! - [`params`](crate::dynamics::params) (physical parameters, validated into a trusted
//!   type) and [`state`](crate::dynamics::state) (ρ, ρ̇, φ, φ̇, α, α̇ and the angle
//!   conventions) describe the system;
//! - [`gravity`](crate::dynamics::gravity) (exact gravity on the end masses) and
//!   `equations` (the right-hand side of Eqs 4–6 and of the winch work) give its motion;
//! - [`integrator`](crate::dynamics::integrator) (DOP853 with exact stops) advances it;
//! - [`length`](crate::dynamics::length) (l(t) profiles with their break times) and
//!   [`winch`](crate::dynamics::winch) (the rate- and acceleration-limited winch) prescribe
//!   the tether;
//! - [`plant`](crate::dynamics::plant) ties them together for a runner;
//! - [`diagnostics`](crate::dynamics::diagnostics) (angular momentum, energy, spin
//!   momentum, tension) and [`elements`](crate::dynamics::elements) (osculating elements of
//!   the mass center) read it;
//! - [`default_case`](crate::dynamics::default_case) is the documented case of Section V.A.

pub mod default_case;
pub mod diagnostics;
pub mod elements;
mod equations;
pub mod gravity;
pub mod integrator;
pub mod length;
pub mod params;
pub mod plant;
pub mod state;
pub mod winch;
