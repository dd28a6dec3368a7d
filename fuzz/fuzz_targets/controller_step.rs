//! Sequences of `Controller::step` with inputs drawn from the fuzz bytes.
//!
//! A case is a configuration (the default one with the winch limits and the tether range
//! drawn from raw `f32` bits; one that does not validate falls back to the default), a
//! starting length, a mode and up to `STEPS_MAX` steps. Every value that reaches the
//! controller is drawn from raw bits, so NaN, ∞, subnormals and huge values all occur.
//!
//! - Free mode: every input arbitrary, the encoder included, the clock jumping by
//!   0–255 ticks.
//! - Plant-consistent mode: a winch that follows the commands; the encoder reads the true
//!   length now, the true length of 1–15 ticks ago with that age, nothing, or a non-finite
//!   value; the clock advances one tick per step.
//!
//! Checked in both modes, from the `Output` alone (`output.rs`, `winch.rs`): the command
//! is finite with |v| ≤ v_max and a positive magnitude when it moves; the rate steps by
//! at most a·Δt (1 %, plus `rate_rounding_m_s` of l_max) unless
//! `limited.length_override`; the length acted
//! on is finite; the command never deploys at or beyond l_max + m nor retrieves at or
//! below l_min − m (m = `LENGTH_MARGIN_M`) from that length, and from inside the limits
//! the next acted-on length l + v·Δt stays inside [l_min − m, l_max + m].
//!
//! Checked in plant-consistent mode as well: no length override ever (a consistent
//! encoder never forces one); the length acted on is the true length bit for bit; the true
//! length stays inside [l_min − m, l_max + m] (plus 1 mm and a few ulps of `f32`).
#![no_main]

use arbitrary::{Arbitrary, Unstructured};
use libfuzzer_sys::fuzz_target;
use tether_controller::{Elements, OrbitUpdate, Reading, StateFix, TetherReading};
use tether_controller::{LENGTH_MARGIN_M, rate_rounding_m_s};
use tether_controller::{Config, Controller, Inputs, Maneuver, Telecommand, Tick, WinchCommand};

/// Most steps of one case (a few seconds of flight at the default 10 Hz tick).
const STEPS_MAX: usize = 600;

/// A reading from raw bits and an age.
#[derive(Arbitrary, Debug, Clone, Copy)]
struct RawReading {
    bits: u32,
    age_ticks: u8,
}

impl RawReading {
    fn reading(self) -> Reading<f32> {
        Reading {
            value: f32::from_bits(self.bits),
            age_ticks: u32::from(self.age_ticks),
        }
    }
}

/// The encoder of a consistent plant in one tick.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Encoder {
    Now,
    Aged(u8),
    Silent,
    NonFinite(u8),
}

/// An orbit update: the nominal orbit (7000 km, e = 0.01) at some epoch, or raw values.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Orbit {
    Nominal {
        mean_anomaly_bits: u64,
    },
    Elements {
        a: u64,
        e: u64,
        w: u64,
        m: u64,
        epoch: u64,
    },
    Fix {
        x: u64,
        y: u64,
        vx: u64,
        vy: u64,
        epoch: u64,
    },
}

impl Orbit {
    fn update(self, now: u64) -> OrbitUpdate {
        let f = f64::from_bits;
        match self {
            Self::Nominal { mean_anomaly_bits } => OrbitUpdate::Elements(Elements {
                semi_major_axis_m: 7.0e6,
                eccentricity: 0.01,
                argument_of_perigee_rad: 0.0,
                mean_anomaly_rad: (mean_anomaly_bits % 6284) as f64 * 1e-3,
                epoch: Tick::new(now),
            }),
            Self::Elements { a, e, w, m, epoch } => OrbitUpdate::Elements(Elements {
                semi_major_axis_m: f(a),
                eccentricity: f(e),
                argument_of_perigee_rad: f(w),
                mean_anomaly_rad: f(m),
                epoch: Tick::new(epoch),
            }),
            Self::Fix {
                x,
                y,
                vx,
                vy,
                epoch,
            } => OrbitUpdate::Fix(StateFix {
                position_m: [f(x), f(y)],
                velocity_m_s: [f(vx), f(vy)],
                epoch: Tick::new(epoch),
            }),
        }
    }
}

/// A telecommand; maneuver parameters from raw bits, or (`in_range`) a reel length inside
/// the tether range and a spin target below the spin limit, so the laws fly as often as
/// they are refused.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Command {
    Idle,
    Hold,
    Abort,
    ClearSafe,
    Engage { law: u8, bits: u32, in_range: bool },
}

impl Command {
    fn telecommand(self, c: &Config) -> Telecommand {
        match self {
            Self::Idle => Telecommand::Idle,
            Self::Hold => Telecommand::Hold,
            Self::Abort => Telecommand::Abort,
            Self::ClearSafe => Telecommand::ClearSafe,
            Self::Engage {
                law,
                bits,
                in_range,
            } => {
                let x = f32::from_bits(bits);
                let fraction = bits as f32 / u32::MAX as f32;
                let (spin, length) = if in_range {
                    (
                        fraction * c.spin_rate_max_rad_s,
                        c.tether_min_m + fraction * (c.tether_max_m - c.tether_min_m),
                    )
                } else {
                    (x, x)
                };
                Telecommand::Engage(match law % 9 {
                    0 => Maneuver::SpinUp {
                        target_rate_rad_s: spin,
                    },
                    1 => Maneuver::SpinDown {
                        target_rate_rad_s: spin,
                    },
                    2 => Maneuver::RaiseApsides,
                    3 => Maneuver::LowerApsides,
                    4 => Maneuver::AdvancePerigee,
                    5 => Maneuver::RegressPerigee,
                    6 => Maneuver::KeepForce { force_m_s2: x },
                    7 => Maneuver::Freeze { amplitude_m_s2: x },
                    _ => Maneuver::ReelTo { length_m: length },
                })
            }
        }
    }
}

/// The inputs of one step.
#[derive(Arbitrary, Debug, Clone, Copy)]
struct Step {
    /// α: `None` for the nominal spin (0.5 rad/s, measured this tick).
    alpha: Option<Option<RawReading>>,
    encoder: Encoder,
    /// The encoder reading of free mode.
    free_length: Option<RawReading>,
    free_rate_bits: u32,
    tension: Option<RawReading>,
    orbit: Option<Orbit>,
    telecommand: Option<Command>,
    tick_jump: u8,
}

/// The configuration of a case: the default, with the winch limits and the tether range
/// drawn from raw bits when they validate.
#[derive(Arbitrary, Debug)]
struct Setup {
    consistent: bool,
    limits: Option<[u32; 4]>,
    start_bits: u32,
}

fn config(setup: &Setup) -> Config {
    let mut c = Config::default();
    if let Some([rate, accel, lo, hi]) = setup.limits {
        let mut d = c;
        d.winch_rate_max_m_s = f32::from_bits(rate);
        d.winch_accel_max_m_s2 = f32::from_bits(accel);
        d.tether_min_m = f32::from_bits(lo);
        d.tether_max_m = f32::from_bits(hi);
        if d.validate().is_ok() {
            c = d;
        }
    }
    c
}

/// Distance tolerance of `f32` lengths near `l`, m: 1 mm plus four ulps.
fn slack(l: f32) -> f32 {
    1e-3 + 4.0 * (l.abs() * f32::EPSILON)
}

fn check(u: &mut Unstructured<'_>) -> arbitrary::Result<()> {
    let setup = Setup::arbitrary(u)?;
    let c = config(&setup);
    let valid = c.validate().expect("the default or a validated config");
    let dt = valid.tick_s();
    let (lo, hi) = (c.tether_min_m, c.tether_max_m);
    let (v_max, a_dt) = (c.winch_rate_max_m_s, c.winch_accel_max_m_s2 * dt);
    let m = LENGTH_MARGIN_M;
    let rounding = rate_rounding_m_s(hi, dt);
    // The tether starts inside its range (the length a configuration message carries).
    let start = (lo + (hi - lo) * (setup.start_bits as f32 / u32::MAX as f32)).clamp(lo, hi);
    let mut ctl = Controller::new(valid, start);
    let (mut tick, mut length, mut rate, mut alpha) = (0_u64, start, 0.0_f32, 0.0_f64);
    let mut past = vec![length];
    let mut prev = 0.0_f32;
    for _ in 0..STEPS_MAX {
        if u.is_empty() {
            break;
        }
        let step = Step::arbitrary(u)?;
        let tether = if setup.consistent {
            match step.encoder {
                Encoder::Now => Some((length, 0)),
                Encoder::Aged(age) => {
                    let age = usize::from(age % 16).min(past.len() - 1);
                    Some((past[past.len() - 1 - age], age as u32))
                }
                Encoder::Silent => None,
                Encoder::NonFinite(k) => Some((
                    [f32::NAN, f32::INFINITY, f32::NEG_INFINITY][usize::from(k % 3)],
                    0,
                )),
            }
            .map(|(length_m, age_ticks)| Reading {
                value: TetherReading {
                    length_m,
                    rate_m_s: rate,
                },
                age_ticks,
            })
        } else {
            step.free_length.map(|r| Reading {
                value: TetherReading {
                    length_m: f32::from_bits(r.bits),
                    rate_m_s: f32::from_bits(step.free_rate_bits),
                },
                age_ticks: u32::from(r.age_ticks),
            })
        };
        let inputs = Inputs {
            alpha_rad: match step.alpha {
                None => Some(Reading {
                    value: alpha as f32,
                    age_ticks: 0,
                }),
                Some(raw) => raw.map(RawReading::reading),
            },
            tether,
            tension_n: step.tension.map(RawReading::reading),
            orbit: step.orbit.map(|o| o.update(tick)),
            telecommand: step.telecommand.map(|t| t.telecommand(&c)),
        };
        let out = ctl.step(Tick::new(tick), &inputs);

        let v = out.command.signed_rate_m_s();
        assert!(
            v.is_finite() && v.abs() <= v_max,
            "v = {v}, v_max = {v_max}"
        );
        if let WinchCommand::Deploy { rate_m_s } | WinchCommand::Retrieve { rate_m_s } = out.command
        {
            assert!(rate_m_s > 0.0, "{:?}", out.command);
        }
        assert!(
            out.limited.length_override || (v - prev).abs() <= a_dt * 1.01 + rounding,
            "rate step {prev} -> {v} beyond a·Δt = {a_dt} without an override"
        );
        let l = out.limited.length_m;
        assert!(l.is_finite(), "acted on l = {l}");
        if l >= hi + m {
            assert!(v <= 0.0, "deploys at l = {l}");
        }
        if l <= lo - m {
            assert!(v >= 0.0, "retrieves at l = {l}");
        }
        if (lo..=hi).contains(&l) {
            let next = l + v * dt;
            assert!(
                (lo - m - slack(lo)..=hi + m + slack(hi)).contains(&next),
                "from l = {l} at v = {v} to {next}"
            );
        }

        if setup.consistent {
            assert!(
                !out.limited.length_override,
                "override on a consistent plant"
            );
            assert!(
                l == length,
                "acted on {l} at {length}"
            );
            rate = v;
            length += v * dt;
            past.push(length);
            if past.len() > 32 {
                past.remove(0);
            }
            assert!(
                (lo - m - slack(lo)..=hi + m + slack(hi)).contains(&length),
                "true length {length} outside [{lo}, {hi}]"
            );
            tick += 1;
        } else {
            tick = tick.wrapping_add(u64::from(step.tick_jump));
        }
        alpha = (alpha + 0.5 * f64::from(dt)).rem_euclid(std::f64::consts::TAU);
        while ctl.log_mut().pop().is_some() {}
        prev = v;
    }
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    let _ = check(&mut Unstructured::new(data));
});
