//! `run.ulg` read back by pyulog, the reader PX4 engineers use (`.ci/check` installs it
//! from PyPI): every time-series value equals `timeseries.csv`'s, every command record
//! equals `log export --csv`'s, the parameters and the logged decisions are there, and
//! `log export --ulog` of the command log alone opens too. Catches a wrong field order
//! or type in a format message, a size that does not frame its payload, a timestamp
//! not in µs, and a record or row left out.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_tether-sim");

/// Reads the ULog with pyulog and compares it with the CSV files; prints `ok` and the
/// counts, or raises.
const CHECK: &str = r#"
import csv, sys
import numpy as np
from pyulog import ULog
ulg, series_csv, records_csv, has_series = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4] == "1"
log = ULog(ulg)
data = {d.name: d.data for d in log.data_list}
records = list(csv.DictReader(open(records_csv)))
cmd = data["winch_command"]
assert len(cmd["timestamp"]) == len(records), (len(cmd["timestamp"]), len(records))
for i, r in enumerate(records):
    assert int(cmd["tick"][i]) == int(r["tick"]), (i, "tick")
    assert int(cmd["sequence"][i]) == int(r["sequence"]), (i, "sequence")
    # The records' f32 values, printed shortest by the CSV, read back as f32.
    assert cmd["rate_m_s"][i] == np.float32(r["rate_m_s"]), (i, "rate")
    assert cmd["step_m_s"][i] == np.float32(r["step_m_s"]), (i, "step")
    assert cmd["length_m"][i] == np.float32(r["length_m"]), (i, "length")
    assert int(cmd["faults"][i]) == int(r["faults"]), (i, "faults")
    assert int(cmd["timestamp"][i]) == round(float(r["t_s"]) * 1e6), (i, "timestamp")
if has_series:
    rows = list(csv.DictReader(open(series_csv)))
    ts = data["timeseries"]
    assert len(ts["timestamp"]) == len(rows), (len(ts["timestamp"]), len(rows))
    for col in ["rho_m", "alpha_rad", "length_m", "a_m", "e", "energy_j_kg", "tension_n", "command_rate_m_s"]:
        for i, r in enumerate(rows):
            assert float(ts[col][i]) == float(r[col]), (col, i, ts[col][i], r[col])
    assert int(ts["timestamp"][-1]) == round(float(rows[-1]["t_s"]) * 1e6)
assert log.initial_parameters["TETHER_MAX_M"] > log.initial_parameters["TETHER_MIN_M"] > 0
assert log.msg_info_dict["sys_name"] == "tidal-tether"
texts = [m.message for m in log.logged_messages]
assert any("engage" in t for t in texts), texts
assert any(t.startswith("outcome:") for t in texts), texts
print("ok", len(records), "records", len(data.get("timeseries", {}).get("timestamp", [])), "rows")
"#;

fn python_check(ulg: &Path, series: &Path, records: &Path, has_series: bool) -> String {
    let script = ulg.with_extension("check.py");
    std::fs::write(&script, CHECK).unwrap();
    let out = Command::new("python3")
        .arg(&script)
        .args([ulg, series, records])
        .arg(if has_series { "1" } else { "0" })
        .output()
        .expect("python3 runs");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "pyulog check failed (is pyulog installed? `pip install pyulog`):\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// A closed-loop run's `run.ulg` holds the time series and every command record,
/// value for value, as pyulog reads them; `ulog_info`, pyulog's own tool, opens it.
#[test]
fn pyulog_reads_the_run_as_the_csv_files_say() {
    let dir = std::env::temp_dir().join(format!("tether-ulog-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("run");
    let run = Command::new(BIN)
        .args(["run", "raise-apsides", "--duration-s", "1200", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let export = Command::new(BIN)
        .args(["log", "export"])
        .arg(out.join("commands.log"))
        .arg("--csv")
        .output()
        .unwrap();
    let records_csv = dir.join("records.csv");
    std::fs::write(&records_csv, &export.stdout).unwrap();
    let ulg = out.join("run.ulg");
    let said = python_check(&ulg, &out.join("timeseries.csv"), &records_csv, true);
    assert!(said.starts_with("ok"), "{said}");
    let info = Command::new("ulog_info")
        .arg(&ulg)
        .output()
        .expect("ulog_info");
    assert!(info.status.success());
    assert!(String::from_utf8_lossy(&info.stdout).contains("winch_command"));

    // The command log alone, exported as ULog.
    let alone = Command::new(BIN)
        .args(["log", "export"])
        .arg(out.join("commands.log"))
        .arg("--ulog")
        .output()
        .unwrap();
    assert!(alone.status.success());
    let alone_ulg = dir.join("commands.ulg");
    std::fs::write(&alone_ulg, &alone.stdout).unwrap();
    let said = python_check(&alone_ulg, Path::new("-"), &records_csv, false);
    assert!(said.starts_with("ok"), "{said}");
}
