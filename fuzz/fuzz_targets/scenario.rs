//! Scenario files: parse and validate arbitrary UTF-8, then fly what validates briefly.
//!
//! Checked, beyond "no panic" of `Scenario::from_toml` and `sil::fly`:
//! - a parsed scenario validates, writes back as TOML, and that TOML parses to a scenario
//!   that writes the same text (the resolved file of an output folder repeats the run);
//! - a flight of at most `FLIGHT_S` (the scenario's duration clamped to it, so at most
//!   2 000 ticks at the shortest 1 ms tick) either is refused with a typed error or flies:
//!   its tick count is what the duration asks for at most, and its command log parses as
//!   a complete log holding the records the flight reports, in the same encoding.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tether_sim::logbook::Log;
use tether_sim::scenario::Scenario;
use tether_sim::sil::{RunOptions, fly};

/// Longest flight of one case, s.
const FLIGHT_S: f64 = 2.0;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(mut scenario) = Scenario::from_toml(text) else {
        return;
    };
    scenario.validate().expect("a parsed scenario validates");
    let written = scenario.to_toml().expect("a valid scenario writes as TOML");
    let reread = Scenario::from_toml(&written).expect("the written TOML parses");
    assert_eq!(
        reread.to_toml().expect("writes again"),
        written,
        "TOML not a fixed point"
    );

    scenario.duration_s = scenario.duration_s.min(FLIGHT_S);
    let options = RunOptions {
        sample_period_s: 1.0,
        progress: None,
        interrupt: None,
    };
    let Ok(flight) = fly(&scenario, &options) else {
        return;
    };
    let ticks_max = (scenario.duration_s / scenario.tick_s()).round() as u64;
    assert!(
        flight.ticks <= ticks_max,
        "{} ticks of {ticks_max}",
        flight.ticks
    );
    let log = Log::parse(&flight.log).expect("the flight's log has a header");
    assert!(log.is_complete(), "{:?}", log.damage);
    assert_eq!(log.records.len(), flight.records.len());
    for (read, flown) in log.records.iter().zip(&flight.records) {
        assert_eq!(read.encode(), flown.encode());
    }
});
