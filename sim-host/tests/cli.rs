//! The `tether-sim` binary as a user runs it: what each run's outcome is, the exit code
//! that carries it, the output folder after a replaced, interrupted or failed run, a
//! reader that goes away, and a Monte Carlo campaign with runs that cannot fly.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_tether-sim");

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tether-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tether_sim(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("tether-sim runs")
}

fn code(out: &Output) -> i32 {
    out.status.code().expect("exited, not killed")
}

/// The built-in `raise-apsides` with `from` replaced by `to` (each must occur), as a file.
fn variant(dir: &Path, name: &str, edits: &[(&str, &str)]) -> String {
    let mut text = String::from_utf8(tether_sim(&["scenario", "raise-apsides"]).stdout).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{from} not in the built-in");
        text = text.replace(from, to);
    }
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).unwrap()
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Each outcome is shown first, written in summary.json and carried by its exit code:
/// nominal 0; a refused law, safe mode and a stopped law 1; an invalid scenario 3; a
/// usage error 2. Catches a refused law or a safe mode reported as "completed" with
/// exit 0 (as every run was before outcomes existed).
#[test]
fn outcomes_carry_their_exit_codes() {
    let dir = scratch("outcomes");
    let out = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let cases = [
        ("nominal", vec![], 0, "nominal", "NOMINAL"),
        (
            "refused",
            vec![(
                "perigee_floor_altitude_m = 300_000.0",
                "perigee_floor_altitude_m = 460_000.0",
            )],
            1,
            "law-refused",
            "LAW REFUSED: raise-apsides refused at t = 10.0 s",
        ),
        (
            "safe",
            vec![("tension_max_n = 1.0e9", "tension_max_n = 1.0e-30")],
            1,
            "safe-mode",
            "SAFE MODE",
        ),
    ];
    for (name, edits, exit, kind, first_line) in cases {
        let file = variant(&dir, name, &edits);
        let run = tether_sim(&["run", &file, "--duration-s", "60", "--out", &out(name)]);
        let stdout = String::from_utf8_lossy(&run.stdout);
        assert_eq!(code(&run), exit, "{name}: {stdout}");
        assert!(stdout.starts_with(first_line), "{name}: {stdout}");
        assert_eq!(summary(&dir.join(name))["outcome"]["kind"], kind, "{name}");
    }
    let bad = variant(&dir, "bad", &[("lambda1 = 0.5", "lambda1 = 1.5")]);
    let run = tether_sim(&["run", &bad, "--out", &out("bad")]);
    assert_eq!(code(&run), 3, "{}", String::from_utf8_lossy(&run.stderr));
    assert!(
        !dir.join("bad").exists(),
        "nothing written for an invalid scenario"
    );
    assert_eq!(code(&tether_sim(&["run", "--no-such-flag"])), 2);
    // An --out that cannot be created fails at once with the I/O code, before any
    // simulation (it was found only after the whole run).
    let unwritable = tether_sim(&["run", "raise-apsides", "--out", "/dev/null/run"]);
    assert_eq!(
        code(&unwritable),
        4,
        "{}",
        String::from_utf8_lossy(&unwritable.stderr)
    );
    assert!(unwritable.stdout.is_empty(), "nothing simulated");
}

/// A law stopped by a fault mid-flight is its own outcome, with the law, the reason and
/// the time, and the timeline shows the hold that followed (a winch stall at 200 s:
/// the tracking monitor puts the controller in safe mode).
#[test]
fn a_stall_is_safe_mode_with_its_time_and_timeline() {
    let dir = scratch("stall");
    let file = variant(
        &dir,
        "stall",
        &[(
            "[[telecommand]]",
            "[[fault]]\nat_s = 200.0\nkind = \"winch-stall\"\nduration_s = 600.0\n\n[[telecommand]]",
        )],
    );
    let out = dir.join("run");
    let run = tether_sim(&[
        "run",
        &file,
        "--duration-s",
        "600",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&run), 1);
    let s = summary(&out);
    assert_eq!(s["outcome"]["kind"], "safe-mode");
    let t = s["outcome"]["t_s"].as_f64().unwrap();
    assert!((200.0..260.0).contains(&t), "safe at {t} s");
    let modes: Vec<&str> = s["timeline"]
        .as_array()
        .unwrap()
        .iter()
        .map(|span| span["mode"].as_str().unwrap())
        .collect();
    assert_eq!(modes, ["idle", "raise-apsides", "safe"]);
}

/// A second run into the same folder needs `--replace`, and then leaves only its own
/// files: an averaged-only run after a full one has no `commands.log` or
/// `timeseries.csv` of the first beside it.
#[test]
fn a_replaced_folder_holds_only_the_new_run() {
    let dir = scratch("replace");
    let out = dir.join("run");
    let out_s = out.to_str().unwrap();
    let first = tether_sim(&["run", "raise-apsides", "--duration-s", "60", "--out", out_s]);
    assert_eq!(code(&first), 0);
    assert!(out.join("timeseries.csv").exists());
    let refused = tether_sim(&[
        "run",
        "raise-apsides",
        "--model",
        "averaged",
        "--out",
        out_s,
    ]);
    assert_eq!(code(&refused), 3);
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--replace"));
    assert!(
        out.join("timeseries.csv").exists(),
        "refused: old run untouched"
    );
    let second = tether_sim(&[
        "run",
        "raise-apsides",
        "--model",
        "averaged",
        "--duration-s",
        "60",
        "--replace",
        "--out",
        out_s,
    ]);
    assert_eq!(
        code(&second),
        0,
        "{}",
        String::from_utf8_lossy(&second.stderr)
    );
    let files = names(&out);
    assert!(!files.contains(&"timeseries.csv".to_owned()), "{files:?}");
    assert!(!files.contains(&"commands.log".to_owned()), "{files:?}");
    assert_eq!(names(&dir), ["run"], "no staging folder left beside --out");
}

/// SIGINT and SIGTERM stop a long run cleanly: exit 130, the folder holds what was
/// flown with the outcome `interrupted` at the time reached, and no staging folder is
/// left (before, a signal left an empty folder or the old results).
#[test]
fn a_signal_writes_what_was_flown_marked_interrupted() {
    for signal in ["INT", "TERM"] {
        let dir = scratch(&format!("signal-{signal}"));
        let out = dir.join("run");
        let child = Command::new(BIN)
            .args(["run", "raise-apsides", "--duration-s", "2592000", "--out"])
            .arg(&out)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let staging = dir.join(format!(".run.partial-{}", child.id()));
        for _ in 0..600 {
            if staging.exists() {
                break;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        assert!(staging.exists(), "the run staged its folder");
        // Let it fly a little before the signal.
        std::thread::sleep(Duration::from_millis(1_500));
        let kill = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
        let done = child.wait_with_output().unwrap();
        assert_eq!(
            code(&done),
            130,
            "{}",
            String::from_utf8_lossy(&done.stderr)
        );
        assert!(String::from_utf8_lossy(&done.stdout).starts_with("INTERRUPTED"));
        let s = summary(&out);
        assert_eq!(s["outcome"]["kind"], "interrupted");
        let t = s["outcome"]["t_s"].as_f64().unwrap();
        assert!(t > 0.0 && t < 2_592_000.0, "interrupted at {t} s");
        assert!(out.join("timeseries.csv").exists() && out.join("commands.log").exists());
        assert_eq!(names(&dir), ["run"], "no staging folder left");
    }
}

/// A reader that goes away (`tether-sim log export FILE --csv | head`) ends the output
/// quietly with exit 0, not a panic with exit 101.
#[test]
fn a_closed_pipe_is_not_a_panic() {
    let dir = scratch("pipe");
    let out = dir.join("run");
    let run = tether_sim(&[
        "run",
        "raise-apsides",
        "--duration-s",
        "600",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&run), 0);
    for args in [
        vec![
            "log",
            "export",
            out.join("commands.log").to_str().unwrap(),
            "--csv",
        ],
        vec!["scenario", "raise-apsides"],
    ] {
        let mut child = Command::new(BIN)
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let done = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&done.stderr);
        assert_eq!(code(&done), 0, "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// A run whose law flies for less than two orbits (raise-apsides over 6 000 s: one
/// orbit's mean inside the flight) says that no mean rate can be had, in the summary and
/// on the report page, instead of a span from 2914.2 to 2914.2 s.
#[test]
fn one_orbit_of_flight_says_no_mean_rates() {
    let dir = scratch("one-orbit");
    let out = dir.join("run");
    let run = tether_sim(&[
        "run",
        "raise-apsides",
        "--duration-s",
        "6000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&run), 0, "{}", String::from_utf8_lossy(&run.stderr));
    let stdout = String::from_utf8_lossy(&run.stdout);
    let note = "no mean rates: one orbit's mean (at 2914.2 s) where the law flew";
    assert!(stdout.contains(note), "{stdout}");
    assert!(!stdout.contains("rates over the span"), "{stdout}");
    let page = std::fs::read_to_string(out.join("report.html")).expect("report.html");
    assert!(page.contains(note));
}

/// A smoke run shorter than a built-in's first telecommand just runs: the telecommand is
/// dropped with a note (it was refused as a scenario error before).
#[test]
fn a_short_smoke_run_drops_later_telecommands_with_a_note() {
    let dir = scratch("smoke");
    let out = dir.join("run");
    let run = tether_sim(&[
        "run",
        "raise-apsides",
        "--duration-s",
        "5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&run), 0, "{}", String::from_utf8_lossy(&run.stderr));
    assert!(String::from_utf8_lossy(&run.stderr).contains("not sent"));
    assert_eq!(summary(&out)["telecommands_not_sent"][0], 10.0);
}

/// A campaign whose draws the scenario validation refuses (a spin-angle σ of 1e308) names
/// each failed run by index and seed and goes on to the end (it aborted the whole
/// campaign with no run named before); the outcome counts say so and the exit is 1.
#[test]
fn a_bad_draw_fails_its_run_not_the_campaign() {
    let dir = scratch("mc-bad");
    let file = variant(
        &dir,
        "wild",
        &[(
            "[[telecommand]]",
            "[dispersions]\nspin_angle_rad = 1.0e308\n\n[[telecommand]]",
        )],
    );
    let out = dir.join("campaign");
    let run = tether_sim(&[
        "montecarlo",
        &file,
        "--runs",
        "3",
        "--duration-s",
        "20",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&run), 1, "{}", String::from_utf8_lossy(&run.stderr));
    let campaign: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("campaign.json")).unwrap()).unwrap();
    assert_eq!(campaign["outcomes"]["failed"], 3);
    let failed = campaign["failed"].as_array().unwrap();
    let runs: Vec<u64> = failed.iter().map(|f| f["run"].as_u64().unwrap()).collect();
    assert_eq!(runs, [0, 1, 2]);
    assert!(
        failed
            .iter()
            .all(|f| f["seed"].is_u64() && f["error"].is_string())
    );
}

/// Finished runs are kept as they finish, so a campaign that lost some runs resumes with
/// only the missing ones and ends with the same campaign summary, bit for bit; and run K
/// flown alone with `run --campaign-seed S --campaign-run K` gives that run's summary.
#[test]
fn a_campaign_resumes_and_its_runs_repeat_alone() {
    let dir = scratch("mc-resume");
    let out = dir.join("campaign");
    let out_s = out.to_str().unwrap();
    let args = [
        "montecarlo",
        "realistic-winch",
        "--runs",
        "3",
        "--seed",
        "7",
        "--duration-s",
        "6000",
        "--out",
        out_s,
    ];
    assert_eq!(code(&tether_sim(&args)), 0);
    let whole = std::fs::read_to_string(out.join("campaign.json")).unwrap();
    std::fs::remove_file(out.join("runs").join("run-000001.json")).unwrap();
    std::fs::remove_file(out.join("campaign.json")).unwrap();
    let again = tether_sim(&args);
    assert_eq!(code(&again), 0);
    assert!(String::from_utf8_lossy(&again.stderr).contains("resuming: 2 of 3"));
    assert_eq!(
        std::fs::read_to_string(out.join("campaign.json")).unwrap(),
        whole
    );

    let kept: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("runs").join("run-000002.json")).unwrap(),
    )
    .unwrap();
    let alone = dir.join("run2");
    let run = tether_sim(&[
        "run",
        "realistic-winch",
        "--campaign-seed",
        "7",
        "--campaign-run",
        "2",
        "--duration-s",
        "6000",
        "--model",
        "full",
        "--out",
        alone.to_str().unwrap(),
    ]);
    assert_eq!(code(&run), 0);
    let s = summary(&alone);
    for key in [
        "seed",
        "ticks",
        "initial",
        "final",
        "conservation",
        "commands",
        "reasons",
    ] {
        assert_eq!(s[key], kept["summary"][key], "{key}");
    }
}

/// A full disk (a 256 KiB tmpfs) fails the run with the I/O exit code 4 and leaves the
/// earlier run in `--out` as it was, with no half-written folder beside it (before, a
/// full disk left `"ended": "completed"` beside a CSV cut mid-row). Needs root to mount
/// the tmpfs; `.ci/check` runs it.
#[test]
#[ignore = "mounts a tmpfs (root only): `.ci/check` runs it with --ignored"]
fn a_full_disk_leaves_the_earlier_run() {
    let dir = scratch("full-disk");
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=256k", "tmpfs"])
        .arg(&dir)
        .status()
        .unwrap();
    assert!(mounted.success(), "mount a tmpfs (needs root)");
    let out = dir.join("run");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("summary.json"), "earlier run").unwrap();
    let run = tether_sim(&[
        "run",
        "raise-apsides",
        "--duration-s",
        "3600",
        "--replace",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
    let after = (
        names(&dir),
        std::fs::read_to_string(out.join("summary.json")),
    );
    let _ = Command::new("umount").arg(&dir).status();
    assert_eq!(code(&run), 4, "{stderr}");
    assert!(stderr.contains("No space left"), "{stderr}");
    assert_eq!(after.0, ["run"], "no staging folder left");
    assert_eq!(after.1.unwrap(), "earlier run");
}

/// A folder in the working directory named like a built-in does not shadow it (it gave
/// "raise-apsides: Is a directory"); `./NAME` still reads a file of that name.
#[test]
fn a_folder_named_like_a_builtin_does_not_shadow_it() {
    let dir = scratch("shadow");
    std::fs::create_dir_all(dir.join("raise-apsides")).unwrap();
    let run = Command::new(BIN)
        .current_dir(&dir)
        .args(["run", "raise-apsides", "--duration-s", "20", "--out", "run"])
        .output()
        .unwrap();
    assert_eq!(code(&run), 0, "{}", String::from_utf8_lossy(&run.stderr));
    let file = Command::new(BIN)
        .current_dir(&dir)
        .args([
            "run",
            "./raise-apsides",
            "--duration-s",
            "20",
            "--out",
            "run2",
        ])
        .output()
        .unwrap();
    assert_eq!(code(&file), 4, "the folder is read as a file: an I/O error");
}

/// `--version` names the commit the binary was built from.
#[test]
fn version_names_the_commit() {
    let out = tether_sim(&["--version"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("tether-sim 0.1.0 (commit "), "{text}");
}

/// `scenarios --json` and `run --json` print JSON a script can read: the list of
/// built-ins, and the run's summary with its outcome.
#[test]
fn json_output_for_scripts() {
    let list: serde_json::Value =
        serde_json::from_slice(&tether_sim(&["scenarios", "--json"]).stdout).unwrap();
    assert!(
        list.as_array()
            .unwrap()
            .iter()
            .any(|s| s["name"] == "raise-apsides")
    );
    let dir = scratch("json");
    let run = tether_sim(&[
        "run",
        "raise-apsides",
        "--duration-s",
        "20",
        "--json",
        "--out",
        dir.join("run").to_str().unwrap(),
    ]);
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(summary["outcome"]["kind"], "nominal");
    assert!(summary["version"].as_str().unwrap().contains("commit"));
}

/// `-q` and `-v` mean for `log` what they mean elsewhere: `-q log inspect` prints the
/// verdict line alone, `-q log diff` its first line, `-q log plot` nothing (errors only),
/// while `-q log export` still writes the records asked for; `-v log inspect` adds every
/// decision of the controller, `-v log diff` every differing field. Catches flags that
/// were parsed and ignored by the `log` subcommands (they printed the same either way).
#[test]
fn quiet_and_verbose_apply_to_the_log_tool() {
    let dir = scratch("log-verbosity");
    let run_dir = dir.join("run");
    let run = tether_sim(&[
        "-q",
        "run",
        "raise-apsides",
        "--duration-s",
        "60",
        "--model",
        "full",
        "--out",
        run_dir.to_str().unwrap(),
    ]);
    assert_eq!(code(&run), 0, "{}", String::from_utf8_lossy(&run.stderr));
    let log = run_dir.join("commands.log");
    let log_s = log.to_str().unwrap();
    let text = |o: &Output| String::from_utf8_lossy(&o.stdout).into_owned();

    let quiet = tether_sim(&["-q", "log", "inspect", log_s]);
    assert_eq!(code(&quiet), 0);
    let line = text(&quiet);
    assert_eq!(line.lines().count(), 1, "{line}");
    assert!(line.starts_with(&format!("{log_s}: complete: ")), "{line}");
    assert!(
        line.contains(" records over ") && line.contains(" lost, faults "),
        "{line}"
    );
    assert!(quiet.stderr.is_empty());
    let normal = text(&tether_sim(&["log", "inspect", log_s]));
    assert!(normal.contains("by command") && !normal.contains("decisions"));
    let verbose = text(&tether_sim(&["log", "inspect", log_s, "-v"]));
    assert!(verbose.starts_with(&normal), "-v adds to the report");
    assert!(
        verbose.contains("decisions") && verbose.contains("telecommand engage raise-apsides"),
        "{verbose}"
    );

    let mut other = std::fs::read(&log).unwrap();
    let last = other.len() - 10;
    other[last] ^= 0x01;
    let other_path = dir.join("other.log");
    std::fs::write(&other_path, other).unwrap();
    let other_s = other_path.to_str().unwrap();
    let same = tether_sim(&["-q", "log", "diff", log_s, log_s]);
    assert_eq!((code(&same), text(&same).as_str()), (0, "identical\n"));
    let differ = tether_sim(&["-q", "log", "diff", log_s, other_s]);
    assert_eq!(code(&differ), 1);
    assert_eq!(text(&differ).lines().count(), 1, "{}", text(&differ));
    assert!(text(&differ).starts_with("logs differ"));
    let normal = text(&tether_sim(&["log", "diff", log_s, other_s]));
    assert!(normal.lines().count() > 1, "{normal}");

    let plot = dir.join("plot");
    let quiet = tether_sim(&["-q", "log", "plot", log_s, "--out", plot.to_str().unwrap()]);
    assert_eq!(code(&quiet), 0);
    assert!(quiet.stdout.is_empty() && quiet.stderr.is_empty());
    assert!(plot.join("log.svg").exists());
    let normal = tether_sim(&["log", "plot", log_s, "--out", plot.to_str().unwrap()]);
    assert!(text(&normal).starts_with("plot written to "));

    let csv = tether_sim(&["-q", "log", "export", "--csv", log_s]);
    assert_eq!(code(&csv), 0);
    assert!(
        text(&csv).starts_with("tick,t_s,"),
        "-q keeps the data asked for"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
