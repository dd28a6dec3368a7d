//! A non-finite input (NaN, ±∞) while a law flies: the law stops (hold), `NON_FINITE` is
//! flagged and `Stop(NonFinite)` is logged in that tick, the winch only decelerates, and
//! the limits hold throughout. Values come from `f32::ANY`, which draws NaN and ±∞ (shown
//! by `f32_any_draws_non_finite_values`); `any::<f32>()` draws neither.

use super::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;

/// The input field that carries this tick's drawn value.
#[derive(Clone, Copy, Debug)]
enum Field {
    Alpha,
    Length,
    Rate,
    Tension,
}

fn any_field() -> impl Strategy<Value = Field> {
    prop_oneof![
        Just(Field::Alpha),
        Just(Field::Length),
        Just(Field::Rate),
        Just(Field::Tension),
    ]
}

/// Over 1 000 draws `f32::ANY` gives NaN, +∞ and −∞ each at least 20 times, so the
/// property below meets each of them in its cases.
#[test]
fn f32_any_draws_non_finite_values() {
    let mut runner = TestRunner::deterministic();
    let (mut nan, mut pos, mut neg) = (0, 0, 0);
    for _ in 0..1_000 {
        let x = prop::num::f32::ANY
            .new_tree(&mut runner)
            .expect("a value")
            .current();
        nan += usize::from(x.is_nan());
        pos += usize::from(x == f32::INFINITY);
        neg += usize::from(x == f32::NEG_INFINITY);
    }
    assert!(nan >= 20 && pos >= 20 && neg >= 20, "{nan} {pos} {neg}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// From a world where each law already flies (`engaged`, every law of the nine), after
    /// `healthy` good ticks, one input field takes a value drawn from `f32::ANY`. On every
    /// tick the command is finite, |v| ≤ v_max and the rate steps by at most a·Δt (on the
    /// drawn tick a finite length may force the length override instead). The law
    /// is still flying before the drawn tick. When the value is non-finite: `NON_FINITE`
    /// is set; there is no override; the mode is hold with `Stop(NonFinite)` logged in that tick, except for a
    /// tension of +∞, which is over the limit first (safe, `OverLimit(Tension)`); no
    /// target is flown and |v| does not grow. An override is logged: the drawn tick's law
    /// record, and no other, carries `LENGTH_OVERRIDE` exactly when the output says so.
    #[test]
    fn flying_law_non_finite_input_holds_flags_and_logs(
        law in 0usize..9,
        healthy in 0usize..40,
        field in any_field(),
        value in prop::num::f32::ANY,
    ) {
        let mut w = engaged(law);
        let c = *w.ctl.config().config();
        let (a_dt, v_max) = (c.winch_accel_max_m_s2 * 0.1, c.winch_rate_max_m_s);
        let mut prev = w.rate_m_s;
        for _ in 0..healthy {
            let out = w.run(1);
            let v = out.command.signed_rate_m_s();
            prop_assert!(v.abs() <= v_max && (v - prev).abs() <= a_dt * 1.01);
            prev = v;
        }
        let flying = w.ctl.mode();
        prop_assert!(matches!(flying, Mode::Maneuver(_)), "law {} stopped: {:?}", law, flying);
        w.records();
        let mut inputs = w.inputs(None, None);
        match field {
            Field::Alpha => inputs.alpha_rad = Some(Reading { value, age_ticks: 0 }),
            Field::Length => {
                if let Some(r) = inputs.tether.as_mut() { r.value.length_m = value; }
            }
            Field::Rate => {
                if let Some(r) = inputs.tether.as_mut() { r.value.rate_m_s = value; }
            }
            Field::Tension => inputs.tension_n = Some(Reading { value, age_ticks: 0 }),
        }
        let tick = w.tick;
        let out = w.step_inputs(&inputs);
        let v = out.command.signed_rate_m_s();
        prop_assert!(v.is_finite() && v.abs() <= v_max);
        // A finite length far from the truth may force the limiter's length override.
        let stepped = (v - prev).abs() <= a_dt * 1.01;
        prop_assert!(stepped || out.limited.length_override, "{} -> {}", prev, v);
        // The override is logged: the tick's law record, and only it, has its bit.
        let records = w.records();
        let marked: Vec<_> = records.iter()
            .filter(|r| r.faults.contains(Faults::LENGTH_OVERRIDE)).collect();
        if out.limited.length_override {
            prop_assert!(marked.len() == 1 && marked[0].reason == Reason::Law
                && marked[0].tick.count() == tick, "{:?}", records);
        } else {
            prop_assert!(marked.is_empty(), "{:?}", records);
        }
        if !value.is_finite() {
            prop_assert!(stepped && !out.limited.length_override, "{} -> {}", prev, v);
            prop_assert!(out.faults.contains(Faults::NON_FINITE));
            let logged = |reason: Reason| records.iter().any(|r| r.reason == reason
                && r.tick.count() == tick && r.mode_code == out.mode.code());
            if matches!(field, Field::Tension) && value == f32::INFINITY {
                prop_assert_eq!(out.mode, Mode::Safe);
                prop_assert!(logged(Reason::OverLimit(Limit::Tension)));
            } else {
                prop_assert_eq!(out.mode, Mode::Hold);
                prop_assert!(logged(Reason::Stop(StopReason::NonFinite)), "{:?}", records);
                prop_assert_eq!(out.target_length_m, None);
                prop_assert!(v.abs() <= prev.abs(), "{} -> {}", prev, v);
            }
        }
    }
}
