//! Orbit updates: elements and position/velocity fixes converted a stage a tick, the
//! orbit in use kept until the verdict, bad ones rejected and logged, a newer update
//! replacing one still being converted.

use super::*;
use crate::kepler::{ELEMENTS_STAGES, FIX_STAGES};

/// The orbit updates' verdict records of `records`, with their ticks.
fn verdicts(records: &[Record]) -> Vec<(u64, Verdict)> {
    records
        .iter()
        .filter_map(|r| match r.reason {
            Reason::OrbitUpdate(v) => Some((r.tick.count(), v)),
            _ => None,
        })
        .collect()
}

/// Steps `w` and a copy of it that gets no orbit update over `ticks` ticks, `first`
/// (this tick's update) given to `w` only; the pairs of orbit states.
fn against_twin(
    w: &mut World,
    first: OrbitUpdate,
    ticks: usize,
) -> Vec<(Option<OrbitState>, Option<OrbitState>)> {
    let mut twin = World {
        ctl: w.ctl.clone(),
        ..*w
    };
    let mut pairs = vec![(
        w.step_with(Some(first), None).orbit,
        twin.step_with(None, None).orbit,
    )];
    for _ in 1..ticks {
        pairs.push((
            w.step_with(None, None).orbit,
            twin.step_with(None, None).orbit,
        ));
    }
    pairs
}

/// A position/velocity fix on the same orbit as the uplinked elements is accepted and
/// gives the same true anomaly (to 1e-5 rad: f64 conversion, f32 storage), from its
/// verdict tick on: `FIX_STAGES` ticks after it arrives (the conversion takes a stage a
/// tick), compared with a copy of the controller still on the elements.
#[test]
fn idle_fix_update_accepted_matches_elements() {
    let mut w = default_world();
    let (a, e) = (7.0e6f64, 0.01f64);
    let tick = w.tick;
    let now = w.ctl.clone().step(Tick::new(tick), &w.inputs(None, None));
    let f = f64::from(now.orbit.unwrap().true_anomaly_rad);
    let p = a * (1.0 - e * e);
    let r = p / (1.0 + e * f.cos());
    let h = (MU * p).sqrt();
    let (vr, vt) = (MU / h * e * f.sin(), h / r);
    let fix = StateFix {
        position_m: [r * f.cos(), r * f.sin()],
        velocity_m_s: [vr * f.cos() - vt * f.sin(), vr * f.sin() + vt * f.cos()],
        epoch: Tick::new(tick),
    };
    let pairs = against_twin(&mut w, OrbitUpdate::Fix(fix), FIX_STAGES as usize + 1);
    let (got, want) = pairs[FIX_STAGES as usize];
    let (got, want) = (got.unwrap(), want.unwrap());
    assert_ne!(got, want, "the fix's orbit in use at its verdict tick");
    assert!((got.true_anomaly_rad - want.true_anomaly_rad).abs() < 1e-5);
    assert!((got.semi_major_axis_m - 7.0e6).abs() < 1.0);
    assert_eq!(
        verdicts(&w.records()),
        [
            (ELEMENTS_STAGES.into(), Verdict::Accepted),
            (tick + u64::from(FIX_STAGES), Verdict::Accepted)
        ]
    );
}

/// Elements are converted over `ELEMENTS_STAGES` ticks: until the verdict tick every
/// output carries the orbit in use before (bit for bit the same as a copy of the
/// controller that got no update), from it on the new orbit; the `Accepted` record is
/// logged at that tick, not when the update arrived. Catches a half-converted orbit put
/// in use, or the verdict logged at the arrival.
#[test]
fn idle_elements_update_used_from_its_verdict_tick() {
    let mut w = default_world();
    w.records();
    let tick = w.tick;
    let update = OrbitUpdate::Elements(Elements {
        mean_anomaly_rad: 2.0,
        epoch: Tick::new(tick),
        ..elements(7.1e6, 0.05)
    });
    let stages = ELEMENTS_STAGES as usize;
    let pairs = against_twin(&mut w, update, stages + 2);
    for (k, (got, want)) in pairs.iter().enumerate() {
        if k < stages {
            assert_eq!(got, want, "tick {k} after the arrival: the old orbit");
        } else {
            let got = got.unwrap();
            assert_eq!(got.semi_major_axis_m, 7.1e6, "tick {k}: the new orbit");
            assert!((got.mean_anomaly_rad - 2.0).abs() < 0.01);
        }
    }
    assert_eq!(
        verdicts(&w.records()),
        [(tick + ELEMENTS_STAGES as u64, Verdict::Accepted)]
    );
}

/// A refused update leaves the orbit in use alone, whichever stage refuses it: e = 1.5
/// (the first stage, one tick after the arrival) and a hyperbolic fix (its energy, the
/// fifth stage). Every output is the twin's, bit for bit, and `BadOrbit` is logged at the
/// tick of the stage that refused.
#[test]
fn idle_bad_orbit_update_rejected_and_logged() {
    let mut w = default_world();
    let recs = w.records();
    assert_eq!(
        verdicts(&recs),
        [(ELEMENTS_STAGES.into(), Verdict::Accepted)]
    );
    let bad = Verdict::Rejected(Rejection::BadOrbit);
    let tick = w.tick;
    let pairs = against_twin(&mut w, OrbitUpdate::Elements(elements(7.0e6, 1.5)), 20);
    assert!(pairs.iter().all(|(got, want)| got == want));
    assert_eq!(verdicts(&w.records()), [(tick + 1, bad)]);
    let tick = w.tick;
    let fast = StateFix {
        position_m: [7.0e6, 0.0],
        velocity_m_s: [0.0, 12_000.0],
        epoch: Tick::new(tick),
    };
    let pairs = against_twin(&mut w, OrbitUpdate::Fix(fast), 20);
    assert!(pairs.iter().all(|(got, want)| got == want));
    assert_eq!(verdicts(&w.records()), [(tick + 5, bad)]);
}

/// A newer update arriving while one is converted replaces it: the older is logged as
/// `Superseded` at the newer's arrival and never used; the newer is converted from the
/// tick after and accepted `ELEMENTS_STAGES` ticks later. Catches an older conversion
/// that finishes anyway, or mixes its values into the newer one.
#[test]
fn idle_second_update_mid_way_supersedes_the_first() {
    let mut w = default_world();
    w.records();
    let tick = w.tick;
    let fix = StateFix {
        position_m: [6.9e6, 0.0],
        velocity_m_s: [0.0, 7_700.0],
        epoch: Tick::new(tick),
    };
    let newer = OrbitUpdate::Elements(Elements {
        epoch: Tick::new(tick + 5),
        ..elements(7.2e6, 0.02)
    });
    let mut twin = World {
        ctl: w.ctl.clone(),
        ..w
    };
    w.step_with(Some(OrbitUpdate::Fix(fix)), None);
    twin.step_with(None, None);
    for _ in 0..4 {
        assert_eq!(w.run(1).orbit, twin.run(1).orbit);
    }
    let out = w.uplink(newer);
    assert_eq!(out.orbit.unwrap().semi_major_axis_m, 7.2e6);
    assert_eq!(
        verdicts(&w.records()),
        [
            (tick + 5, Verdict::Rejected(Rejection::Superseded)),
            (tick + 5 + ELEMENTS_STAGES as u64, Verdict::Accepted),
        ]
    );
    // The newer update alone gives the same orbit: nothing of the fix in it.
    let mut alone = twin;
    assert_eq!(alone.uplink(newer).orbit, out.orbit);
}

/// The number of stages is what the constants say, and the stages are the one-tick
/// conversion cut into pieces: the same orbit to the bit as running them all at once
/// (`Conversion::finish`), for elements, an elliptic fix and a circular fix (which skips
/// four stages).
#[test]
fn conversion_stage_counts() {
    use crate::kepler::{Conversion, Progress};
    let count = |update: OrbitUpdate| {
        let mut c = Conversion::new(&update, MU, 100_000);
        let whole = c.finish();
        let mut n = 1;
        loop {
            match c.advance() {
                Progress::Working => n += 1,
                Progress::Done(r) => {
                    assert_eq!(r, whole);
                    return n;
                }
            }
        }
    };
    let el = OrbitUpdate::Elements(elements(7.0e6, 0.01));
    assert_eq!(count(el), ELEMENTS_STAGES);
    let fix = |vy: f64| {
        OrbitUpdate::Fix(StateFix {
            position_m: [7.0e6, 0.0],
            velocity_m_s: [0.0, vy],
            epoch: Tick::new(0),
        })
    };
    assert_eq!(count(fix(7_600.0)), FIX_STAGES);
    assert_eq!(count(fix((MU / 7.0e6).sqrt())), FIX_STAGES - 4);
}
