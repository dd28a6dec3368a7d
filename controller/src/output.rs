//! What the controller tells the winch each tick.
//!
//! Summary: [`WinchCommand`](crate::output::WinchCommand) is the one actuator command of the flight code. It is always
//! finite and, when produced by the controller, already inside the length, rate and
//! acceleration limits of the configured winch (see `winch.rs`), on the understanding that
//! the winch holds the commanded rate until the next step (one tick). [`Output`](crate::output::Output) carries it
//! with the telemetry of the step: mode, faults, the law's target, the estimates and what
//! the limiter acted on (so a test or fuzz harness checks the limits from the `Output`
//! alone).

use crate::estimator::SpinEstimate;
use crate::kepler::OrbitState;
use crate::mode::Mode;
use crate::safety::Faults;

/// What the winch is told to do this tick (rates are magnitudes, m/s, finite, ≥ 0).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum WinchCommand {
    /// Keep the tether length: reel stopped.
    Hold,
    /// Pay the tether out at `rate_m_s` (m/s, finite, ≥ 0).
    Deploy {
        /// Deploy rate magnitude, m/s.
        rate_m_s: f32,
    },
    /// Reel the tether in at `rate_m_s` (m/s, finite, ≥ 0).
    Retrieve {
        /// Retrieve rate magnitude, m/s.
        rate_m_s: f32,
    },
}

impl WinchCommand {
    /// The signed length rate dl/dt this command asks for, m/s: positive when deploying,
    /// negative when retrieving, zero when holding.
    pub fn signed_rate_m_s(&self) -> f32 {
        match *self {
            Self::Hold => 0.0,
            Self::Deploy { rate_m_s } => rate_m_s,
            Self::Retrieve { rate_m_s } => -rate_m_s,
        }
    }

    /// Stable name of the direction, as the CSV, the log tool and the PIL log print it.
    pub const fn name(&self) -> &'static str {
        match self {
            Self::Hold => "hold",
            Self::Deploy { .. } => "deploy",
            Self::Retrieve { .. } => "retrieve",
        }
    }

    /// Stable one-byte code of the direction used in the command log.
    pub const fn code(&self) -> u8 {
        match self {
            Self::Hold => 0,
            Self::Deploy { .. } => 1,
            Self::Retrieve { .. } => 2,
        }
    }

    /// The command of a direction code and a signed rate, `None` unless a controller
    /// writes them: the rate finite, zero for hold, positive for deploy, negative for
    /// retrieve.
    pub fn from_code(code: u8, signed_rate_m_s: f32) -> Option<Self> {
        let v = signed_rate_m_s;
        let command = [
            Self::Hold,
            Self::Deploy { rate_m_s: v },
            Self::Retrieve { rate_m_s: -v },
        ]
        .into_iter()
        .find(|c| c.code() == code)?;
        let valid = v.is_finite()
            && match command {
                Self::Hold => v == 0.0,
                Self::Deploy { .. } => v > 0.0,
                Self::Retrieve { .. } => v < 0.0,
            };
        valid.then_some(command)
    }
}

/// What the limiter acted on in one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Limited {
    /// The length the limits were applied to, m: this tick's reading brought forward by
    /// the commands since it was taken, or the dead-reckoned length.
    pub length_m: f32,
    /// Whether a reading of this tick was used for `length_m`.
    pub measured: bool,
    /// Whether the length limits overrode the acceleration limit this tick (a length
    /// correction toward a limit beyond what a·Δt of deceleration can absorb within
    /// [`LENGTH_MARGIN_M`](crate::winch::LENGTH_MARGIN_M)): the one documented reason for a rate step above a·Δt.
    pub length_override: bool,
}

/// Everything one step produces.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Output {
    /// The winch command, inside every limit.
    pub command: WinchCommand,
    /// Mode after the step.
    pub mode: Mode,
    /// Fault conditions seen this step.
    pub faults: Faults,
    /// The active law's target length, m (`None` when no law flies).
    pub target_length_m: Option<f32>,
    /// The active law's expected efficiency against instantaneous switching.
    pub expected_efficiency: Option<f32>,
    /// Spin estimate acted on.
    pub spin: SpinEstimate,
    /// Orbit state acted on (`None` when stale or never received).
    pub orbit: Option<OrbitState>,
    /// What the winch limiter acted on: the length it applied the limits to and whether
    /// the length limits overrode the acceleration limit (`winch.rs`).
    pub limited: Limited,
    /// Log records dropped so far because the ring was full.
    pub log_dropped: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sign convention other crates build on: +deploy, −retrieve, 0 hold (exact).
    #[test]
    fn signed_rate_follows_direction() {
        assert_eq!(WinchCommand::Hold.signed_rate_m_s(), 0.0);
        assert_eq!(
            WinchCommand::Deploy { rate_m_s: 0.5 }.signed_rate_m_s(),
            0.5
        );
        assert_eq!(
            WinchCommand::Retrieve { rate_m_s: 0.5 }.signed_rate_m_s(),
            -0.5
        );
    }

    /// A logged command reads back only with the sign its direction has: hold at exactly
    /// 0, deploy above 0, retrieve below 0; a zero or wrong-signed rate, a non-finite rate
    /// or an unknown code is no command (a mutation run let a retrieve at 0 m/s through).
    #[test]
    fn from_code_accepts_only_the_direction_sign() {
        use WinchCommand as C;
        assert_eq!(C::from_code(0, 0.0), Some(C::Hold));
        assert_eq!(C::from_code(1, 2.5), Some(C::Deploy { rate_m_s: 2.5 }));
        assert_eq!(C::from_code(2, -2.5), Some(C::Retrieve { rate_m_s: 2.5 }));
        for (code, v) in [
            (0, 1.0),
            (1, 0.0),
            (1, -0.0),
            (1, -1.0),
            (2, 0.0),
            (2, -0.0),
            (2, 1.0),
            (1, f32::INFINITY),
            (2, f32::NEG_INFINITY),
            (2, f32::NAN),
            (3, 0.0),
        ] {
            assert_eq!(C::from_code(code, v), None, "code {code}, rate {v}");
        }
    }
}
