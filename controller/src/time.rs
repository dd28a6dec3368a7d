//! On-board time: an integer tick count.
//!
//! Summary: the controller never reads a clock; the caller passes the current [`Tick`](crate::time::Tick) to
//! every step. Time is never accumulated in `f32` (at 8192 s one `f32` ulp is already about
//! 1 ms): durations are integer tick differences, converted to seconds only when small.

/// A count of controller ticks since boot (the tick period is in the configuration).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Tick(u64);

impl Tick {
    /// The tick with this count.
    pub const fn new(count: u64) -> Self {
        Self(count)
    }

    /// The raw tick count.
    pub const fn count(self) -> u64 {
        self.0
    }

    /// Ticks elapsed from `earlier` to `self`, zero if `earlier` is in the future.
    pub const fn saturating_since(self, earlier: Tick) -> u64 {
        self.0.saturating_sub(earlier.0)
    }

    /// Ticks elapsed from `earlier` to `self`, `None` if `earlier` is in the future (the
    /// caller's clock went backwards: an estimate timed by it cannot be called fresh).
    pub const fn since(self, earlier: Tick) -> Option<u64> {
        self.0.checked_sub(earlier.0)
    }

    /// Signed difference `self − other` in ticks, modulo 2⁶⁴ (exact for any pair less
    /// than 2⁶³ ticks apart, which is all of them).
    pub const fn wrapping_diff(self, other: Tick) -> u64 {
        self.0.wrapping_sub(other.0)
    }

    /// The next tick.
    pub const fn next(self) -> Self {
        Self(self.0.wrapping_add(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Durations are exact integers in both directions.
    #[test]
    fn differences_are_exact() {
        let a = Tick::new(10);
        let b = Tick::new(25);
        assert_eq!(b.saturating_since(a), 15);
        assert_eq!(a.saturating_since(b), 0);
        assert_eq!(b.since(a), Some(15));
        assert_eq!(a.since(b), None);
        assert_eq!(a.wrapping_diff(b) as i64, -15);
        assert_eq!(a.next().count(), 11);
    }
}
