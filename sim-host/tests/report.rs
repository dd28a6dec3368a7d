//! What a run shows people and scripts: `-q` and `-v`, shell completions, `montecarlo
//! merge` as a subcommand of its own, summary times at their precision, the figures'
//! event markers, and `report.html`, checked as a browser shows it (headless Chromium).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_tether-sim");

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tether-report-{name}-{}", std::process::id()));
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

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Flies `scenario` for `duration` s into `dir/name` (extra arguments after).
fn fly(
    dir: &Path,
    name: &str,
    scenario: &str,
    duration: &str,
    extra: &[&str],
) -> (PathBuf, Output) {
    let out = dir.join(name);
    let mut args = vec!["run", scenario, "--duration-s", duration, "--out"];
    args.push(out.to_str().unwrap());
    args.extend_from_slice(extra);
    let run = tether_sim(&args);
    (out, run)
}

/// `-q` prints the outcome line and nothing else (no table, no note on stderr); `-v`
/// prints what it is doing and every decision of the controller on stderr, the summary
/// on stdout as without it. Catches a quiet flag that still prints the table or a note.
#[test]
fn quiet_prints_the_outcome_verbose_the_decisions() {
    let dir = scratch("verbosity");
    // 20 s drops the later telecommands of nothing; 5 s drops the engage at 10 s.
    let (_, quiet) = fly(&dir, "q", "raise-apsides", "5", &["-q"]);
    assert_eq!(code(&quiet), 0);
    assert_eq!(
        text(&quiet.stdout),
        "NOMINAL: every commanded maneuver flew as commanded\n"
    );
    assert_eq!(text(&quiet.stderr), "", "no note under -q");
    let (_, verbose) = fly(&dir, "v", "raise-apsides", "60", &["-v"]);
    let stderr = text(&verbose.stderr);
    assert!(stderr.contains("flying raise-apsides: 60 s"), "{stderr}");
    assert!(
        stderr.contains("telecommand engage raise-apsides (accepted) → raise-apsides"),
        "{stderr}"
    );
    assert!(
        text(&verbose.stdout).contains("rate "),
        "the table as without -v"
    );
    let both = tether_sim(&["-q", "-v", "scenarios"]);
    assert_eq!(code(&both), 2, "-q and -v together are a usage error");
}

/// `completions bash|zsh|fish` print a script that knows the subcommands, `merge`
/// included.
#[test]
fn completions_for_each_shell() {
    for shell in ["bash", "zsh", "fish"] {
        let out = tether_sim(&["completions", shell]);
        assert_eq!(code(&out), 0, "{shell}");
        let script = text(&out.stdout);
        for word in ["montecarlo", "merge", "report", "sample-s"] {
            assert!(script.contains(word), "{shell}: {word} missing");
        }
    }
    assert_eq!(code(&tether_sim(&["completions", "tcsh"])), 2);
}

/// `montecarlo merge` has its own help and refuses the campaign's options (it showed
/// the campaign's help and ignored them); two shards merge into the campaign the whole
/// campaign gives.
#[test]
fn merge_is_a_subcommand_of_its_own() {
    let help = text(&tether_sim(&["montecarlo", "merge", "--help"]).stdout);
    assert!(help.contains("shard result files"), "{help}");
    assert!(!help.contains("--runs"), "{help}");
    let wrong = tether_sim(&["montecarlo", "merge", "a.json", "--runs", "3", "--out", "x"]);
    assert_eq!(code(&wrong), 2);
    assert!(
        text(&wrong.stderr).contains("--runs"),
        "{}",
        text(&wrong.stderr)
    );
    assert_eq!(code(&tether_sim(&["montecarlo", "merge", "--out", "x"])), 2);
    assert_eq!(code(&tether_sim(&["montecarlo", "--runs", "3"])), 2);

    let dir = scratch("merge");
    let shards = dir.join("shards");
    let shards_s = shards.to_str().unwrap();
    for k in ["1/2", "2/2"] {
        let args = [
            "montecarlo",
            "realistic-winch",
            "--runs",
            "2",
            "--seed",
            "3",
            "--duration-s",
            "600",
            "--shard",
            k,
            "--out",
            shards_s,
            "-q",
        ];
        let out = tether_sim(&args);
        assert_eq!(code(&out), 0, "{}", text(&out.stderr));
        assert!(
            text(&out.stdout).starts_with("NOMINAL: shard"),
            "{}",
            text(&out.stdout)
        );
    }
    let merged = dir.join("merged");
    let a = shards.join("shard-1-of-2.json");
    let b = shards.join("shard-2-of-2.json");
    let merge = tether_sim(&[
        "montecarlo",
        "merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code(&merge), 0, "{}", text(&merge.stderr));
    assert_eq!(
        text(&merge.stdout),
        "NOMINAL: campaign realistic-winch, 2 of 2 runs nominal\n"
    );
    assert!(merged.join("campaign.json").exists());
}

/// Times in summary.json are the decimals they stand for: a run of 2613.9 s ends at
/// 2613.9, not at 26139 × 0.1 = 2613.8999999999996.
#[test]
fn summary_times_are_decimal() {
    let dir = scratch("times");
    let (out, run) = fly(&dir, "r", "raise-apsides", "2613.9", &["-q"]);
    assert_eq!(code(&run), 0);
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"to_s\": 2613.9"), "{summary}");
    assert!(!summary.contains("2613.899"), "{summary}");
}

/// Every figure of a run marks the controller's decisions (the engage at 10 s and the
/// fault raised at boot), and the mode is a named line, not a float code.
#[test]
fn every_figure_marks_the_events() {
    let dir = scratch("markers");
    let (out, run) = fly(&dir, "r", "raise-apsides", "7200", &["-q"]);
    assert_eq!(code(&run), 0);
    for name in ["elements.svg", "tether.svg", "loads.svg", "switching.svg"] {
        let svg = std::fs::read_to_string(out.join(name)).unwrap();
        assert!(svg.contains("mode change (1)"), "{name}");
    }
    let tether = std::fs::read_to_string(out.join("tether.svg")).unwrap();
    // plotters writes each label on a line of its own.
    assert!(tether.contains("\nraise-apsides\n") && tether.contains("\nidle\n"));
}

/// The page of a run stands alone: every image inline (no file or network reference),
/// the outcome first, and `tether-sim report DIR` rebuilds it byte for byte, for a
/// nominal run and for one in safe mode (whose summary did not read back); a folder that
/// is not a run's is refused as invalid input.
#[test]
fn report_page_is_self_contained_and_rebuilt() {
    let dir = scratch("page");
    let (out, run) = fly(&dir, "r", "raise-apsides", "600", &["-q"]);
    assert_eq!(code(&run), 0);
    let page = out.join("report.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(!html.contains("http"), "no network reference");
    assert_eq!(html.matches("<img ").count(), 4);
    assert_eq!(html.matches("src=\"data:image/svg+xml;base64,").count(), 4);
    let outcome = html.find("id=\"outcome\"").unwrap();
    assert!(
        outcome < html.find("<h2>").unwrap(),
        "the outcome comes first"
    );
    std::fs::remove_file(&page).unwrap();
    let rebuilt = tether_sim(&["report", out.to_str().unwrap()]);
    assert_eq!(code(&rebuilt), 0, "{}", text(&rebuilt.stderr));
    assert_eq!(std::fs::read_to_string(&page).unwrap(), html);
    assert_eq!(code(&tether_sim(&["report", dir.to_str().unwrap()])), 3);

    // A departure's summary reads back too (its outcome carries a time).
    let scenario = text(&tether_sim(&["scenario", "raise-apsides"]).stdout);
    let safe = dir.join("safe.toml");
    std::fs::write(
        &safe,
        scenario.replace("tension_max_n = 1.0e9", "tension_max_n = 1.0e-30"),
    )
    .unwrap();
    let (out, run) = fly(&dir, "safe", safe.to_str().unwrap(), "60", &["-q"]);
    assert_eq!(code(&run), 1);
    let page = out.join("report.html");
    let html = std::fs::read_to_string(&page).unwrap();
    std::fs::remove_file(&page).unwrap();
    let rebuilt = tether_sim(&["report", out.to_str().unwrap()]);
    assert_eq!(code(&rebuilt), 0, "{}", text(&rebuilt.stderr));
    assert_eq!(std::fs::read_to_string(&page).unwrap(), html);
    assert!(html.contains("SAFE MODE: entered at"));
}

/// The Chromium binary of Debian's `chromium` package.
const CHROMIUM: &str = "chromium";

/// Runs headless Chromium on a file with `args` before its URL.
fn chromium(args: &[&str], page: &Path) -> Output {
    Command::new(CHROMIUM)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
        ])
        .args(args)
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs: install Debian's chromium (.ci/check does)")
}

/// Opens the page of a nominal run and of a run that went to safe mode in headless
/// Chromium: the outcome text is shown, every image loaded (the page marks each image
/// `loaded` or `broken` once it has loaded), and a screenshot is written beside the page
/// (`report.png`) for a person to look at. Catches a page whose images do not decode
/// (a wrong base64, an SVG Chromium refuses) or that hides its outcome.
#[test]
#[ignore = "needs Debian's chromium: `.ci/check` installs it and runs this with --ignored"]
fn report_page_in_headless_chromium() {
    let dir = scratch("chromium");
    let scenario = text(&tether_sim(&["scenario", "raise-apsides"]).stdout);
    let safe = dir.join("safe.toml");
    let edited = scenario.replace("tension_max_n = 1.0e9", "tension_max_n = 1.0e-30");
    std::fs::write(&safe, edited).unwrap();
    let cases = [
        (
            "raise-apsides",
            "NOMINAL: every commanded maneuver flew as commanded",
        ),
        (safe.to_str().unwrap(), "SAFE MODE: entered at"),
    ];
    for (i, (scenario, outcome)) in cases.iter().enumerate() {
        let (out, _) = fly(&dir, &format!("run{i}"), scenario, "7200", &["-q"]);
        let page = out.join("report.html");
        let images = std::fs::read_to_string(&page)
            .unwrap()
            .matches("<img ")
            .count();
        let dom = chromium(&["--virtual-time-budget=10000", "--dump-dom"], &page);
        let dom = text(&dom.stdout);
        assert!(
            dom.contains("data-images=\"checked\""),
            "the check ran: {dom:.300}"
        );
        assert!(dom.contains(outcome), "{outcome} not shown");
        assert_eq!(
            dom.matches("data-state=\"loaded\"").count(),
            images,
            "{scenario}"
        );
        assert!(!dom.contains("data-state=\"broken\""), "{scenario}");
        let shot = out.join("report.png");
        let arg = format!("--screenshot={}", shot.display());
        chromium(&["--window-size=1200,2400", &arg], &page);
        let png = std::fs::read(&shot).expect("screenshot written");
        assert!(
            png.starts_with(b"\x89PNG") && png.len() > 50_000,
            "{} bytes",
            png.len()
        );
        eprintln!("screenshot: {}", shot.display());
    }
}
