//! Boot with working sensors: the α tracker settles without a fault, and telecommands
//! that arrive while it settles are decided, not mistaken for a dropout.

use super::*;

/// Perfect sensors from tick 0: α measured every tick (0.5 rad/s), the encoder at 7 km,
/// the orbit uplinked at tick 0; `tc` arrives at tick `tc_at`.
fn boot(ticks: u64, tc_at: u64, tc: Option<Telecommand>) -> (Vec<Output>, Vec<Record>) {
    let mut ctl = Controller::new(Config::default().validate().unwrap(), 7_000.0);
    let mut outs = Vec::new();
    let mut length = 7_000.0f32;
    for k in 0..ticks {
        let inputs = Inputs {
            alpha_rad: Some(Reading {
                value: (0.05 * k as f64).rem_euclid(std::f64::consts::TAU) as f32,
                age_ticks: 0,
            }),
            tether: Some(Reading {
                value: TetherReading {
                    length_m: length,
                    rate_m_s: 0.0,
                },
                age_ticks: 0,
            }),
            tension_n: Some(Reading {
                value: 100.0,
                age_ticks: 0,
            }),
            orbit: (k == 0).then_some(OrbitUpdate::Elements(elements(7.0e6, 0.01))),
            telecommand: if k == tc_at { tc } else { None },
        };
        let out = ctl.step(Tick::new(k), &inputs);
        length += out.command.signed_rate_m_s() * 0.1;
        outs.push(out);
    }
    let records = core::iter::from_fn(|| ctl.log_mut().pop()).collect();
    (outs, records)
}

/// With a fresh first α reading nothing is stale: no `STALE_ALPHA` bit while the tracker
/// settles and no stop record at all. Before the `Settling` state every run logged
/// "stop: StaleAlpha" at tick 0 and `log inspect` counted it as a dropout. The only
/// record of a quiet boot is the orbit update.
#[test]
fn boot_fresh_alpha_no_fault_at_tick_0() {
    let (outs, records) = boot(40, u64::MAX, None);
    for (k, out) in outs.iter().enumerate() {
        assert!(!out.faults.contains(Faults::STALE_ALPHA), "tick {k}");
        assert_eq!(out.faults.0 & Faults::STALE_LENGTH, 0, "tick {k}");
    }
    assert_eq!(outs[0].spin.freshness, Freshness::Settling);
    assert_eq!(outs[39].spin.freshness, Freshness::Fresh);
    let reasons: Vec<Reason> = records.iter().map(|r| r.reason).collect();
    assert_eq!(reasons, [Reason::OrbitUpdate(Verdict::Accepted)]);
}

/// An orbit law commanded while the tracker settles (tick 5 of 20) is refused with its
/// own reason, `NotConverged`, logged; the same command after tick 20 is accepted.
#[test]
fn boot_engage_while_settling_refused_not_converged() {
    let (outs, records) = boot(10, 5, Some(Telecommand::Engage(Maneuver::RaiseApsides)));
    assert_eq!(outs[5].mode, Mode::Idle);
    let refused = Reason::Telecommand(
        CommandKind::Engage(4),
        Verdict::Rejected(Rejection::LawRefused(StopReason::NotConverged)),
    );
    assert!(
        records
            .iter()
            .any(|r| r.reason == refused && r.tick == Tick::new(5))
    );
    let (outs, _) = boot(30, 25, Some(Telecommand::Engage(Maneuver::RaiseApsides)));
    assert_eq!(outs[25].mode, Mode::Maneuver(Maneuver::RaiseApsides));
}

/// A first orbit uplinked late (tick 30, the tracker settled): until then `STALE_ORBIT`
/// is raised; from its arrival on, while it is converted (to tick 30 +
/// `ELEMENTS_STAGES`), it is orbit data and nothing is stale, but there is no orbit to
/// fly on: an orbit law commanded then (tick 32) is refused with `StaleOrbit`, not with
/// the `SpinTooSlow` the averaging check gives without ḟ. After the verdict it flies.
#[test]
fn boot_engage_while_the_first_orbit_converts_refused_stale_orbit() {
    let mut ctl = Controller::new(Config::default().validate().unwrap(), 7_000.0);
    let mut outs = Vec::new();
    let arrival = 30;
    let verdict = arrival + u64::from(crate::kepler::ELEMENTS_STAGES);
    let engage = |k: u64| {
        (k == 32 || k == verdict + 1).then_some(Telecommand::Engage(Maneuver::RaiseApsides))
    };
    for k in 0..verdict + 2 {
        let inputs = Inputs {
            alpha_rad: Some(Reading {
                value: (0.05 * k as f64) as f32,
                age_ticks: 0,
            }),
            tether: Some(Reading {
                value: TetherReading {
                    length_m: 7_000.0,
                    rate_m_s: 0.0,
                },
                age_ticks: 0,
            }),
            tension_n: None,
            orbit: (k == arrival).then_some(OrbitUpdate::Elements(Elements {
                epoch: Tick::new(arrival),
                ..elements(7.0e6, 0.01)
            })),
            telecommand: engage(k),
        };
        outs.push(ctl.step(Tick::new(k), &inputs));
    }
    for (k, out) in outs.iter().enumerate() {
        let stale = out.faults.contains(Faults::STALE_ORBIT);
        assert_eq!(stale, (k as u64) < arrival, "tick {k}");
    }
    let records: Vec<Record> = core::iter::from_fn(|| ctl.log_mut().pop()).collect();
    let refused = Reason::Telecommand(
        CommandKind::Engage(Maneuver::RaiseApsides.code()),
        Verdict::Rejected(Rejection::LawRefused(StopReason::StaleOrbit)),
    );
    assert!(
        records
            .iter()
            .any(|r| r.tick == Tick::new(32) && r.reason == refused)
    );
    assert_eq!(
        outs[verdict as usize + 1].mode,
        Mode::Maneuver(Maneuver::RaiseApsides)
    );
}

/// A reel-to uses neither α nor α̇: commanded at tick 7, while the tracker settles (to
/// tick 20), it is accepted at once and the winch starts moving (before, it was refused
/// with `StaleAlpha`). Tick 7 is the first after the orbit of tick 0 is accepted
/// (`ELEMENTS_STAGES` = 6 ticks of conversion): every law, reel-to included, needs an
/// orbit in use, and until then is refused for want of one (the tick moved from 2 when
/// the orbit update was converted in one tick).
#[test]
fn boot_reel_to_while_settling_accepted() {
    let m = Maneuver::ReelTo { length_m: 8_000.0 };
    let at = crate::kepler::ELEMENTS_STAGES as usize + 1;
    let (outs, records) = boot(30, at as u64, Some(Telecommand::Engage(m)));
    assert_eq!(outs[at].mode, Mode::Maneuver(m));
    assert!(outs[at + 1].command.signed_rate_m_s() > 0.0);
    assert!(records.iter().any(|r| matches!(
        r.reason,
        Reason::Telecommand(CommandKind::Engage(11), Verdict::Accepted)
    )));
}

/// With no α at all the tracker is stale from the start (a dead sensor is a fault):
/// the stale-α stop is logged at tick 0, as before.
#[test]
fn boot_without_alpha_is_stale() {
    let mut ctl = Controller::new(Config::default().validate().unwrap(), 7_000.0);
    let out = ctl.step(Tick::new(0), &Inputs::default());
    assert!(out.faults.contains(Faults::STALE_ALPHA));
    assert_eq!(
        ctl.log_mut().pop().map(|r| r.reason),
        Some(Reason::Stop(StopReason::StaleAlpha))
    );
}

/// No input at all at tick 0: hold, idle, and every staleness bit set.
#[test]
fn idle_no_inputs_holds() {
    let cfg = Config::default().validate().unwrap();
    let mut ctl = Controller::new(cfg, 7_000.0);
    let out = ctl.step(Tick::new(0), &Inputs::default());
    assert_eq!(out.command, WinchCommand::Hold);
    assert_eq!(out.mode, Mode::Idle);
    assert!(
        out.faults
            .contains(Faults::STALE_ALPHA | Faults::STALE_LENGTH | Faults::STALE_ORBIT)
    );
}
