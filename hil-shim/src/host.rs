//! The host's end of the link (feature `std`): lockstep exchanges with a target over any
//! byte stream, and QEMU started on the `pil` firmware with UART0 on a loopback socket.
//!
//! Summary: [`HostLink::configure`] sends the controller's configuration and initial
//! tether length and waits for the target's verdict; [`HostLink::exchange`] sends one
//! sensor message and waits for the command message that answers it;
//! [`HostLink::drain`] flushes the log records still waiting on the target at the end of
//! a run; [`HostLink::send_raw`] puts arbitrary bytes on the line (the
//! PIL run's corruption injection). A rig's reset: [`HostLink::arm_reset`] makes the
//! target lose power during the save of the next exchange's step (it answers that
//! exchange, then resets); [`HostLink::restore`] powers it back: the target, numbering its
//! frames from 0 again, rebuilds its controller from what it kept. [`Qemu::start`] runs `qemu-system-arm -machine
//! mps2-an386` on a firmware ELF and returns the connected stream (`TCP_NODELAY` on both
//! ends: without it a round trip takes 45 ms, see `docs/embedded.md`) and collects QEMU's
//! stdout; [`Qemu::stop`] kills QEMU and returns that output (the firmware's defmt
//! frames, decoded by [`defmt_log::decode`]); QEMU is also killed when the [`Qemu`] is
//! dropped. [`Loopback`] serves a target in this process instead.
//!
//! Assumptions and limitations: one answer per sensor message, in order; an answer that
//! fails its checks is an error (the target is trusted to speak the protocol, the line
//! is not).
//!
//! [`HostLink::configure`]: crate::host::HostLink::configure
//! [`HostLink::exchange`]: crate::host::HostLink::exchange
//! [`HostLink::drain`]: crate::host::HostLink::drain
//! [`HostLink::send_raw`]: crate::host::HostLink::send_raw
//! [`HostLink::arm_reset`]: crate::host::HostLink::arm_reset
//! [`HostLink::restore`]: crate::host::HostLink::restore
//! [`Qemu::start`]: crate::host::Qemu::start
//! [`Qemu::stop`]: crate::host::Qemu::stop
//! [`defmt_log::decode`]: crate::host::defmt_log::decode
//! [`Qemu`]: crate::host::Qemu
//! [`Loopback`]: crate::host::loopback::Loopback

use crate::link::records::records;
use crate::link::{
    CommandMessage, ConfigureMessage, Direction, ENCODED_LEN_MAX, EncodeError, Kind, Message,
    ReceiveError, Received, Receiver, ResetMessage, RestoreMessage, RxCounters, SensorMessage,
    Transmitter, Verdict,
};
use std::io::{self, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::process::{Child, Command, Stdio};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use tether_controller::Inputs;
use tether_controller::Problem;
use tether_controller::log::{DecodeError, Record};
use tether_controller::{Config, Restored, Tick};

/// Why an exchange with the target failed.
#[derive(Debug)]
pub enum HostError {
    /// The byte stream failed.
    Io(io::Error),
    /// No byte of the answer came within the stream's read timeout (the firmware stuck,
    /// or QEMU starved of CPU on a loaded machine).
    Silent,
    /// The sensor message could not be encoded.
    Encode(EncodeError),
    /// A frame from the target was rejected.
    BadAnswer(ReceiveError),
    /// The answer is for another tick.
    WrongTick {
        /// The tick that was sent.
        sent: Tick,
        /// The tick the answer carries.
        answered: Tick,
    },
    /// The answer is of another kind than the request calls for.
    UnexpectedAnswer(Kind),
    /// The target refused the configuration.
    Refused {
        /// The refused field.
        field: String,
        /// What is wrong with it.
        problem: Problem,
    },
    /// A log record from the target does not decode.
    BadRecord(DecodeError),
    /// The target's log did not empty within the flush limit.
    Undrained,
    /// QEMU could not be started or did not connect in time.
    Qemu(String),
    /// The firmware ELF's defmt table could not be read.
    DefmtTable(String),
}

impl std::fmt::Display for HostError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Io(error) => write!(f, "link I/O: {error}"),
            Self::Silent => write!(
                f,
                "no answer from the target within the link's read timeout (the firmware \
                 stuck, or QEMU starved of CPU)"
            ),
            Self::Encode(error) => write!(f, "encoding the sensor message: {error}"),
            Self::BadAnswer(error) => write!(f, "answer from the target rejected: {error}"),
            Self::WrongTick { sent, answered } => write!(
                f,
                "answer for tick {} to the sensor message of tick {}",
                answered.count(),
                sent.count()
            ),
            Self::UnexpectedAnswer(kind) => write!(f, "unexpected answer of kind {kind:?}"),
            Self::Refused { field, problem } => {
                write!(
                    f,
                    "the target refused configuration field `{field}` ({problem:?})"
                )
            }
            Self::BadRecord(error) => write!(f, "log record from the target: {error:?}"),
            Self::Undrained => write!(f, "the target's log did not empty"),
            Self::Qemu(reason) => write!(f, "QEMU: {reason}"),
            Self::DefmtTable(reason) => write!(f, "defmt table of the firmware: {reason}"),
        }
    }
}

impl std::error::Error for HostError {}

impl From<io::Error> for HostError {
    fn from(error: io::Error) -> Self {
        Self::Io(error)
    }
}

/// Lockstep sender of sensor messages and receiver of the answers.
#[derive(Debug)]
pub struct HostLink<S> {
    stream: S,
    tx: Transmitter,
    rx: Receiver,
}

impl<S: Read + Write> HostLink<S> {
    /// A link over `stream` (connected to the target's UART).
    pub fn new(stream: S) -> Self {
        Self {
            stream,
            tx: Transmitter::new(),
            rx: Receiver::new(Direction::ToHost),
        }
    }

    /// Configures the target's controller with `config` and `initial_length_m`; returns
    /// how many sensor messages the target had answered with `Hold` before.
    ///
    /// # Errors
    /// [`HostError::Refused`] with the field the target's `Config::validate` refused, or a
    /// link failure.
    pub fn configure(&mut self, config: &Config, initial_length_m: f32) -> Result<u32, HostError> {
        self.send(&Message::Configure(ConfigureMessage {
            config: *config,
            initial_length_m,
        }))?;
        match self.answer()? {
            Message::Configured(answer) => match answer.verdict {
                Verdict::Accepted => Ok(answer.unconfigured_frames),
                Verdict::Refused { field, problem } => Err(HostError::Refused {
                    field: field.as_str().to_owned(),
                    problem,
                }),
            },
            other => Err(HostError::UnexpectedAnswer(other.kind())),
        }
    }

    /// Arms the target's power cut: during the snapshot save of the next exchange's step,
    /// after `save_bytes` bytes of it changed. The target answers that exchange (with its
    /// records only when the save completed), then resets; no answer to this message.
    ///
    /// # Errors
    /// A link failure.
    pub fn arm_reset(&mut self, save_bytes: u32) -> Result<(), HostError> {
        self.send(&Message::Reset(ResetMessage { save_bytes }))
    }

    /// Powers the target back after a reset: it validates `config` and rebuilds its
    /// controller from what it kept, for a first exchange at `tick` (the tether at
    /// `length_m` when it kept nothing readable); returns what the restore found. The
    /// target numbers its frames from 0 again: the host's receiver starts anew.
    ///
    /// # Errors
    /// [`HostError::Refused`] with the field the target refused, or a link failure.
    pub fn restore(
        &mut self,
        tick: Tick,
        config: &Config,
        length_m: f32,
    ) -> Result<Restored, HostError> {
        self.rx = Receiver::new(Direction::ToHost);
        self.send(&Message::Restore(RestoreMessage {
            tick,
            config: *config,
            length_m,
        }))?;
        match self.answer()? {
            Message::Restored(answer) => Ok(answer.restored),
            Message::Configured(answer) => match answer.verdict {
                Verdict::Refused { field, problem } => Err(HostError::Refused {
                    field: field.as_str().to_owned(),
                    problem,
                }),
                Verdict::Accepted => Err(HostError::UnexpectedAnswer(Kind::Configured)),
            },
            other => Err(HostError::UnexpectedAnswer(other.kind())),
        }
    }

    /// Sends the inputs of `tick` and returns the target's answer.
    ///
    /// # Errors
    /// A link failure, a rejected answer or an answer for another tick.
    pub fn exchange(&mut self, tick: Tick, inputs: &Inputs) -> Result<CommandMessage, HostError> {
        self.send(&Message::Sensor(SensorMessage {
            tick,
            inputs: *inputs,
        }))?;
        let answer = self.command()?;
        if answer.tick != tick {
            return Err(HostError::WrongTick {
                sent: tick,
                answered: answer.tick,
            });
        }
        Ok(answer)
    }

    /// Sends one flush message and returns its answer: the last decision again, with the
    /// next log records still waiting on the target (none when its log is empty).
    ///
    /// # Errors
    /// A link failure or a rejected answer.
    pub fn flush(&mut self) -> Result<CommandMessage, HostError> {
        self.send(&Message::Flush)?;
        self.command()
    }

    /// Flushes until an answer carries no record, at most `max_flushes` times; returns the
    /// records in order.
    ///
    /// # Errors
    /// As [`flush`](Self::flush), [`HostError::BadRecord`], and [`HostError::Undrained`]
    /// when records still come after `max_flushes`.
    pub fn drain(&mut self, max_flushes: usize) -> Result<Vec<Record>, HostError> {
        let mut drained = Vec::new();
        for _ in 0..max_flushes {
            let answer = self.flush()?;
            if answer.log.is_empty() {
                return Ok(drained);
            }
            for record in records(&answer.log) {
                drained.push(record.map_err(HostError::BadRecord)?);
            }
        }
        Err(HostError::Undrained)
    }

    /// Encodes the inputs of `tick` as the next frame without sending it, for a caller
    /// that damages it and sends it with [`send_raw`](Self::send_raw).
    pub fn encode_next(&mut self, tick: Tick, inputs: &Inputs) -> Result<Vec<u8>, HostError> {
        let mut out = [0_u8; ENCODED_LEN_MAX];
        let sensor = Message::Sensor(SensorMessage {
            tick,
            inputs: *inputs,
        });
        let len = self
            .tx
            .encode(&sensor, &mut out)
            .map_err(HostError::Encode)?;
        Ok(out.get(..len).unwrap_or(&[]).to_vec())
    }

    /// Puts `bytes` on the line as they are and awaits no answer: they must hold no frame
    /// the target accepts, or its answer is taken for the next exchange's
    /// ([`HostError::WrongTick`]).
    pub fn send_raw(&mut self, bytes: &[u8]) -> Result<(), HostError> {
        self.stream.write_all(bytes)?;
        Ok(self.stream.flush()?)
    }

    /// The host's receive counters (answers from the target).
    pub fn counters(&self) -> &RxCounters {
        self.rx.counters()
    }

    fn send(&mut self, message: &Message) -> Result<(), HostError> {
        let mut out = [0_u8; ENCODED_LEN_MAX];
        let len = self
            .tx
            .encode(message, &mut out)
            .map_err(HostError::Encode)?;
        self.send_raw(out.get(..len).unwrap_or(&[]))
    }

    fn command(&mut self) -> Result<CommandMessage, HostError> {
        match self.answer()? {
            Message::Command(command) => Ok(command),
            other => Err(HostError::UnexpectedAnswer(other.kind())),
        }
    }

    /// Reads byte by byte up to the end of one answer, so that no byte of a later frame is
    /// consumed (the stream is unbuffered; a round trip is dominated by the target).
    fn answer(&mut self) -> Result<Message, HostError> {
        let mut byte = [0_u8; 1];
        loop {
            // A read timeout is `WouldBlock` on Unix and `TimedOut` on Windows.
            self.stream
                .read_exact(&mut byte)
                .map_err(|e| match e.kind() {
                    io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut => HostError::Silent,
                    _ => HostError::Io(e),
                })?;
            match self.rx.push(byte[0]) {
                Some(Ok(Received { message, .. })) => return Ok(message),
                None => {}
                Some(Err(error)) => return Err(HostError::BadAnswer(error)),
            }
        }
    }
}

/// QEMU running a firmware with UART0 on a loopback socket; killed when dropped.
#[derive(Debug)]
pub struct Qemu {
    child: Child,
    /// Collects QEMU's stdout (the firmware's semihosting output) until QEMU ends.
    stdout: Option<JoinHandle<io::Result<Vec<u8>>>>,
}

impl Qemu {
    /// Starts `qemu-system-arm` (mps2-an386, Cortex-M4, semihosting on) on `elf` and waits
    /// up to `timeout` for its UART0 to connect; returns QEMU and the stream. QEMU's
    /// stdout, where the firmware's semihosting writes (its defmt frames) arrive, is
    /// collected until [`stop`](Self::stop).
    pub fn start(elf: &std::path::Path, timeout: Duration) -> Result<(Self, TcpStream), HostError> {
        let listener = TcpListener::bind("127.0.0.1:0")?;
        let port = listener.local_addr()?.port();
        let chardev = format!("socket,id=u0,host=127.0.0.1,port={port},server=off,nodelay=on");
        let mut child = Command::new("qemu-system-arm")
            .args([
                "-machine",
                "mps2-an386",
                "-cpu",
                "cortex-m4",
                "-display",
                "none",
            ])
            .args([
                "-monitor",
                "none",
                "-chardev",
                &chardev,
                "-serial",
                "chardev:u0",
            ])
            .args(["-semihosting-config", "enable=on,target=native", "-kernel"])
            .arg(elf)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .spawn()
            .map_err(|e| HostError::Qemu(format!("cannot start qemu-system-arm: {e}")))?;
        let stdout = child.stdout.take().map(|mut out| {
            std::thread::spawn(move || {
                let mut bytes = Vec::new();
                out.read_to_end(&mut bytes).map(|_| bytes)
            })
        });
        let qemu = Self { child, stdout };
        let stream = accept(&listener, timeout)?;
        stream.set_nodelay(true)?;
        stream.set_read_timeout(Some(timeout))?;
        Ok((qemu, stream))
    }
}

impl Qemu {
    /// Stops QEMU and returns everything it wrote on stdout. The firmware's semihosting
    /// writes complete before the guest runs on, so every byte logged before the last
    /// answer the host received is in.
    ///
    /// # Errors
    /// [`HostError::Io`] when reading QEMU's stdout failed.
    pub fn stop(mut self) -> Result<Vec<u8>, HostError> {
        let _ = self.child.kill();
        let _ = self.child.wait();
        match self.stdout.take().map(JoinHandle::join) {
            Some(Ok(read)) => Ok(read?),
            Some(Err(_)) => Err(HostError::Qemu("the stdout reader panicked".to_owned())),
            None => Ok(Vec::new()),
        }
    }
}

impl Drop for Qemu {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn accept(listener: &TcpListener, timeout: Duration) -> Result<TcpStream, HostError> {
    listener.set_nonblocking(true)?;
    let deadline = Instant::now() + timeout;
    loop {
        match listener.accept() {
            Ok((stream, _)) => {
                stream.set_nonblocking(false)?;
                return Ok(stream);
            }
            Err(e) if e.kind() == io::ErrorKind::WouldBlock && Instant::now() < deadline => {
                std::thread::sleep(Duration::from_millis(10));
            }
            Err(e) => return Err(HostError::Qemu(format!("UART0 did not connect: {e}"))),
        }
    }
}

/// The firmware's defmt log decoded against its ELF's defmt table.
pub mod defmt_log;
/// A target served in this process, for host code tested without QEMU.
pub mod loopback;

#[cfg(test)]
mod tests;
