//! Parameters that make no physical sense are refused with the field and the value; a
//! trajectory that reaches the surface ends with a clear event, not a NaN; a scenario the
//! run would refuse is refused before the run, with its key, line, value and range.

use tether_sim::dynamics::params::{Field, Problem};
use tether_sim::{AdvanceError, ConstantLength, Plant, SmoothChange, State, Winch, WinchLimits};
use tether_tests::{PERIGEE_M, RTOL, SPIN_RAD_S, earth, start};

fn build(length_m: f64, state: State) -> Result<Plant<ConstantLength>, tether_sim::ParamError> {
    Plant::new(earth(), ConstantLength { length_m }, state, 0.0, RTOL)
}

#[test]
fn nonpositive_length_is_refused() {
    let e = build(0.0, start(0.0, 0.0, SPIN_RAD_S)).expect_err("refused");
    assert_eq!(
        (e.field, e.problem),
        (Field::LengthMin, Problem::NotPositive)
    );
    let e = build(-5.0, start(0.0, 0.0, SPIN_RAD_S)).expect_err("refused");
    assert!(e.to_string().contains("-5"), "{e}");
}

/// 10 % of the 6,778 km perigee radius is 677.8 km: 700 km is refused, 600 km accepted.
#[test]
fn length_not_small_against_perigee_is_refused() {
    let e = build(700e3, start(0.0, 0.0, SPIN_RAD_S)).expect_err("refused");
    assert_eq!(e.field, Field::LengthMax);
    assert!(
        matches!(e.problem, Problem::NotSmallAgainstPerigee(limit) if (limit - 0.1 * PERIGEE_M).abs() < 1.0)
    );
    assert!(build(600e3, start(0.0, 0.0, SPIN_RAD_S)).is_ok());
}

#[test]
fn inverted_winch_range_is_refused() {
    let limits = WinchLimits {
        length_min_m: 20e3,
        length_max_m: 10e3,
        rate_max_m_s: 10.0,
        accel_max_m_s2: 0.5,
    };
    let e = Winch::new(limits, 15e3, 0.0).expect_err("refused");
    assert_eq!((e.field, e.value), (Field::LengthMin, 20e3));
    assert_eq!(
        e.to_string(),
        "length_min_m = 20000: must not exceed length_max_m = 10000 m"
    );
}

#[test]
fn radius_below_surface_and_nan_state_are_refused() {
    let mut s = start(0.0, 0.0, SPIN_RAD_S);
    s.rho_m = 6.0e6;
    let e = build(20e3, s).expect_err("refused");
    assert_eq!(e.field, Field::State("rho_m"));
    let mut s = start(0.0, 0.0, SPIN_RAD_S);
    s.alpha_dot_rad_s = f64::NAN;
    let e = build(20e3, s).expect_err("refused");
    assert_eq!(
        (e.field, e.problem),
        (Field::State("alpha_dot_rad_s"), Problem::NotFinite)
    );
    let e = Plant::new(
        earth(),
        ConstantLength { length_m: 20e3 },
        start(0.0, 0.0, 0.05),
        0.0,
        f64::NAN,
    )
    .expect_err("refused");
    assert_eq!(e.field, Field::Integrator("rtol"));
}

/// A deployment profile whose range includes 0 is refused on its shortest length.
#[test]
fn profile_reaching_zero_length_is_refused() {
    let change = SmoothChange {
        from_m: 10e3,
        to_m: 0.0,
        start_s: 0.0,
        duration_s: 100.0,
    };
    let e =
        Plant::new(earth(), change, start(0.0, 0.0, SPIN_RAD_S), 0.0, RTOL).expect_err("refused");
    assert_eq!(e.field, Field::LengthMin);
}

/// An orbit with perigee 100 km below the surface (apogee at 400 km altitude) hits the
/// ground on its way down: the run ends with `Surface` at a time where the lower end
/// mass is at the surface to 1 m (contact located to 1e-9 s, at < 8 km/s), the state is
/// finite, and every later call returns the same event.
#[test]
fn reaching_the_surface_ends_with_an_event() {
    let mu = earth().mu_m3_s2();
    let apogee = PERIGEE_M;
    let perigee = earth().body_radius_m() - 100e3;
    let a = 0.5 * (apogee + perigee);
    let h = (mu * a * (1.0 - ((apogee - perigee) / (apogee + perigee)).powi(2))).sqrt();
    let s = State {
        rho_m: apogee,
        rho_dot_m_s: 0.0,
        phi_rad: 0.0,
        phi_dot_rad_s: h / (apogee * apogee),
        alpha_rad: 0.0,
        alpha_dot_rad_s: SPIN_RAD_S,
    };
    // The length check uses the perigee radius: a 20 km tether is small against it.
    let mut p = build(20e3, s).expect("valid start");
    let err = p.advance_to(6000.0).expect_err("must hit the surface");
    let AdvanceError::Surface { t_s, .. } = err else {
        panic!("unexpected {err}");
    };
    assert!((p.time_s() - t_s).abs() < 1e-12 && t_s > 0.0 && t_s < 6000.0);
    let d = p.diagnostics();
    assert!(d.r1_m.is_finite() && d.r2_m.is_finite());
    let lowest = d.r1_m.min(d.r2_m);
    assert!(
        (lowest - earth().body_radius_m()).abs() < 1.0,
        "lowest {lowest}"
    );
    assert_eq!(p.advance_to(7000.0), Err(err));
}

/// The values a run used to refuse only once it started (the controller's "outside its
/// documented range" with no value, line or range, or the plant's "state.rho_m … must
/// be above the body's radius") are refused by the scenario before anything runs, each
/// with the key as written in the file, the value, its line and the controller's or the
/// plant's range; the run itself would still refuse them. A perigee of 1e120 m, which
/// hung the run, is refused the same way.
#[test]
fn scenario_refuses_before_the_run_what_the_run_refused() {
    use tether_sim::scenario::{Scenario, ScenarioError, builtin_text};
    use tether_sim::sil::{RunOptions, fly};
    let text = builtin_text("raise-apsides").expect("built-in");
    let cases = [
        (
            "rate_max_m_s = 400.0",
            "rate_max_m_s = 2.0e4",
            "winch.rate_max_m_s",
            "20000",
            "[0.001, 10000]",
        ),
        (
            "lambda1 = 0.5",
            "lambda1 = 1.0e-300",
            "tether.lambda1",
            "1e-300 (0 in the controller's f32)",
            "(0, 1)",
        ),
        (
            "seed = 1",
            "seed = 1\n[body]\nmu_m3_s2 = 1.0e300",
            "body.mu_m3_s2",
            "1e300",
            "(0, 1e25)",
        ),
        (
            "length_min_m = 20_000.0",
            "length_min_m = 180_000.0",
            "tether.length_max_m",
            "180000",
            "(180000, 667813.7]",
        ),
        (
            "tension_max_n = 1.0e9",
            "averaging_ratio_min = 1.0e308",
            "controller.averaging_ratio_min",
            "1e308 (inf in the controller's f32)",
            "[1, 3.4028235e38]",
        ),
        (
            "perigee_altitude_m = 453_863.0",
            "perigee_altitude_m = 10_000.0",
            "orbit.perigee_altitude_m",
            "10000",
            "(90000, ",
        ),
        (
            "perigee_altitude_m = 453_863.0",
            "perigee_altitude_m = 1.0e120",
            "orbit.perigee_altitude_m",
            "1e120",
            "(90000, ",
        ),
    ];
    for (from, to, key, value, allowed) in cases {
        assert!(text.contains(from), "{from}");
        let edited = text.replacen(from, to, 1);
        let err = Scenario::from_toml(&edited).expect_err(key);
        let ScenarioError::Invalid(found) = &err else {
            panic!("{key}: {err}");
        };
        let hit = found
            .iter()
            .find(|v| v.field == key)
            .unwrap_or_else(|| panic!("{key} not named: {err}"));
        let name = key.rsplit('.').next().unwrap_or(key);
        let line = edited
            .lines()
            .position(|l| l.starts_with(&format!("{name} =")));
        assert_eq!(hit.line, line.map(|l| l + 1), "{err}");
        assert_eq!(hit.value.as_deref(), Some(value), "{err}");
        assert!(hit.allowed.starts_with(allowed), "{key}: {}", hit.allowed);
        if value != "1e120" {
            // What the run made of it, from the same values set in code.
            let mut s = tether_sim::scenario::builtin("raise-apsides").expect("built-in");
            s.duration_s = 1.0;
            match key {
                "winch.rate_max_m_s" => s.winch.rate_max_m_s = 2.0e4,
                "tether.lambda1" => s.tether.lambda1 = 1.0e-300,
                "body.mu_m3_s2" => s.body.mu_m3_s2 = 1.0e300,
                "tether.length_max_m" => s.tether.length_min_m = 180_000.0,
                "controller.averaging_ratio_min" => s.controller.averaging_ratio_min = 1.0e308,
                _ => s.orbit.perigee_altitude_m = 10_000.0,
            }
            assert!(s.validate().is_err(), "{key}");
            let options = RunOptions {
                sample_period_s: 1.0,
                progress: None,
                interrupt: None,
            };
            assert!(fly(&s, &options).is_err(), "{key}: the run accepts it");
        }
    }
}
