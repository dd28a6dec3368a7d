//! A target served in this process: the byte stream a [`HostLink`] talks to when no QEMU
//! is wanted (host tests, the simulator's PIL runner tested without an emulator).
//!
//! Summary: [`Loopback`] is a [`TargetLink`] behind an in-memory line: every byte written
//! is served at once (at target tick 0, so the link never goes stale), and the answers
//! are queued for reading. Reading an empty queue returns end of stream, so a host waiting
//! for an answer that never comes fails instead of hanging.
//!
//! [`HostLink`]: crate::host::HostLink
//! [`TargetLink`]: crate::link::TargetLink
//! [`Loopback`]: crate::host::loopback::Loopback

use crate::link::TargetLink;
use std::collections::VecDeque;
use std::io::{self, Read, Write};

/// A [`TargetLink`] behind an in-memory line.
#[derive(Debug)]
pub struct Loopback {
    target: TargetLink,
    answers: VecDeque<u8>,
}

impl Loopback {
    /// An unconfigured target whose link goes stale after `stale_timeout_ticks` (never
    /// reached here: the target clock stays at 0).
    pub fn new(stale_timeout_ticks: u64) -> Self {
        Self {
            target: TargetLink::new(stale_timeout_ticks),
            answers: VecDeque::new(),
        }
    }

    /// The target's end, to inspect its controller and health.
    pub const fn target(&self) -> &TargetLink {
        &self.target
    }
}

impl Write for Loopback {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        for &byte in bytes {
            if let Some(encoded) = self.target.serve(byte, 0) {
                let answer = encoded.map_err(|e| io::Error::other(e.to_string()))?;
                self.answers.extend(answer);
            }
        }
        Ok(bytes.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

impl Read for Loopback {
    fn read(&mut self, buffer: &mut [u8]) -> io::Result<usize> {
        let n = buffer.len().min(self.answers.len());
        for (slot, byte) in buffer.iter_mut().zip(self.answers.drain(..n)) {
            *slot = byte;
        }
        Ok(n)
    }
}
