//! Shared test fixtures of the link: one typical message of each kind.

use super::message::{
    CommandMessage, Health, LinkState, Message, ModeCode, OrbitElements, OrbitReport, RxCounters,
    SensorMessage, Telecommand, WinchReading,
};
use tether_controller::WinchCommand;

/// A typical sensor body: every measurement valid, elements uplinked, a mode selected.
pub fn sensor_body(tick: u64) -> SensorMessage {
    SensorMessage {
        tick,
        alpha_rad: Some(1.234_5),
        winch: Some(WinchReading {
            encoder_count: 123_456,
            length_m: 1_234.5,
            rate_m_s: -0.25,
        }),
        tension_n: Some(12.5),
        orbit: Some(OrbitReport::Elements(OrbitElements {
            epoch_tick: 1_000,
            semi_major_axis_m: 7_000_000.0,
            eccentricity: 0.01,
            periapsis_argument_rad: 0.5,
            mean_anomaly_rad: 2.0,
        })),
        telecommand: Some(Telecommand::SelectMode(ModeCode(3))),
    }
}

/// [`sensor_body`] as a message.
pub fn sensor(tick: u64) -> Message {
    Message::Sensor(sensor_body(tick))
}

/// A typical command body: deploying, link fresh, 48 bytes of log.
pub fn command_body(tick: u64) -> CommandMessage {
    let mut log = heapless::Vec::new();
    for byte in 0..48_u8 {
        log.push(byte).unwrap();
    }
    CommandMessage {
        tick,
        winch: WinchCommand::Deploy { rate_m_s: 0.75 },
        mode: ModeCode(3),
        health: Health {
            rx: RxCounters {
                accepted: 1_000,
                crc: 2,
                ..RxCounters::default()
            },
            link: LinkState::Fresh,
            stale_episodes: 0,
        },
        log,
    }
}

/// [`command_body`] as a message.
pub fn command(tick: u64) -> Message {
    Message::Command(command_body(tick))
}
