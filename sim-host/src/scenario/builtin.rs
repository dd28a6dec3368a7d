//! The built-in scenarios: one per maneuver of the paper, compiled in from
//! `sim-host/scenarios/*.toml`.

use super::{Scenario, ScenarioError};

/// The built-in scenarios, (name, TOML text), compiled in from `sim-host/scenarios/`.
pub const BUILTIN: &[(&str, &str)] = &[
    ("spin-up", include_str!("../../scenarios/spin-up.toml")),
    ("spin-down", include_str!("../../scenarios/spin-down.toml")),
    (
        "raise-apsides",
        include_str!("../../scenarios/raise-apsides.toml"),
    ),
    (
        "advance-perigee",
        include_str!("../../scenarios/advance-perigee.toml"),
    ),
    (
        "hold-apsides",
        include_str!("../../scenarios/hold-apsides.toml"),
    ),
    (
        "frozen-orbit",
        include_str!("../../scenarios/frozen-orbit.toml"),
    ),
    (
        "realistic-winch",
        include_str!("../../scenarios/realistic-winch.toml"),
    ),
    (
        "retrieval-energy",
        include_str!("../../scenarios/retrieval-energy.toml"),
    ),
];

/// The TOML text of a built-in scenario.
///
/// # Errors
/// [`ScenarioError::UnknownBuiltin`].
pub fn builtin_text(name: &str) -> Result<&'static str, ScenarioError> {
    BUILTIN
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
        .ok_or_else(|| ScenarioError::UnknownBuiltin(name.to_owned()))
}

/// A built-in scenario, parsed and validated.
///
/// # Errors
/// [`ScenarioError::UnknownBuiltin`], or a defect of the built-in file itself.
pub fn builtin(name: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml(builtin_text(name)?)
}
