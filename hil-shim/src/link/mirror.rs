//! Serde mirrors of the controller's types, so that the link carries exactly what the
//! controller consumes and produces.
//!
//! Summary: the controller crate has no serde (it need not know about the link); each of
//! its types that crosses the link has a private mirror here with the same fields, and the
//! `with` modules ([`tick`], [`inputs`], [`mode`], [`winch_command`], [`config`],
//! [`problem`], [`restored`]) serialize the
//! controller's type through its mirror. Conversions are exhaustive struct literals and
//! matches with no `_` arm: a change of a controller type breaks this build rather than the
//! wire. `f64` orbit values and `f32` readings travel as their exact bits, so the firmware
//! steps on bit-identical inputs (PIL equals SIL).
//!
//! Assumptions and limitations: the mirrors follow the controller's field and variant
//! order; reordering them is a wire change and bumps
//! [`VERSION`]. A `serde` feature in the controller would
//! make this module unnecessary.
//!
//! [`tick`]: crate::link::mirror::tick
//! [`inputs`]: crate::link::mirror::inputs
//! [`mode`]: crate::link::mirror::mode
//! [`winch_command`]: crate::link::mirror::winch_command
//! [`config`]: crate::link::mirror::config
//! [`problem`]: crate::link::mirror::problem
//! [`restored`]: crate::link::mirror::restored
//! [`VERSION`]: crate::link::frame::VERSION

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use tether_controller::Tick;
use tether_controller::log::DecodeError;
use tether_controller::{Config, WinchCommand};
use tether_controller::{
    Elements, Inputs, OrbitUpdate, Reading, StateFix, Telecommand, TetherReading,
};
use tether_controller::{Maneuver, Mode};
use tether_controller::{Problem, Restored, SafeReaction, Staleness};

#[derive(Serialize, Deserialize)]
struct ReadingWire<T> {
    value: T,
    age_ticks: u32,
}

#[derive(Serialize, Deserialize)]
struct TetherWire {
    length_m: f32,
    rate_m_s: f32,
}

#[derive(Serialize, Deserialize)]
struct ElementsWire {
    semi_major_axis_m: f64,
    eccentricity: f64,
    argument_of_perigee_rad: f64,
    mean_anomaly_rad: f64,
    epoch: u64,
}

#[derive(Serialize, Deserialize)]
struct FixWire {
    position_m: [f64; 2],
    velocity_m_s: [f64; 2],
    epoch: u64,
}

#[derive(Serialize, Deserialize)]
enum OrbitWire {
    Elements(ElementsWire),
    Fix(FixWire),
}

#[derive(Serialize, Deserialize)]
enum ManeuverWire {
    SpinUp { target_rate_rad_s: f32 },
    SpinDown { target_rate_rad_s: f32 },
    RaiseApsides,
    LowerApsides,
    AdvancePerigee,
    RegressPerigee,
    KeepForce { force_m_s2: f32 },
    Freeze { amplitude_m_s2: f32 },
    ReelTo { length_m: f32 },
}

#[derive(Serialize, Deserialize)]
enum TelecommandWire {
    Idle,
    Hold,
    Engage(ManeuverWire),
    Abort,
    ClearSafe,
}

#[derive(Serialize, Deserialize)]
struct InputsWire {
    alpha_rad: Option<ReadingWire<f32>>,
    tether: Option<ReadingWire<TetherWire>>,
    tension_n: Option<ReadingWire<f32>>,
    orbit: Option<OrbitWire>,
    telecommand: Option<TelecommandWire>,
}

#[derive(Serialize, Deserialize)]
enum ModeWire {
    Idle,
    Hold,
    Maneuver(ManeuverWire),
    Safe,
}

#[derive(Serialize, Deserialize)]
enum WinchCommandWire {
    Hold,
    Deploy { rate_m_s: f32 },
    Retrieve { rate_m_s: f32 },
}

#[derive(Serialize, Deserialize)]
enum SafeReactionWire {
    HoldLength,
    DeployToMax,
}

#[derive(Serialize, Deserialize)]
struct ConfigWire {
    lambda1: f32,
    tether_min_m: f32,
    tether_max_m: f32,
    winch_rate_max_m_s: f32,
    winch_accel_max_m_s2: f32,
    tick_period_us: u32,
    mu_m3_s2: f64,
    body_radius_m: f32,
    perigee_floor_altitude_m: f32,
    spin_rate_max_rad_s: f32,
    tension_max_n: f32,
    safe_reaction: SafeReactionWire,
    alpha_timeout_ticks: u32,
    length_timeout_ticks: u32,
    tension_timeout_ticks: u32,
    orbit_timeout_ticks: u32,
    alpha_gain: f32,
    rate_gain: f32,
    averaging_ratio_min: f32,
    transition_fraction_max: f32,
    efficiency_min: f32,
    eccentricity_min: f32,
    winch_tracking_tolerance_m_s: f32,
    winch_tracking_ticks: u32,
    reel_tolerance_m: f32,
}

#[derive(Serialize, Deserialize)]
enum ProblemWire {
    NotFinite,
    OutOfRange,
}

#[derive(Serialize, Deserialize)]
enum RestoredWire {
    Resumed { age_ticks: u64 },
    Stale(StalenessWire),
    Damaged(DecodeErrorWire),
}

#[derive(Serialize, Deserialize)]
enum StalenessWire {
    ClockBack,
    TooOld { age_ticks: u64 },
    OtherConfig,
}

#[derive(Serialize, Deserialize)]
enum DecodeErrorWire {
    Truncated,
    BadMagic,
    UnsupportedVersion,
    BadSync,
    BadChecksum,
    BadField,
}

fn reading_to_wire<T, W>(reading: Reading<T>, value: impl FnOnce(T) -> W) -> ReadingWire<W> {
    ReadingWire {
        value: value(reading.value),
        age_ticks: reading.age_ticks,
    }
}

fn reading_from_wire<W, T>(wire: ReadingWire<W>, value: impl FnOnce(W) -> T) -> Reading<T> {
    Reading {
        value: value(wire.value),
        age_ticks: wire.age_ticks,
    }
}

impl From<TetherReading> for TetherWire {
    fn from(r: TetherReading) -> Self {
        Self {
            length_m: r.length_m,
            rate_m_s: r.rate_m_s,
        }
    }
}

impl From<TetherWire> for TetherReading {
    fn from(w: TetherWire) -> Self {
        Self {
            length_m: w.length_m,
            rate_m_s: w.rate_m_s,
        }
    }
}

impl From<OrbitUpdate> for OrbitWire {
    fn from(update: OrbitUpdate) -> Self {
        match update {
            OrbitUpdate::Elements(e) => Self::Elements(ElementsWire {
                semi_major_axis_m: e.semi_major_axis_m,
                eccentricity: e.eccentricity,
                argument_of_perigee_rad: e.argument_of_perigee_rad,
                mean_anomaly_rad: e.mean_anomaly_rad,
                epoch: e.epoch.count(),
            }),
            OrbitUpdate::Fix(f) => Self::Fix(FixWire {
                position_m: f.position_m,
                velocity_m_s: f.velocity_m_s,
                epoch: f.epoch.count(),
            }),
        }
    }
}

impl From<OrbitWire> for OrbitUpdate {
    fn from(wire: OrbitWire) -> Self {
        match wire {
            OrbitWire::Elements(e) => Self::Elements(Elements {
                semi_major_axis_m: e.semi_major_axis_m,
                eccentricity: e.eccentricity,
                argument_of_perigee_rad: e.argument_of_perigee_rad,
                mean_anomaly_rad: e.mean_anomaly_rad,
                epoch: Tick::new(e.epoch),
            }),
            OrbitWire::Fix(f) => Self::Fix(StateFix {
                position_m: f.position_m,
                velocity_m_s: f.velocity_m_s,
                epoch: Tick::new(f.epoch),
            }),
        }
    }
}

impl From<Maneuver> for ManeuverWire {
    fn from(m: Maneuver) -> Self {
        match m {
            Maneuver::SpinUp { target_rate_rad_s } => Self::SpinUp { target_rate_rad_s },
            Maneuver::SpinDown { target_rate_rad_s } => Self::SpinDown { target_rate_rad_s },
            Maneuver::RaiseApsides => Self::RaiseApsides,
            Maneuver::LowerApsides => Self::LowerApsides,
            Maneuver::AdvancePerigee => Self::AdvancePerigee,
            Maneuver::RegressPerigee => Self::RegressPerigee,
            Maneuver::KeepForce { force_m_s2 } => Self::KeepForce { force_m_s2 },
            Maneuver::Freeze { amplitude_m_s2 } => Self::Freeze { amplitude_m_s2 },
            Maneuver::ReelTo { length_m } => Self::ReelTo { length_m },
        }
    }
}

impl From<ManeuverWire> for Maneuver {
    fn from(w: ManeuverWire) -> Self {
        match w {
            ManeuverWire::SpinUp { target_rate_rad_s } => Self::SpinUp { target_rate_rad_s },
            ManeuverWire::SpinDown { target_rate_rad_s } => Self::SpinDown { target_rate_rad_s },
            ManeuverWire::RaiseApsides => Self::RaiseApsides,
            ManeuverWire::LowerApsides => Self::LowerApsides,
            ManeuverWire::AdvancePerigee => Self::AdvancePerigee,
            ManeuverWire::RegressPerigee => Self::RegressPerigee,
            ManeuverWire::KeepForce { force_m_s2 } => Self::KeepForce { force_m_s2 },
            ManeuverWire::Freeze { amplitude_m_s2 } => Self::Freeze { amplitude_m_s2 },
            ManeuverWire::ReelTo { length_m } => Self::ReelTo { length_m },
        }
    }
}

impl From<Telecommand> for TelecommandWire {
    fn from(t: Telecommand) -> Self {
        match t {
            Telecommand::Idle => Self::Idle,
            Telecommand::Hold => Self::Hold,
            Telecommand::Engage(m) => Self::Engage(m.into()),
            Telecommand::Abort => Self::Abort,
            Telecommand::ClearSafe => Self::ClearSafe,
        }
    }
}

impl From<TelecommandWire> for Telecommand {
    fn from(w: TelecommandWire) -> Self {
        match w {
            TelecommandWire::Idle => Self::Idle,
            TelecommandWire::Hold => Self::Hold,
            TelecommandWire::Engage(m) => Self::Engage(m.into()),
            TelecommandWire::Abort => Self::Abort,
            TelecommandWire::ClearSafe => Self::ClearSafe,
        }
    }
}

impl From<Inputs> for InputsWire {
    fn from(i: Inputs) -> Self {
        Self {
            alpha_rad: i.alpha_rad.map(|r| reading_to_wire(r, |v| v)),
            tether: i.tether.map(|r| reading_to_wire(r, TetherWire::from)),
            tension_n: i.tension_n.map(|r| reading_to_wire(r, |v| v)),
            orbit: i.orbit.map(OrbitWire::from),
            telecommand: i.telecommand.map(TelecommandWire::from),
        }
    }
}

impl From<InputsWire> for Inputs {
    fn from(w: InputsWire) -> Self {
        Self {
            alpha_rad: w.alpha_rad.map(|r| reading_from_wire(r, |v| v)),
            tether: w.tether.map(|r| reading_from_wire(r, TetherReading::from)),
            tension_n: w.tension_n.map(|r| reading_from_wire(r, |v| v)),
            orbit: w.orbit.map(OrbitUpdate::from),
            telecommand: w.telecommand.map(Telecommand::from),
        }
    }
}

impl From<Mode> for ModeWire {
    fn from(m: Mode) -> Self {
        match m {
            Mode::Idle => Self::Idle,
            Mode::Hold => Self::Hold,
            Mode::Maneuver(m) => Self::Maneuver(m.into()),
            Mode::Safe => Self::Safe,
        }
    }
}

impl From<ModeWire> for Mode {
    fn from(w: ModeWire) -> Self {
        match w {
            ModeWire::Idle => Self::Idle,
            ModeWire::Hold => Self::Hold,
            ModeWire::Maneuver(m) => Self::Maneuver(m.into()),
            ModeWire::Safe => Self::Safe,
        }
    }
}

impl From<WinchCommand> for WinchCommandWire {
    fn from(c: WinchCommand) -> Self {
        match c {
            WinchCommand::Hold => Self::Hold,
            WinchCommand::Deploy { rate_m_s } => Self::Deploy { rate_m_s },
            WinchCommand::Retrieve { rate_m_s } => Self::Retrieve { rate_m_s },
        }
    }
}

impl From<WinchCommandWire> for WinchCommand {
    fn from(w: WinchCommandWire) -> Self {
        match w {
            WinchCommandWire::Hold => Self::Hold,
            WinchCommandWire::Deploy { rate_m_s } => Self::Deploy { rate_m_s },
            WinchCommandWire::Retrieve { rate_m_s } => Self::Retrieve { rate_m_s },
        }
    }
}

impl From<SafeReaction> for SafeReactionWire {
    fn from(r: SafeReaction) -> Self {
        match r {
            SafeReaction::HoldLength => Self::HoldLength,
            SafeReaction::DeployToMax => Self::DeployToMax,
        }
    }
}

impl From<SafeReactionWire> for SafeReaction {
    fn from(w: SafeReactionWire) -> Self {
        match w {
            SafeReactionWire::HoldLength => Self::HoldLength,
            SafeReactionWire::DeployToMax => Self::DeployToMax,
        }
    }
}

impl From<Problem> for ProblemWire {
    fn from(p: Problem) -> Self {
        match p {
            Problem::NotFinite => Self::NotFinite,
            Problem::OutOfRange => Self::OutOfRange,
        }
    }
}

impl From<ProblemWire> for Problem {
    fn from(w: ProblemWire) -> Self {
        match w {
            ProblemWire::NotFinite => Self::NotFinite,
            ProblemWire::OutOfRange => Self::OutOfRange,
        }
    }
}

impl From<Restored> for RestoredWire {
    fn from(r: Restored) -> Self {
        match r {
            Restored::Resumed { age_ticks } => Self::Resumed { age_ticks },
            Restored::Stale(s) => Self::Stale(match s {
                Staleness::ClockBack => StalenessWire::ClockBack,
                Staleness::TooOld { age_ticks } => StalenessWire::TooOld { age_ticks },
                Staleness::OtherConfig => StalenessWire::OtherConfig,
            }),
            Restored::Damaged(e) => Self::Damaged(match e {
                DecodeError::Truncated => DecodeErrorWire::Truncated,
                DecodeError::BadMagic => DecodeErrorWire::BadMagic,
                DecodeError::UnsupportedVersion => DecodeErrorWire::UnsupportedVersion,
                DecodeError::BadSync => DecodeErrorWire::BadSync,
                DecodeError::BadChecksum => DecodeErrorWire::BadChecksum,
                DecodeError::BadField => DecodeErrorWire::BadField,
            }),
        }
    }
}

impl From<RestoredWire> for Restored {
    fn from(w: RestoredWire) -> Self {
        match w {
            RestoredWire::Resumed { age_ticks } => Self::Resumed { age_ticks },
            RestoredWire::Stale(s) => Self::Stale(match s {
                StalenessWire::ClockBack => Staleness::ClockBack,
                StalenessWire::TooOld { age_ticks } => Staleness::TooOld { age_ticks },
                StalenessWire::OtherConfig => Staleness::OtherConfig,
            }),
            RestoredWire::Damaged(e) => Self::Damaged(match e {
                DecodeErrorWire::Truncated => DecodeError::Truncated,
                DecodeErrorWire::BadMagic => DecodeError::BadMagic,
                DecodeErrorWire::UnsupportedVersion => DecodeError::UnsupportedVersion,
                DecodeErrorWire::BadSync => DecodeError::BadSync,
                DecodeErrorWire::BadChecksum => DecodeError::BadChecksum,
                DecodeErrorWire::BadField => DecodeError::BadField,
            }),
        }
    }
}

/// Generates both conversions between [`Config`] and its mirror from one field list, as
/// exhaustive struct literals (a field added to `Config` breaks this build).
macro_rules! config_mirror {
    ($($field:ident),* ; $($converted:ident),*) => {
        impl From<Config> for ConfigWire {
            fn from(c: Config) -> Self {
                Self {
                    $($field: c.$field,)*
                    $($converted: c.$converted.into(),)*
                }
            }
        }

        impl From<ConfigWire> for Config {
            fn from(w: ConfigWire) -> Self {
                Self {
                    $($field: w.$field,)*
                    $($converted: w.$converted.into(),)*
                }
            }
        }
    };
}

config_mirror!(
    lambda1, tether_min_m, tether_max_m, winch_rate_max_m_s, winch_accel_max_m_s2,
    tick_period_us, mu_m3_s2, body_radius_m, perigee_floor_altitude_m, spin_rate_max_rad_s,
    tension_max_n, alpha_timeout_ticks, length_timeout_ticks, tension_timeout_ticks,
    orbit_timeout_ticks, alpha_gain, rate_gain, averaging_ratio_min, transition_fraction_max,
    efficiency_min, eccentricity_min, winch_tracking_tolerance_m_s, winch_tracking_ticks,
    reel_tolerance_m;
    safe_reaction
);

/// `#[serde(with)]` for [`Tick`]: its count as a `u64`.
pub mod tick {
    use super::*;

    /// Serializes the tick count.
    pub fn serialize<S: Serializer>(tick: &Tick, serializer: S) -> Result<S::Ok, S::Error> {
        tick.count().serialize(serializer)
    }

    /// Deserializes a tick count.
    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Tick, D::Error> {
        u64::deserialize(deserializer).map(Tick::new)
    }
}

/// Defines a `#[serde(with)]` module that goes through a mirror type.
macro_rules! with_mirror {
    ($(#[$doc:meta])* $name:ident, $ty:ty, $wire:ty) => {
        $(#[$doc])*
        pub mod $name {
            use super::*;

            /// Serializes through the mirror.
            pub fn serialize<S>(value: &$ty, serializer: S) -> Result<S::Ok, S::Error>
            where
                S: Serializer,
            {
                <$wire>::from(*value).serialize(serializer)
            }

            /// Deserializes through the mirror.
            pub fn deserialize<'de, D>(deserializer: D) -> Result<$ty, D::Error>
            where
                D: Deserializer<'de>,
            {
                <$wire>::deserialize(deserializer).map(<$ty>::from)
            }
        }
    };
}

with_mirror!(
    /// `#[serde(with)]` for the controller's [`Inputs`].
    inputs, Inputs, InputsWire
);
with_mirror!(
    /// `#[serde(with)]` for the controller's [`Mode`].
    mode, Mode, ModeWire
);
with_mirror!(
    /// `#[serde(with)]` for the controller's [`WinchCommand`].
    winch_command, WinchCommand, WinchCommandWire
);
with_mirror!(
    /// `#[serde(with)]` for the controller's [`Config`] (every field, declaration order).
    config, Config, ConfigWire
);
with_mirror!(
    /// `#[serde(with)]` for the controller's configuration [`Problem`].
    problem, Problem, ProblemWire
);
with_mirror!(
    /// `#[serde(with)]` for the controller's [`Restored`] (what a restore after a reset
    /// found).
    restored, Restored, RestoredWire
);
