//! The command log as a record of every winch command, and the log tool on damaged logs.
//!
//! - Every built-in flown for up to 6 000 s, sampled every tick: each tick's commanded
//!   rate, rebuilt from `commands.log` alone (`logbook::commanded_rates`: the law
//!   records' rates and profile steps), equals the time series' `command_rate_m_s` bit
//!   for bit. Catches a controller that logs only direction changes (the ±400 m/s of
//!   raise-apsides never appeared), a step that is not the limiter's a·Δt, and a
//!   reconstruction that is close but not exact.
//! - `log export` of a damaged log writes the valid records, warns on stderr with the
//!   damaged byte range and exits 3 (invalid input); `log inspect --json` and
//!   `log diff --json` print JSON.

use std::process::Command;
use tether_sim::logbook::{self, Log};
use tether_sim::scenario::{BUILTIN, builtin};
use tether_sim::sil::{RunOptions, fly};

const BIN: &str = env!("CARGO_BIN_EXE_tether-sim");

#[test]
fn every_tick_command_is_rebuilt_from_the_log() {
    for (name, _) in BUILTIN {
        let mut s = builtin(name).unwrap();
        s.duration_s = s.duration_s.min(6_000.0);
        let options = RunOptions {
            sample_period_s: s.tick_s(),
            progress: None,
            interrupt: None,
        };
        let flight = fly(&s, &options).unwrap();
        let log = Log::parse(&flight.log).unwrap();
        assert!(log.is_complete(), "{name}: {:?}", log.damage);
        assert_eq!(
            flight.rows.len() as u64,
            flight.ticks,
            "{name}: a row every tick"
        );
        let rates = logbook::commanded_rates(&log.records, flight.ticks);
        let mut moving = 0;
        for (k, (row, rebuilt)) in flight.rows.iter().zip(&rates).enumerate() {
            let commanded = row.command_rate_m_s as f32;
            assert_eq!(
                rebuilt.to_bits(),
                commanded.to_bits(),
                "{name}, tick {k}: rebuilt {rebuilt}, commanded {commanded}"
            );
            moving += usize::from(commanded != 0.0);
        }
        assert!(moving > 100, "{name}: the winch moved in {moving} ticks");
    }
}

fn raise_apsides_log(dir: &std::path::Path) -> Vec<u8> {
    let mut s = builtin("raise-apsides").unwrap();
    s.duration_s = 700.0;
    let options = RunOptions {
        sample_period_s: 10.0,
        progress: None,
        interrupt: None,
    };
    let bytes = fly(&s, &options).unwrap().log;
    std::fs::create_dir_all(dir).unwrap();
    bytes
}

#[test]
fn damaged_log_export_warns_and_exits_3() {
    let dir = std::env::temp_dir().join(format!("tether-log-tool-{}", std::process::id()));
    let good = raise_apsides_log(&dir);
    let records = Log::parse(&good).unwrap().records.len();
    let mut bad = good.clone();
    let at = tether_controller::log::HEADER_LEN + 2 * tether_controller::log::RECORD_LEN;
    bad[at + 40] ^= 0x01;
    let (good_path, bad_path) = (dir.join("good.log"), dir.join("bad.log"));
    std::fs::write(&good_path, &good).unwrap();
    std::fs::write(&bad_path, &bad).unwrap();

    let out = Command::new(BIN)
        .args(["log", "export", "--csv"])
        .arg(&bad_path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let span = format!("bytes {at}..{}", at + tether_controller::log::RECORD_LEN);
    assert!(
        stderr.contains(&span) && stderr.contains("damaged"),
        "{stderr}"
    );
    let csv = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        csv.lines().count(),
        records,
        "every record but the damaged one"
    );

    let ok = Command::new(BIN)
        .args(["log", "export", "--csv"])
        .arg(&good_path)
        .output()
        .unwrap();
    assert_eq!(ok.status.code(), Some(0));
    assert!(ok.stderr.is_empty());

    let inspect = Command::new(BIN)
        .args(["log", "inspect", "--json"])
        .arg(&bad_path)
        .output()
        .unwrap();
    assert_eq!(inspect.status.code(), Some(0));
    let json: serde_json::Value = serde_json::from_slice(&inspect.stdout).unwrap();
    assert_eq!(json["damage"][0]["start"], at);
    assert_eq!(json["records"], records - 1);

    let diff = Command::new(BIN)
        .args(["log", "diff", "--json"])
        .arg(&good_path)
        .arg(&bad_path)
        .output()
        .unwrap();
    assert_eq!(diff.status.code(), Some(1));
    let json: serde_json::Value = serde_json::from_slice(&diff.stdout).unwrap();
    assert_eq!(json["identical"], false);
    assert_eq!(json["records"][0]["change"], "damaged_in_b");
    assert_eq!(json["records"][0]["sequence"], 2);
    assert_eq!(json["records"][0]["fields"][0]["field"], "f_rad");
    assert_eq!(json["records_same"], records - 1);
    let _ = std::fs::remove_dir_all(&dir);
}

/// No built-in has a fault at boot, and the averaging condition is no fault event: flown
/// for 600 s, the first record of each (the verdict on the orbit update sent at t = 0,
/// `ELEMENTS_STAGES` ticks later) carries no fault bit,
/// no event of the run is a fault, `log inspect` lists no fault and no record with the
/// limiter's length override (nominal flight never needs one); a spin law whose
/// spin is too slow for the orbit laws (`spin-up`: 0.011 rad/s at 10 km) has the
/// condition counted on its own line. Catches the spin-too-slow bit the controller set
/// while its α tracker settled (every log listed it, every plot marked a fault at t = 0)
/// and an admission condition drawn as a fault of the flight.
#[test]
fn no_fault_at_boot_and_the_averaging_condition_is_no_fault() {
    use tether_sim::output::events::{EventKind, of_records};
    for (name, _) in BUILTIN {
        let mut s = builtin(name).unwrap();
        s.duration_s = 600.0;
        let options = RunOptions {
            sample_period_s: 10.0,
            progress: None,
            interrupt: None,
        };
        let flight = fly(&s, &options).unwrap();
        let log = Log::parse(&flight.log).unwrap();
        let first = log.records.first().unwrap();
        let verdict_tick = u64::from(tether_controller::ELEMENTS_STAGES);
        assert_eq!(
            (first.tick.count(), first.faults.0),
            (verdict_tick, 0),
            "{name}"
        );
        let events = of_records(&log.records, log.tick_s());
        let faults: Vec<_> = events
            .iter()
            .filter(|e| e.kind == EventKind::Fault)
            .collect();
        assert!(faults.is_empty(), "{name}: {faults:?}");
        let inspection = logbook::inspection(&log);
        assert_eq!(inspection.faults_seen, "none", "{name}");
        assert_eq!(inspection.length_override_records, 0, "{name}");
        if *name == "spin-up" {
            let slow = inspection.spin_too_slow_records;
            assert_eq!(
                slow,
                log.records.len() - 1,
                "{name}: all but the boot record"
            );
            assert!(logbook::inspect(&inspection).contains(&format!(
                "spin-too-slow in {slow} of {} records",
                log.records.len()
            )));
        }
    }
}

/// `log inspect`'s switching summary measures the law's own transitions (Table 3's
/// switching points f = 0, π): raise-apsides flown for its day has 29, the engage move
/// at t = 0 (from the initial length to the law's first, not at a switching point) and
/// the end-of-ramp trims left out; mean 5.98e-4 rad and worst 1.53e-3 rad measured,
/// bounded 5 % above. Catches the engage move counted as a transition (30 transitions,
/// worst 0.35 rad when planted).
#[test]
fn switching_summary_is_the_law_transitions() {
    let s = builtin("raise-apsides").unwrap();
    let options = RunOptions {
        sample_period_s: 600.0,
        progress: None,
        interrupt: None,
    };
    let flight = fly(&s, &options).unwrap();
    let log = Log::parse(&flight.log).unwrap();
    let sw = logbook::inspection(&log).switching.unwrap();
    assert_eq!(sw.transitions, 29, "{sw:?}");
    assert!(sw.mean_error_rad < 6.3e-4, "{sw:?}");
    assert!(sw.worst_error_rad < 1.61e-3, "{sw:?}");
    let engage = log.records.first().unwrap().tick.count();
    let first = logbook::switches(&log.records)[0].start_tick;
    assert!(
        first > engage,
        "the engage move at tick {engage} is not a switch"
    );
}
