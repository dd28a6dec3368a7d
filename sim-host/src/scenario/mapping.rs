//! From a scenario to the models it drives: the controller's configuration (one key per
//! `Config` field, [`source`](crate::scenario::mapping::source)), the plant's parameters and initial state, and the
//! controller's telecommands. The runners (SIL, PIL, reports, the averaged prediction)
//! all map a scenario through here.

use super::{ControllerSettings, SafeReactionSetting, Scenario, SelectableMode, TelecommandKind};
use crate::{PlantParams, State};
use tether_controller::{Config, Maneuver, Telecommand};
use tether_controller::{Field, SafeReaction};

impl Scenario {
    /// Controller tick, s (`controller.tick_period_us`).
    pub fn tick_s(&self) -> f64 {
        f64::from(self.controller.tick_period_us) / 1e6
    }
}

/// The plant's initial state from the scenario's orbit and spin.
pub fn initial_state(s: &Scenario) -> State {
    let mu = s.body.mu_m3_s2;
    let (e, f) = (s.orbit.eccentricity, s.orbit.true_anomaly_rad);
    let p = s.perigee_radius_m() * (1.0 + e);
    let rho = p / (1.0 + e * f.cos());
    let phi_dot = (mu * p).sqrt() / (rho * rho);
    State {
        rho_m: rho,
        rho_dot_m_s: (mu / p).sqrt() * e * f.sin(),
        phi_rad: s.orbit.argument_of_perigee_rad + f,
        phi_dot_rad_s: phi_dot,
        alpha_rad: s.tether.spin_angle_rad,
        alpha_dot_rad_s: s.tether.spin_rate_rad_s - phi_dot,
    }
}

/// The plant parameters of a scenario (mass split, central body).
///
/// # Errors
/// [`ParamError`](crate::ParamError) when the plant refuses them.
pub fn plant_params(s: &Scenario) -> Result<crate::ValidParams, crate::ParamError> {
    PlantParams {
        lambda1: s.tether.lambda1,
        mu_m3_s2: s.body.mu_m3_s2,
        body_radius_m: s.body.radius_m,
        ..PlantParams::default()
    }
    .validate()
}

/// The flight configuration a scenario flies with: every field from the one key that
/// sets it ([`source`]), narrowed to the controller's `f32` where the field is one.
pub fn controller_config(s: &Scenario) -> Config {
    let t = &s.tether;
    let k = &s.controller;
    Config {
        lambda1: t.lambda1 as f32,
        tether_min_m: t.length_min_m as f32,
        tether_max_m: t.length_max_m as f32,
        winch_rate_max_m_s: s.winch.rate_max_m_s as f32,
        winch_accel_max_m_s2: s.winch.accel_max_m_s2 as f32,
        tick_period_us: k.tick_period_us,
        mu_m3_s2: s.body.mu_m3_s2,
        body_radius_m: s.body.radius_m as f32,
        perigee_floor_altitude_m: k.perigee_floor_altitude_m as f32,
        spin_rate_max_rad_s: k.spin_rate_max_rad_s as f32,
        tension_max_n: k.tension_max_n as f32,
        safe_reaction: match k.safe_reaction {
            SafeReactionSetting::HoldLength => SafeReaction::HoldLength,
            SafeReactionSetting::DeployToMax => SafeReaction::DeployToMax,
        },
        alpha_timeout_ticks: k.alpha_timeout_ticks,
        length_timeout_ticks: k.length_timeout_ticks,
        tension_timeout_ticks: k.tension_timeout_ticks,
        orbit_timeout_ticks: k.orbit_timeout_ticks,
        alpha_gain: k.alpha_gain as f32,
        rate_gain: k.rate_gain as f32,
        averaging_ratio_min: k.averaging_ratio_min as f32,
        transition_fraction_max: k.transition_fraction_max as f32,
        efficiency_min: k.efficiency_min as f32,
        eccentricity_min: k.eccentricity_min as f32,
        winch_tracking_tolerance_m_s: k.winch_tracking_tolerance_m_s as f32,
        winch_tracking_ticks: k.winch_tracking_ticks,
        reel_tolerance_m: k.reel_tolerance_m as f32,
    }
}

/// The scenario key that sets a controller field, and the value written there.
pub fn source(s: &Scenario, field: Field) -> (&'static str, f64) {
    let k = &s.controller;
    let int = f64::from;
    match field {
        Field::Lambda1 => ("tether.lambda1", s.tether.lambda1),
        Field::TetherMinM => ("tether.length_min_m", s.tether.length_min_m),
        Field::TetherMaxM => ("tether.length_max_m", s.tether.length_max_m),
        Field::WinchRateMaxMS => ("winch.rate_max_m_s", s.winch.rate_max_m_s),
        Field::WinchAccelMaxMS2 => ("winch.accel_max_m_s2", s.winch.accel_max_m_s2),
        Field::TickPeriodUs => ("controller.tick_period_us", int(k.tick_period_us)),
        Field::MuM3S2 => ("body.mu_m3_s2", s.body.mu_m3_s2),
        Field::BodyRadiusM => ("body.radius_m", s.body.radius_m),
        Field::PerigeeFloorAltitudeM => (
            "controller.perigee_floor_altitude_m",
            k.perigee_floor_altitude_m,
        ),
        Field::SpinRateMaxRadS => ("controller.spin_rate_max_rad_s", k.spin_rate_max_rad_s),
        Field::TensionMaxN => ("controller.tension_max_n", k.tension_max_n),
        Field::AlphaTimeoutTicks => ("controller.alpha_timeout_ticks", int(k.alpha_timeout_ticks)),
        Field::LengthTimeoutTicks => (
            "controller.length_timeout_ticks",
            int(k.length_timeout_ticks),
        ),
        Field::TensionTimeoutTicks => (
            "controller.tension_timeout_ticks",
            int(k.tension_timeout_ticks),
        ),
        Field::OrbitTimeoutTicks => ("controller.orbit_timeout_ticks", int(k.orbit_timeout_ticks)),
        Field::AlphaGain => ("controller.alpha_gain", k.alpha_gain),
        Field::RateGain => ("controller.rate_gain", k.rate_gain),
        Field::AveragingRatioMin => ("controller.averaging_ratio_min", k.averaging_ratio_min),
        Field::TransitionFractionMax => (
            "controller.transition_fraction_max",
            k.transition_fraction_max,
        ),
        Field::EfficiencyMin => ("controller.efficiency_min", k.efficiency_min),
        Field::EccentricityMin => ("controller.eccentricity_min", k.eccentricity_min),
        Field::WinchTrackingToleranceMS => (
            "controller.winch_tracking_tolerance_m_s",
            k.winch_tracking_tolerance_m_s,
        ),
        Field::WinchTrackingTicks => (
            "controller.winch_tracking_ticks",
            int(k.winch_tracking_ticks),
        ),
        Field::ReelToleranceM => ("controller.reel_tolerance_m", k.reel_tolerance_m),
    }
}

/// The `[controller]` table of a configuration (its defaults are
/// `settings_of(&Config::default())`).
pub fn settings_of(c: &Config) -> ControllerSettings {
    ControllerSettings {
        tick_period_us: c.tick_period_us,
        perigee_floor_altitude_m: widen(c.perigee_floor_altitude_m),
        spin_rate_max_rad_s: widen(c.spin_rate_max_rad_s),
        tension_max_n: widen(c.tension_max_n),
        safe_reaction: match c.safe_reaction {
            SafeReaction::HoldLength => SafeReactionSetting::HoldLength,
            SafeReaction::DeployToMax => SafeReactionSetting::DeployToMax,
        },
        alpha_timeout_ticks: c.alpha_timeout_ticks,
        length_timeout_ticks: c.length_timeout_ticks,
        tension_timeout_ticks: c.tension_timeout_ticks,
        orbit_timeout_ticks: c.orbit_timeout_ticks,
        alpha_gain: widen(c.alpha_gain),
        rate_gain: widen(c.rate_gain),
        averaging_ratio_min: widen(c.averaging_ratio_min),
        transition_fraction_max: widen(c.transition_fraction_max),
        efficiency_min: widen(c.efficiency_min),
        eccentricity_min: widen(c.eccentricity_min),
        winch_tracking_tolerance_m_s: widen(c.winch_tracking_tolerance_m_s),
        winch_tracking_ticks: c.winch_tracking_ticks,
        reel_tolerance_m: widen(c.reel_tolerance_m),
    }
}

/// The decimal an `f32` is written as (0.2, not 0.200 000 002 98), as an `f64`, so that a
/// resolved scenario file shows the controller's defaults as they are documented.
/// Narrowing it back gives the same `f32` (checked for every default in the tests).
fn widen(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(f64::from(x))
}

/// The controller's telecommand for a scenario telecommand. Validation refuses a
/// `select` without a mode, and without a target for a mode that takes one, so neither
/// reaches here from a validated scenario; a scenario built in code without them selects
/// hold, or a target of 0.
pub fn telecommand(
    command: TelecommandKind,
    mode: Option<SelectableMode>,
    target: Option<f64>,
) -> Telecommand {
    let target = target.unwrap_or(0.0) as f32;
    match (command, mode) {
        (TelecommandKind::Abort, _) => Telecommand::Abort,
        (TelecommandKind::Select, None | Some(SelectableMode::Hold)) => Telecommand::Hold,
        (TelecommandKind::Select, Some(SelectableMode::Idle)) => Telecommand::Idle,
        (TelecommandKind::Select, Some(m)) => Telecommand::Engage(match m {
            SelectableMode::SpinUp => Maneuver::SpinUp {
                target_rate_rad_s: target,
            },
            SelectableMode::SpinDown => Maneuver::SpinDown {
                target_rate_rad_s: target,
            },
            SelectableMode::RaiseApsides => Maneuver::RaiseApsides,
            SelectableMode::LowerApsides => Maneuver::LowerApsides,
            SelectableMode::AdvancePerigee => Maneuver::AdvancePerigee,
            SelectableMode::RegressPerigee => Maneuver::RegressPerigee,
            SelectableMode::HoldApsides => Maneuver::KeepForce { force_m_s2: target },
            SelectableMode::FrozenOrbit => Maneuver::Freeze {
                amplitude_m_s2: target,
            },
            SelectableMode::ReelTo => Maneuver::ReelTo { length_m: target },
            SelectableMode::Idle | SelectableMode::Hold => return Telecommand::Hold,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `[controller]` defaults are the controller's: the configuration of a scenario
    /// that sets nothing in `[controller]` equals `Config::default()` in each of those
    /// eighteen fields (so `widen` narrows back exactly), and no field is missing.
    #[test]
    fn controller_defaults_are_the_controllers() {
        let mut s = crate::scenario::builtin("raise-apsides").expect("built-in");
        s.controller = ControllerSettings::default();
        let got = controller_config(&s);
        let want = Config::default();
        for field in Field::ALL {
            let (key, _) = source(&s, field);
            if key.starts_with("controller.") {
                assert_eq!(
                    got.value(field).to_bits(),
                    want.value(field).to_bits(),
                    "{key}"
                );
            }
        }
        assert_eq!(got.safe_reaction, want.safe_reaction);
        assert_eq!(settings_of(&got), s.controller);
        assert!(s.to_toml().expect("toml").contains("alpha_gain = 0.2\n"));
    }

    /// Every controller field has one key, and the value there is the one configured.
    #[test]
    fn every_field_has_one_key_with_its_value() {
        let s = crate::scenario::builtin("realistic-winch").expect("built-in");
        let c = controller_config(&s);
        let mut keys: Vec<&str> = Field::ALL.iter().map(|f| source(&s, *f).0).collect();
        for field in Field::ALL {
            let (key, value) = source(&s, field);
            let flown = if field == Field::MuM3S2 {
                value
            } else {
                f64::from(value as f32)
            };
            assert_eq!(c.value(field).to_bits(), flown.to_bits(), "{key}");
        }
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), Field::ALL.len());
    }
}
