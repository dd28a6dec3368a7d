//! Shared test fixtures of the link: one typical message of each kind.

use super::health::{Health, LinkState, RxCounters};
use super::message::{CommandMessage, Message, SensorMessage};
use tether_controller::Tick;
use tether_controller::WinchCommand;
use tether_controller::{Elements, Inputs, OrbitUpdate, Reading, Telecommand, TetherReading};
use tether_controller::{Maneuver, Mode};

/// Typical inputs: every measurement valid, elements uplinked, a maneuver engaged.
pub fn inputs() -> Inputs {
    Inputs {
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
    }
}

/// A typical sensor body at `tick`.
pub fn sensor_body(tick: u64) -> SensorMessage {
    SensorMessage {
        tick: Tick::new(tick),
        inputs: inputs(),
    }
}

/// [`sensor_body`] as a message.
pub fn sensor(tick: u64) -> Message {
    Message::Sensor(sensor_body(tick))
}

/// A typical command body: deploying in a maneuver, link fresh, 48 bytes of log.
pub fn command_body(tick: u64) -> CommandMessage {
    let mut log = heapless::Vec::new();
    for byte in 0..48_u8 {
        log.push(byte).unwrap();
    }
    CommandMessage {
        tick: Tick::new(tick),
        winch: WinchCommand::Deploy { rate_m_s: 0.75 },
        mode: Mode::Maneuver(Maneuver::RaiseApsides),
        expected_efficiency: Some(0.93),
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
