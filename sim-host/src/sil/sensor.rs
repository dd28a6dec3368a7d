//! Sensor model: what the controller would measure, given the truth.
//!
//! Each tick [`Sensors::measure`](crate::sil::sensor::Sensors::measure) turns the plant's truth into the controller's
//! [`Inputs`](tether_controller::Inputs):
//! - α: truth + bias + Gaussian noise, delivered `alpha_latency_ticks` late (its age says
//!   so), lost with probability `alpha_dropout_probability` per tick and during injected
//!   dropouts;
//! - winch encoder: length quantized to `encoder_quantum_m`, rate from the tachometer;
//! - tension: the truth (Eq 17, in newtons), or the injected spike, delivered late with
//!   its age during a `tension-late` fault;
//! - orbit, every `orbit_update_period_s` (once at the start when 0) until an injected
//!   orbit loss: either osculating elements of the mass center, with the position error
//!   mapped to a semi-major-axis error σ and a mean-anomaly error σ/a, or a position and
//!   velocity fix with Gaussian errors on each axis (`orbit_source`).
//!
//! Every draw comes from one ChaCha8 stream seeded by the scenario's seed, in a fixed
//! order per tick, so a run is bit-for-bit repeatable on any machine.

use crate::scenario::{OrbitSource, SensorSettings};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, StandardUniform};
use std::collections::VecDeque;
use tether_controller::Tick;
use tether_controller::{
    Elements as UplinkElements, Inputs, OrbitUpdate, Reading, StateFix, TetherReading,
};

/// The truth a sensor sees at every tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    /// Tether azimuth α, rad.
    pub alpha_rad: f64,
    /// Tether length, m.
    pub length_m: f64,
    /// Tether rate, m/s.
    pub length_rate_m_s: f64,
    /// Tension, N.
    pub tension_n: f64,
}

/// The orbit's truth an uplink is made from: only computed at the ticks an uplink goes out
/// (its mean anomaly and position cost more than the rest of a tick's truth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitTruth {
    /// Osculating semi-major axis, m.
    pub a_m: f64,
    /// Osculating eccentricity.
    pub e: f64,
    /// Osculating argument of perigee, rad.
    pub omega_rad: f64,
    /// Osculating mean anomaly, rad.
    pub mean_anomaly_rad: f64,
    /// Inertial position of the mass center in the orbit plane, m.
    pub position_m: [f64; 2],
    /// Inertial velocity of the mass center, m/s.
    pub velocity_m_s: [f64; 2],
}

/// Faults the sensor model is told about this tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorFaults {
    /// No α measurement arrives.
    pub alpha_dropout: bool,
    /// The tension reading is replaced by this value, N.
    pub tension_spike_n: Option<f64>,
    /// No orbit update arrives any more.
    pub orbit_lost: bool,
    /// No encoder reading arrives.
    pub encoder_dropout: bool,
    /// The encoder reads NaN.
    pub encoder_nan: bool,
    /// The encoder's reading arrives this many ticks late, with that age.
    pub encoder_late_ticks: Option<u32>,
    /// The tension reading arrives this many ticks late, with that age.
    pub tension_late_ticks: Option<u32>,
}

/// The seeded sensor model of one run.
pub struct Sensors {
    settings: SensorSettings,
    rng: ChaCha8Rng,
    alpha_noise: Normal<f64>,
    orbit_noise: Normal<f64>,
    velocity_noise: Normal<f64>,
    /// α truths waiting out the latency, oldest first.
    alpha_delay: VecDeque<f64>,
    /// The last encoder readings (length, rate), newest first, for late readings.
    encoder_history: VecDeque<(f64, f64)>,
    /// The last tension readings (spikes included), newest first, for late readings.
    tension_history: VecDeque<f64>,
    /// Ticks between orbit uplinks (0: only the first).
    uplink_every_ticks: u64,
}

/// Encoder and tension readings kept for `encoder-late` and `tension-late` faults (one
/// more than the longest delay).
const HISTORY: usize = crate::scenario::MAX_LATE_TICKS as usize + 1;

impl Sensors {
    /// The encoder reading of this tick: quantised length and tachometer rate, or none
    /// (dropout), NaN, or the reading of `k` ticks ago with age `k` (late).
    fn encoder(&mut self, truth: &Truth, faults: SensorFaults) -> Option<Reading<TetherReading>> {
        let length_m = quantize(truth.length_m, self.settings.encoder_quantum_m);
        if self.encoder_history.len() == HISTORY {
            self.encoder_history.pop_back();
        }
        self.encoder_history
            .push_front((length_m, truth.length_rate_m_s));
        if faults.encoder_dropout {
            return None;
        }
        let late = faults.encoder_late_ticks.unwrap_or(0);
        let (length_m, rate_m_s) = self
            .encoder_history
            .get(late as usize)
            .copied()
            .unwrap_or((length_m, truth.length_rate_m_s));
        let value = if faults.encoder_nan {
            TetherReading {
                length_m: f32::NAN,
                rate_m_s: f32::NAN,
            }
        } else {
            TetherReading {
                length_m: length_m as f32,
                rate_m_s: rate_m_s as f32,
            }
        };
        Some(Reading {
            value,
            age_ticks: late,
        })
    }

    /// The tension reading of this tick: the truth or the injected spike, or during a
    /// `tension-late` fault the reading of `k` ticks ago with age `k`.
    fn tension(&mut self, truth: &Truth, faults: SensorFaults) -> Reading<f32> {
        let now = faults.tension_spike_n.unwrap_or(truth.tension_n);
        if self.tension_history.len() == HISTORY {
            self.tension_history.pop_back();
        }
        self.tension_history.push_front(now);
        let late = faults.tension_late_ticks.unwrap_or(0);
        let value = self
            .tension_history
            .get(late as usize)
            .copied()
            .unwrap_or(now);
        Reading {
            value: value as f32,
            age_ticks: late,
        }
    }

    /// A sensor model with these settings, seeded.
    ///
    /// # Errors
    /// A noise standard deviation that is negative or not finite.
    pub fn new(
        settings: SensorSettings,
        seed: u64,
        tick_s: f64,
    ) -> Result<Self, rand_distr::NormalError> {
        let period = settings.orbit_update_period_s;
        Ok(Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            alpha_noise: Normal::new(0.0, settings.alpha_noise_rad)?,
            orbit_noise: Normal::new(0.0, settings.orbit_position_error_m)?,
            velocity_noise: Normal::new(0.0, settings.orbit_velocity_error_m_s)?,
            alpha_delay: VecDeque::with_capacity(settings.alpha_latency_ticks as usize + 1),
            encoder_history: VecDeque::with_capacity(HISTORY),
            tension_history: VecDeque::with_capacity(HISTORY),
            uplink_every_ticks: if period > 0.0 {
                (period / tick_s).round().max(1.0) as u64
            } else {
                0
            },
            settings,
        })
    }

    /// The controller's inputs at tick `now` (telecommands are added by the runner);
    /// `orbit_truth` is called only when an orbit uplink goes out at this tick.
    pub fn measure(
        &mut self,
        now: Tick,
        truth: &Truth,
        orbit_truth: impl FnOnce() -> OrbitTruth,
        faults: SensorFaults,
    ) -> Inputs {
        // Fixed draw order every tick, whether or not a value is used: the stream, and so
        // the run, does not depend on which faults are active.
        let draws = Draws {
            alpha_noise_rad: self.alpha_noise.sample(&mut self.rng),
            dropout: StandardUniform.sample(&mut self.rng),
            a_error_m: self.orbit_noise.sample(&mut self.rng),
            m_error_m: self.orbit_noise.sample(&mut self.rng),
            fix_error: [
                self.orbit_noise.sample(&mut self.rng),
                self.orbit_noise.sample(&mut self.rng),
                self.velocity_noise.sample(&mut self.rng),
                self.velocity_noise.sample(&mut self.rng),
            ],
        };
        Inputs {
            alpha_rad: self.alpha(truth, faults, &draws),
            tether: self.encoder(truth, faults),
            tension_n: Some(self.tension(truth, faults)),
            orbit: self.orbit(now, orbit_truth, faults, &draws),
            telecommand: None,
        }
    }

    /// The α reading: delayed by the latency, biased, noisy, or lost to a dropout.
    fn alpha(
        &mut self,
        truth: &Truth,
        faults: SensorFaults,
        draws: &Draws,
    ) -> Option<Reading<f32>> {
        let s = self.settings;
        self.alpha_delay.push_back(truth.alpha_rad);
        let latency = s.alpha_latency_ticks as usize;
        let delayed = if self.alpha_delay.len() > latency {
            self.alpha_delay.pop_front()
        } else {
            None
        };
        let lost = faults.alpha_dropout || draws.dropout < s.alpha_dropout_probability;
        match delayed {
            Some(alpha) if !lost => Some(Reading {
                value: (alpha + s.alpha_bias_rad + draws.alpha_noise_rad) as f32,
                age_ticks: s.alpha_latency_ticks,
            }),
            _ => None,
        }
    }

    /// The orbit knowledge uplinked at tick `now`, if one is due and not lost: elements
    /// with errors in a and in the mean anomaly, or a position/velocity fix with errors.
    fn orbit(
        &self,
        now: Tick,
        orbit_truth: impl FnOnce() -> OrbitTruth,
        faults: SensorFaults,
        draws: &Draws,
    ) -> Option<OrbitUpdate> {
        let due = now.count() == 0
            || (self.uplink_every_ticks > 0 && now.count().is_multiple_of(self.uplink_every_ticks));
        let e = draws.fix_error;
        (due && !faults.orbit_lost).then(|| match (self.settings.orbit_source, orbit_truth()) {
            (OrbitSource::Elements, truth) => OrbitUpdate::Elements(UplinkElements {
                semi_major_axis_m: truth.a_m + draws.a_error_m,
                eccentricity: truth.e,
                argument_of_perigee_rad: truth.omega_rad,
                mean_anomaly_rad: truth.mean_anomaly_rad + draws.m_error_m / truth.a_m,
                epoch: now,
            }),
            (OrbitSource::Fix, truth) => OrbitUpdate::Fix(StateFix {
                position_m: [truth.position_m[0] + e[0], truth.position_m[1] + e[1]],
                velocity_m_s: [truth.velocity_m_s[0] + e[2], truth.velocity_m_s[1] + e[3]],
                epoch: now,
            }),
        })
    }
}

/// One tick's random draws, taken in a fixed order.
struct Draws {
    alpha_noise_rad: f64,
    dropout: f64,
    a_error_m: f64,
    m_error_m: f64,
    fix_error: [f64; 4],
}

/// Rounds to the nearest multiple of `quantum` (identity for 0).
fn quantize(x: f64, quantum: f64) -> f64 {
    if quantum > 0.0 {
        (x / quantum).round() * quantum
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn truth(alpha: f64) -> Truth {
        Truth {
            alpha_rad: alpha,
            length_m: 20_000.004,
            length_rate_m_s: 1.5,
            tension_n: 100.0,
        }
    }

    fn orbit() -> OrbitTruth {
        OrbitTruth {
            a_m: 7.0e6,
            e: 0.02,
            omega_rad: 0.1,
            mean_anomaly_rad: 0.2,
            position_m: [7.0e6, 0.0],
            velocity_m_s: [0.0, 7.5e3],
        }
    }

    /// α arrives `alpha_latency_ticks` late with that age; the encoder is quantized; the
    /// first tick carries the uplink.
    #[test]
    fn latency_quantum_and_first_uplink() {
        let settings = SensorSettings {
            alpha_latency_ticks: 2,
            encoder_quantum_m: 0.01,
            ..SensorSettings::default()
        };
        let mut s = Sensors::new(settings, 1, 0.1).unwrap();
        let first = s.measure(Tick::new(0), &truth(0.0), orbit, SensorFaults::default());
        assert!(first.alpha_rad.is_none() && first.orbit.is_some());
        assert!(
            s.measure(Tick::new(1), &truth(0.1), orbit, SensorFaults::default())
                .alpha_rad
                .is_none()
        );
        let third = s.measure(Tick::new(2), &truth(0.2), orbit, SensorFaults::default());
        let alpha = third.alpha_rad.unwrap();
        assert_eq!((alpha.value, alpha.age_ticks), (0.0, 2));
        assert!((third.tether.unwrap().value.length_m - 20_000.0).abs() < 1e-3);
        assert!(third.orbit.is_none());
    }

    /// The same seed gives the same noise; a dropout fault removes α; a spike replaces the
    /// tension.
    #[test]
    fn seeded_noise_and_faults() {
        let settings = SensorSettings {
            alpha_noise_rad: 0.01,
            ..SensorSettings::default()
        };
        let draw = |seed| {
            Sensors::new(settings, seed, 0.1).unwrap().measure(
                Tick::new(0),
                &truth(1.0),
                orbit,
                SensorFaults::default(),
            )
        };
        assert_eq!(draw(3), draw(3));
        assert_ne!(draw(3).alpha_rad, draw(4).alpha_rad);
        let faults = SensorFaults {
            alpha_dropout: true,
            tension_spike_n: Some(5e5),
            orbit_lost: true,
            ..SensorFaults::default()
        };
        let mut s = Sensors::new(settings, 3, 0.1).unwrap();
        let m = s.measure(Tick::new(0), &truth(1.0), orbit, faults);
        assert!(m.alpha_rad.is_none() && m.orbit.is_none());
        assert!((m.tension_n.unwrap().value - 5e5).abs() < 1.0);
    }

    /// The orbit's truth is computed at the uplink ticks only (the first and every
    /// `orbit_update_period_s`), and not while the orbit is lost; the uplinks carry it.
    /// Catches a runner's lazy truth that is asked for at the wrong ticks or not at all.
    #[test]
    fn orbit_truth_only_at_uplinks() {
        let settings = SensorSettings {
            orbit_update_period_s: 0.3,
            ..SensorSettings::default()
        };
        let mut s = Sensors::new(settings, 5, 0.1).unwrap();
        let mut asked = Vec::new();
        for k in 0..7 {
            let faults = SensorFaults {
                orbit_lost: k == 6,
                ..SensorFaults::default()
            };
            let inputs = s.measure(
                Tick::new(k),
                &truth(0.0),
                || {
                    asked.push(k);
                    orbit()
                },
                faults,
            );
            assert_eq!(inputs.orbit.is_some(), k == 0 || k == 3, "tick {k}");
        }
        assert_eq!(asked, [0, 3]);
    }

    /// During a `tension-late` fault of `k` ticks the tension reading is the one measured
    /// `k` ticks before, spike included, with age `k`; outside it the reading is this
    /// tick's with age 0. Catches a late reading that carries age 0 or today's value.
    #[test]
    fn late_tension_is_an_older_reading_with_its_age() {
        let mut s = Sensors::new(SensorSettings::default(), 1, 0.1).unwrap();
        let mut read = |k: u64, tension_n: f64, faults: SensorFaults| {
            let t = Truth {
                tension_n,
                ..truth(0.0)
            };
            s.measure(Tick::new(k), &t, orbit, faults)
                .tension_n
                .unwrap()
        };
        let late = |ticks| SensorFaults {
            tension_late_ticks: Some(ticks),
            ..SensorFaults::default()
        };
        for k in 0..5 {
            let r = read(k, 100.0 + k as f64, SensorFaults::default());
            assert_eq!((r.value, r.age_ticks), (100.0 + k as f32, 0));
        }
        let spike = SensorFaults {
            tension_spike_n: Some(9e3),
            ..late(3)
        };
        let r = read(5, 105.0, spike);
        assert_eq!((r.value, r.age_ticks), (102.0, 3), "tick 5");
        let r = read(6, 106.0, late(3));
        assert_eq!((r.value, r.age_ticks), (103.0, 3), "tick 6");
        let r = read(7, 107.0, late(3));
        assert_eq!((r.value, r.age_ticks), (104.0, 3), "tick 7");
        let r = read(8, 108.0, late(3));
        assert_eq!(
            (r.value, r.age_ticks),
            (9e3, 3),
            "the spike of tick 5 at tick 8"
        );
        let r = read(9, 109.0, SensorFaults::default());
        assert_eq!((r.value, r.age_ticks), (109.0, 0));
    }
}
