use super::{Log, mode_name, reason_name};
use std::fmt::Write as _;

/// Every record as CSV (header row with units).
pub fn export_csv(log: &Log) -> String {
    let mut s = String::from(
        "tick,t_s,sequence,mode,command,rate_m_s,reason,faults,alpha_rad,f_rad,length_m\n",
    );
    let tick_s = log.tick_s();
    for r in &log.records {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},\"{}\",{},{},{},{}",
            r.tick.count(),
            r.tick.count() as f64 * tick_s,
            r.sequence,
            mode_name(r.mode_code),
            r.command.name(),
            r.command.signed_rate_m_s(),
            reason_name(&r.reason).replace('"', "'"),
            r.faults.0,
            r.alpha_rad,
            r.true_anomaly_rad,
            r.length_m
        );
    }
    s
}
