//! A maneuver: which law flies and its target, as a telecommand names it.
//!
//! Summary: [`Maneuver`](crate::maneuver::Maneuver) is what an engage telecommand asks for
//! and what [`Mode::Maneuver`](crate::mode::Mode::Maneuver) flies. Its log name and code
//! are the mode kind's (`mode.rs`); here is what the law needs to know about itself.

/// A maneuver: one law and its direction (and target where it has one).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Maneuver {
    /// Table 2, increase |h_s|; stops when |α̇| reaches the target, rad/s.
    SpinUp {
        /// Spin rate |α̇| at which the maneuver ends, rad/s.
        target_rate_rad_s: f32,
    },
    /// Table 2, decrease |h_s|; stops when |α̇| falls to the target, rad/s.
    SpinDown {
        /// Spin rate |α̇| at which the maneuver ends, rad/s.
        target_rate_rad_s: f32,
    },
    /// Table 3, \[ȧ\]max: raise a and e (lowers perigee: the perigee floor applies).
    RaiseApsides,
    /// Table 3, \[ȧ\]min: lower a and e.
    LowerApsides,
    /// Table 4, \[ω̇\]max: advance the argument of perigee.
    AdvancePerigee,
    /// Table 4, \[ω̇\]min: regress the argument of perigee.
    RegressPerigee,
    /// Section V.B: hold mean a and e with a constant F_r, m/s² (negative).
    KeepForce {
        /// The constant averaged force to hold, m/s² (negative).
        force_m_s2: f32,
    },
    /// Section V.B: freeze a, e and ω with F_r = A(1 + e cos f)², A in m/s² (negative).
    Freeze {
        /// The amplitude A, m/s² (negative).
        amplitude_m_s2: f32,
    },
    /// Reel the tether to a length inside the rate and acceleration limits, then hold: the
    /// ordinary deployment or retrieval (the paper's Fig 6 retrieval, 10 → 4 km).
    ReelTo {
        /// Length to reel to, m, in \[`tether_min_m`, `tether_max_m`\].
        length_m: f32,
    },
}

impl Maneuver {
    /// Whether this is an orbit law (needs the averaged model: |α̇| ≫ |ḟ|).
    pub const fn is_orbit_law(&self) -> bool {
        match self {
            Self::SpinUp { .. } | Self::SpinDown { .. } | Self::ReelTo { .. } => false,
            Self::RaiseApsides
            | Self::LowerApsides
            | Self::AdvancePerigee
            | Self::RegressPerigee
            | Self::KeepForce { .. }
            | Self::Freeze { .. } => true,
        }
    }

    /// Whether the law reads the spin estimate (α for Table 2's quadrants, α̇ for the
    /// averaging condition of the orbit laws): such a law does not fly while the α tracker
    /// settles. A reel-to only moves the length.
    pub const fn uses_spin_estimate(&self) -> bool {
        match self {
            Self::ReelTo { .. } => false,
            Self::SpinUp { .. }
            | Self::SpinDown { .. }
            | Self::RaiseApsides
            | Self::LowerApsides
            | Self::AdvancePerigee
            | Self::RegressPerigee
            | Self::KeepForce { .. }
            | Self::Freeze { .. } => true,
        }
    }
}
