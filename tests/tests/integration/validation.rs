//! One validation layer: the scenario refuses exactly what the controller or the plant
//! would refuse (a property test over every controller field), and the winch range
//! derived from Table 2 flies the paper's regime.

use proptest::prelude::*;
use tether_controller::log::{Reason, Verdict};
use tether_controller::{Config, ConfigError};
use tether_controller::{Field, Range};
use tether_controller::{Rejection, StopReason};
use tether_sim::scenario::{self, MAX_APOGEE_BODY_RADII, Scenario, mapping};
use tether_sim::sil::{Flight, RunOptions, fly};

/// Sets the scenario key that `mapping::source` names for `field`.
fn set(s: &mut Scenario, field: Field, v: f64) {
    let k = &mut s.controller;
    let int = |v: f64| v as u32;
    match field {
        Field::Lambda1 => s.tether.lambda1 = v,
        Field::TetherMinM => s.tether.length_min_m = v,
        Field::TetherMaxM => s.tether.length_max_m = v,
        Field::WinchRateMaxMS => s.winch.rate_max_m_s = v,
        Field::WinchAccelMaxMS2 => s.winch.accel_max_m_s2 = v,
        Field::TickPeriodUs => k.tick_period_us = int(v),
        Field::MuM3S2 => s.body.mu_m3_s2 = v,
        Field::BodyRadiusM => s.body.radius_m = v,
        Field::PerigeeFloorAltitudeM => k.perigee_floor_altitude_m = v,
        Field::SpinRateMaxRadS => k.spin_rate_max_rad_s = v,
        Field::TensionMaxN => k.tension_max_n = v,
        Field::AlphaTimeoutTicks => k.alpha_timeout_ticks = int(v),
        Field::LengthTimeoutTicks => k.length_timeout_ticks = int(v),
        Field::TensionTimeoutTicks => k.tension_timeout_ticks = int(v),
        Field::OrbitTimeoutTicks => k.orbit_timeout_ticks = int(v),
        Field::AlphaGain => k.alpha_gain = v,
        Field::RateGain => k.rate_gain = v,
        Field::AveragingRatioMin => k.averaging_ratio_min = v,
        Field::TransitionFractionMax => k.transition_fraction_max = v,
        Field::EfficiencyMin => k.efficiency_min = v,
        Field::EccentricityMin => k.eccentricity_min = v,
        Field::WinchTrackingToleranceMS => k.winch_tracking_tolerance_m_s = v,
        Field::WinchTrackingTicks => k.winch_tracking_ticks = int(v),
        Field::ReelToleranceM => k.reel_tolerance_m = v,
    }
}

/// A value for a field, by `choice` (kept for 21 and up): a bound of its range (at the base
/// configuration), one `f64` step outside or inside a bound (which the controller's
/// `f32` may round onto it), a value anywhere from 1e-320 to 1e320 of either sign, a
/// special one (0, −1, NaN, ∞), or the value scaled by up to ten either way.
fn candidate(field: Field, base: f64, range: Range, choice: u8, wide: (bool, f64)) -> f64 {
    let bound = |x: f64| if x.is_finite() { x } else { base };
    let v = match choice {
        0 => bound(range.min),
        1 => bound(range.max),
        2 => bound(range.min).next_down(),
        3 => bound(range.min).next_up(),
        4 => bound(range.max).next_up(),
        5 => bound(range.max).next_down(),
        6 => {
            let magnitude = 10f64.powf(wide.1);
            if wide.0 { -magnitude } else { magnitude }
        }
        7 => 0.0,
        8 => -1.0,
        9 => f64::NAN,
        10 => f64::INFINITY,
        11..=20 => base * 10f64.powf(wide.1 / 320.0),
        _ => base,
    };
    if field.is_integer() {
        // The scenario holds these as u32: keep to what a file can write.
        if v.is_finite() {
            f64::from(v.round().clamp(0.0, f64::from(u32::MAX)) as u32)
        } else {
            base
        }
    } else {
        v
    }
}

/// The scenario's own orbit rule (the orbit here is fixed, so only the tether's reach and
/// the body's radius move it): the perigee radius less max(λ1, λ2)·l_max above the
/// body's radius, and the apogee within `MAX_APOGEE_BODY_RADII` body radii.
fn orbit_physical(s: &Scenario) -> bool {
    let t = &s.tether;
    let reach = t.lambda1.max(1.0 - t.lambda1) * t.length_max_m;
    let e = s.orbit.eccentricity;
    let radius = s.body.radius_m;
    let highest = MAX_APOGEE_BODY_RADII * radius * (1.0 - e) / (1.0 + e) - radius;
    let h = s.orbit.perigee_altitude_m;
    !(reach.is_finite() && highest.is_finite()) || (radius + h - reach > radius && h <= highest)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4_096))]

    /// Parity of the scenario with the controller and the plant. The 24 numeric fields of
    /// the controller's `Config` are set through their scenario keys, each kept five
    /// times in six, else put on, just inside or just outside a bound, scaled, anywhere
    /// in ±1e±320, NaN or ∞; the rest of the scenario is the raise-apsides built-in, half
    /// the time with a perigee floor above the perigee (so that the plant's bound on l_max
    /// is the tighter one). The scenario validates exactly when the controller accepts its
    /// configuration, the plant builds and the orbit rule holds; when the controller
    /// refuses, the scenario names the key of the field it names. Catches a scenario range
    /// wider or narrower than the controller's (or checked on the `f64` as written rather
    /// than the `f32` flown), a key mapped to the wrong field, and a plant condition the
    /// scenario does not check. Measured over the 4 096 cases: 790 accepted; 102 of the
    /// refused were accepted by the controller, 82 of them refused by the plant (10 also
    /// by the orbit rule) and 20 by the orbit rule alone.
    #[test]
    fn scenario_accepts_what_controller_and_plant_accept(
        choices in prop::collection::vec((0u8..120, any::<bool>(), -320.0f64..320.0), 24),
        high_floor in any::<bool>(),
    ) {
        let mut s = scenario::builtin("raise-apsides").expect("built-in");
        if high_floor {
            // Above the 454 km perigee: the controller's bound on l_max, 0.1·(R + floor)
            // = 837.8 km, is then looser than the plant's, 0.1·r_p = 683.2 km.
            s.controller.perigee_floor_altitude_m = 2_000_000.0;
        }
        let base = mapping::controller_config(&s);
        for (field, (choice, negative, exponent)) in Field::ALL.into_iter().zip(choices) {
            let (_, written) = mapping::source(&s, field);
            let v = candidate(field, written, base.range(field), choice, (negative, exponent));
            set(&mut s, field, v);
            prop_assert_eq!(mapping::source(&s, field).1.to_bits(), v.to_bits());
        }
        let config: Config = mapping::controller_config(&s);
        let controller = config.validate().map(|_| ());
        let plant = tether_sim::sil::plant_of(&s).map(|_| ());
        let verdict = s.validate();
        let expected = controller.is_ok() && plant.is_ok() && orbit_physical(&s);
        prop_assert_eq!(
            verdict.is_ok(),
            expected,
            "scenario {:?}, controller {:?}, plant {:?}",
            verdict.as_ref().err().map(ToString::to_string),
            controller,
            plant.err(),
        );
        if let (Err(ConfigError { field, .. }), Err(scenario::ScenarioError::Invalid(found))) =
            (controller, &verdict)
        {
            let named = Field::ALL.into_iter().find(|f| f.name() == field).expect("a field");
            let key = mapping::source(&s, named).0;
            prop_assert!(found.iter().any(|v| v.field == key), "{} not named", key);
        }
    }
}

fn flown(s: &Scenario) -> Flight {
    fly(
        s,
        &RunOptions {
            sample_period_s: 10.0,
            progress: None,
            interrupt: None,
        },
    )
    .expect("run starts")
}

/// The verdict on the first engage telecommand.
fn engage_verdict(f: &Flight) -> Verdict {
    f.records
        .iter()
        .find_map(|r| match r.reason {
            Reason::Telecommand(_, verdict) => Some(verdict),
            _ => None,
        })
        .expect("telecommand logged")
}

/// The simulator flies the idealised winch of the paper's Table 2 regime at the
/// controller's default transition bound (a quarter of a quarter spin): spin-up with a
/// 2 km/s, 2 km/s² winch is accepted and raises the spin momentum over 20 min (measured
/// from 2.75e5 to 3.05e5 m²/s, +10.8 %), while
/// the former 1 km/s limit gives a 7 s transition against 5.7 s allowed and the law is
/// refused as WinchTooSlow. Catches a winch range that cannot fly Table 2.
#[test]
fn table2_idealised_winch_flies_at_the_default_transition_bound() {
    let mut s = scenario::builtin("spin-up").expect("built-in");
    s.duration_s = 1_200.0;
    let defaults = scenario::ControllerSettings::default();
    s.controller.transition_fraction_max = defaults.transition_fraction_max;
    s.controller.efficiency_min = defaults.efficiency_min;
    s.winch.rate_max_m_s = 2_000.0;
    s.winch.accel_max_m_s2 = 2_000.0;
    s.validate().expect("a 2 km/s winch validates");
    let f = flown(&s);
    assert_eq!(engage_verdict(&f), Verdict::Accepted);
    let first = f.rows.first().expect("rows").spin_momentum_m2_s;
    let last = f.rows.last().expect("rows").spin_momentum_m2_s;
    assert!(last > first * 1.05, "h_s {first} → {last}");

    s.winch.rate_max_m_s = 1_000.0;
    s.winch.accel_max_m_s2 = 1_000.0;
    let f = flown(&s);
    assert_eq!(
        engage_verdict(&f),
        Verdict::Rejected(Rejection::LawRefused(StopReason::WinchTooSlow))
    );
}
