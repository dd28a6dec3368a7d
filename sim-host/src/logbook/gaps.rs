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
