//! Controller tests: one fixture world shared by the files of `tests/`, one file per
//! behaviour, tests named `<mode>_<event>_<outcome>`.

use super::*;
use crate::config::Config;
use crate::input::{Elements, Reading, StateFix, TetherReading};
use crate::log::Record;
use crate::mode::Limit;
use proptest::prelude::*;
use std::vec::Vec;

const MU: f64 = 3.986_004_418e14;

/// A world around the controller: a 7000 km orbit (e = 0.01) uplinked at tick 0 (in use
/// from tick `ELEMENTS_STAGES`, when its conversion ends), a spin
/// of `spin_rate` rad/s measured every tick, a perfect winch following the commands
/// (its encoder reads at tick k + 1 the rate commanded at tick k) unless `stalled`,
/// and a tension sensor. Each sensor's reading carries the age `*_age_ticks` (0 unless a
/// test sets it) and then holds the value of that many ticks ago (exact for α at a constant
/// spin, and for the length while the winch rate is constant).
struct World {
    ctl: Controller,
    tick: u64,
    length_m: f32,
    rate_m_s: f32,
    stalled: bool,
    alpha_rad: f64,
    spin_rate: f64,
    tension_n: f32,
    alpha_ok: bool,
    alpha_value: Option<f32>,
    encoder_ok: bool,
    encoder_value: Option<f32>,
    alpha_age_ticks: u32,
    encoder_age_ticks: u32,
    tension_age_ticks: u32,
}

fn elements(a: f64, e: f64) -> Elements {
    Elements {
        semi_major_axis_m: a,
        eccentricity: e,
        argument_of_perigee_rad: 0.0,
        mean_anomaly_rad: 0.2,
        epoch: Tick::new(0),
    }
}

impl World {
    fn new(cfg: Config) -> Self {
        Self::at(cfg, 7_000.0, 0.5)
    }

    /// The world with the tether at `length_m` and the spin at `spin_rate` rad/s, after
    /// the uplink at tick 0 and 30 ticks (the α tracker has settled).
    fn at(cfg: Config, length_m: f32, spin_rate: f64) -> Self {
        let mut w = Self {
            ctl: Controller::new(cfg.validate().unwrap(), length_m),
            tick: 0,
            length_m,
            rate_m_s: 0.0,
            stalled: false,
            alpha_rad: 0.0,
            spin_rate,
            tension_n: 100.0,
            alpha_ok: true,
            alpha_value: None,
            encoder_ok: true,
            encoder_value: None,
            alpha_age_ticks: 0,
            encoder_age_ticks: 0,
            tension_age_ticks: 0,
        };
        w.step_with(Some(OrbitUpdate::Elements(elements(7.0e6, 0.01))), None);
        w.run(30);
        w
    }

    fn inputs(&self, orbit: Option<OrbitUpdate>, tc: Option<Telecommand>) -> Inputs {
        let then_s = 0.1 * f64::from(self.alpha_age_ticks);
        let alpha = (self.alpha_rad - self.spin_rate * then_s).rem_euclid(std::f64::consts::TAU);
        let alpha = self.alpha_value.unwrap_or(alpha as f32);
        let length = self.length_m - self.rate_m_s * 0.1 * self.encoder_age_ticks as f32;
        Inputs {
            alpha_rad: self.alpha_ok.then_some(Reading {
                value: alpha,
                age_ticks: self.alpha_age_ticks,
            }),
            tether: self.encoder_ok.then_some(Reading {
                value: TetherReading {
                    length_m: self.encoder_value.unwrap_or(length),
                    rate_m_s: self.rate_m_s,
                },
                age_ticks: self.encoder_age_ticks,
            }),
            tension_n: Some(Reading {
                value: self.tension_n,
                age_ticks: self.tension_age_ticks,
            }),
            orbit,
            telecommand: tc,
        }
    }

    fn step_with(&mut self, orbit: Option<OrbitUpdate>, tc: Option<Telecommand>) -> Output {
        let inputs = self.inputs(orbit, tc);
        self.step_inputs(&inputs)
    }

    /// One step on `inputs` (however a test made them), the world moving on as usual.
    fn step_inputs(&mut self, inputs: &Inputs) -> Output {
        let out = self.ctl.step(Tick::new(self.tick), inputs);
        self.rate_m_s = if self.stalled {
            0.0
        } else {
            out.command.signed_rate_m_s()
        };
        self.length_m += self.rate_m_s * 0.1;
        self.alpha_rad = (self.alpha_rad + self.spin_rate * 0.1).rem_euclid(std::f64::consts::TAU);
        self.tick += 1;
        out
    }

    /// Uplinks `update` and steps to its verdict: the tick it arrives, then one tick per
    /// stage of its conversion (`kepler/staged.rs`); the output of the verdict tick.
    fn uplink(&mut self, update: OrbitUpdate) -> Output {
        let stages = match update {
            OrbitUpdate::Elements(_) => crate::kepler::ELEMENTS_STAGES,
            OrbitUpdate::Fix(_) => crate::kepler::FIX_STAGES,
        };
        self.step_with(Some(update), None);
        self.run(stages as usize)
    }

    fn command(&mut self, tc: Telecommand) -> Output {
        self.step_with(None, Some(tc))
    }

    fn run(&mut self, n: usize) -> Output {
        let mut out = self.step_with(None, None);
        for _ in 1..n {
            out = self.step_with(None, None);
        }
        out
    }

    fn records(&mut self) -> Vec<Record> {
        core::iter::from_fn(|| self.ctl.log_mut().pop()).collect()
    }
}

fn default_world() -> World {
    World::new(Config::default())
}

/// Table 2 needs each length change to fit in a small part of a quarter spin: a fast
/// winch (1 km/s, 1 km/s²) over a 0.5 km swing takes 1.4 s, against a 31 s quarter spin
/// at 0.05 rad/s.
fn spin_world() -> World {
    let cfg = Config {
        tether_min_m: 4_000.0,
        tether_max_m: 4_500.0,
        winch_rate_max_m_s: 1_000.0,
        winch_accel_max_m_s2: 1_000.0,
        transition_fraction_max: 1.0,
        ..Config::default()
    };
    let mut w = World::new(cfg);
    w.spin_rate = 0.05;
    w.length_m = 4_200.0;
    w.run(400);
    w
}

fn any_reading() -> impl Strategy<Value = Option<Reading<f32>>> {
    prop::option::of(
        (prop::num::f32::ANY, 0u32..40).prop_map(|(value, age_ticks)| Reading { value, age_ticks }),
    )
}

fn any_telecommand() -> impl Strategy<Value = Option<Telecommand>> {
    prop::option::weighted(
        0.2,
        prop_oneof![
            Just(Telecommand::Idle),
            Just(Telecommand::Hold),
            Just(Telecommand::Abort),
            Just(Telecommand::ClearSafe),
            Just(Telecommand::Engage(Maneuver::RaiseApsides)),
            Just(Telecommand::Engage(Maneuver::AdvancePerigee)),
            prop::num::f32::ANY.prop_map(|t| Telecommand::Engage(Maneuver::SpinUp {
                target_rate_rad_s: t
            })),
            prop::num::f32::ANY
                .prop_map(|f| Telecommand::Engage(Maneuver::KeepForce { force_m_s2: f })),
            prop::num::f32::ANY
                .prop_map(|a| Telecommand::Engage(Maneuver::Freeze { amplitude_m_s2: a })),
            prop::num::f32::ANY.prop_map(|l| Telecommand::Engage(Maneuver::ReelTo { length_m: l })),
        ],
    )
}

fn any_orbit() -> impl Strategy<Value = Option<OrbitUpdate>> {
    prop::option::weighted(
        0.05,
        (
            any::<f64>(),
            any::<f64>(),
            any::<f64>(),
            prop_oneof![Just(7.0e6), 6.0e6f64..8.0e6],
            0.0f64..0.95,
        )
            .prop_map(|(w, m, x, a, e)| {
                let el = Elements {
                    semi_major_axis_m: a,
                    eccentricity: e,
                    argument_of_perigee_rad: w,
                    mean_anomaly_rad: m,
                    epoch: Tick::new(0),
                };
                if x > 0.0 {
                    OrbitUpdate::Elements(el)
                } else {
                    OrbitUpdate::Elements(Elements {
                        semi_major_axis_m: x,
                        ..el
                    })
                }
            }),
    )
}

/// Every law, already flying (the worlds below engage each one and check it flies).
fn engaged(law: usize) -> World {
    let tidal = TidalModel::new(0.5, MU as f32);
    let force = tidal.radial_force_m_s2(7.0e6, 7_000.0);
    let maneuvers = [
        Maneuver::RaiseApsides,
        Maneuver::LowerApsides,
        Maneuver::AdvancePerigee,
        Maneuver::RegressPerigee,
        Maneuver::KeepForce { force_m_s2: force },
        Maneuver::Freeze {
            amplitude_m_s2: force,
        },
        Maneuver::ReelTo { length_m: 9_000.0 },
        Maneuver::SpinUp {
            target_rate_rad_s: 1.0,
        },
        Maneuver::SpinDown {
            target_rate_rad_s: 0.001,
        },
    ];
    let m = maneuvers[law % maneuvers.len()];
    let mut w = if matches!(m, Maneuver::SpinUp { .. } | Maneuver::SpinDown { .. }) {
        spin_world()
    } else {
        default_world()
    };
    assert_eq!(w.command(Telecommand::Engage(m)).mode, Mode::Maneuver(m));
    w.run(5);
    w.records();
    w
}

/// Telecommands from idle: engaged or refused with the logged reason.
mod admission;
/// The averaging condition referred to each law's longest length.
mod averaging;
/// Section V.B's keeping laws in the loop.
mod keeping;
/// The limiter's guarantees through the whole step, under any inputs.
mod limits;
/// A non-finite input while a law flies: hold, the flag and a logged `NonFinite`.
mod non_finite;
/// Tables 3, 4 and Section V.B on the averaged model at the rates of Eqs 27–29.
mod orbit_rates;
/// Orbit updates accepted and rejected.
mod orbit_update;
/// Over-limit conditions go to safe mode.
mod over_limit;
/// Reel-to reaches its length and holds.
mod reel;
/// Table 2 in the loop.
mod spin_laws;
/// Boot and the α tracker's settling: no fault at tick 0, early telecommands.
mod startup;
/// Every timeout at the tick before and the tick at which it expires.
mod timeouts;
