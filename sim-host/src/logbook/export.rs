use super::{mode_name, reason_name, seconds};
use std::fmt::Write as _;
use tether_controller::log::Record;

/// The CSV's header row (with units).
pub const CSV_HEADER: &str =
    "tick,t_s,sequence,mode,command,rate_m_s,step_m_s,reason,faults,alpha_rad,f_rad,length_m\n";

/// Appends record `r` of a log on a clock of `tick_period_us` to `s` as a CSV row.
/// `f32` values print as `f32` (the shortest text that reads back to the same `f32`),
/// times exact in decimal.
pub fn csv_row(s: &mut String, r: &Record, tick_period_us: u32) {
    let _ = writeln!(
        s,
        "{},{},{},{},{},{},{},\"{}\",{},{},{},{}",
        r.tick.count(),
        seconds(r.tick.count(), tick_period_us),
        r.sequence,
        mode_name(r.mode_code),
        r.command.name(),
        r.command.signed_rate_m_s(),
        r.step_m_s,
        reason_name(&r.reason).replace('"', "'"),
        r.faults.0,
        r.alpha_rad,
        r.true_anomaly_rad,
        r.length_m
    );
}
