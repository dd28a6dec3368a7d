//! The target's end of the link with the real controller: good frames step it exactly as
//! a controller stepped directly on the same inputs (a twin), bad frames never reach it,
//! and a silent link holds the tether until good frames return.

use super::*;
use crate::link::frame::{self, Frame};
use crate::link::health::LinkState;
use crate::link::records::records;
use crate::link::{ENCODED_LEN_MAX, Received, SensorMessage};
use tether_controller::input::{
    Elements, Inputs, OrbitUpdate, Reading, Telecommand, TetherReading,
};
use tether_controller::log::Record;
use tether_controller::{Config, Maneuver, Mode, Tick};

/// Stale after more than 3 target ticks without a good frame.
const TIMEOUT_TICKS: u64 = 3;

fn controller() -> Controller {
    Controller::new(Config::default().validate().unwrap(), 5_000.0)
}

/// Inputs of host tick `k`: α turning at 0.3 rad a tick, tether at 5 km, elements at the
/// first tick, optional tension and telecommand.
fn inputs(k: u64, tension_n: Option<f32>, telecommand: Option<Telecommand>) -> Inputs {
    let reading = |value| Reading {
        value,
        age_ticks: 0,
    };
    Inputs {
        alpha_rad: Some(reading((k as f32 * 0.3) % core::f32::consts::TAU)),
        tether: Some(Reading {
            value: TetherReading {
                length_m: 5_000.0,
                rate_m_s: 0.0,
            },
            age_ticks: 0,
        }),
        tension_n: tension_n.map(reading),
        orbit: (k == 0).then_some(OrbitUpdate::Elements(Elements {
            semi_major_axis_m: 7_000_000.0,
            eccentricity: 0.01,
            argument_of_perigee_rad: 0.5,
            mean_anomaly_rad: 0.0,
            epoch: Tick::new(0),
        })),
        telecommand,
    }
}

/// The host's end: numbers the sensor frames and decodes the answers.
struct Host {
    tx: Transmitter,
    rx: Receiver,
}

impl Host {
    fn new() -> Self {
        Self {
            tx: Transmitter::new(),
            rx: Receiver::new(Direction::ToHost),
        }
    }

    fn frame(&mut self, k: u64, inputs: Inputs) -> Vec<u8> {
        let mut out = [0_u8; ENCODED_LEN_MAX];
        let sensor = Message::Sensor(SensorMessage {
            tick: Tick::new(k),
            inputs,
        });
        let len = self.tx.encode(&sensor, &mut out).unwrap();
        out[..len].to_vec()
    }

    /// Feeds `bytes` to the target at target tick `now`; returns the decoded answers.
    fn exchange(
        &mut self,
        target: &mut TargetLink,
        controller: &mut Controller,
        bytes: &[u8],
        now: u64,
    ) -> Vec<CommandMessage> {
        let mut answers = Vec::new();
        let mut out = [0_u8; ENCODED_LEN_MAX];
        for &byte in bytes {
            if let Some(encoded) = target.serve(byte, now, controller, &mut out) {
                let len = encoded.unwrap();
                for &answer_byte in &out[..len] {
                    if let Some(Ok(Received {
                        message: Message::Command(command),
                        ..
                    })) = self.rx.push(answer_byte)
                    {
                        answers.push(command);
                    }
                }
            }
        }
        answers
    }
}

/// What the twin controller's log holds after a step, at most five records (as sent).
fn twin_records(twin: &mut Controller) -> Vec<Record> {
    core::iter::from_fn(|| twin.log_mut().pop())
        .take(5)
        .collect()
}

fn sent_records(answer: &CommandMessage) -> Vec<Record> {
    records(&answer.log).map(Result::unwrap).collect()
}

/// 50 ticks with a maneuver telecommand at tick 2: every answer carries the twin's
/// command, mode and log records, bit for bit (exact equality: same code, same inputs).
#[test]
fn good_frames_step_controller_exactly_as_twin() {
    let (mut host, mut target, mut flight, mut twin) = (
        Host::new(),
        TargetLink::new(TIMEOUT_TICKS),
        controller(),
        controller(),
    );
    let engage = Telecommand::Engage(Maneuver::SpinUp {
        target_rate_rad_s: 0.5,
    });
    let mut logged = 0;
    for k in 0..50 {
        let inputs = inputs(k, None, (k == 2).then_some(engage));
        let frame = host.frame(k, inputs);
        let answers = host.exchange(&mut target, &mut flight, &frame, k);
        assert_eq!(answers.len(), 1, "tick {k}");
        let expected = twin.step(Tick::new(k), &inputs);
        let answer = &answers[0];
        assert_eq!(answer.tick, Tick::new(k));
        assert_eq!(answer.winch, expected.command, "tick {k}");
        assert_eq!(answer.mode, expected.mode, "tick {k}");
        let sent = sent_records(answer);
        assert_eq!(sent, twin_records(&mut twin), "tick {k}");
        logged += sent.len();
        assert_eq!(answer.health.rx.accepted, k as u32 + 1);
        assert_eq!(answer.health.link, LinkState::Fresh);
    }
    assert!(logged > 0, "the scenario logs records");
}

/// A sensor frame encoded as `kind` with `version` (for frames the transmitter refuses to
/// make).
fn forged(kind: u8, version: u8, sequence: u32, inputs: Inputs) -> Vec<u8> {
    let body = Message::Sensor(SensorMessage {
        tick: Tick::new(99),
        inputs,
    });
    let mut payload = [0_u8; 400];
    let len = body.emit(&mut payload).unwrap();
    let mut raw = vec![0_u8; frame::buffer_len(len)];
    let mut frame = Frame::new_unchecked(&mut raw[..]);
    frame.set_version(version);
    frame.set_kind(kind);
    frame.set_sequence(sequence);
    frame.payload_mut().copy_from_slice(&payload[..len]);
    frame.fill_crc();
    let mut out = vec![0_u8; ENCODED_LEN_MAX];
    out[0] = 0;
    let stuffed = cobs::encode(&raw, &mut out[1..]);
    out.truncate(stuffed + 2);
    out[stuffed + 1] = 0;
    out
}

/// Frames carrying an `Abort`, each damaged a different way (cut, flipped bit, unknown
/// kind, other version, replayed, for the other endpoint), are never acted on: the
/// controller stays in the maneuver it was engaged in, in step with a twin that saw only
/// the good frames, and each rejection is counted once by kind.
#[test]
fn bad_frames_never_reach_controller_and_are_counted() {
    let (mut host, mut target, mut flight, mut twin) = (
        Host::new(),
        TargetLink::new(TIMEOUT_TICKS),
        controller(),
        controller(),
    );
    let engage = Telecommand::Engage(Maneuver::SpinUp {
        target_rate_rad_s: 0.5,
    });
    let mut last_good = Vec::new();
    for k in 0..6 {
        let inputs = inputs(k, None, (k == 1).then_some(engage));
        last_good = host.frame(k, inputs);
        host.exchange(&mut target, &mut flight, &last_good, k);
        twin.step(Tick::new(k), &inputs);
        twin_records(&mut twin);
    }
    let mode_before = twin.mode();
    let abort = inputs(6, None, Some(Telecommand::Abort));

    let whole = host.frame(6, abort);
    let mut bad = whole[..whole.len() / 2].to_vec();
    let mut flipped = host.frame(6, abort);
    flipped[20] ^= 0x08;
    bad.extend_from_slice(&flipped);
    bad.extend_from_slice(&forged(0x42, frame::VERSION, 100, abort));
    bad.extend_from_slice(&forged(0x01, frame::VERSION + 1, 101, abort));
    bad.extend_from_slice(&forged(0x81, frame::VERSION, 102, abort));
    bad.extend_from_slice(&last_good);
    assert!(host.exchange(&mut target, &mut flight, &bad, 6).is_empty());
    assert_eq!(flight.mode(), mode_before);

    let next = inputs(7, None, None);
    let frame = host.frame(7, next);
    let answers = host.exchange(&mut target, &mut flight, &frame, 7);
    let expected = twin.step(Tick::new(7), &next);
    assert_eq!(answers.len(), 1);
    assert_eq!(answers[0].winch, expected.command);
    assert_eq!(answers[0].mode, expected.mode);
    assert!(matches!(
        answers[0].mode,
        Mode::Maneuver(_) | Mode::Hold | Mode::Idle
    ));
    let rx = answers[0].health.rx;
    // The cut frame breaks the stuffing (framing); the flipped bit breaks the stuffing or
    // the CRC, depending on whether it hit a COBS code byte (byte 20 here is one).
    assert_eq!(rx.framing + rx.crc, 2, "{rx:?}");
    let counts = [rx.unknown_kind, rx.version, rx.wrong_direction, rx.replayed];
    assert_eq!(counts, [1, 1, 1, 1], "{rx:?}");
    assert_eq!(rx.accepted, 7);
    // Sequence numbers 6 and 7 of the host were the damaged copies of tick 6 (both
    // frames lost on the way), so the good frame of tick 7 (number 8) shows 2 lost.
    assert_eq!(rx.lost, 2);
}

/// Over-tension puts the controller in safe mode, whose reaction here deploys (so the
/// command is not `Hold` and the guard's effect shows). The guard flies it while frames
/// arrive, holds after more than 3 silent target ticks, reports the stale episode in the
/// next answer and flies the controller's command again.
#[test]
fn silent_link_holds_then_recovers() {
    let (mut host, mut target, mut flight) =
        (Host::new(), TargetLink::new(TIMEOUT_TICKS), controller());
    assert_eq!(target.guard(0), WinchCommand::Hold, "no frame yet");
    let mut last = None;
    for k in 0..3 {
        let frame = host.frame(k, inputs(k, Some(5_000.0), None));
        last = host.exchange(&mut target, &mut flight, &frame, k).pop();
    }
    let last = last.unwrap();
    assert_eq!(last.mode, Mode::Safe);
    assert!(
        matches!(last.winch, WinchCommand::Deploy { .. }),
        "{:?}",
        last.winch
    );
    assert_eq!(target.guard(2), last.winch);
    assert_eq!(target.guard(5), last.winch, "age 3: still fresh");
    assert_eq!(target.guard(6), WinchCommand::Hold, "age 4: stale");
    assert_eq!(target.guard(20), WinchCommand::Hold);

    let frame = host.frame(3, inputs(3, Some(5_000.0), None));
    let answer = host
        .exchange(&mut target, &mut flight, &frame, 21)
        .pop()
        .unwrap();
    assert_eq!(answer.health.link, LinkState::Fresh);
    assert_eq!(answer.health.stale_episodes, 1);
    assert_eq!(target.guard(21), answer.winch);
    assert!(matches!(answer.winch, WinchCommand::Deploy { .. }));
}
