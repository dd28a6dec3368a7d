//! The generator's spread, and the controller's guarantees over generated configurations.

use super::*;
use crate::Telecommand;
use crate::controller::Controller;
use crate::input::{Elements, Inputs, OrbitUpdate, Reading, TetherReading};
use crate::maneuver::Maneuver;
use crate::output::WinchCommand;
use crate::time::Tick;
use crate::winch::{LENGTH_MARGIN_M, rate_rounding_m_s};
use proptest::prelude::*;
use std::string::String;
use std::vec::Vec;

/// A splitmix64 stream from `seed`: the draws of the spread test.
fn stream(mut seed: u64) -> impl FnMut() -> u64 {
    move || {
        seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// The neighbours of a field's value in its own type (below, above).
fn neighbours(field: Field, v: f64) -> (f64, f64) {
    match width(field) {
        Width::U32 => (v - 1.0, v + 1.0),
        Width::F32 => {
            let x = v as f32;
            (f64::from(x.next_down()), f64::from(x.next_up()))
        }
        Width::F64 => (v.next_down(), v.next_up()),
    }
}

/// Over 4 000 streams every field takes the lowest and the highest value the
/// configuration allows (with its neighbour below, resp. above, `validate` refuses the
/// configuration), and values of at least 20
/// binades (the integers: bit lengths) between: the whole range, not a corner. Catches a
/// generator that copies narrower ranges, never reaches a bound, or samples uniformly
/// (then every wide float field would sit in its top few binades).
#[test]
fn generated_configs_cover_every_range() {
    let configs: Vec<Config> = (0..4_000)
        .filter_map(|seed| Config::generate(stream(seed)).ok())
        .map(|v| *v.config())
        .collect();
    assert!(configs.len() > 3_900, "{} of 4000 generated", configs.len());
    for field in Field::ALL {
        let (mut lowest, mut highest) = (false, false);
        let mut binades = std::collections::BTreeSet::new();
        for c in &configs {
            let v = c.value(field);
            let r = c.range(field);
            assert!(r.contains(v), "{} = {v} outside {r}", field.name());
            let (below, above) = neighbours(field, v);
            // An integer beyond u32 has no configuration to refuse.
            let refused = |x: f64| {
                if width(field) == Width::U32 && !(0.0..=f64::from(u32::MAX)).contains(&x) {
                    return true;
                }
                let mut d = *c;
                d.set(field, x);
                d.validate().is_err()
            };
            lowest |= refused(below);
            highest |= refused(above);
            binades.insert(if v > 0.0 { libm::ilogb(v) } else { i32::MIN });
        }
        let name = field.name();
        assert!(
            lowest && highest,
            "{name}: lowest {lowest}, highest {highest}"
        );
        let wide = c_range_is_wide(&configs, field);
        assert!(
            !wide || binades.len() >= 20,
            "{name}: {} binades",
            binades.len()
        );
    }
    for reaction in [SafeReaction::HoldLength, SafeReaction::DeployToMax] {
        assert!(configs.iter().any(|c| c.safe_reaction == reaction));
    }
}

/// Whether the field's range spans more than 40 binades in some configuration.
fn c_range_is_wide(configs: &[Config], field: Field) -> bool {
    configs.iter().any(|c| {
        let r = c.range(field);
        let lo = if r.min > 0.0 {
            libm::ilogb(r.min)
        } else {
            -1_074
        };
        libm::ilogb(r.max.min(f64::MAX)) - lo > 40
    })
}

/// A stream of zeros gives the lowest value of every field when that validates, and the
/// result is reproducible: the same stream, the same configuration.
#[test]
fn generation_is_deterministic() {
    let a = Config::generate(stream(7)).map(|v| *v.config());
    let b = Config::generate(stream(7)).map(|v| *v.config());
    assert_eq!(a, b);
    // Zeros: every shortest tether exceeds the longest the body allows, 16 times.
    assert!(Config::generate(|| 0).is_err());
}

/// The encoder of a winch that follows the commands, in one tick.
#[derive(Clone, Copy, Debug)]
enum Encoder {
    Now,
    Aged(u32),
    Silent,
    NotANumber,
}

fn encoder() -> impl Strategy<Value = Encoder> {
    prop_oneof![
        4 => Just(Encoder::Now),
        1 => (1u32..16).prop_map(Encoder::Aged),
        1 => Just(Encoder::Silent),
        1 => Just(Encoder::NotANumber),
    ]
}

/// A telecommand, targets drawn inside the configuration's ranges (`fraction`).
fn telecommand(kind: u8, fraction: f32, c: &Config) -> Option<Telecommand> {
    let length_m = c.tether_min_m + fraction * (c.tether_max_m - c.tether_min_m);
    let rate = fraction * c.spin_rate_max_rad_s;
    Some(match kind {
        0 => Telecommand::Engage(Maneuver::ReelTo { length_m }),
        1 => Telecommand::Engage(Maneuver::SpinUp {
            target_rate_rad_s: rate,
        }),
        2 => Telecommand::Engage(Maneuver::SpinDown {
            target_rate_rad_s: rate,
        }),
        3 => Telecommand::Engage(Maneuver::RaiseApsides),
        4 => Telecommand::Hold,
        5 => Telecommand::Idle,
        6 => Telecommand::ClearSafe,
        _ => return None,
    })
}

/// An orbit the configuration can propagate when there is one: radius twice the
/// perigee floor radius or twice the radius where a tick is a quarter turn.
fn orbit(cfg: &ValidConfig) -> OrbitUpdate {
    let c = cfg.config();
    let floor = f64::from(c.body_radius_m) + f64::from(c.perigee_floor_altitude_m);
    let quarter = libm::cbrt(
        c.mu_m3_s2
            * ((f64::from(cfg.config().tick_period_us) * 1e-6) / core::f64::consts::FRAC_PI_2)
                .powi(2),
    );
    OrbitUpdate::Elements(Elements {
        semi_major_axis_m: 2.0 * floor.max(quarter),
        eccentricity: 0.01,
        argument_of_perigee_rad: 0.0,
        mean_anomaly_rad: 0.0,
        epoch: Tick::new(0),
    })
}

/// Distance tolerance of `f32` lengths near `l`, m: 1 mm plus four ulps.
fn slack(l: f32) -> f32 {
    1e-3 + 4.0 * (l.abs() * f32::EPSILON)
}

/// One tick of the harness: the encoder, a telecommand kind (most are none), its target
/// fraction and whether the tension is over its limit.
type Tick4 = (Encoder, u8, f32, bool);

/// Flies `steps` on `valid` (module `generated_configs_keep_the_guarantees`): the
/// guarantee that failed, or whether the tether moved at all.
fn fly(valid: ValidConfig, start: f32, spin: f32, steps: &[Tick4]) -> Result<bool, String> {
    let c = *valid.config();
    let dt = valid.tick_s();
    let (lo, hi, m) = (c.tether_min_m, c.tether_max_m, LENGTH_MARGIN_M);
    let rounding = rate_rounding_m_s(hi, dt);
    let (v_max, a_dt) = (c.winch_rate_max_m_s, c.winch_accel_max_m_s2 * dt);
    let mut length = (lo + start * (hi - lo)).clamp(lo, hi);
    let mut ctl = Controller::new(valid, length);
    let (mut rate, mut prev, mut alpha) = (0.0f32, 0.0f32, 0.0f32);
    let mut past = vec![length];
    let spin_rad_s = spin * c.spin_rate_max_rad_s;
    for (k, &(enc, kind, fraction, over)) in steps.iter().enumerate() {
        let reading = |length_m, age_ticks| {
            Some(Reading {
                value: TetherReading {
                    length_m,
                    rate_m_s: rate,
                },
                age_ticks,
            })
        };
        let tether = match enc {
            Encoder::Now => reading(length, 0),
            Encoder::Aged(age) => {
                let age = (age as usize).min(past.len() - 1);
                reading(past[past.len() - 1 - age], age as u32)
            }
            Encoder::Silent => None,
            Encoder::NotANumber => reading(f32::NAN, 0),
        };
        let inputs = Inputs {
            alpha_rad: Some(Reading {
                value: alpha,
                age_ticks: 0,
            }),
            tether,
            tension_n: Some(Reading {
                value: if over { 2.0 * c.tension_max_n } else { 0.0 },
                age_ticks: 0,
            }),
            orbit: (k == 0).then(|| orbit(&valid)),
            telecommand: telecommand(kind, fraction, &c),
        };
        let out = ctl.step(Tick::new(k as u64), &inputs);
        let v = out.command.signed_rate_m_s();
        let fail = |what: String| Err(format!("tick {k}: {what} ({c:?})"));
        if !(v.is_finite() && v.abs() <= v_max) {
            return fail(format!("v = {v}, v_max = {v_max}"));
        }
        if let WinchCommand::Deploy { rate_m_s } | WinchCommand::Retrieve { rate_m_s } = out.command
            && !(rate_m_s > 0.0)
        {
            return fail(format!("{:?}", out.command));
        }
        if !((v - prev).abs() <= a_dt * 1.01 + rounding) {
            return fail(format!(
                "{prev} -> {v} beyond a·Δt = {a_dt} ({:?})",
                out.limited
            ));
        }
        rate = v;
        length += v * dt;
        past.push(length);
        if !(lo - m - slack(lo)..=hi + m + slack(hi)).contains(&length) {
            return fail(format!("true length {length} outside [{lo}, {hi}]"));
        }
        alpha = crate::math::wrap_two_pi(alpha + spin_rad_s * dt);
        while ctl.log_mut().pop().is_some() {}
        prev = v;
    }
    Ok(past.iter().any(|l| *l != past[0]))
}

fn ticks() -> impl Strategy<Value = Vec<Tick4>> {
    prop::collection::vec(
        (
            encoder(),
            0u8..128,
            prop_oneof![Just(0.0f32), Just(1.0f32), 0.0f32..=1.0],
            prop::bool::weighted(0.005),
        ),
        1..1_500,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Over generated configurations (any tick, winch, tether range, gains, timeouts,
    /// body and safe reaction `validate` accepts), a winch that follows the commands,
    /// an encoder that reads the true length now, aged, not at all or NaN, a spin, a
    /// tension now and then over its limit, and telecommands that engage reel-to, spin
    /// and orbit laws, hold, idle or clear safe: every command is finite with
    /// |v| ≤ v_max and a positive magnitude when it moves, the rate steps by at most
    /// a·Δt (1 %, plus `rate_rounding_m_s` of l_max: a 70 km tether with a 0.12 s tick
    /// moves only 16 ulps in a·Δt², and rounding the length moved a step 1.5 % past
    /// a·Δt), and the true length stays in [l_min − m, l_max + m] (m = `LENGTH_MARGIN_M`,
    /// plus 1 mm and four ulps). With the limiter decelerating by a·Δt where the stopping
    /// curve asks for a rounding more, or bringing aged readings forward by the summed
    /// rates, 475–768 km tethers raised overrides on 1.002–1.13·a·Δt steps.
    /// Catches a guarantee that holds for the default configuration only (a limiter
    /// that assumes l_max − l_min ≫ a·Δt², a tick of 0.1 s or v_max ≥ a·Δt).
    #[test]
    fn generated_configs_keep_the_guarantees(
        draws in prop::collection::vec(any::<u64>(), 64..160),
        start in 0.0f32..=1.0,
        spin in -1.0f32..=1.0,
        steps in ticks(),
    ) {
        let mut words = draws.into_iter();
        let generated = Config::generate(|| words.next().unwrap_or(0));
        prop_assume!(generated.is_ok());
        if let Err(e) = fly(generated.unwrap(), start, spin, &steps) {
            prop_assert!(false, "{}", e);
        }
    }
}

/// The property above is not vacuous: on 300 generated configurations with one fixed
/// script (reel to three quarters of the range; the tension over its limit, so safe
/// mode deploys to l_max where configured; safe cleared; reel to a quarter), the tether
/// moves in most of them (measured 178 of 300, 0.593; the others have a body or tick no
/// orbit update fits, so every law is refused, or a winch too slow to move an `f32`
/// length).
#[test]
fn generated_configs_fly() {
    let mut script: Vec<Tick4> = vec![(Encoder::Now, 255, 0.0, false); 400];
    script[1] = (Encoder::Now, 0, 0.75, false);
    script[100] = (Encoder::Now, 255, 0.0, true);
    script[200] = (Encoder::Now, 6, 0.0, false);
    script[201] = (Encoder::Now, 0, 0.25, false);
    let moved = (0..300)
        .filter_map(|seed| Config::generate(stream(seed)).ok())
        .map(|valid| fly(valid, 0.5, 0.5, &script))
        .collect::<Result<Vec<bool>, String>>()
        .unwrap();
    let share = moved.iter().filter(|m| **m).count() as f64 / moved.len() as f64;
    std::eprintln!("moved in {share:.3} of {}", moved.len());
    assert!(share >= 0.57, "{share}");
}
