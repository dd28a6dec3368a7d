//! Scripted sensor readings for runs of the controller on a target without a plant: the
//! processor-in-the-loop twin (`examples/pil_twin.rs`, host and QEMU firmware side by
//! side) and the instruction-count probe (the firmware's `step_cost`).
//!
//! Summary: a script says, tick by tick, what the world is (α, the tether's length and
//! rate, an override of the tension, the orbit knowledge and telecommand due);
//! [`inputs`](crate::script::inputs) turns it into the controller's `Inputs` with the
//! imperfections a real sensor suite has, the same on every run and on every processor:
//! α with noise of 0.002 rad and one dropout in 13 ticks, the encoder with 1 cm and
//! 1 mm/s of noise, readings 0–2 ticks old, a tension of 100–110 N unless overridden.
//! The noise is SplitMix64 of the tick and a stream number, so two sides that script the
//! same ticks see the same bits.

use core::f32::consts::TAU;
use tether_controller::{Inputs, OrbitUpdate, Reading, Telecommand, TetherReading};

/// A deterministic pseudo-random number in [0, 1) for tick `k` and stream `salt`
/// (SplitMix64's mix of the two), 24 bits of it.
pub fn noise(k: u64, salt: u64) -> f32 {
    let mut z = k.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ salt.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 40) as f32 / (1_u64 << 24) as f32
}

/// The world of one scripted tick, before the sensors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct World {
    /// True tether angle α, rad (noise is added and the sum wrapped to [0, 2π)).
    pub alpha_rad: f32,
    /// True tether length, m.
    pub length_m: f32,
    /// True reel rate, m/s.
    pub rate_m_s: f32,
    /// A tension reading that replaces the nominal one (an over-limit value, a NaN), N.
    pub tension_override_n: Option<f32>,
    /// Orbit knowledge arriving this tick.
    pub orbit: Option<OrbitUpdate>,
    /// Telecommand arriving this tick.
    pub telecommand: Option<Telecommand>,
}

/// The controller's inputs of scripted tick `k` in `world`.
pub fn inputs(k: u64, world: World) -> Inputs {
    // Readings 0, 1 or 2 ticks old.
    let age_ticks = (k % 3) as u32;
    let tension = world
        .tension_override_n
        .unwrap_or(100.0 + 10.0 * noise(k, 2));
    Inputs {
        alpha_rad: (k % 13 != 7).then_some(Reading {
            value: (world.alpha_rad + 0.002 * noise(k, 1)) % TAU,
            age_ticks,
        }),
        tether: Some(Reading {
            value: TetherReading {
                length_m: world.length_m + 0.01 * (noise(k, 3) - 0.5),
                rate_m_s: world.rate_m_s + 0.001 * (noise(k, 4) - 0.5),
            },
            age_ticks,
        }),
        tension_n: Some(Reading {
            value: tension,
            age_ticks,
        }),
        orbit: world.orbit,
        telecommand: world.telecommand,
    }
}
