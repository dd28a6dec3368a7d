//! The length, rate and acceleration guarantees of the whole step (`winch.rs`), checked
//! from the `Output` alone, on plants whose encoder follows the commands.

use super::*;
use crate::winch::LENGTH_MARGIN_M;

/// Reels toward l_max until the tether is `before_m` short of it, then lets the encoder
/// say `silence` (nothing, or NaN) for `ticks` ticks; returns the longest tether and the
/// largest rate step of the run.
fn silent_encoder_near_l_max(before_m: f32, ticks: usize, nan: bool) -> (f32, f32) {
    let mut w = default_world();
    w.command(Telecommand::Engage(Maneuver::ReelTo { length_m: 10_000.0 }));
    let (mut longest, mut worst_step, mut prev) = (0.0f32, 0.0f32, w.rate_m_s);
    let mut silent_left = None;
    for _ in 0..2_000 {
        if silent_left.is_none() && 10_000.0 - w.length_m <= before_m {
            silent_left = Some(ticks);
        }
        match silent_left {
            Some(0) | None => {
                w.encoder_ok = true;
                w.encoder_value = None;
            }
            Some(n) => {
                silent_left = Some(n - 1);
                w.encoder_ok = nan;
                w.encoder_value = nan.then_some(f32::NAN);
            }
        }
        let out = w.run(1);
        let v = out.command.signed_rate_m_s();
        worst_step = worst_step.max((v - prev).abs());
        prev = v;
        longest = longest.max(w.length_m);
    }
    (longest, worst_step)
}

/// Nine ticks of encoder silence (or NaN readings) starting 7.2 m before l_max: the
/// limiter dead-reckons from the last reading, so the tether stops at l_max (to f32
/// rounding) and the rate never steps by more than a·Δt = 2 m/s (1 %). Before, the last
/// reading was used as the length now while it was "fresh": the tether ran to 10 009 m
/// (NaN: 10 004 m) and the rate dropped 44 → 15.25 m/s when the reading returned.
#[test]
fn maneuver_encoder_silent_near_limit_stays_inside() {
    for nan in [false, true] {
        for before in [7.2f32, 3.0, 20.0] {
            let (longest, step) = silent_encoder_near_l_max(before, 9, nan);
            assert!(
                longest <= 10_000.0 + 2e-3,
                "nan {nan}, {before} m before: {longest}"
            );
            assert!(
                step <= 2.0 * 1.01,
                "nan {nan}, {before} m before: step {step}"
            );
        }
    }
}

/// A tick that goes backwards (a caller clock reset) does not make old readings fresh:
/// without a new reading at the earlier tick the length is stale at once (before, the
/// reading of tick 200 looked fresh at tick 150 until the clock caught up).
#[test]
fn tick_backwards_old_reading_is_stale() {
    let mut w = default_world();
    w.run(170);
    assert!(!w.run(1).faults.contains(Faults::STALE_LENGTH));
    w.tick = 150;
    w.encoder_ok = false;
    let out = w.run(1);
    assert!(
        out.faults.contains(Faults::STALE_LENGTH),
        "{:?}",
        out.faults
    );
    w.encoder_ok = true;
    assert!(!w.run(1).faults.contains(Faults::STALE_LENGTH));
}

/// One tick's encoder as a plant-consistent rig may deliver it: the true length now, the
/// true length of `age` ticks ago with that age, nothing, or a non-finite value.
#[derive(Clone, Copy, Debug)]
enum Encoder {
    Now,
    Aged(u32),
    Silent,
    NonFinite(f32),
}

fn any_encoder() -> impl Strategy<Value = Encoder> {
    prop_oneof![
        4 => Just(Encoder::Now),
        2 => (1u32..12).prop_map(Encoder::Aged),
        2 => Just(Encoder::Silent),
        1 => prop_oneof![Just(f32::NAN), Just(f32::INFINITY), Just(f32::NEG_INFINITY)]
            .prop_map(Encoder::NonFinite),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// From a world where each law already flies, any sequence of inputs (α, tension,
    /// targets drawn from `f32::ANY`: NaN and ∞ included; telecommands; orbit updates;
    /// the encoder true, aged, silent or non-finite) on a winch that follows the
    /// commands: every command is finite with |v| ≤ v_max; the rate steps by at most
    /// a·Δt (1 %: f32 rounding) since a consistent encoder never forces a length
    /// override, which `Output::limited` would show; the tether stays in
    /// [l_min − m, l_max + m] (m = `LENGTH_MARGIN_M`, plus 1 mm); the length the limiter
    /// acted on is the true length to 1 cm (f32 sums of the commands); and a non-finite
    /// input never starts motion outside safe mode.
    #[test]
    fn flying_laws_keep_limits_under_any_inputs(
        law in 0usize..9,
        steps in prop::collection::vec(
            (any_encoder(), any_reading(), any_reading(), any_orbit(), any_telecommand()),
            1..200,
        )
    ) {
        let mut w = engaged(law);
        let c = *w.ctl.config().config();
        let (a_dt, v_max) = (c.winch_accel_max_m_s2 * 0.1, c.winch_rate_max_m_s);
        let mut past = vec![w.length_m];
        let mut prev = w.rate_m_s;
        for (encoder, alpha, tension, orbit, tc) in steps {
            let tether = match encoder {
                Encoder::Now => Some((w.length_m, 0)),
                Encoder::Aged(age) => {
                    let age = age.min(past.len() as u32 - 1);
                    Some((past[past.len() - 1 - age as usize], age))
                }
                Encoder::Silent => None,
                Encoder::NonFinite(x) => Some((x, 0)),
            };
            let inputs = Inputs {
                alpha_rad: alpha,
                tether: tether.map(|(length_m, age_ticks)| Reading {
                    value: TetherReading { length_m, rate_m_s: w.rate_m_s },
                    age_ticks,
                }),
                tension_n: tension,
                orbit,
                telecommand: tc,
            };
            let out = w.ctl.step(Tick::new(w.tick), &inputs);
            w.tick += 1;
            let v = out.command.signed_rate_m_s();
            prop_assert!(v.is_finite() && v.abs() <= v_max);
            prop_assert!(!out.limited.length_override);
            prop_assert!((v - prev).abs() <= a_dt * 1.01, "{} -> {}", prev, v);
            prop_assert!((out.limited.length_m - w.length_m).abs() < 1e-2,
                "acted on {} at {}", out.limited.length_m, w.length_m);
            if prev == 0.0 && safety::any_non_finite(&inputs) && out.mode != Mode::Safe {
                prop_assert_eq!(v, 0.0);
            }
            prev = v;
            w.rate_m_s = v;
            w.length_m += v * 0.1;
            past.push(w.length_m);
            let m = LENGTH_MARGIN_M + 1e-3;
            prop_assert!(
                (c.tether_min_m - m..=c.tether_max_m + m).contains(&w.length_m),
                "l = {}", w.length_m
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Arbitrary input streams (NaN, ∞, stale, out-of-range, random telecommands and
    /// orbit updates; `f32::ANY` draws NaN and ∞), fed through a winch that follows the
    /// commands: every command is finite and within ±v_max, and the consistent winch
    /// stays inside [l_min − m, l_max + m] (m = `LENGTH_MARGIN_M`, plus 1 mm of f32
    /// rounding). Every mode change and every telecommand is logged in its step. The
    /// controller starts in idle and these streams seldom let a law engage: the laws in
    /// flight are `flying_laws_keep_limits_under_any_inputs` above and `non_finite.rs`.
    #[test]
    fn any_inputs_command_stays_inside_limits(
        steps in prop::collection::vec(
            (any_reading(), any::<bool>(), any_reading(), any_orbit(), any_telecommand(), prop::num::f32::ANY),
            1..300,
        )
    ) {
        let cfg = Config::default().validate().unwrap();
        let mut ctl = Controller::new(cfg, 7_000.0);
        let mut l = 7_000.0f32;
        let mut mode = Mode::Idle;
        let mut v = 0.0f32;
        for (k, (alpha, encoder_ok, tension, orbit, tc, noise)) in steps.into_iter().enumerate() {
            let measured = if noise.is_finite() { l } else { noise };
            let inputs = Inputs {
                alpha_rad: alpha,
                tether: encoder_ok.then_some(Reading { value: TetherReading { length_m: measured, rate_m_s: v }, age_ticks: 0 }),
                tension_n: tension,
                orbit,
                telecommand: tc,
            };
            let out = ctl.step(Tick::new(k as u64), &inputs);
            v = out.command.signed_rate_m_s();
            prop_assert!(v.is_finite() && v.abs() <= 50.0);
            l += v * 0.1;
            let m = LENGTH_MARGIN_M + 1e-3;
            prop_assert!((4_000.0 - m..=10_000.0 + m).contains(&l), "l = {}", l);
            // Every mode change is logged in the same step with its new mode, and every
            // telecommand leaves a record (accepted or rejected).
            let records: Vec<Record> = core::iter::from_fn(|| ctl.log_mut().pop()).collect();
            if out.mode != mode {
                prop_assert!(records.iter().any(|r| r.mode_code == out.mode.code() && r.reason != Reason::Law));
            }
            if tc.is_some() {
                prop_assert!(records.iter().any(|r| matches!(r.reason, Reason::Telecommand(..))));
            }
            prop_assert_eq!(out.log_dropped, 0);
            mode = out.mode;
        }
    }
}

/// The limiter's override is a logged decision. Reeling out at full speed (50 m/s, a
/// 62.5 m stop at 20 m/s²) toward l_max, the encoder jumps 280 m ahead when 300 m are
/// left: only braking harder than a·Δt stops inside, so the limiter overrides the law
/// (`length_override`) and that tick's law record carries [`Faults::LENGTH_OVERRIDE`]
/// (the outputs' faults do not: the flag is `limited.length_override` there); no record
/// before the jump has it, the bit raises no event (no record but the law's), the next
/// tick's telecommand record (written before that tick's limiter) does not carry it, and
/// later records carry it only when the limiter overrides again. Catches an override
/// that leaves no trace in the log.
#[test]
fn maneuver_length_override_is_in_the_law_record() {
    let mut w = default_world();
    w.command(Telecommand::Engage(Maneuver::ReelTo { length_m: 10_000.0 }));
    for _ in 0..2_000 {
        if 10_000.0 - w.length_m <= 300.0 {
            break;
        }
        let out = w.run(1);
        assert!(!out.limited.length_override);
    }
    assert!(10_000.0 - w.length_m <= 300.0, "reeled to {} m", w.length_m);
    assert_eq!(w.rate_m_s, 50.0, "at full speed");
    let before = w.records();
    assert!(
        before
            .iter()
            .all(|r| !r.faults.contains(Faults::LENGTH_OVERRIDE)),
        "{before:?}"
    );
    w.encoder_value = Some(w.length_m + 280.0);
    let out = w.run(1);
    assert!(out.limited.length_override, "{:?}", out.limited);
    assert!(!out.faults.contains(Faults::LENGTH_OVERRIDE));
    let records = w.records();
    assert_eq!(records.len(), 1, "{records:?}");
    assert_eq!(records[0].reason, Reason::Law);
    assert!(records[0].faults.contains(Faults::LENGTH_OVERRIDE));
    assert_eq!(records[0].tick.count(), w.tick - 1);
    // The next tick's telecommand record is written before that tick's limiter runs:
    // the bit taken by the law record does not leak into it.
    w.command(Telecommand::Hold);
    let records = w.records();
    assert!(
        records
            .iter()
            .any(|r| matches!(r.reason, Reason::Telecommand(..))),
        "{records:?}"
    );
    assert!(
        records
            .iter()
            .filter(|r| r.reason != Reason::Law)
            .all(|r| !r.faults.contains(Faults::LENGTH_OVERRIDE)),
        "{records:?}"
    );
    for _ in 0..100 {
        let out = w.run(1);
        let records = w.records();
        let marked = records
            .iter()
            .filter(|r| r.faults.contains(Faults::LENGTH_OVERRIDE))
            .count();
        assert_eq!(
            marked,
            usize::from(out.limited.length_override),
            "{records:?}"
        );
    }
}
