//! The host's end against the target's end over an in-memory line (no QEMU): answers are
//! the controller's, damaged frames get none, and a stray answer is caught.

use super::loopback::Loopback;
use super::*;
use tether_controller::{Config, Controller, Maneuver, WinchCommand};
use tether_controller::{Reading, Telecommand, TetherReading};

/// A host link to a loopback target configured with the defaults and 5 km of tether.
fn configured_link() -> HostLink<Loopback> {
    let mut link = HostLink::new(Loopback::new(20));
    assert_eq!(link.configure(&Config::default(), 5_000.0).unwrap(), 0);
    link
}

fn controller() -> Controller {
    Controller::new(Config::default().validate().unwrap(), 5_000.0)
}

fn inputs(k: u64) -> Inputs {
    Inputs {
        alpha_rad: Some(Reading {
            value: (k as f32 * 0.3) % std::f32::consts::TAU,
            age_ticks: 0,
        }),
        tether: Some(Reading {
            value: TetherReading {
                length_m: 5_000.0,
                rate_m_s: 0.0,
            },
            age_ticks: 0,
        }),
        tension_n: Some(Reading {
            value: if k >= 10 { 5_000.0 } else { 100.0 },
            age_ticks: 0,
        }),
        orbit: None,
        telecommand: (k == 2).then_some(Telecommand::Engage(Maneuver::SpinUp {
            target_rate_rad_s: 0.5,
        })),
    }
}

/// 20 exchanges: each answer carries the tick sent and the command and mode of a twin
/// controller stepped directly (over-tension from tick 10 makes the commands move).
#[test]
fn exchanges_return_the_controllers_answers() {
    let mut link = configured_link();
    let mut twin = controller();
    for k in 0..20 {
        let answer = link.exchange(Tick::new(k), &inputs(k)).unwrap();
        let expected = twin.step(Tick::new(k), &inputs(k));
        assert_eq!(answer.tick, Tick::new(k));
        assert_eq!(
            (answer.winch, answer.mode),
            (expected.command, expected.mode)
        );
    }
    assert_eq!(
        link.counters().accepted,
        21,
        "the configured answer and 20 commands"
    );
}

/// A damaged frame sent raw gets no answer and is counted by the target; the next
/// exchange is answered normally.
#[test]
fn damaged_raw_frame_gets_no_answer() {
    let mut link = configured_link();
    link.exchange(Tick::new(0), &inputs(0)).unwrap();
    let mut damaged = link.encode_next(Tick::new(1), &inputs(1)).unwrap();
    damaged[10] ^= 0x01;
    link.send_raw(&damaged).unwrap();
    let answer = link.exchange(Tick::new(1), &inputs(1)).unwrap();
    let rx = answer.health.rx;
    assert_eq!(rx.crc + rx.framing, 1, "{rx:?}");
    assert_eq!(rx.lost, 1, "the damaged frame's sequence number");
    assert_eq!(answer.tick, Tick::new(1));
}

/// A raw frame the target accepts is answered, and that stray answer is caught by the
/// next exchange as an answer for the wrong tick.
#[test]
fn stray_answer_is_wrong_tick() {
    let mut link = configured_link();
    let valid = link.encode_next(Tick::new(5), &inputs(5)).unwrap();
    link.send_raw(&valid).unwrap();
    match link.exchange(Tick::new(6), &inputs(6)) {
        Err(HostError::WrongTick { sent, answered }) => {
            assert_eq!((sent, answered), (Tick::new(6), Tick::new(5)));
        }
        other => panic!("expected WrongTick, got {other:?}"),
    }
}

/// A target that never answers ends the exchange with an end-of-stream error.
#[test]
fn silent_target_is_an_io_error() {
    struct Silent;
    impl Read for Silent {
        fn read(&mut self, _: &mut [u8]) -> io::Result<usize> {
            Ok(0)
        }
    }
    impl Write for Silent {
        fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
            Ok(bytes.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }
    let mut link = HostLink::new(Silent);
    let error = link.exchange(Tick::new(0), &inputs(0)).unwrap_err();
    assert!(matches!(error, HostError::Io(ref e) if e.kind() == io::ErrorKind::UnexpectedEof));
}

/// A read that times out (`WouldBlock` from a socket's read timeout on Unix, `TimedOut`
/// on Windows) is reported as a target that did not answer, not as "Resource
/// temporarily unavailable (os error 11)", which a loaded machine's slow QEMU gave.
#[test]
fn read_timeout_is_a_silent_target() {
    struct Slow(io::ErrorKind);
    impl Read for Slow {
        fn read(&mut self, _: &mut [u8]) -> io::Result<usize> {
            Err(self.0.into())
        }
    }
    impl Write for Slow {
        fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
            Ok(bytes.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }
    for kind in [io::ErrorKind::WouldBlock, io::ErrorKind::TimedOut] {
        let mut link = HostLink::new(Slow(kind));
        let error = link.exchange(Tick::new(0), &inputs(0)).unwrap_err();
        assert!(matches!(error, HostError::Silent), "{kind:?}: {error:?}");
        assert!(error.to_string().starts_with("no answer from the target"));
    }
}

/// A configuration the target's `Config::validate` refuses comes back as the named field
/// and problem; the target stays unconfigured and answers sensor messages with `Hold`
/// (counted, and reported by the next accepted configuration).
#[test]
fn refused_configuration_is_an_error_naming_the_field() {
    let mut link = HostLink::new(Loopback::new(20));
    let bad = Config {
        tension_max_n: -1.0,
        ..Config::default()
    };
    match link.configure(&bad, 5_000.0) {
        Err(HostError::Refused { field, problem }) => {
            assert_eq!(field, "tension_max_n");
            assert_eq!(problem, Problem::OutOfRange);
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    let answer = link.exchange(Tick::new(0), &inputs(0)).unwrap();
    assert_eq!(answer.winch, WinchCommand::Hold);
    assert_eq!(link.configure(&Config::default(), 5_000.0).unwrap(), 1);
}

/// After lockstep exchanges the target's ring is empty (each answer carries its tick's
/// record), so draining takes one flush and returns nothing; the flush answers repeat the
/// last tick.
#[test]
fn drain_after_lockstep_returns_nothing_in_one_flush() {
    let mut link = configured_link();
    let mut last = None;
    for k in 0..12 {
        last = Some(link.exchange(Tick::new(k), &inputs(k)).unwrap());
    }
    let accepted = link.counters().accepted;
    assert_eq!(link.drain(3).unwrap(), Vec::new());
    assert_eq!(link.counters().accepted, accepted + 1, "one flush answered");
    let again = link.flush().unwrap();
    let last = last.unwrap();
    assert_eq!(
        (again.tick, again.winch, again.mode),
        (last.tick, last.winch, last.mode)
    );
}
