//! Processor in the loop: the SIL runner with the flight code on a target behind the link.
//!
//! Summary: [`TargetComputer`] is a [`FlightComputer`] whose every step is one
//! [`HostLink::exchange`] with a target (the `pil` firmware on QEMU `mps2-an386`, or an
//! in-process [`Loopback`] in tests): the tick's inputs go out as a sensor frame, the
//! command, the mode and the log records of that tick come back in the command frame
//! (records decoded with the controller's own `Record::decode`). [`fly_on_qemu`] starts
//! QEMU on a firmware ELF, configures the target with [`controller_config`] and the
//! scenario's initial length, flies [`sil::fly_with`] and then drains the records still
//! in the target's ring into the flight's log, so that `commands.log` is built exactly as
//! in SIL (header from the same configuration, then every record in order).
//!
//! Corruption injection: with `corrupt_every_ticks` = N, before every N-th tick's frame
//! the host puts one bad frame on the line, in turn a copy of that frame with one bit
//! flipped, a copy cut in half, and a burst of pseudo-random bytes (SplitMix64 of the
//! tick, so every run injects the same). Each is built to end as exactly one rejected
//! frame at the target; [`TargetComputer::finish`] checks that the target's rejection
//! counters add up to the number injected, and the lockstep itself checks that none was
//! answered (an answered one would be taken for the next tick's answer:
//! [`HostError::WrongTick`]).
//!
//! Resets (the scenario's `reset` fault, as in SIL): [`TargetComputer`] arms the target's
//! power cut ([`HostLink::arm_reset`]) before the step of the fault's tick, so the target
//! loses power during that step's snapshot save after the fault's number of bytes; it
//! answers the step (its records only when the save completed) and resets (the `pil`
//! firmware: `SCB::sys_reset`, its snapshot in RAM no ELF section covers). At the boot tick
//! the runner restarts it: [`HostLink::restore`] with the configuration and the tether
//! length at boot, answered with what the restore found (kept in [`Flight::restores`]).
//! The target's restored ring repeats records the host has: they are dropped by their
//! sequence number, as SIL's ground does, unless the snapshot was damaged (a new log,
//! numbered from 0). The target's rejection counters restart at its reset: the count
//! before is carried over for the corruption check.
//!
//! Assumptions and limitations: the target's command frame carries the law's expected
//! efficiency, so a PIL `summary.json` reports it as the SIL one does.
//!
//! The firmware's defmt log: QEMU's stdout (the `pil` firmware's `defmt-semihosting`
//! frames) is collected for the whole run and decoded at the end against the firmware
//! ELF's defmt table ([`tether_hil::host::defmt_log::decode`], the `defmt-decoder` crate);
//! the lines are in [`PilRun::defmt_log`] and in `pil.json` (`defmt_log`), and
//! [`PilRun::write_defmt_log`] writes them to `pil-defmt.log`, one line per frame.
//!
//! [`PilRun::defmt_log`]: crate::sil::pil::PilRun::defmt_log
//! [`PilRun::write_defmt_log`]: crate::sil::pil::PilRun::write_defmt_log
//!
//! [`TargetComputer`]: crate::sil::pil::TargetComputer
//! [`TargetComputer::finish`]: crate::sil::pil::TargetComputer::finish
//! [`FlightComputer`]: crate::sil::FlightComputer
//! [`HostLink::exchange`]: tether_hil::host::HostLink::exchange
//! [`HostLink::arm_reset`]: tether_hil::host::HostLink::arm_reset
//! [`HostLink::restore`]: tether_hil::host::HostLink::restore
//! [`Flight::restores`]: crate::sil::Flight::restores
//! [`Loopback`]: tether_hil::host::loopback::Loopback
//! [`fly_on_qemu`]: crate::sil::pil::fly_on_qemu
//! [`controller_config`]: crate::scenario::controller_config
//! [`sil::fly_with`]: crate::sil::fly_with
//! [`HostError::WrongTick`]: tether_hil::host::HostError::WrongTick

use crate::scenario::Scenario;
use crate::sil::{self, Decision, Flight, FlightComputer, RunError, RunOptions};
use std::io::{Read, Write};
use std::path::Path;
use std::time::{Duration, Instant};
use tether_controller::log::{DecodeError, Record};
use tether_controller::{Config, Inputs, Restored, Tick};
use tether_hil::host::defmt_log::{self, DecodedLog};
use tether_hil::host::{HostError, HostLink, Qemu};
use tether_hil::link::Health;
use tether_hil::link::records::records;

/// Longest wait for QEMU to connect, or for one answer.
pub const LINK_TIMEOUT: Duration = Duration::from_secs(10);

/// Most flush messages sent to empty the target's ring at the end (the ring holds 64
/// records, five leave per answer: 13 flushes empty a full ring, the last one confirms).
pub const MAX_FLUSHES: usize = 14;

/// Why a PIL step or run failed.
#[derive(Debug, thiserror::Error)]
pub enum PilError {
    /// The link or QEMU failed, or the target refused the configuration.
    #[error("{0}")]
    Link(#[from] HostError),
    /// A log record from the target does not decode.
    #[error("log record from the target: {0:?}")]
    Record(DecodeError),
    /// The target's rejection counters do not add up to the corruption injected.
    #[error("{injected} bad frames injected, the target rejected {rejected}")]
    Unaccounted {
        /// Bad frames the host put on the line.
        injected: u64,
        /// Frames the target counted as rejected.
        rejected: u64,
    },
}

/// The link at the end of a run, after the drain.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LinkEnd {
    /// The target's link health after the last flush.
    pub health: Health,
    /// Bad frames the host injected.
    pub injected: u64,
    /// Records that were still in the target's ring after the last tick.
    pub drained_records: usize,
}

/// What the link reports at the end of a PIL run (`pil.json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LinkReport {
    /// Health, injection and drain.
    #[serde(flatten)]
    pub end: LinkEnd,
    /// Ticks flown.
    pub ticks: u64,
    /// Wall time of the run from QEMU start to the last flush, s.
    pub wall_s: f64,
    /// Lockstep rate: ticks (plant step, exchange) per wall second.
    pub ticks_per_wall_s: f64,
    /// The firmware's defmt log, decoded: one line per frame.
    pub defmt_log: Vec<String>,
    /// defmt frames that did not decode against the firmware's table.
    pub defmt_malformed: usize,
}

/// A PIL run: the flight, as from `tether-sim run`, and the link's report.
pub struct PilRun {
    /// The flight, with the drained records in its log.
    pub flight: Flight,
    /// Health, injection, timing and the firmware's decoded defmt log.
    pub link: LinkReport,
}

impl PilRun {
    /// The firmware's decoded defmt log, one line per frame.
    pub fn defmt_log(&self) -> &[String] {
        &self.link.defmt_log
    }

    /// Writes the decoded defmt log to `dir/pil-defmt.log`, one line per frame.
    ///
    /// # Errors
    /// The file cannot be written.
    pub fn write_defmt_log(&self, dir: &Path) -> std::io::Result<()> {
        let mut text = self.link.defmt_log.join("\n");
        if !text.is_empty() {
            text.push('\n');
        }
        std::fs::write(dir.join("pil-defmt.log"), text)
    }
}

/// The flight code on a target behind a [`HostLink`].
#[derive(Debug)]
pub struct TargetComputer<S> {
    link: HostLink<S>,
    config: Config,
    corrupt_every_ticks: Option<u64>,
    injected: u64,
    /// A power cut to arm before the next step: its bytes.
    cut: Option<usize>,
    /// Rejections the target counted before its last reset.
    rejected_before: u64,
    /// Rejections in the target's last answer (since its last boot).
    rejected_now: u64,
    /// The sequence number of the last record received (`None`: a new log).
    received: Option<u32>,
}

impl<S: Read + Write> TargetComputer<S> {
    /// Configures the target on `stream` for `scenario` ([`controller_config`](crate::scenario::controller_config) and
    /// its initial tether length); with `corrupt_every_ticks` = N, a bad frame goes before
    /// every N-th tick's frame.
    ///
    /// # Errors
    /// [`PilError::Link`]: the link failed or the target refused the configuration.
    pub fn configure(
        stream: S,
        scenario: &Scenario,
        corrupt_every_ticks: Option<u64>,
    ) -> Result<Self, PilError> {
        let mut link = HostLink::new(stream);
        let config = crate::scenario::controller_config(scenario);
        link.configure(&config, scenario.tether.length_m as f32)?;
        Ok(Self {
            link,
            config,
            corrupt_every_ticks: corrupt_every_ticks.filter(|&n| n > 0),
            injected: 0,
            cut: None,
            rejected_before: 0,
            rejected_now: 0,
            received: None,
        })
    }

    /// Appends to `out` the records of `log` the host does not have yet (module doc).
    fn receive(&mut self, log: &[u8], out: &mut Vec<Record>) -> Result<(), PilError> {
        for record in records(log) {
            let record = record.map_err(PilError::Record)?;
            if self.received.is_none_or(|last| record.sequence > last) {
                self.received = Some(record.sequence);
                out.push(record);
            }
        }
        Ok(())
    }

    /// Drains the records left in the target's ring into `flight` (records and encoded
    /// log) and checks the target's rejections against the injected corruption.
    ///
    /// # Errors
    /// [`PilError::Link`], [`PilError::Unaccounted`].
    pub fn finish(mut self, flight: &mut Flight) -> Result<LinkEnd, PilError> {
        let drained: Vec<Record> = self
            .link
            .drain(MAX_FLUSHES)?
            .into_iter()
            .filter(|r| self.received.is_none_or(|last| r.sequence > last))
            .collect();
        for record in &drained {
            flight.log.extend_from_slice(&record.encode());
        }
        let count = drained.len();
        flight.records.extend(drained);
        let health = self.link.flush()?.health;
        let rejected = self.rejected_before + health.rx.rejected();
        if rejected != self.injected {
            return Err(PilError::Unaccounted {
                injected: self.injected,
                rejected,
            });
        }
        Ok(LinkEnd {
            health,
            injected: self.injected,
            drained_records: count,
        })
    }

    /// Puts the bad frame of tick `now` on the line (one of three kinds, in turn).
    fn inject(&mut self, now: Tick, inputs: &Inputs) -> Result<(), HostError> {
        let k = now.count();
        let bytes = match self.injected % 3 {
            0 => {
                let mut frame = self.link.encode_next(now, inputs)?;
                let middle = frame.len() / 2;
                if let Some(byte) = frame.get_mut(middle) {
                    // Never 0x00: that would split the frame into two rejected runs.
                    *byte ^= if *byte == 0x10 { 0x01 } else { 0x10 };
                }
                frame
            }
            1 => {
                let mut frame = self.link.encode_next(now, inputs)?;
                // Opening delimiter kept, closing one cut: the next frame's opening
                // delimiter ends this run.
                frame.truncate(frame.len() / 2);
                frame
            }
            _ => {
                let len = 1 + (splitmix(k) % 64) as usize;
                let mut burst: Vec<u8> = (0..len as u64)
                    .map(|i| (splitmix(k ^ (i << 32)) % 255) as u8 + 1)
                    .collect();
                burst.push(0);
                burst
            }
        };
        self.link.send_raw(&bytes)?;
        self.injected += 1;
        Ok(())
    }
}

impl<S: Read + Write> FlightComputer for TargetComputer<S> {
    type Error = PilError;

    fn step(
        &mut self,
        now: Tick,
        inputs: &Inputs,
        records_out: &mut Vec<Record>,
    ) -> Result<Decision, Self::Error> {
        if let Some(bytes) = self.cut.take() {
            // Saturated: more than a save needs is all of it.
            self.link
                .arm_reset(u32::try_from(bytes).unwrap_or(u32::MAX))?;
        }
        if let Some(every) = self.corrupt_every_ticks
            && now.count() % every == every - 1
        {
            self.inject(now, inputs)?;
        }
        let answer = self.link.exchange(now, inputs)?;
        self.rejected_now = answer.health.rx.rejected();
        self.receive(&answer.log, records_out)?;
        Ok(Decision {
            command: answer.winch,
            mode: answer.mode,
            expected_efficiency: answer.expected_efficiency,
        })
    }

    fn cut_power_after(&mut self, bytes: usize) {
        self.cut = Some(bytes);
    }

    fn restart(
        &mut self,
        now: Tick,
        length_m: f32,
        _records: &mut Vec<Record>,
    ) -> Result<Option<Restored>, Self::Error> {
        // The target's counters and frame numbers start again at its boot.
        self.rejected_before += std::mem::take(&mut self.rejected_now);
        let restored = self.link.restore(now, &self.config, length_m)?;
        if matches!(restored, Restored::Damaged(_)) {
            self.received = None;
        }
        // The restore's records wait in the target's ring: they come with the next
        // answers, before that step's own.
        Ok(Some(restored))
    }
}

/// SplitMix64 of `x`: a deterministic pseudo-random word.
fn splitmix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Flies `scenario` with the flight code on `stream`'s target: configure, lockstep run,
/// drain, corruption check.
///
/// # Errors
/// [`RunError`]; every link failure is a [`RunError::FlightComputer`] holding a
/// [`PilError`].
pub fn fly_on_target<S: Read + Write>(
    stream: S,
    scenario: &Scenario,
    options: &RunOptions<'_>,
    corrupt_every_ticks: Option<u64>,
) -> Result<(Flight, LinkEnd), RunError> {
    let failed = |e: PilError| RunError::FlightComputer(Box::new(e));
    let mut computer =
        TargetComputer::configure(stream, scenario, corrupt_every_ticks).map_err(failed)?;
    let mut flight = sil::fly_with(scenario, options, &mut computer)?;
    let end = computer.finish(&mut flight).map_err(failed)?;
    Ok((flight, end))
}

/// Starts QEMU on the `pil` firmware `firmware` and flies `scenario` on it
/// ([`fly_on_target`]); QEMU is stopped at the end and its defmt log decoded against the
/// firmware's table.
///
/// # Errors
/// As [`fly_on_target`]; QEMU that does not start or connect, and a firmware whose defmt
/// table cannot be read, are a [`RunError::FlightComputer`].
pub fn fly_on_qemu(
    firmware: &Path,
    scenario: &Scenario,
    options: &RunOptions<'_>,
    corrupt_every_ticks: Option<u64>,
) -> Result<PilRun, RunError> {
    let failed = |e: HostError| RunError::FlightComputer(Box::new(PilError::Link(e)));
    // Read first: a firmware that cannot be decoded fails before the flight, not after.
    let elf = std::fs::read(firmware).map_err(|e| failed(HostError::Io(e)))?;
    defmt_log::decode(&elf, &[]).map_err(failed)?;
    let started = Instant::now();
    let (qemu, stream) = Qemu::start(firmware, LINK_TIMEOUT).map_err(failed)?;
    let (flight, end) = fly_on_target(stream, scenario, options, corrupt_every_ticks)?;
    let wall_s = started.elapsed().as_secs_f64();
    let logged = qemu.stop().map_err(failed)?;
    let DecodedLog { lines, malformed } = defmt_log::decode(&elf, &logged).map_err(failed)?;
    let ticks = flight.ticks;
    Ok(PilRun {
        flight,
        link: LinkReport {
            end,
            ticks,
            wall_s,
            ticks_per_wall_s: ticks as f64 / wall_s,
            defmt_log: lines,
            defmt_malformed: malformed,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario;
    use tether_hil::host::loopback::Loopback;

    fn options() -> RunOptions<'static> {
        RunOptions {
            sample_period_s: 0.0,
            progress: None,
            interrupt: None,
        }
    }

    /// The realistic-winch scenario over 300 s (3 000 ticks, the winch reeling and the law
    /// engaged) flown with the controller behind the link on an in-process target, with a
    /// bad frame before every 7th tick's: `commands.log` and every time-series row equal
    /// the SIL run's exactly (same code, same inputs bit for bit over the link, so any
    /// difference is a defect of the link), and every bad frame is counted as rejected.
    #[test]
    fn loopback_pil_equals_sil_under_corruption() {
        let mut s = scenario::builtin("realistic-winch").unwrap();
        s.duration_s = 300.0;
        let sil = sil::fly(&s, &options()).unwrap();
        let (pil, end) = fly_on_target(Loopback::new(20), &s, &options(), Some(7)).unwrap();
        assert!(sil.records.len() >= 3, "{} records", sil.records.len());
        assert_eq!(pil.log, sil.log);
        assert_eq!(pil.records, sil.records);
        assert_eq!(pil.rows, sil.rows);
        assert_eq!(end.injected, 3_000 / 7);
        assert_eq!(end.drained_records, 0);
        // Configure, 3 000 sensor frames, one flush in the drain and one for the health.
        assert_eq!(end.health.rx.accepted, 3_003);
    }

    /// `realistic-winch` with a 50 m/s, 2 m/s² winch reeling from 25 km to 21 km from
    /// 10 s, for 200 s, with `resets` (at s, off for s, bytes of the save kept).
    fn reeling_with_resets(resets: &[(f64, f64, f64)]) -> Scenario {
        use crate::scenario::{
            FaultKind, SelectableMode, TelecommandKind, TimedFault, TimedTelecommand,
        };
        let mut s = scenario::builtin("realistic-winch").unwrap();
        s.duration_s = 200.0;
        s.winch.rate_max_m_s = 50.0;
        s.winch.accel_max_m_s2 = 2.0;
        s.telecommands = vec![TimedTelecommand {
            at_s: 10.0,
            command: TelecommandKind::Select,
            mode: Some(SelectableMode::ReelTo),
            target: Some(21_000.0),
        }];
        s.faults = resets
            .iter()
            .map(|&(at_s, duration_s, magnitude)| TimedFault {
                at_s,
                kind: FaultKind::Reset,
                duration_s,
                magnitude,
            })
            .collect();
        s.validate().unwrap();
        s
    }

    /// The `reset` fault in PIL, on the in-process target that keeps its snapshot as the
    /// firmware does: power cut mid-maneuver at several bytes of a save (17, 2 999: inside
    /// it; 10⁶: after it), off shorter and longer than `alpha_timeout_ticks`, one run cut
    /// before any snapshot and two in the engage's tick (its save cut before any byte, and
    /// whole: the restored ring repeats the engage's record), a bad frame before every 7th
    /// tick's: `commands.log`, every row and every restore's outcome equal
    /// SIL's. Catches a target that sends records before they are saved (the cut tick's
    /// records would be in PIL's log only), a host that keeps the restored ring's repeats
    /// (planted: no dedup by sequence number; the logs differ) and a rejection count lost
    /// at the reset (`Unaccounted`).
    #[test]
    fn loopback_pil_equals_sil_across_resets() {
        let runs: [&[(f64, f64, f64)]; 4] = [
            &[
                (12.3, 1.0, 17.0),
                (55.1, 0.5, 2_999.0),
                (77.7, 0.1, 1e6),
                (120.0, 3.0, 1e6),
            ],
            &[(0.0, 0.5, 0.0)],
            &[(10.0, 0.3, 0.0)],
            &[(10.0, 0.3, 1e6)],
        ];
        for resets in runs {
            let s = reeling_with_resets(resets);
            let sil = sil::fly(&s, &options()).unwrap();
            let (pil, _) = fly_on_target(Loopback::new(20), &s, &options(), Some(7)).unwrap();
            assert_eq!(sil.restores.len(), resets.len(), "{resets:?}");
            assert_eq!(pil.restores, sil.restores, "{resets:?}");
            // The log's bytes hold every record (a record's NaN fields fail `==`).
            assert_eq!(pil.log, sil.log, "{resets:?}");
            assert_eq!(pil.rows, sil.rows, "{resets:?}");
        }
    }

    /// `pil-defmt.log` holds the decoded lines in order, one per frame, each ended by a
    /// newline; an empty log writes an empty file (not a lone newline).
    #[test]
    fn defmt_log_file_has_one_line_per_frame() {
        let mut s = scenario::builtin("realistic-winch").unwrap();
        s.duration_s = 1.0;
        let (flight, end) = fly_on_target(Loopback::new(20), &s, &options(), None).unwrap();
        let mut run = PilRun {
            flight,
            link: LinkReport {
                end,
                ticks: 10,
                wall_s: 1.0,
                ticks_per_wall_s: 10.0,
                defmt_log: vec!["INFO a".to_owned(), "INFO b".to_owned()],
                defmt_malformed: 0,
            },
        };
        let dir = std::env::temp_dir().join(format!("tether-sim-pil-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let written = |run: &PilRun| {
            run.write_defmt_log(&dir).unwrap();
            std::fs::read_to_string(dir.join("pil-defmt.log")).unwrap()
        };
        assert_eq!(written(&run), "INFO a\nINFO b\n");
        assert_eq!(run.defmt_log().len(), 2);
        run.link.defmt_log.clear();
        assert_eq!(written(&run), "");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The rejections must add up to the injections exactly: one bad frame on the line
    /// that the computer did not inject (a frame the target may have acted on, as far as
    /// the count can tell) fails the run.
    #[test]
    fn unaccounted_corruption_fails_the_run() {
        let s = scenario::builtin("realistic-winch").unwrap();
        let mut computer = TargetComputer::configure(Loopback::new(20), &s, None).unwrap();
        // A bad frame the target rejects, sent behind the computer's back: one rejection
        // with none injected.
        computer
            .link
            .send_raw(&[0x00, 0x05, 0x01, 0x02, 0x00])
            .unwrap();
        let mut flight = sil::fly_with(
            &Scenario {
                duration_s: 1.0,
                ..s.clone()
            },
            &options(),
            &mut computer,
        )
        .unwrap();
        match computer.finish(&mut flight) {
            Err(PilError::Unaccounted { injected, rejected }) => {
                assert_eq!((injected, rejected), (0, 1));
            }
            other => panic!("expected Unaccounted, got {other:?}"),
        }
    }
}
