//! Link staleness: how long since the last good frame, and the hold it forces.
//!
//! Summary: [`LinkMonitor`] is told each tick whether a good frame arrived; when none has
//! arrived for more than the configured timeout (in target ticks) the link is
//! [`LinkState::Stale`] and [`LinkMonitor::guard`] replaces any winch command by
//! [`WinchCommand::Hold`]. Before the first good frame the link is
//! [`LinkState::Waiting`], which holds too. Good frames make it fresh again at once.
//!
//! Assumptions: the tick count is the target's own, monotonic clock (not the host tick in
//! the messages, which stops when the link does). A tick earlier than the last good one
//! (impossible with a monotonic clock) counts as zero age.
//!
//! [`LinkMonitor`]: crate::link::LinkMonitor
//! [`LinkState::Stale`]: crate::link::LinkState::Stale
//! [`LinkMonitor::guard`]: crate::link::LinkMonitor::guard
//! [`WinchCommand::Hold`]: tether_controller::WinchCommand::Hold
//! [`LinkState::Waiting`]: crate::link::LinkState::Waiting

use super::health::LinkState;
use tether_controller::WinchCommand;

/// Watches the age of the last good frame.
#[derive(Clone, Debug)]
pub struct LinkMonitor {
    timeout_ticks: u64,
    last_good_tick: Option<u64>,
    state: LinkState,
    stale_episodes: u32,
}

impl LinkMonitor {
    /// A monitor that declares the link stale after more than `timeout_ticks` ticks
    /// without a good frame.
    pub const fn new(timeout_ticks: u64) -> Self {
        Self {
            timeout_ticks,
            last_good_tick: None,
            state: LinkState::Waiting,
            stale_episodes: 0,
        }
    }

    /// Records a good frame at `now_tick`.
    pub fn frame_received(&mut self, now_tick: u64) {
        self.last_good_tick = Some(now_tick);
        self.state = LinkState::Fresh;
    }

    /// Updates and returns the state at `now_tick`; counts each entry into `Stale`.
    pub fn update(&mut self, now_tick: u64) -> LinkState {
        let next = match self.last_good_tick {
            None => LinkState::Waiting,
            Some(last) if now_tick.saturating_sub(last) > self.timeout_ticks => LinkState::Stale,
            Some(_) => LinkState::Fresh,
        };
        if next == LinkState::Stale && self.state != LinkState::Stale {
            self.stale_episodes = self.stale_episodes.saturating_add(1);
        }
        self.state = next;
        next
    }

    /// The state at the last [`update`](Self::update) or good frame.
    pub const fn state(&self) -> LinkState {
        self.state
    }

    /// How many times the link has gone stale.
    pub const fn stale_episodes(&self) -> u32 {
        self.stale_episodes
    }

    /// The command to send: `command` while the link is fresh, `Hold` otherwise.
    pub fn guard(&self, command: WinchCommand) -> WinchCommand {
        match self.state {
            LinkState::Fresh => command,
            LinkState::Waiting | LinkState::Stale => WinchCommand::Hold,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEPLOY: WinchCommand = WinchCommand::Deploy { rate_m_s: 1.0 };

    #[test]
    fn waiting_holds_until_first_frame() {
        let mut monitor = LinkMonitor::new(3);
        assert_eq!(monitor.update(0), LinkState::Waiting);
        assert_eq!(monitor.guard(DEPLOY), WinchCommand::Hold);
        monitor.frame_received(1);
        assert_eq!(monitor.update(1), LinkState::Fresh);
        assert_eq!(monitor.guard(DEPLOY), DEPLOY);
    }

    /// Timeout 3: ages 0..=3 are fresh, age 4 is stale (exact tick boundary).
    #[test]
    fn silent_link_goes_stale_past_timeout_and_holds() {
        let mut monitor = LinkMonitor::new(3);
        monitor.frame_received(10);
        assert_eq!(monitor.update(13), LinkState::Fresh);
        assert_eq!(monitor.update(14), LinkState::Stale);
        assert_eq!(monitor.guard(DEPLOY), WinchCommand::Hold);
        assert_eq!(monitor.update(15), LinkState::Stale);
        assert_eq!(monitor.stale_episodes(), 1);
    }

    #[test]
    fn good_frame_recovers_and_next_silence_counts_again() {
        let mut monitor = LinkMonitor::new(0);
        monitor.frame_received(0);
        assert_eq!(monitor.update(1), LinkState::Stale);
        monitor.frame_received(2);
        assert_eq!(monitor.state(), LinkState::Fresh);
        assert_eq!(monitor.guard(DEPLOY), DEPLOY);
        assert_eq!(monitor.update(3), LinkState::Stale);
        assert_eq!(monitor.stale_episodes(), 2);
    }
}
