//! Link check on the target: the emulated Cortex-M4F encodes and decodes link frames
//! with the shim's code, and rejects each kind of bad input exactly as the host tests
//! expect. Prints one line per check on the UART0 console and exits with the number of
//! failed checks (0 = pass). Expected output: `link_check.out` beside this file.
#![no_std]
#![no_main]

use core::fmt::Write;
use cortex_m_rt::entry;
use panic_semihosting as _;
use tether_controller::Maneuver;
use tether_controller::Tick;
use tether_controller::{Elements, Inputs, OrbitUpdate, Reading, Telecommand, TetherReading};
use tether_hil::link::{
    Direction, ENCODED_LEN_MAX, LinkMonitor, LinkState, Message, ReceiveError, Received, Receiver,
    SensorMessage, Transmitter, encode_frame,
};
use tether_hil_firmware::{exit::exit, uart::Uart};

/// The host's encoding of `sensor(7)` with sequence 0 (the golden vector `SENSOR_SEQ_0` of
/// the shim's receiver tests): the target must decode it and encode the same bytes.
static HOST_SENSOR_FRAME: [u8; 79] = [
    0x00, 0x03, 0x03, 0x01, 0x01, 0x01, 0x01, 0x07, 0x07, 0x01, 0x19, 0x04, 0x9E, 0x3F, 0x02, 0x01,
    0x04, 0x50, 0x9A, 0x44, 0x01, 0x05, 0x80, 0xBE, 0x01, 0x01, 0x01, 0x03, 0x48, 0x41, 0x02, 0x01,
    0x01, 0x01, 0x01, 0x01, 0x0D, 0xF0, 0xB3, 0x5A, 0x41, 0x7B, 0x14, 0xAE, 0x47, 0xE1, 0x7A, 0x84,
    0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x03, 0xE0, 0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x01, 0x06,
    0x40, 0xE8, 0x07, 0x01, 0x02, 0x09, 0x9A, 0x99, 0x99, 0x3E, 0x88, 0x62, 0xB5, 0x60, 0x00,
];

/// The sensor message of the host tests' fixture at `tick`.
fn sensor(tick: u64) -> Message {
    Message::Sensor(SensorMessage {
        tick: Tick::new(tick),
        inputs: Inputs {
            alpha_rad: Some(Reading {
                value: 1.234_5,
                age_ticks: 0,
            }),
            tether: Some(Reading {
                value: TetherReading {
                    length_m: 1_234.5,
                    rate_m_s: -0.25,
                },
                age_ticks: 1,
            }),
            tension_n: Some(Reading {
                value: 12.5,
                age_ticks: 0,
            }),
            orbit: Some(OrbitUpdate::Elements(Elements {
                semi_major_axis_m: 7_000_000.0,
                eccentricity: 0.01,
                argument_of_perigee_rad: 0.5,
                mean_anomaly_rad: 2.0,
                epoch: Tick::new(1_000),
            })),
            telecommand: Some(Telecommand::Engage(Maneuver::SpinUp {
                target_rate_rad_s: 0.3,
            })),
        },
    })
}

/// Console and failure count.
struct Report {
    uart: Uart,
    failures: u32,
}

impl Report {
    fn check(&mut self, name: &str, pass: bool) {
        let verdict = if pass { "ok" } else { "FAILED" };
        // The UART's `write_str` cannot fail.
        let _ = writeln!(self.uart, "{name}: {verdict}");
        if !pass {
            self.failures += 1;
        }
    }
}

/// Feeds `bytes` and returns the last verdict and how many there were.
fn feed(rx: &mut Receiver, bytes: &[u8]) -> (Option<Result<Received, ReceiveError>>, usize) {
    let mut last = None;
    let mut count = 0;
    for &byte in bytes {
        if let Some(verdict) = rx.push(byte) {
            last = Some(verdict);
            count += 1;
        }
    }
    (last, count)
}

fn accepted(verdict: &Option<Result<Received, ReceiveError>>, sequence: u32, tick: u64) -> bool {
    *verdict
        == Some(Ok(Received {
            sequence,
            message: sensor(tick),
        }))
}

#[entry]
fn main() -> ! {
    let Some(uart) = Uart::take() else { exit(100) };
    let mut report = Report { uart, failures: 0 };
    let _ = writeln!(report.uart, "link_check: tether-hil link on the Cortex-M4F");

    let mut out = [0_u8; ENCODED_LEN_MAX];
    let encoded = encode_frame(&sensor(7), 0, &mut out);
    let same = matches!(encoded, Ok(len) if out.get(..len) == Some(&HOST_SENSOR_FRAME[..]));
    report.check("target encoding equals host encoding", same);

    let mut rx = Receiver::new(Direction::ToTarget);
    let (verdict, _) = feed(&mut rx, &HOST_SENSOR_FRAME);
    report.check("host frame decodes bit for bit", accepted(&verdict, 0, 7));

    let mut tx = Transmitter::new();
    tx.encode(&sensor(0), &mut out).ok();
    let mut frame = [0_u8; ENCODED_LEN_MAX];
    let len = tx.encode(&sensor(1), &mut frame).unwrap_or(0);
    let frame = frame.get(..len).unwrap_or(&[]);

    let cut = frame.get(..len / 2).unwrap_or(&[]);
    let (verdict, _) = feed(&mut rx, cut);
    report.check("cut frame pending, nothing yielded", verdict.is_none());
    let (verdict, count) = feed(&mut rx, frame);
    let recovered = count == 2 && accepted(&verdict, 1, 1) && rx.counters().framing == 1;
    report.check("cut frame rejected, next frame accepted", recovered);

    let (verdict, _) = feed(&mut rx, frame);
    let replayed = verdict
        == Some(Err(ReceiveError::Replayed {
            sequence: 1,
            last: 1,
        }));
    report.check("replayed frame rejected", replayed);

    let mut flipped = [0_u8; ENCODED_LEN_MAX];
    let len = tx.encode(&sensor(2), &mut flipped).unwrap_or(0);
    if let Some(byte) = flipped.get_mut(len / 2) {
        *byte ^= 0x04;
    }
    let (verdict, _) = feed(&mut rx, flipped.get(..len).unwrap_or(&[]));
    report.check("flipped bit rejected", verdict.is_some_and(|v| v.is_err()));

    let (_, count) = feed(
        &mut rx,
        &[0x5A, 0x00, 0xC3, 0x17, 0x00, 0xFF, 0xFF, 0x00, 0x01],
    );
    report.check(
        "garbage burst rejected",
        count == 3 && rx.counters().accepted == 2,
    );

    let len = tx.encode(&sensor(3), &mut out).unwrap_or(0);
    let (verdict, _) = feed(&mut rx, out.get(..len).unwrap_or(&[]));
    report.check(
        "next good frame accepted, one lost",
        accepted(&verdict, 3, 3) && rx.counters().lost == 1,
    );

    let mut monitor = LinkMonitor::new(3);
    monitor.frame_received(10);
    let fresh = monitor.update(13) == LinkState::Fresh;
    let stale = monitor.update(14) == LinkState::Stale;
    let deploy = tether_controller::WinchCommand::Deploy { rate_m_s: 1.0 };
    let holds = monitor.guard(deploy) == tether_controller::WinchCommand::Hold;
    report.check("silent link goes stale and holds", fresh && stale && holds);

    let c = *rx.counters();
    let _ = writeln!(
        report.uart,
        "counters: accepted {} framing {} crc {} truncated {} replayed {} lost {}",
        c.accepted, c.framing, c.crc, c.truncated, c.replayed, c.lost
    );
    let failures = report.failures;
    let _ = writeln!(report.uart, "link_check: {} failed", failures);
    exit(failures)
}
