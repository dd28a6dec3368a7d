//! The plant driven the way the SIL runner will drive it: the winch commanded every
//! 0.1 s tick, the integration stopped exactly at each tick.

use tether_sim::{Plant, Winch, WinchLimits};
use tether_tests::{RTOL, earth, rel, start};

/// 0.1 s controller tick, s.
const TICK_S: f64 = 0.1;

/// Retrieval 10 → 4 km commanded at −20 m/s (0.5 m/s² limit), then deployment back at
/// +20 m/s until it rests at 10 km, 9,000 ticks of 0.1 s at spin 0.021 rad/s: the plant lands exactly on every
/// tick time, the length never leaves [4, 10] km (1e-6 m: the winch's quadratic pieces),
/// rate and acceleration stay within their limits, M is conserved to 1e-10, and E moves
/// by exactly the winch work to 1e-8 of its largest excursion (as in the prescribed-
/// profile test; here every tick is a break of l̈, so this also shows the stops cost no
/// accuracy). Measured: M 2.4e-14, bookkeeping 4.9e-11, one step per tick. The runner's
/// tick times k·0.1 s and the winch's t + 0.1 s differ by an ulp at some ticks: the
/// plant must treat those as the same instant rather than attempt a 1e-16 s step.
#[test]
fn winch_commanded_each_tick_keeps_limits_and_bookkeeping() {
    let limits = WinchLimits {
        length_min_m: 4e3,
        length_max_m: 10e3,
        rate_max_m_s: 20.0,
        accel_max_m_s2: 0.5,
    };
    let winch = Winch::new(limits, 10e3, 0.0).expect("valid winch");
    let mut p = Plant::new(earth(), winch, start(0.01, 0.0, 0.021), 0.0, RTOL).expect("valid");
    let d0 = p.diagnostics();
    let (mut worst_m, mut worst_book, mut largest) = (0.0_f64, 0.0_f64, 0.0_f64);
    for k in 0..9000 {
        let now = p.time_s();
        let command = if k < 3000 { -20.0 } else { 20.0 };
        p.length_mut().command(now, command, TICK_S);
        let next = f64::from(k + 1) * TICK_S;
        p.advance_to(next).expect("no event");
        assert!((p.time_s() - next).abs() < 1e-12, "time {}", p.time_s());
        let tether = p.tether();
        assert!(
            (4e3 - 1e-6..=10e3 + 1e-6).contains(&tether.length_m),
            "{tether:?}"
        );
        assert!(tether.rate_m_s.abs() <= 20.0 + 1e-9 && tether.accel_m_s2.abs() <= 0.5 + 1e-12);
        let d = p.diagnostics();
        worst_m = worst_m.max(rel(d.angular_momentum_m2_s, d0.angular_momentum_m2_s));
        let change = d.energy_j_kg - d0.energy_j_kg;
        largest = largest.max(change.abs());
        worst_book = worst_book.max((change - p.winch_work_j_kg()).abs());
    }
    assert!(worst_m < 1e-10, "M drift {worst_m:e}");
    assert!(
        worst_book < 1e-8 * largest,
        "bookkeeping {worst_book} of {largest}"
    );
    let end = p.tether();
    assert!((end.length_m - 10e3).abs() < 1.0, "back at l_max: {end:?}");
}
