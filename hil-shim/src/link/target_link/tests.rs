//! The target's end of the link with the real controller: good frames step it exactly as
//! a controller stepped directly on the same inputs (a twin), bad frames never reach it,
//! and a silent link holds the tether until good frames return.

use super::*;
use crate::link::frame::{self, Frame};
use crate::link::health::LinkState;
use crate::link::records::records;
use crate::link::{
    ConfigureMessage, ConfiguredMessage, ENCODED_LEN_MAX, Message, Received, ResetMessage,
    RestoreMessage, RestoredMessage, SensorMessage, Verdict,
};
use tether_controller::Problem;
use tether_controller::log::Record;
use tether_controller::{Config, Maneuver, Mode, Tick};
use tether_controller::{Elements, Inputs, OrbitUpdate, Reading, Telecommand, TetherReading};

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

    fn encode(&mut self, message: &Message) -> Vec<u8> {
        let mut out = [0_u8; ENCODED_LEN_MAX];
        let len = self.tx.encode(message, &mut out).unwrap();
        out[..len].to_vec()
    }

    fn frame(&mut self, k: u64, inputs: Inputs) -> Vec<u8> {
        self.encode(&Message::Sensor(SensorMessage {
            tick: Tick::new(k),
            inputs,
        }))
    }

    fn configure_frame(&mut self, config: &Config, initial_length_m: f32) -> Vec<u8> {
        self.encode(&Message::Configure(ConfigureMessage {
            config: *config,
            initial_length_m,
        }))
    }

    /// Feeds `bytes` to the target at target tick `now`; returns every decoded answer.
    fn serve(&mut self, target: &mut TargetLink, bytes: &[u8], now: u64) -> Vec<Message> {
        let mut answers = Vec::new();
        for &byte in bytes {
            if let Some(encoded) = target.serve(byte, now) {
                for &answer_byte in encoded.unwrap() {
                    if let Some(Ok(Received { message, .. })) = self.rx.push(answer_byte) {
                        answers.push(message);
                    }
                }
            }
        }
        answers
    }

    /// Feeds `bytes` to the target at target tick `now`; returns the command answers.
    fn exchange(&mut self, target: &mut TargetLink, bytes: &[u8], now: u64) -> Vec<CommandMessage> {
        self.serve(target, bytes, now)
            .into_iter()
            .filter_map(|message| match message {
                Message::Command(command) => Some(command),
                _ => None,
            })
            .collect()
    }

    /// Configures `target` and returns its one answer.
    fn configure(
        &mut self,
        target: &mut TargetLink,
        config: &Config,
        initial_length_m: f32,
    ) -> ConfiguredMessage {
        let frame = self.configure_frame(config, initial_length_m);
        match self.serve(target, &frame, 0).as_slice() {
            [Message::Configured(answer)] => answer.clone(),
            other => panic!("expected one configured answer, got {other:?}"),
        }
    }

    /// A target configured with the default configuration and 5 km of tether.
    fn configured(&mut self) -> TargetLink {
        let mut target = TargetLink::new(TIMEOUT_TICKS);
        let answer = self.configure(&mut target, &Config::default(), 5_000.0);
        assert_eq!(answer.verdict, Verdict::Accepted);
        target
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
    let (mut host, mut twin) = (Host::new(), controller());
    let mut target = host.configured();
    let engage = Telecommand::Engage(Maneuver::SpinUp {
        target_rate_rad_s: 0.5,
    });
    let mut logged = 0;
    for k in 0..50 {
        let inputs = inputs(k, None, (k == 2).then_some(engage));
        let frame = host.frame(k, inputs);
        let answers = host.exchange(&mut target, &frame, k);
        assert_eq!(answers.len(), 1, "tick {k}");
        let expected = twin.step(Tick::new(k), &inputs);
        let answer = &answers[0];
        assert_eq!(answer.tick, Tick::new(k));
        assert_eq!(answer.winch, expected.command, "tick {k}");
        assert_eq!(answer.mode, expected.mode, "tick {k}");
        let sent = sent_records(answer);
        // Compared as encoded bytes: a record's f is NaN before the first orbit is in use.
        let bytes = |records: &[Record]| records.iter().map(Record::encode).collect::<Vec<_>>();
        assert_eq!(bytes(&sent), bytes(&twin_records(&mut twin)), "tick {k}");
        logged += sent.len();
        // The configure frame, then one sensor frame a tick.
        assert_eq!(answer.health.rx.accepted, k as u32 + 2);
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
    let (mut host, mut twin) = (Host::new(), controller());
    let mut target = host.configured();
    let engage = Telecommand::Engage(Maneuver::SpinUp {
        target_rate_rad_s: 0.5,
    });
    let mut last_good = Vec::new();
    for k in 0..6 {
        let inputs = inputs(k, None, (k == 1).then_some(engage));
        last_good = host.frame(k, inputs);
        host.exchange(&mut target, &last_good, k);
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
    assert!(host.exchange(&mut target, &bad, 6).is_empty());
    assert_eq!(target.controller().unwrap().mode(), mode_before);

    let next = inputs(7, None, None);
    let frame = host.frame(7, next);
    let answers = host.exchange(&mut target, &frame, 7);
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
    assert_eq!(rx.accepted, 8, "the configure frame and 7 sensor frames");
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
    let mut host = Host::new();
    let mut target = TargetLink::new(TIMEOUT_TICKS);
    assert_eq!(target.guard(0), WinchCommand::Hold, "no frame yet");
    host.configure(&mut target, &Config::default(), 5_000.0);
    assert_eq!(
        target.guard(0),
        WinchCommand::Hold,
        "configured, no sensor frame yet"
    );
    let mut last = None;
    for k in 0..3 {
        let frame = host.frame(k, inputs(k, Some(5_000.0), None));
        last = host.exchange(&mut target, &frame, k).pop();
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
    let answer = host.exchange(&mut target, &frame, 21).pop().unwrap();
    assert_eq!(answer.health.link, LinkState::Fresh);
    assert_eq!(answer.health.stale_episodes, 1);
    assert_eq!(target.guard(21), answer.winch);
    assert!(matches!(answer.winch, WinchCommand::Deploy { .. }));
}

/// The configure message of `Config::default()` and 5 000 m with sequence 0, as encoded by
/// version 3 (golden: a change of these bytes is a change of the wire format). Kind 0x02
/// at byte 3, then the 25 fields of `Config` in declaration order (postcard: `f32` as 4 LE
/// bytes, `u32` as varints, `mu_m3_s2` as 8 LE bytes) and the initial length (0x459C4000
/// = 5 000.0) before the CRC.
static CONFIGURE_DEFAULT_SEQ_0: [u8; 105] = [
    0x00, 0x03, 0x03, 0x02, 0x01, 0x01, 0x01, 0x01, 0x01, 0x01, 0x02, 0x3F, 0x01, 0x03, 0x7A, 0x45,
    0x04, 0x40, 0x1C, 0x46, 0x01, 0x03, 0x48, 0x42, 0x01, 0x06, 0xA0, 0x41, 0xA0, 0x8D, 0x06, 0x0C,
    0x54, 0xDA, 0x5B, 0x66, 0xA8, 0xF6, 0x42, 0x70, 0x6D, 0xC2, 0x4A, 0x04, 0x7C, 0x92, 0x48, 0x01,
    0x03, 0x80, 0x3F, 0x01, 0x13, 0xFA, 0x44, 0x01, 0x14, 0x0A, 0x0A, 0x80, 0x9A, 0x9E, 0x01, 0xCD,
    0xCC, 0x4C, 0x3E, 0x0A, 0xD7, 0x23, 0x3C, 0x01, 0x03, 0xA0, 0x41, 0x01, 0x03, 0x80, 0x3E, 0x01,
    0x01, 0x06, 0x3F, 0x6F, 0x12, 0x83, 0x3A, 0x01, 0x01, 0x03, 0x3F, 0x05, 0x01, 0x03, 0x80, 0x3F,
    0x08, 0x40, 0x9C, 0x45, 0xD0, 0xBA, 0x47, 0x94, 0x00,
];

/// The encoder produces the golden bytes, and the target accepts them: the controller it
/// builds is in step with a twin built directly on the same configuration.
#[test]
fn configure_message_matches_golden_bytes_and_is_accepted() {
    let mut host = Host::new();
    assert_eq!(
        host.configure_frame(&Config::default(), 5_000.0),
        CONFIGURE_DEFAULT_SEQ_0
    );
    let mut target = TargetLink::new(TIMEOUT_TICKS);
    let answers = Host::new().serve(&mut target, &CONFIGURE_DEFAULT_SEQ_0, 0);
    let expected = ConfiguredMessage {
        verdict: Verdict::Accepted,
        unconfigured_frames: 0,
    };
    assert_eq!(answers, [Message::Configured(expected)]);
    let twin = controller();
    assert_eq!(target.controller().map(Controller::mode), Some(twin.mode()));
}

/// Every field of a configuration crosses the link bit for bit (a mirror that swapped two
/// fields of the same type would show here): each field gets a distinct value.
#[test]
fn every_config_field_round_trips() {
    let config = Config {
        lambda1: 0.25,
        tether_min_m: 1_234.5,
        tether_max_m: 23_456.7,
        winch_rate_max_m_s: 3.5,
        winch_accel_max_m_s2: 0.75,
        tick_period_us: 50_000,
        mu_m3_s2: 4.9048695e12,
        body_radius_m: 1_737_400.0,
        perigee_floor_altitude_m: 50_000.0,
        spin_rate_max_rad_s: 0.125,
        tension_max_n: 321.0,
        safe_reaction: tether_controller::SafeReaction::HoldLength,
        alpha_timeout_ticks: 7,
        length_timeout_ticks: 8,
        tension_timeout_ticks: 9,
        orbit_timeout_ticks: 100_000,
        alpha_gain: 0.3,
        rate_gain: 0.02,
        averaging_ratio_min: 25.0,
        transition_fraction_max: 0.2,
        efficiency_min: 0.6,
        eccentricity_min: 2e-3,
        winch_tracking_tolerance_m_s: 0.4,
        winch_tracking_ticks: 6,
        reel_tolerance_m: 2.5,
    };
    let message = Message::Configure(ConfigureMessage {
        config,
        initial_length_m: 2_000.0,
    });
    let mut payload = [0_u8; 400];
    let len = message.emit(&mut payload).unwrap();
    assert_eq!(Message::parse(message.kind(), &payload[..len]), Ok(message));
}

/// A configure frame with a flipped bit is rejected (CRC or stuffing) and builds no
/// controller; sensor frames before a valid configuration are answered with `Hold` and
/// counted, and the count comes back with the next verdict.
#[test]
fn damaged_configure_is_not_acted_on_and_sensor_frames_hold_until_configured() {
    let mut host = Host::new();
    let mut target = TargetLink::new(TIMEOUT_TICKS);
    let mut damaged = host.configure_frame(&Config::default(), 5_000.0);
    damaged[40] ^= 0x04;
    assert!(host.serve(&mut target, &damaged, 0).is_empty());
    assert!(target.controller().is_none());
    let rx = target.health().rx;
    assert_eq!(rx.crc + rx.framing, 1, "{rx:?}");

    let engage = Telecommand::Engage(Maneuver::SpinUp {
        target_rate_rad_s: 0.5,
    });
    for k in 0..3 {
        let frame = host.frame(k, inputs(k, Some(100.0), Some(engage)));
        let answers = host.exchange(&mut target, &frame, k);
        assert_eq!(answers.len(), 1);
        assert_eq!(answers[0].tick, Tick::new(k));
        assert_eq!(answers[0].winch, WinchCommand::Hold);
        assert_eq!(answers[0].mode, Mode::Hold);
        assert!(answers[0].log.is_empty());
    }
    assert_eq!(target.unconfigured_frames(), 3);
    let answer = host.configure(&mut target, &Config::default(), 5_000.0);
    assert_eq!(answer.verdict, Verdict::Accepted);
    assert_eq!(answer.unconfigured_frames, 3);
}

/// What `Config::validate` refuses is refused by the target with the same field and
/// problem, and so is a non-finite or non-positive initial length; no controller is built,
/// and a refusal after an accepted configuration keeps the running controller. The
/// firmware's log reads the same verdicts from `configure_outcome`, counted one a message.
#[test]
fn refused_configuration_names_the_field_and_builds_nothing() {
    let refused = |field: &str, problem| Verdict::Refused {
        field: field.try_into().unwrap(),
        problem,
    };
    let cases = [
        (
            Config {
                lambda1: 1.5,
                ..Config::default()
            },
            5_000.0,
            refused("lambda1", Problem::OutOfRange),
        ),
        (
            Config {
                tether_min_m: f32::NAN,
                ..Config::default()
            },
            5_000.0,
            refused("tether_min_m", Problem::NotFinite),
        ),
        (
            Config {
                winch_tracking_tolerance_m_s: 0.0,
                ..Config::default()
            },
            5_000.0,
            refused("winch_tracking_tolerance_m_s", Problem::OutOfRange),
        ),
        (
            Config::default(),
            f32::INFINITY,
            refused("initial_length_m", Problem::NotFinite),
        ),
        (
            Config::default(),
            -1.0,
            refused("initial_length_m", Problem::OutOfRange),
        ),
    ];
    let mut host = Host::new();
    let mut target = TargetLink::new(TIMEOUT_TICKS);
    assert_eq!(target.configure_outcome(), (0, None));
    for (served, (config, length, verdict)) in (1..).zip(&cases) {
        assert_eq!(
            host.configure(&mut target, config, *length).verdict,
            *verdict
        );
        assert!(target.controller().is_none());
        let (count, Some(Err(error))) = target.configure_outcome() else {
            panic!("expected a refusal, got {:?}", target.configure_outcome());
        };
        assert_eq!(count, served);
        assert_eq!(Verdict::refused(error), *verdict);
    }
    assert_eq!(
        host.configure(&mut target, &Config::default(), 5_000.0)
            .verdict,
        Verdict::Accepted
    );
    assert_eq!(target.configure_outcome(), (6, Some(Ok(()))));
    for k in 0..3 {
        let frame = host.frame(k, inputs(k, None, (k == 1).then_some(Telecommand::Hold)));
        host.exchange(&mut target, &frame, k);
    }
    // A fresh controller would be idle: hold shows the running one was kept.
    let mode = target.controller().unwrap().mode();
    assert_eq!(mode, Mode::Hold);
    let (config, length, verdict) = &cases[0];
    assert_eq!(
        host.configure(&mut target, config, *length).verdict,
        *verdict
    );
    assert_eq!(target.controller().unwrap().mode(), mode);
}

/// A flush is answered with the last decision again (tick, command, mode) and the records
/// still waiting, none here: the controller logs at most one record a step and each answer
/// carries up to five, so the lockstep answers leave the ring empty.
#[test]
fn flush_repeats_last_decision_with_waiting_records() {
    let mut host = Host::new();
    let mut target = host.configured();
    let engage = Telecommand::Engage(Maneuver::SpinUp {
        target_rate_rad_s: 0.5,
    });
    let mut last = None;
    for k in 0..5 {
        let frame = host.frame(k, inputs(k, None, (k == 2).then_some(engage)));
        last = host.exchange(&mut target, &frame, k).pop();
    }
    let last = last.unwrap();
    assert_eq!(target.decision(), (last.tick, last.winch, last.mode));
    let flush = host.encode(&Message::Flush);
    let answers = host.exchange(&mut target, &flush, 5);
    assert_eq!(answers.len(), 1);
    let answer = &answers[0];
    assert_eq!(
        (answer.tick, answer.winch, answer.mode),
        (last.tick, last.winch, last.mode)
    );
    assert!(answer.log.is_empty());
    assert_eq!(answer.health.rx.accepted, last.health.rx.accepted + 1);
}

/// A keeper that counts what the link asks of it: a save fails while a cut is armed.
#[derive(Default)]
struct Counting {
    forgotten: u32,
    saved: u32,
    cut: Option<u32>,
}

impl Keeper for Counting {
    fn forget(&mut self) {
        self.forgotten += 1;
    }

    fn save(&mut self, _: &Controller, _: Tick) -> bool {
        self.saved += 1;
        self.cut.take().is_none()
    }

    fn restore(
        &mut self,
        config: &tether_controller::ValidConfig,
        now: Tick,
        length_m: f32,
        slot: &mut Option<Controller>,
    ) -> Restored {
        Forgetful.restore(config, now, length_m, slot)
    }

    fn cut_power_after(&mut self, bytes: u32) {
        self.cut = Some(bytes);
    }
}

/// Serves `bytes` with `keeper`; returns every decoded answer.
fn serve_kept(
    host: &mut Host,
    target: &mut TargetLink,
    keeper: &mut Counting,
    bytes: &[u8],
) -> Vec<Message> {
    let mut answers = Vec::new();
    for &byte in bytes {
        if let Some(encoded) = target.serve_kept(byte, 0, keeper) {
            for &answer_byte in encoded.unwrap() {
                if let Some(Ok(Received { message, .. })) = host.rx.push(answer_byte) {
                    answers.push(message);
                }
            }
        }
    }
    answers
}

/// A configuration erases what was kept; each step is saved, and its records are sent
/// only when the save completed. A reset message is not answered; it arms the cut of the
/// next step's save, whose answer carries the command but no record, and the link then
/// asks for the reset. After it, a restore message rebuilds the controller from the
/// keeper (nothing kept here: damaged, a new controller in hold that logs why) and is
/// answered with the outcome; a restore with a length that is not positive is refused
/// naming `length_m`. Catches records sent before their save and a reset that does not
/// wait for the step it cuts.
#[test]
fn reset_cuts_the_next_save_and_restore_rebuilds_from_the_keeper() {
    let mut host = Host::new();
    let mut target = TargetLink::new(TIMEOUT_TICKS);
    let mut keeper = Counting::default();
    let frame = host.configure_frame(&Config::default(), 5_000.0);
    serve_kept(&mut host, &mut target, &mut keeper, &frame);
    assert_eq!(keeper.forgotten, 1);
    let frame = host.frame(0, inputs(0, None, None));
    serve_kept(&mut host, &mut target, &mut keeper, &frame);
    let reset = host.encode(&Message::Reset(ResetMessage { save_bytes: 17 }));
    assert!(serve_kept(&mut host, &mut target, &mut keeper, &reset).is_empty());
    assert!(!target.reset_due());
    let engage = Some(Telecommand::Engage(Maneuver::RaiseApsides));
    let frame = host.frame(1, inputs(1, None, engage));
    let answers = serve_kept(&mut host, &mut target, &mut keeper, &frame);
    let [Message::Command(answer)] = answers.as_slice() else {
        panic!("one command answer expected: {answers:?}")
    };
    assert_eq!(answer.tick, Tick::new(1));
    assert!(answer.log.is_empty(), "records of a cut save were sent");
    assert_eq!((keeper.saved, keeper.cut), (2, None));
    assert!(target.reset_due());

    let mut target = TargetLink::new(TIMEOUT_TICKS);
    host.rx = Receiver::new(Direction::ToHost);
    let refused = host.encode(&Message::Restore(RestoreMessage {
        tick: Tick::new(5),
        config: Config::default(),
        length_m: 0.0,
    }));
    let answers = serve_kept(&mut host, &mut target, &mut keeper, &refused);
    assert!(
        matches!(answers.as_slice(), [Message::Configured(ConfiguredMessage {
            verdict: Verdict::Refused { field, problem: Problem::OutOfRange }, ..
        })] if field == "length_m"),
        "{answers:?}"
    );
    assert!(target.controller().is_none());
    let restore = host.encode(&Message::Restore(RestoreMessage {
        tick: Tick::new(5),
        config: Config::default(),
        length_m: 5_000.0,
    }));
    let answers = serve_kept(&mut host, &mut target, &mut keeper, &restore);
    assert!(
        matches!(
            answers.as_slice(),
            [Message::Restored(RestoredMessage {
                restored: Restored::Damaged(_)
            })]
        ),
        "{answers:?}"
    );
    assert!(
        matches!(target.restore_outcome(), (1, Some(Restored::Damaged(_)))),
        "{:?}",
        target.restore_outcome()
    );
    assert_eq!(keeper.forgotten, 1, "a restore erased the keeper");
    let frame = host.frame(5, inputs(5, None, None));
    let answers = serve_kept(&mut host, &mut target, &mut keeper, &frame);
    let [Message::Command(answer)] = answers.as_slice() else {
        panic!("one command answer expected: {answers:?}")
    };
    assert_eq!(answer.mode, Mode::Hold);
    let logged: Vec<_> = records(&answer.log).map(Result::unwrap).collect();
    assert_eq!(
        logged.first().map(|r| r.reason),
        Some(tether_controller::log::Reason::Stop(
            tether_controller::StopReason::DamagedSnapshot
        ))
    );
}
