//! Table 3 (a, e law): on the full model and with the mean-element propagator,
//! ȧ/ė = 2ea/(1 − e²) and p = a(1 − e²) stays constant (Eqs 27–28).

use tether_sim::averaged::mean_elements::{
    Apsides, ApsidesSchedule, MeanElementPropagator, MeanElements, MeanElementsError, mean_rates,
};
use tether_tests::averaged::orbit_means;
use tether_tests::switching::ApsisSwitching;
use tether_tests::{PERIGEE_M, RTOL, earth, period_s, plant, rel, start};

const E0: f64 = 0.02;

fn initial_mean() -> MeanElements {
    MeanElements {
        semi_major_axis_m: PERIGEE_M / (1.0 - E0),
        eccentricity: E0,
        arg_perigee_rad: 0.0,
    }
}

/// Full model, one day, Table 3 [ȧ]_max between 20 and 60 km (300 s transitions centred
/// on perigee and apogee), spin 0.051 rad/s at 60 km (0.46 rad/s at 20 km), e = 0.02;
/// changes between the first and the 15th per-orbit means (measured in brackets):
/// - Δa/Δe = 2ea/(1 − e²) to 1e-3 [1.0e-4]: Eqs 27–28 hold for any radial force; what
///   the full model adds is the spin–orbit exchange at each length change, which averages
///   out because each 300 s change spans 2–20 spin periods.
/// - |Δp| < 1e-2·Δa [1e-4·Δa]: the same exchange is the only way h, hence p, can move.
/// - Δa within 3 % of the mean-element prediction at the initial elements [0.7 %]: e
///   grows by 1.8 % over the day (ȧ ∝ e, +0.9 % on average), and finite transitions of
///   19° of anomaly shave ~0.5 %. Δa is 98 m, against a ~5 m wobble of the means.
#[test]
fn full_model_table3_moves_a_and_e_together_at_constant_p() {
    let params = earth();
    let per_orbit = 200;
    let period = period_s(E0);
    let profile = ApsisSwitching {
        length_min_m: 20e3,
        length_max_m: 60e3,
        period_s: period,
        transition_s: 300.0,
    };
    // Starts at perigee just after the switch to l_min: spin 0.051·(60/20)² at 20 km.
    let mut p = plant(profile, start(E0, 0.0, 0.051 * 9.0), RTOL);
    let dt = period / per_orbit as f64;
    let states: Vec<_> = (1..=15 * per_orbit)
        .map(|k| {
            p.advance_to(k as f64 * dt).expect("no event");
            p.state()
        })
        .collect();
    let means = orbit_means(params.mu_m3_s2(), &states, per_orbit);
    let (first, last) = (means[0], means[means.len() - 1]);
    let (da, de) = (last[0] - first[0], last[1] - first[1]);
    let (a, e) = (0.5 * (first[0] + last[0]), 0.5 * (first[1] + last[1]));
    let p_first = first[0] * (1.0 - first[1] * first[1]);
    let p_last = last[0] * (1.0 - last[1] * last[1]);
    let schedule = ApsidesSchedule {
        length_min_m: 20e3,
        length_max_m: 60e3,
        direction: Apsides::Raise,
    };
    let rates = mean_rates(&params, &initial_mean(), &schedule);
    let predicted_da = rates.semi_major_axis_m_s * 14.0 * period;
    assert!(da > 0.0 && de > 0.0);
    assert!(
        rel(da / de, 2.0 * e * a / (1.0 - e * e)) < 1e-3,
        "{}",
        da / de
    );
    assert!(
        (p_last - p_first).abs() < 1e-2 * da,
        "Δp {}",
        p_last - p_first
    );
    assert!(rel(da, predicted_da) < 0.03, "{da} vs {predicted_da}");
}

/// Mean elements under Table 3 between 20 and 30 km from e = 0.02, 6 h RK4 steps:
/// [ȧ]_max for one year raises a by 9.2 km and e to 0.042; [ȧ]_min for half a year lowers
/// both (e reaches 0 after ~11 months, where the law stops making sense). In both, p stays
/// constant to 1e-12 relative (measured ≤ 2e-15 with 1 h, 6 h or 1 day steps): the
/// propagated rates must satisfy ȧ(1 − e²) = 2aeė, so a wrong factor in Eq 27 or 28, or
/// a wrong conversion to the (a, e cos ω, e sin ω) variables, shows at once.
#[test]
fn mean_elements_table3_keeps_p() {
    let params = earth();
    let days = 86_400.0;
    for (direction, duration, sign) in [
        (Apsides::Raise, 365.25 * days, 1.0),
        (Apsides::Lower, 180.0 * days, -1.0),
    ] {
        let schedule = ApsidesSchedule {
            length_min_m: 20e3,
            length_max_m: 30e3,
            direction,
        };
        let start = initial_mean();
        let p0 = start.semi_latus_rectum_m();
        let prop = MeanElementPropagator::new(params, &schedule, 21_600.0);
        let mut worst_p = 0.0_f64;
        let end = prop
            .propagate(start, duration, |_, el| {
                worst_p = worst_p.max(rel(el.semi_latus_rectum_m(), p0));
            })
            .expect("stays above the surface");
        let da = end.semi_major_axis_m - start.semi_major_axis_m;
        let de = end.eccentricity - start.eccentricity;
        assert!(worst_p < 1e-12, "{direction:?}: p drift {worst_p:e}");
        assert!(
            sign * da > 1e3 && sign * de > 0.0,
            "{direction:?}: Δa {da} Δe {de}"
        );
    }
}

/// The paper's Fig 11 case (20–180 km, e = 0.02) raises a at ~46 m/h and e by 4e-3 a day
/// at constant p, so the perigee falls: the mean propagation stops with
/// `PerigeeBelowSurface` (perigee ≤ 6,378 km) within 60 days instead of running on.
#[test]
fn mean_elements_stop_at_the_perigee_floor() {
    let params = earth();
    let schedule = ApsidesSchedule {
        length_min_m: 20e3,
        length_max_m: 180e3,
        direction: Apsides::Raise,
    };
    let rate = mean_rates(&params, &initial_mean(), &schedule).semi_major_axis_m_s * 3600.0;
    assert!((40.0..55.0).contains(&rate), "ȧ = {rate} m/h");
    let prop = MeanElementPropagator::new(params, &schedule, 21_600.0);
    let err = prop
        .propagate(initial_mean(), 60.0 * 86_400.0, |_, _| {})
        .expect_err("perigee must reach the surface");
    assert!(
        matches!(err, MeanElementsError::PerigeeBelowSurface { perigee_m, .. } if perigee_m <= params.body_radius_m())
    );
}
