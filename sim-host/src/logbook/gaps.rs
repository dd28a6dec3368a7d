use tether_controller::log::Record;

/// Sequence gaps: (sequence expected, sequence found) wherever records were lost, or
/// repeated or out of order (a found sequence behind the expected one).
pub fn gaps(records: &[Record]) -> Vec<(u32, u32)> {
    records
        .windows(2)
        .filter(|p| p[1].sequence != p[0].sequence.wrapping_add(1))
        .map(|p| (p[0].sequence.wrapping_add(1), p[1].sequence))
        .collect()
}

/// How a sequence gap reads: records lost (the found sequence ahead of the expected one,
/// by less than half the 32-bit range: a wrap of the counter is a forward step), or a
/// step back (the same record again, or a log joined across a reboot).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gap {
    /// This many records are missing.
    Lost(u32),
    /// The sequence went back (repeated or out-of-order records).
    Back,
}

impl Gap {
    /// The gap from `expected` to `found`.
    pub fn of((expected, found): (u32, u32)) -> Self {
        match found.wrapping_sub(expected) {
            ahead if ahead < 1 << 31 => Self::Lost(ahead),
            _ => Self::Back,
        }
    }
}

/// Times the tick went backwards from one record to the next (a log concatenated across
/// reboots, or a caller clock that went back).
pub fn tick_steps_back(records: &[Record]) -> usize {
    records.windows(2).filter(|p| p[1].tick < p[0].tick).count()
}
