use super::{Log, mode_name, reason_name, seconds};
use std::fmt::Write as _;

/// Every valid record as CSV (header row with units). `f32` values print as `f32`
/// (the shortest text that reads back to the same `f32`), times exact in decimal.
pub fn export_csv(log: &Log) -> String {
    let mut s = String::from(
        "tick,t_s,sequence,mode,command,rate_m_s,step_m_s,reason,faults,alpha_rad,f_rad,length_m\n",
    );
    for r in &log.records {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},\"{}\",{},{},{},{}",
            r.tick.count(),
            seconds(r.tick.count(), log.header.tick_period_us),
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
    s
}
