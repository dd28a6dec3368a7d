//! Plant benchmarks: full-model wall time per simulated orbit at rtol 1e-10 (l = 20 km
//! and 180 km, spin 0.051 rad/s, over 1, 10 and 100 orbits) and one simulated year of
//! mean-element propagation. Figures are recorded in BENCHMARKS.md ("Plant").
//!
//! Run: `cargo bench -p tether-sim --bench plant`. Sample sizes are small so the whole
//! run takes about a minute.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use tether_sim::averaged::mean_elements::{
    Apsides, ApsidesSchedule, MeanElementPropagator, MeanElements,
};
use tether_sim::{ConstantLength, Plant, State, ValidParams};

/// The benchmark case: perigee 6,778 km, e = 0.02, α = 0, spin 0.051 rad/s.
fn start() -> State {
    State::at_perigee(ValidParams::earth().mu_m3_s2(), 6.778e6, 0.02, 0.0, 0.051)
}

/// Kepler period of the benchmark orbit, s.
fn period_s() -> f64 {
    let a = 6.778e6 / 0.98;
    core::f64::consts::TAU * (a * a * a / ValidParams::earth().mu_m3_s2()).sqrt()
}

fn full_model(c: &mut Criterion) {
    let mut group = c.benchmark_group("full_model_rtol_1e-10");
    for length_m in [20e3, 180e3] {
        for orbits in [1.0, 10.0, 100.0] {
            let id = BenchmarkId::new(
                format!("l_{}km", length_m / 1e3),
                format!("{orbits}_orbits"),
            );
            group.bench_function(id, |b| {
                b.iter(|| {
                    let mut p = Plant::new(
                        ValidParams::earth(),
                        ConstantLength { length_m },
                        start(),
                        0.0,
                        1e-10,
                    )
                    .expect("valid case");
                    p.advance_to(orbits * period_s()).expect("no event");
                    black_box(p.state())
                });
            });
        }
    }
    group.finish();
}

fn mean_elements_year(c: &mut Criterion) {
    let schedule = ApsidesSchedule {
        length_min_m: 20e3,
        length_max_m: 30e3,
        direction: Apsides::Raise,
    };
    let start = MeanElements {
        semi_major_axis_m: 6.778e6 / 0.98,
        eccentricity: 0.02,
        arg_perigee_rad: 0.0,
    };
    c.bench_function("mean_elements_one_year_6h_steps", |b| {
        b.iter(|| {
            let prop = MeanElementPropagator::new(ValidParams::earth(), &schedule, 21_600.0);
            black_box(prop.propagate(start, 365.25 * 86_400.0, |_, _| {}))
        });
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    targets = full_model, mean_elements_year
}
criterion_main!(benches);
