//! Host time per `Controller::step` in the three kinds of tick: idle, an orbit law
//! flying (Table 3, the common case), and a tick that logs (telecommand).
//!
//! Run: `cargo bench -p tether-controller --bench step`. Host numbers are not a proxy
//! for the Cortex-M4F (libm's f32 functions compute in f64, soft-float there); they
//! track regressions of the algorithm.

// criterion_group! generates an undocumented `pub fn benches`.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use tether_controller::{
    Config, Controller, Elements, Inputs, Maneuver, OrbitUpdate, Reading, Telecommand,
    TetherReading, Tick,
};

fn inputs(k: u64, tc: Option<Telecommand>) -> Inputs {
    Inputs {
        alpha_rad: Some(Reading {
            value: (k as f32 * 0.05) % std::f32::consts::TAU,
            age_ticks: 0,
        }),
        tether: Some(Reading {
            value: TetherReading {
                length_m: 7_000.0,
                rate_m_s: 0.0,
            },
            age_ticks: 0,
        }),
        tension_n: Some(Reading {
            value: 100.0,
            age_ticks: 0,
        }),
        orbit: None,
        telecommand: tc,
    }
}

fn ready() -> (Controller, u64) {
    // Millions of iterations: keep the uplinked orbit fresh for all of them.
    let cfg = Config {
        orbit_timeout_ticks: u32::MAX,
        ..Config::default()
    };
    let cfg = cfg.validate().expect("defaults are valid");
    let mut ctl = Controller::new(cfg, 7_000.0);
    let el = Elements {
        semi_major_axis_m: 7.0e6,
        eccentricity: 0.01,
        argument_of_perigee_rad: 0.0,
        mean_anomaly_rad: 0.0,
        epoch: Tick::new(0),
    };
    let first = Inputs {
        orbit: Some(OrbitUpdate::Elements(el)),
        ..inputs(0, None)
    };
    ctl.step(Tick::new(0), &first);
    for k in 1..20 {
        ctl.step(Tick::new(k), &inputs(k, None));
    }
    (ctl, 20)
}

fn bench_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    group.sample_size(20);
    let (mut ctl, mut k) = ready();
    group.bench_function("idle", |b| {
        b.iter(|| {
            k += 1;
            black_box(ctl.step(Tick::new(k), black_box(&inputs(k, None))))
        })
    });
    let (mut ctl, mut k) = ready();
    ctl.step(
        Tick::new(k),
        &inputs(k, Some(Telecommand::Engage(Maneuver::RaiseApsides))),
    );
    group.bench_function("raise_apsides", |b| {
        b.iter(|| {
            k += 1;
            black_box(ctl.step(Tick::new(k), black_box(&inputs(k, None))))
        })
    });
    assert_eq!(
        ctl.mode(),
        tether_controller::Mode::Maneuver(Maneuver::RaiseApsides)
    );
    let (mut ctl, mut k) = ready();
    group.bench_function("telecommand_logged", |b| {
        b.iter(|| {
            k += 1;
            let tc = if k % 2 == 0 {
                Telecommand::Engage(Maneuver::AdvancePerigee)
            } else {
                Telecommand::Hold
            };
            black_box(ctl.step(Tick::new(k), black_box(&inputs(k, Some(tc)))))
        })
    });
    group.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
