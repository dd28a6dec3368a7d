//! The winch encoder failing in closed loop (SIL): silent, reading NaN, or late. Whatever
//! it does, the tether stays inside its length limits (within the limiter's 5 cm
//! margin), every command is finite and within the rate limit, and the controller's
//! reaction is the documented one, logged: a silence beyond `length_timeout_ticks` stops
//! the law (StaleLength), a NaN reading stops it (NonFinite), late readings carrying
//! their age are brought forward and the law flies on. Catches a limiter that trusts a
//! late length as the length now, or that does not dead-reckon through a silence (each
//! planted: a command 2.5 m past what the winch can stop from; measured with the
//! limiter as it is: at most 1e-4 m).

use tether_controller::StopReason;
use tether_controller::log::Reason;
use tether_sim::outcome::Outcome;
use tether_sim::scenario::{self, FaultKind, TimedFault};
use tether_sim::sil::{Flight, RunOptions, fly};

/// `realistic-winch` (20–25 km) with a 50 m/s, 2 m/s² winch for 3 000 s with one encoder fault.
fn fly_with_fault(kind: FaultKind, at_s: f64, duration_s: f64, magnitude: f64) -> Flight {
    fly_with_faults(&[TimedFault {
        at_s,
        kind,
        duration_s,
        magnitude,
    }])
}

fn fly_with_faults(faults: &[TimedFault]) -> Flight {
    let mut s = scenario::builtin("realistic-winch").expect("built-in");
    s.duration_s = 3_000.0;
    // A winch fast enough that a reading a few ticks old is metres off (50 m/s, 2 m/s²).
    s.winch.rate_max_m_s = V_MAX_M_S;
    s.winch.accel_max_m_s2 = A_MAX_M_S2;
    s.faults.extend_from_slice(faults);
    s.validate().expect("valid scenario");
    let options = RunOptions {
        sample_period_s: 0.0,
        progress: None,
        interrupt: None,
    };
    fly(&s, &options).expect("flies")
}

const V_MAX_M_S: f64 = 50.0;
const A_MAX_M_S2: f64 = 2.0;

/// The guarantees that hold whatever the encoder does: every command finite and within
/// the rate limit, and every command one the winch can still stop from before the limit
/// it heads for (true length + v²/2a + half a tick at v, the distance of braking a·Δt a
/// tick, within the 5 cm margin). The plant's
/// winch brakes at its limits by itself, so the length alone would not show a
/// controller that asks for too much; its command does.
fn assert_inside_limits(f: &Flight) {
    let (l_min, l_max, margin, dt) = (20_000.0, 25_000.0, 0.05, 0.1);
    for r in &f.rows {
        let v = r.command_rate_m_s;
        assert!(
            v.is_finite() && v.abs() <= V_MAX_M_S * (1.0 + 1e-6),
            "command {v} m/s at t = {} s",
            r.t_s
        );
        let reach = v * v / (2.0 * A_MAX_M_S2) + 0.5 * v.abs() * dt;
        let past = if v > 0.0 {
            r.length_m + reach - l_max
        } else {
            l_min - (r.length_m - reach)
        };
        assert!(
            past <= margin,
            "command {v} m/s at l = {} m, t = {} s: cannot stop before the limit ({past} m past)",
            r.length_m,
            r.t_s
        );
    }
}

fn stop_reason(f: &Flight) -> Option<String> {
    match &f.outcome {
        Outcome::LawStopped { reason, .. } => Some(reason.clone()),
        _ => None,
    }
}

/// 30 s of encoder silence from tick F = 12 000 (300 ticks against a 10-tick timeout):
/// the last reading arrives at F − 1 with age 0, so the length is fresh while its age is
/// below T = `length_timeout_ticks` and the law stops on StaleLength at exactly tick
/// F − 1 + T (not one tick earlier: `<` against `<=` in the age test), with the winch
/// inside its limits.
#[test]
fn encoder_silence_stops_the_law_inside_the_limits() {
    let f = fly_with_fault(FaultKind::EncoderDropout, 1_200.0, 30.0, 0.0);
    assert_inside_limits(&f);
    assert_eq!(
        stop_reason(&f).as_deref(),
        Some("StaleLength"),
        "{}",
        f.outcome
    );
    let timeout = u64::from(
        scenario::builtin("realistic-winch")
            .expect("built-in")
            .controller
            .length_timeout_ticks,
    );
    let stale = f
        .records
        .iter()
        .find(|r| r.reason == Reason::Stop(StopReason::StaleLength))
        .map(|r| r.tick.count());
    assert_eq!(stale, Some(12_000 - 1 + timeout));
}

/// A NaN reading stops the law at once (NonFinite) and never starts motion.
#[test]
fn encoder_nan_stops_the_law_and_starts_no_motion() {
    let f = fly_with_fault(FaultKind::EncoderNan, 1_200.0, 5.0, 0.0);
    assert_inside_limits(&f);
    assert_eq!(
        stop_reason(&f).as_deref(),
        Some("NonFinite"),
        "{}",
        f.outcome
    );
    let after: Vec<f64> = f
        .rows
        .iter()
        .filter(|r| r.t_s > 1_200.0)
        .map(|r| r.command_rate_m_s.abs())
        .collect();
    // Once stopped the winch brakes and then holds: the command never grows again.
    let first_zero = after
        .iter()
        .position(|v| *v == 0.0)
        .expect("the winch stops");
    assert!(after[first_zero..].iter().all(|v| *v == 0.0));
}

/// Readings 9 ticks late, with that age, over the whole flight (every swing reaches a
/// limit at full speed): younger than the 10-tick timeout, so they are used, brought
/// forward by the commands since; the law flies on and the tether stays inside.
#[test]
fn late_encoder_readings_keep_the_law_flying_inside_the_limits() {
    let f = fly_with_fault(FaultKind::EncoderLate, 100.0, 2_800.0, 9.0);
    assert_inside_limits(&f);
    assert!(f.outcome.is_nominal(), "{}", f.outcome);
}

/// Silences of 9 ticks in every 2 s over the whole flight, each shorter than the
/// timeout: the limiter dead-reckons through them and the law flies on inside the limits.
#[test]
fn short_silences_keep_the_law_flying_inside_the_limits() {
    let windows: Vec<TimedFault> = (0..1_400)
        .map(|i| TimedFault {
            at_s: 100.0 + 2.0 * f64::from(i),
            kind: FaultKind::EncoderDropout,
            duration_s: 0.9,
            magnitude: 0.0,
        })
        .collect();
    let f = fly_with_faults(&windows);
    assert_inside_limits(&f);
    assert!(f.outcome.is_nominal(), "{}", f.outcome);
}
