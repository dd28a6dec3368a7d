//! Receiver throughput on the host: bytes per second through `Receiver::push` for a stream
//! of typical sensor frames (what the target receives) and command frames (what the host
//! receives), and the cost of encoding one frame.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use tether_controller::Tick;
use tether_controller::WinchCommand;
use tether_controller::{Elements, Inputs, OrbitUpdate, Reading, TetherReading};
use tether_controller::{Maneuver, Mode};
use tether_hil::link::{
    CommandMessage, Direction, ENCODED_LEN_MAX, Health, LinkState, Message, Receiver, RxCounters,
    SensorMessage, Transmitter,
};

/// Frames per benchmark iteration.
const FRAMES: usize = 100;

/// A typical sensor message: every reading valid, elements uplinked (as in the tests).
fn sensor(tick: u64) -> Message {
    let reading = |value| Reading {
        value,
        age_ticks: 0,
    };
    Message::Sensor(SensorMessage {
        tick: Tick::new(tick),
        inputs: Inputs {
            alpha_rad: Some(reading(1.234_5)),
            tether: Some(Reading {
                value: TetherReading {
                    length_m: 1_234.5,
                    rate_m_s: -0.25,
                },
                age_ticks: 1,
            }),
            tension_n: Some(reading(12.5)),
            orbit: Some(OrbitUpdate::Elements(Elements {
                semi_major_axis_m: 7_000_000.0,
                eccentricity: 0.01,
                argument_of_perigee_rad: 0.5,
                mean_anomaly_rad: 2.0,
                epoch: Tick::new(1_000),
            })),
            telecommand: None,
        },
    })
}

/// A typical command message: deploying, 48 bytes of log.
fn command(tick: u64) -> Message {
    let mut log = heapless::Vec::new();
    log.resize(48, 0xA5).expect("48 bytes fit the log");
    Message::Command(CommandMessage {
        tick: Tick::new(tick),
        winch: WinchCommand::Deploy { rate_m_s: 0.75 },
        mode: Mode::Maneuver(Maneuver::RaiseApsides),
        expected_efficiency: Some(0.93),
        health: Health {
            rx: RxCounters {
                accepted: 1_000,
                ..RxCounters::default()
            },
            link: LinkState::Fresh,
            stale_episodes: 0,
        },
        log,
    })
}

fn stream(make: fn(u64) -> Message) -> Vec<u8> {
    let mut transmitter = Transmitter::new();
    let mut out = [0_u8; ENCODED_LEN_MAX];
    let mut bytes = Vec::new();
    for tick in 0..FRAMES as u64 {
        let len = transmitter.encode(&make(tick), &mut out).expect("fits");
        bytes.extend_from_slice(&out[..len]);
    }
    bytes
}

fn receive(c: &mut Criterion) {
    let mut group = c.benchmark_group("receiver");
    for (name, direction, make) in [
        (
            "sensor_frames",
            Direction::ToTarget,
            sensor as fn(u64) -> Message,
        ),
        (
            "command_frames",
            Direction::ToHost,
            command as fn(u64) -> Message,
        ),
    ] {
        let bytes = stream(make);
        group.throughput(Throughput::Bytes(bytes.len() as u64));
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut receiver = Receiver::new(direction);
                for &byte in black_box(&bytes) {
                    if let Some(verdict) = receiver.push(byte) {
                        black_box(verdict.is_ok());
                    }
                }
                assert_eq!(receiver.counters().accepted as usize, FRAMES);
            });
        });
    }
    group.finish();
}

fn encode(c: &mut Criterion) {
    let message = command(7);
    let mut transmitter = Transmitter::new();
    let mut out = [0_u8; ENCODED_LEN_MAX];
    c.bench_function("transmitter/command_frame", |b| {
        b.iter(|| {
            transmitter
                .encode(black_box(&message), &mut out)
                .expect("fits")
        });
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = receive, encode
}
criterion_main!(benches);
