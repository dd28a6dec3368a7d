//! Operating modes and the transitions between them.
//!
//! Summary: one [`Mode`](crate::mode::Mode) is active; it changes only through [`next_mode`](crate::mode::next_mode), an exhaustive
//! `match (mode, event)` without a catch-all arm, so adding a mode or an event forces a
//! decision for every pair. The controller logs every transition and every rejection
//! with its reason.
//!
//! Transitions:
//!
//! | from \ event | Command Idle | Command Hold | Engage(m) | Abort | ClearSafe | Stop(fault) | OverLimit | TargetReached |
//! |---|---|---|---|---|---|---|---|---|
//! | Idle | Idle | Hold | Maneuver(m) | Idle | rejected | Idle | Safe | Idle |
//! | Hold | Idle | Hold | Maneuver(m) | Hold | rejected | Hold | Safe | Hold |
//! | Maneuver | Idle | Hold | Maneuver(m) | Hold | rejected | Hold | Safe | Hold |
//! | Safe | rejected | rejected | rejected | Safe | Idle | Safe | Safe | Safe |
//!
//! Names and log codes: [`ModeKind`](crate::mode::ModeKind) (a mode without its
//! parameters), [`StopReason`](crate::mode::StopReason) and [`Limit`](crate::mode::Limit)
//! each have `code`, `from_code` and `name`, the one place they are spelled: the log, the
//! log tool, the CSV and the PIL firmware read them here.
//!
//! Law admission (can the law fly now?) is decided before an `Engage` event is made;
//! a refused law is logged as a rejected telecommand and makes no event.

use crate::input::Telecommand;

use crate::maneuver::Maneuver;

impl Maneuver {
    /// The mode kind of this maneuver (its name and log code).
    pub const fn kind(&self) -> ModeKind {
        match self {
            Self::SpinUp { .. } => ModeKind::SpinUp,
            Self::SpinDown { .. } => ModeKind::SpinDown,
            Self::RaiseApsides => ModeKind::RaiseApsides,
            Self::LowerApsides => ModeKind::LowerApsides,
            Self::AdvancePerigee => ModeKind::AdvancePerigee,
            Self::RegressPerigee => ModeKind::RegressPerigee,
            Self::KeepForce { .. } => ModeKind::KeepForce,
            Self::Freeze { .. } => ModeKind::Freeze,
            Self::ReelTo { .. } => ModeKind::ReelTo,
        }
    }

    /// Stable one-byte code used in the command log ([`ModeKind::code`]).
    pub const fn code(&self) -> u8 {
        self.kind().code()
    }

    /// Stable name, as the CSV, the summary and the log tool print it ([`ModeKind::name`]).
    pub const fn name(&self) -> &'static str {
        self.kind().name()
    }
}

/// A mode without its parameters: what a log record's mode code names. The one place
/// the names and codes of the modes are spelled; every other crate reads them here.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ModeKind {
    /// [`Mode::Idle`].
    Idle,
    /// [`Mode::Hold`].
    Hold,
    /// [`Maneuver::SpinUp`].
    SpinUp,
    /// [`Maneuver::SpinDown`].
    SpinDown,
    /// [`Maneuver::RaiseApsides`].
    RaiseApsides,
    /// [`Maneuver::LowerApsides`].
    LowerApsides,
    /// [`Maneuver::AdvancePerigee`].
    AdvancePerigee,
    /// [`Maneuver::RegressPerigee`].
    RegressPerigee,
    /// [`Maneuver::KeepForce`].
    KeepForce,
    /// [`Maneuver::Freeze`].
    Freeze,
    /// [`Mode::Safe`].
    Safe,
    /// [`Maneuver::ReelTo`].
    ReelTo,
}

impl ModeKind {
    /// Every kind, in code order (a test checks it against [`ModeKind::code`]).
    pub const ALL: [Self; 12] = [
        Self::Idle,
        Self::Hold,
        Self::SpinUp,
        Self::SpinDown,
        Self::RaiseApsides,
        Self::LowerApsides,
        Self::AdvancePerigee,
        Self::RegressPerigee,
        Self::KeepForce,
        Self::Freeze,
        Self::Safe,
        Self::ReelTo,
    ];

    /// Stable one-byte code used in the command log (0 idle, 1 hold, 2–9 maneuvers,
    /// 10 safe, 11 reel to length).
    pub const fn code(self) -> u8 {
        match self {
            Self::Idle => 0,
            Self::Hold => 1,
            Self::SpinUp => 2,
            Self::SpinDown => 3,
            Self::RaiseApsides => 4,
            Self::LowerApsides => 5,
            Self::AdvancePerigee => 6,
            Self::RegressPerigee => 7,
            Self::KeepForce => 8,
            Self::Freeze => 9,
            Self::Safe => 10,
            Self::ReelTo => 11,
        }
    }

    /// The kind of a log code, `None` for a code no writer produces.
    pub fn from_code(code: u8) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.code() == code)
    }

    /// Stable kebab-case name, as the CSV, the summary and the log tool print it (the
    /// keeping laws by the scenario names `hold-apsides` and `frozen-orbit`).
    pub const fn name(self) -> &'static str {
        match self {
            Self::Idle => "idle",
            Self::Hold => "hold",
            Self::SpinUp => "spin-up",
            Self::SpinDown => "spin-down",
            Self::RaiseApsides => "raise-apsides",
            Self::LowerApsides => "lower-apsides",
            Self::AdvancePerigee => "advance-perigee",
            Self::RegressPerigee => "regress-perigee",
            Self::KeepForce => "hold-apsides",
            Self::Freeze => "frozen-orbit",
            Self::Safe => "safe",
            Self::ReelTo => "reel-to",
        }
    }

    /// Whether this kind is a maneuver (the only kinds an engage telecommand names).
    pub const fn is_maneuver(self) -> bool {
        match self {
            Self::Idle | Self::Hold | Self::Safe => false,
            Self::SpinUp
            | Self::SpinDown
            | Self::RaiseApsides
            | Self::LowerApsides
            | Self::AdvancePerigee
            | Self::RegressPerigee
            | Self::KeepForce
            | Self::Freeze
            | Self::ReelTo => true,
        }
    }
}

/// The operating mode.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Mode {
    /// No law engaged; winch stopped. The mode at boot.
    Idle,
    /// Length held after an abort, a fault or a reached target.
    Hold,
    /// A law is flying.
    Maneuver(Maneuver),
    /// An over-limit condition: the configured safe reaction.
    Safe,
}

impl Mode {
    /// The kind of this mode (its name and log code).
    pub const fn kind(&self) -> ModeKind {
        match self {
            Self::Idle => ModeKind::Idle,
            Self::Hold => ModeKind::Hold,
            Self::Maneuver(m) => m.kind(),
            Self::Safe => ModeKind::Safe,
        }
    }

    /// Stable one-byte code used in the command log ([`ModeKind::code`]).
    pub const fn code(&self) -> u8 {
        self.kind().code()
    }

    /// Stable name, as the CSV, the summary and the log tool print it ([`ModeKind::name`]).
    pub const fn name(&self) -> &'static str {
        self.kind().name()
    }
}

/// A fault that stops a law (the mode goes to hold; idle and hold stay).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum StopReason {
    /// α not measured within its timeout.
    StaleAlpha,
    /// Orbit not updated within its timeout, or never.
    StaleOrbit,
    /// Winch encoder silent within its timeout.
    StaleLength,
    /// The law would take perigee below the floor.
    PerigeeFloor,
    /// |α̇| not ≫ |ḟ|: the averaged model behind the orbit laws does not hold.
    SpinTooSlow,
    /// The winch cannot finish a length change in time: expected efficiency too low.
    WinchTooSlow,
    /// The keeping law's force is outside the achievable range on this orbit.
    ForceOutOfRange,
    /// A NaN or ∞ arrived in an input.
    NonFinite,
    /// The reel-to length is outside \[`tether_min_m`, `tether_max_m`\].
    LengthOutOfRange,
    /// The α tracker has measured but not yet converged (its first
    /// [`SETTLE_MEASUREMENTS`](crate::estimator::SETTLE_MEASUREMENTS) measurements after
    /// boot or a gap, 2 s at 10 Hz): a law that uses α or α̇ is refused with this reason
    /// (not queued); the ground sends it again once the estimate has converged.
    NotConverged,
    /// After a reset, the saved controller state was too old to resume from (the tick
    /// clock went back, or `alpha_timeout_ticks` or more passed since it was saved) or
    /// was saved under another configuration: a maneuver is not resumed (the mode goes
    /// to hold; safe and idle stay). See `controller/snapshot.rs`.
    StaleSnapshot,
    /// After a reset, no saved controller state could be read (none, or damaged: bad
    /// checksum, unknown version, a field no writer produces): the controller starts
    /// in hold.
    DamagedSnapshot,
}

impl StopReason {
    /// Every reason, in code order (a test checks it against [`StopReason::code`]).
    pub const ALL: [Self; 12] = [
        Self::StaleAlpha,
        Self::StaleOrbit,
        Self::StaleLength,
        Self::PerigeeFloor,
        Self::SpinTooSlow,
        Self::WinchTooSlow,
        Self::ForceOutOfRange,
        Self::NonFinite,
        Self::LengthOutOfRange,
        Self::NotConverged,
        Self::StaleSnapshot,
        Self::DamagedSnapshot,
    ];

    /// Stable one-byte code used in the command log (new reasons are appended).
    pub const fn code(self) -> u8 {
        match self {
            Self::StaleAlpha => 0,
            Self::StaleOrbit => 1,
            Self::StaleLength => 2,
            Self::PerigeeFloor => 3,
            Self::SpinTooSlow => 4,
            Self::WinchTooSlow => 5,
            Self::ForceOutOfRange => 6,
            Self::NonFinite => 7,
            Self::LengthOutOfRange => 8,
            Self::NotConverged => 9,
            Self::StaleSnapshot => 10,
            Self::DamagedSnapshot => 11,
        }
    }

    /// The reason of a log code, `None` for a code no writer produces.
    pub fn from_code(code: u8) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.code() == code)
    }

    /// Stable name, as the log tool and the summary print it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::StaleAlpha => "StaleAlpha",
            Self::StaleOrbit => "StaleOrbit",
            Self::StaleLength => "StaleLength",
            Self::PerigeeFloor => "PerigeeFloor",
            Self::SpinTooSlow => "SpinTooSlow",
            Self::WinchTooSlow => "WinchTooSlow",
            Self::ForceOutOfRange => "ForceOutOfRange",
            Self::NonFinite => "NonFinite",
            Self::LengthOutOfRange => "LengthOutOfRange",
            Self::NotConverged => "NotConverged",
            Self::StaleSnapshot => "StaleSnapshot",
            Self::DamagedSnapshot => "DamagedSnapshot",
        }
    }
}

/// An over-limit condition (the mode goes to safe).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Limit {
    /// Tension above `tension_max_n`.
    Tension,
    /// |α̇| above `spin_rate_max_rad_s`.
    SpinRate,
    /// The winch does not follow its commands (stalled or slipping drum): the measured
    /// reel rate stayed off the planned one for more than `winch_tracking_ticks`.
    WinchTracking,
}

impl Limit {
    /// Every limit, in code order (a test checks it against [`Limit::code`]).
    pub const ALL: [Self; 3] = [Self::Tension, Self::SpinRate, Self::WinchTracking];

    /// Stable one-byte code used in the command log.
    pub const fn code(self) -> u8 {
        match self {
            Self::Tension => 0,
            Self::SpinRate => 1,
            Self::WinchTracking => 2,
        }
    }

    /// The limit of a log code, `None` for a code no writer produces.
    pub fn from_code(code: u8) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.code() == code)
    }

    /// Stable name, as the log tool and the summary print it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Tension => "Tension",
            Self::SpinRate => "SpinRate",
            Self::WinchTracking => "WinchTracking",
        }
    }
}

/// What can change the mode.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Event {
    /// A telecommand (an `Engage` only after its law was admitted).
    Command(Telecommand),
    /// A fault that stops a law.
    Stop(StopReason),
    /// An over-limit condition.
    OverLimit(Limit),
    /// The active maneuver reached its target.
    TargetReached,
}

/// Why an event could not change the mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Rejection {
    /// Safe mode is left only by `ClearSafe`.
    InSafe,
    /// `ClearSafe` outside safe mode.
    NotInSafe,
    /// The law refused to engage, with the reason.
    LawRefused(StopReason),
    /// An over-limit condition remains: safe mode cannot be cleared.
    LimitActive(Limit),
    /// The orbit update could not be used.
    BadOrbit,
    /// The orbit update was still being converted when a newer one arrived, which
    /// replaced it (`kepler/staged.rs`).
    Superseded,
}

impl Rejection {
    /// Stable name of the kind of rejection (without its detail), as the log tool prints
    /// it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::InSafe => "InSafe",
            Self::NotInSafe => "NotInSafe",
            Self::LawRefused(_) => "LawRefused",
            Self::LimitActive(_) => "LimitActive",
            Self::BadOrbit => "BadOrbit",
            Self::Superseded => "Superseded",
        }
    }
}

/// The mode after `event` in `mode`, or why the event is rejected.
///
/// # Errors
/// [`Rejection`] when the event is not allowed in `mode`.
pub fn next_mode(mode: Mode, event: Event) -> Result<Mode, Rejection> {
    use Telecommand as Tc;
    match (mode, event) {
        (Mode::Safe, Event::Command(Tc::ClearSafe)) => Ok(Mode::Idle),
        (Mode::Idle | Mode::Hold | Mode::Maneuver(_), Event::Command(Tc::ClearSafe)) => {
            Err(Rejection::NotInSafe)
        }
        (Mode::Safe, Event::Command(Tc::Idle | Tc::Hold | Tc::Engage(_))) => Err(Rejection::InSafe),
        (Mode::Safe, Event::Command(Tc::Abort)) => Ok(Mode::Safe),
        (Mode::Idle | Mode::Hold | Mode::Maneuver(_), Event::Command(Tc::Idle)) => Ok(Mode::Idle),
        (Mode::Idle | Mode::Hold | Mode::Maneuver(_), Event::Command(Tc::Hold)) => Ok(Mode::Hold),
        (Mode::Idle | Mode::Hold | Mode::Maneuver(_), Event::Command(Tc::Engage(m))) => {
            Ok(Mode::Maneuver(m))
        }
        (Mode::Idle, Event::Command(Tc::Abort)) => Ok(Mode::Idle),
        (Mode::Hold | Mode::Maneuver(_), Event::Command(Tc::Abort)) => Ok(Mode::Hold),
        (Mode::Idle, Event::Stop(_) | Event::TargetReached) => Ok(Mode::Idle),
        (Mode::Hold | Mode::Maneuver(_), Event::Stop(_) | Event::TargetReached) => Ok(Mode::Hold),
        (Mode::Safe, Event::Stop(_) | Event::TargetReached) => Ok(Mode::Safe),
        (Mode::Idle | Mode::Hold | Mode::Maneuver(_) | Mode::Safe, Event::OverLimit(_)) => {
            Ok(Mode::Safe)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Telecommand as Tc;
    use std::vec::Vec;

    const M: Maneuver = Maneuver::RaiseApsides;
    const ALL: [Mode; 4] = [Mode::Idle, Mode::Hold, Mode::Maneuver(M), Mode::Safe];

    /// The names the log tool, the CSV, the summary and ground scripts read are these,
    /// through every type that names one (the kinds' own names are pinned by the code
    /// test below; a mutation run blanked each `name` wrapper with every controller test
    /// green: only the host's goldens noticed).
    #[test]
    fn names_are_the_documented_ones() {
        assert_eq!(Mode::Idle.name(), "idle");
        assert_eq!(Mode::Safe.name(), "safe");
        assert_eq!(Mode::Maneuver(M).name(), "raise-apsides");
        assert_eq!(M.name(), "raise-apsides");
        assert_eq!(
            Maneuver::Freeze {
                amplitude_m_s2: 1e-4
            }
            .name(),
            "frozen-orbit"
        );
        let stops: Vec<&str> = StopReason::ALL.iter().map(|r| r.name()).collect();
        assert_eq!(
            stops,
            [
                "StaleAlpha",
                "StaleOrbit",
                "StaleLength",
                "PerigeeFloor",
                "SpinTooSlow",
                "WinchTooSlow",
                "ForceOutOfRange",
                "NonFinite",
                "LengthOutOfRange",
                "NotConverged",
                "StaleSnapshot",
                "DamagedSnapshot"
            ]
        );
        let limits: Vec<&str> = Limit::ALL.iter().map(|l| l.name()).collect();
        assert_eq!(limits, ["Tension", "SpinRate", "WinchTracking"]);
        let rejections = [
            Rejection::InSafe,
            Rejection::NotInSafe,
            Rejection::LawRefused(StopReason::NonFinite),
            Rejection::LimitActive(Limit::Tension),
            Rejection::BadOrbit,
            Rejection::Superseded,
        ]
        .map(Rejection::name);
        assert_eq!(
            rejections,
            [
                "InSafe",
                "NotInSafe",
                "LawRefused",
                "LimitActive",
                "BadOrbit",
                "Superseded"
            ]
        );
    }

    #[test]
    fn idle_engage_enters_maneuver() {
        assert_eq!(
            next_mode(Mode::Idle, Event::Command(Tc::Engage(M))),
            Ok(Mode::Maneuver(M))
        );
    }

    #[test]
    fn hold_engage_enters_maneuver() {
        assert_eq!(
            next_mode(Mode::Hold, Event::Command(Tc::Engage(M))),
            Ok(Mode::Maneuver(M))
        );
    }

    #[test]
    fn maneuver_engage_switches_law() {
        let other = Maneuver::AdvancePerigee;
        let got = next_mode(Mode::Maneuver(M), Event::Command(Tc::Engage(other)));
        assert_eq!(got, Ok(Mode::Maneuver(other)));
    }

    #[test]
    fn maneuver_abort_holds() {
        assert_eq!(
            next_mode(Mode::Maneuver(M), Event::Command(Tc::Abort)),
            Ok(Mode::Hold)
        );
    }

    #[test]
    fn maneuver_stop_holds() {
        for r in [
            StopReason::StaleAlpha,
            StopReason::StaleOrbit,
            StopReason::NonFinite,
        ] {
            assert_eq!(next_mode(Mode::Maneuver(M), Event::Stop(r)), Ok(Mode::Hold));
        }
    }

    #[test]
    fn maneuver_target_reached_holds() {
        assert_eq!(
            next_mode(Mode::Maneuver(M), Event::TargetReached),
            Ok(Mode::Hold)
        );
    }

    #[test]
    fn idle_stop_stays_idle() {
        assert_eq!(
            next_mode(Mode::Idle, Event::Stop(StopReason::StaleAlpha)),
            Ok(Mode::Idle)
        );
    }

    #[test]
    fn any_over_limit_goes_safe() {
        for m in ALL {
            assert_eq!(
                next_mode(m, Event::OverLimit(Limit::Tension)),
                Ok(Mode::Safe)
            );
        }
    }

    #[test]
    fn safe_commands_rejected_until_clear() {
        for tc in [Tc::Idle, Tc::Hold, Tc::Engage(M)] {
            assert_eq!(
                next_mode(Mode::Safe, Event::Command(tc)),
                Err(Rejection::InSafe)
            );
        }
        assert_eq!(
            next_mode(Mode::Safe, Event::Command(Tc::Abort)),
            Ok(Mode::Safe)
        );
        assert_eq!(
            next_mode(Mode::Safe, Event::Stop(StopReason::StaleAlpha)),
            Ok(Mode::Safe)
        );
        assert_eq!(
            next_mode(Mode::Safe, Event::Command(Tc::ClearSafe)),
            Ok(Mode::Idle)
        );
    }

    #[test]
    fn not_safe_clear_safe_rejected() {
        for m in [Mode::Idle, Mode::Hold, Mode::Maneuver(M)] {
            assert_eq!(
                next_mode(m, Event::Command(Tc::ClearSafe)),
                Err(Rejection::NotInSafe)
            );
        }
    }

    #[test]
    fn any_idle_command_goes_idle_and_hold_command_holds() {
        for m in [Mode::Idle, Mode::Hold, Mode::Maneuver(M)] {
            assert_eq!(next_mode(m, Event::Command(Tc::Idle)), Ok(Mode::Idle));
            assert_eq!(next_mode(m, Event::Command(Tc::Hold)), Ok(Mode::Hold));
        }
        assert_eq!(
            next_mode(Mode::Idle, Event::Command(Tc::Abort)),
            Ok(Mode::Idle)
        );
    }

    /// Log codes are distinct for every mode and maneuver.
    #[test]
    fn codes_are_distinct() {
        let modes = [
            Mode::Idle,
            Mode::Hold,
            Mode::Safe,
            Mode::Maneuver(Maneuver::SpinUp {
                target_rate_rad_s: 0.0,
            }),
            Mode::Maneuver(Maneuver::SpinDown {
                target_rate_rad_s: 0.0,
            }),
            Mode::Maneuver(Maneuver::RaiseApsides),
            Mode::Maneuver(Maneuver::LowerApsides),
            Mode::Maneuver(Maneuver::AdvancePerigee),
            Mode::Maneuver(Maneuver::RegressPerigee),
            Mode::Maneuver(Maneuver::KeepForce { force_m_s2: 0.0 }),
            Mode::Maneuver(Maneuver::Freeze {
                amplitude_m_s2: 0.0,
            }),
            Mode::Maneuver(Maneuver::ReelTo { length_m: 0.0 }),
        ];
        let mut codes: Vec<u8> = modes.iter().map(Mode::code).collect();
        assert!(
            codes.iter().all(|&c| ModeKind::from_code(c).is_some()),
            "{codes:?}"
        );
        codes.sort_unstable();
        codes.dedup();
        assert_eq!(codes.len(), modes.len());
        assert_eq!(codes.len(), ModeKind::ALL.len());
    }

    /// Each `ALL` table lists every variant once, in code order, and `from_code` reads
    /// back exactly the codes written: a variant added to an enum but not to its `ALL`
    /// fails here (its `code` and `name` arms are compile errors already). Codes no
    /// writer produces read as `None`.
    #[test]
    fn all_tables_round_trip_their_codes() {
        for (i, k) in ModeKind::ALL.into_iter().enumerate() {
            assert_eq!(usize::from(k.code()), i);
            assert_eq!(ModeKind::from_code(k.code()), Some(k));
        }
        for (i, r) in StopReason::ALL.into_iter().enumerate() {
            assert_eq!(usize::from(r.code()), i);
            assert_eq!(StopReason::from_code(r.code()), Some(r));
        }
        for (i, l) in Limit::ALL.into_iter().enumerate() {
            assert_eq!(usize::from(l.code()), i);
            assert_eq!(Limit::from_code(l.code()), Some(l));
        }
        assert_eq!(ModeKind::from_code(12), None);
        assert_eq!(ModeKind::from_code(200), None);
        assert_eq!(StopReason::from_code(12), None);
        assert_eq!(Limit::from_code(3), None);
        let names: Vec<&str> = ModeKind::ALL.iter().map(|k| k.name()).collect();
        assert_eq!(
            names,
            [
                "idle",
                "hold",
                "spin-up",
                "spin-down",
                "raise-apsides",
                "lower-apsides",
                "advance-perigee",
                "regress-perigee",
                "hold-apsides",
                "frozen-orbit",
                "safe",
                "reel-to"
            ]
        );
    }
}
