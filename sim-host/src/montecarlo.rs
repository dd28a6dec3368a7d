//! Monte Carlo campaigns: dispersed runs on all cores, split into shards for batch systems.
//!
//! A campaign is (scenario, number of runs N, campaign seed S). Run i (0-based) flies the
//! scenario with its dispersions drawn from a ChaCha stream seeded by (S, i) and its own
//! sensor seed derived the same way, so any run can be repeated alone and the result of
//! a campaign does not depend on how it was split or how many threads ran it. `--shard
//! K/N` runs the indices i ≡ K−1 (mod N); `montecarlo merge` joins shard files after
//! checking they belong to one campaign and cover every run exactly once. Distribution
//! itself is left to the batch system (a Slurm job array, a Kubernetes indexed Job): each
//! array task runs one shard.

use crate::output::report::Summary;
use crate::scenario::Scenario;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Which part of a campaign this process runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based index of this shard.
    pub index: u32,
    /// Number of shards.
    pub count: u32,
}

impl Shard {
    /// The whole campaign in one process.
    pub const WHOLE: Self = Self { index: 1, count: 1 };

    /// Parses `K/N` with 1 ≤ K ≤ N.
    ///
    /// # Errors
    /// [`CampaignError::BadShard`] for anything else.
    pub fn parse(text: &str) -> Result<Self, CampaignError> {
        let bad = || CampaignError::BadShard(text.to_owned());
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let index: u32 = k.trim().parse().map_err(|_| bad())?;
        let count: u32 = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// The run indices of this shard among `runs`.
    pub fn runs(&self, runs: u32) -> impl Iterator<Item = u32> + use<> {
        let (first, step) = (self.index - 1, self.count);
        (first..runs).step_by(step as usize)
    }
}

/// Why a campaign or a merge was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum CampaignError {
    /// `--shard` is not `K/N` with 1 ≤ K ≤ N.
    BadShard(String),
    /// Shard files of different campaigns (scenario, runs or seed differ).
    Mismatch(String),
    /// A run is missing or present twice after merging.
    Coverage(String),
}

impl fmt::Display for CampaignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BadShard(s) => write!(f, "--shard `{s}`: expected K/N with 1 ≤ K ≤ N"),
            Self::Mismatch(s) => write!(f, "shards of different campaigns: {s}"),
            Self::Coverage(s) => write!(f, "incomplete campaign: {s}"),
        }
    }
}

impl std::error::Error for CampaignError {}

/// The seed of run `run` of a campaign seeded `seed` (SplitMix64 of the pair).
pub fn run_seed(seed: u64, run: u32) -> u64 {
    let mut z = seed ^ (u64::from(run).wrapping_add(1)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The scenario of run `run`: dispersions drawn from its own stream, its own sensor seed.
pub fn dispersed(base: &Scenario, seed: u64, run: u32) -> Scenario {
    let run_seed = run_seed(seed, run);
    let mut rng = ChaCha8Rng::seed_from_u64(run_seed);
    let mut draw = |sigma: f64| {
        if sigma > 0.0 {
            Normal::new(0.0, sigma).map_or(0.0, |n| n.sample(&mut rng))
        } else {
            0.0
        }
    };
    let d = base.dispersions;
    let mut s = base.clone();
    s.seed = run_seed;
    s.tether.spin_rate_rad_s += draw(d.spin_rate_rad_s);
    s.tether.spin_angle_rad += draw(d.spin_angle_rad);
    s.orbit.true_anomaly_rad += draw(d.true_anomaly_rad);
    s.sensors.alpha_noise_rad = (s.sensors.alpha_noise_rad + draw(d.alpha_noise_rad)).max(0.0);
    s.winch.rate_max_m_s *= (1.0 + draw(d.winch_rate_fraction)).max(0.1);
    s
}

/// What one run of a campaign produced: its summary, or why it could not fly.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RunResult {
    /// Run index in the campaign, 0-based.
    pub run: u32,
    /// The run's seed (its dispersions and sensor noise derive from it; fly the run
    /// alone with `tether-sim run NAME --campaign-seed S --campaign-run K`).
    pub seed: u64,
    /// The run's summary, when it flew.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub summary: Option<Summary>,
    /// Why the run could not fly (a dispersed value refused, a plant refused), when it
    /// did not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failed: Option<String>,
}

impl RunResult {
    /// The outcome kind counted for the campaign (`failed` for a run that did not fly).
    pub fn kind(&self) -> &'static str {
        self.summary.as_ref().map_or("failed", |s| s.outcome.kind())
    }

    /// Whether the run flew as commanded.
    pub fn is_nominal(&self) -> bool {
        self.summary
            .as_ref()
            .is_some_and(|s| s.outcome.is_nominal())
    }

    /// Whether a signal stopped the run (it is not kept: a resumed campaign flies it again).
    pub fn is_interrupted(&self) -> bool {
        self.kind() == "interrupted"
    }
}

/// A shard's results, as written to `shard-K-of-N.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ShardResult {
    /// The `tether-sim` that wrote it: version and commit ([`crate::VERSION`]).
    #[serde(default)]
    pub version: String,
    /// Scenario name.
    pub scenario: String,
    /// Fingerprint of the resolved scenario text (FNV-1a, hex): shards must agree.
    pub scenario_fingerprint: String,
    /// Runs in the whole campaign.
    pub runs: u32,
    /// Campaign seed.
    pub seed: u64,
    /// Which shard this is.
    pub shard: Shard,
    /// One result per run of the shard, in run order.
    pub outcomes: Vec<RunResult>,
}

/// The campaign a run store belongs to (`runs/campaign.json`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Eq)]
struct StoreId {
    scenario_fingerprint: String,
    runs: u32,
    seed: u64,
}

/// Finished runs of one campaign kept on disk as they finish (`OUT/runs/run-K.json`,
/// each written atomically), so an interrupted campaign resumes where it stopped.
#[derive(Debug)]
pub struct RunStore {
    dir: std::path::PathBuf,
}

/// Why a run store could not be used.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The folder holds runs of another campaign.
    #[error(
        "{0}: holds runs of another campaign (scenario, runs or seed differ): use another --out"
    )]
    OtherCampaign(std::path::PathBuf),
    /// A file could not be read, parsed or written.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: std::path::PathBuf,
        /// What went wrong.
        message: String,
    },
}

impl RunStore {
    /// Opens (or creates) the store of campaign (`fingerprint`, `runs`, `seed`) in
    /// `out/runs`.
    ///
    /// # Errors
    /// [`StoreError::OtherCampaign`] when it holds another campaign's runs, or
    /// [`StoreError::File`].
    pub fn open(
        out: &std::path::Path,
        fingerprint: &str,
        runs: u32,
        seed: u64,
    ) -> Result<Self, StoreError> {
        let dir = out.join("runs");
        let file_error = |path: &std::path::Path| {
            let path = path.to_owned();
            move |e: std::io::Error| StoreError::File {
                path,
                message: e.to_string(),
            }
        };
        std::fs::create_dir_all(&dir).map_err(file_error(&dir))?;
        let id = StoreId {
            scenario_fingerprint: fingerprint.to_owned(),
            runs,
            seed,
        };
        let id_path = dir.join("campaign.json");
        match std::fs::read_to_string(&id_path) {
            Ok(text) => {
                let found: Option<StoreId> = serde_json::from_str(&text).ok();
                if found.as_ref() != Some(&id) {
                    return Err(StoreError::OtherCampaign(dir));
                }
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                let text = serde_json::to_string_pretty(&id).unwrap_or_default();
                crate::output::output_folder::write_atomically(&id_path, text.as_bytes())
                    .map_err(file_error(&id_path))?;
            }
            Err(e) => return Err(file_error(&id_path)(e)),
        }
        Ok(Self { dir })
    }

    /// The store's folder.
    pub fn path(&self) -> &std::path::Path {
        &self.dir
    }

    fn file(&self, run: u32) -> std::path::PathBuf {
        self.dir.join(format!("run-{run:06}.json"))
    }

    /// The kept results among `indices`.
    ///
    /// # Errors
    /// [`StoreError::File`] for a kept file that does not parse.
    pub fn load(&self, indices: &[u32]) -> Result<Vec<RunResult>, StoreError> {
        let mut out = Vec::new();
        for &run in indices {
            let path = self.file(run);
            let Ok(text) = std::fs::read_to_string(&path) else {
                continue;
            };
            let result: RunResult = serde_json::from_str(&text).map_err(|e| StoreError::File {
                path: path.clone(),
                message: e.to_string(),
            })?;
            out.push(result);
        }
        Ok(out)
    }

    /// Keeps one finished run.
    ///
    /// # Errors
    /// [`StoreError::File`] when it cannot be written.
    pub fn keep(&self, result: &RunResult) -> Result<(), StoreError> {
        let path = self.file(result.run);
        let text = serde_json::to_string(result).map_err(|e| StoreError::File {
            path: path.clone(),
            message: e.to_string(),
        })?;
        crate::output::output_folder::write_atomically(&path, text.as_bytes()).map_err(|e| {
            StoreError::File {
                path,
                message: e.to_string(),
            }
        })
    }
}

/// Percentiles of one outcome quantity over the campaign.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Spread {
    /// Runs that produced the quantity.
    pub n: usize,
    /// Smallest value.
    pub min: f64,
    /// 5th percentile.
    pub p05: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest value.
    pub max: f64,
}

impl Spread {
    /// Percentiles by linear interpolation between order statistics; `None` if empty.
    pub fn of(mut values: Vec<f64>) -> Option<Self> {
        values.retain(|v| v.is_finite());
        values.sort_by(f64::total_cmp);
        let n = values.len();
        let at = |q: f64| {
            let pos = q * (n - 1) as f64;
            let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
            let w = pos - lo as f64;
            values[lo] * (1.0 - w) + values[hi] * w
        };
        (n > 0).then(|| Self {
            n,
            min: at(0.0),
            p05: at(0.05),
            p50: at(0.5),
            p95: at(0.95),
            max: at(1.0),
        })
    }
}

/// A run that could not fly, named so it can be repeated alone.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct FailedRun {
    /// Run index, 0-based.
    pub run: u32,
    /// Its seed.
    pub seed: u64,
    /// Why it could not fly.
    pub error: String,
}

/// The campaign summary: runs counted by outcome, and percentiles of the rates per
/// outcome (a stopped law's rates are not mixed with nominal ones).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CampaignSummary {
    /// Scenario name.
    pub scenario: String,
    /// Runs in the campaign.
    pub runs: u32,
    /// Campaign seed.
    pub seed: u64,
    /// Runs by outcome kind (`nominal`, `law-stopped`, `safe-mode`, …, `failed`).
    pub outcomes: std::collections::BTreeMap<String, u32>,
    /// Runs that could not fly, with index and seed.
    pub failed: Vec<FailedRun>,
    /// Percentiles by outcome kind, then by quantity name (`a_m_per_h`, `e_per_day`, ...).
    pub spreads: std::collections::BTreeMap<String, std::collections::BTreeMap<String, Spread>>,
}

impl CampaignSummary {
    /// Whether every run flew as commanded.
    pub fn all_nominal(&self) -> bool {
        self.outcomes.keys().all(|k| k == "nominal")
    }
}

/// The campaign as a table for people: outcome counts first, then percentiles per
/// outcome, then the runs that failed.
pub fn campaign_table(summary: &CampaignSummary) -> String {
    let mut out = format!(
        "campaign {} ({} runs, seed {})\n",
        summary.scenario, summary.runs, summary.seed
    );
    for (kind, n) in &summary.outcomes {
        out += &format!("  {kind:<18}{n:>6} runs\n");
    }
    for (kind, spreads) in &summary.spreads {
        out += &format!(
            "{:<32}{:>6}{:>14}{:>14}{:>14}\n",
            format!("{kind}: quantity"),
            "n",
            "p05",
            "p50",
            "p95"
        );
        for (name, s) in spreads {
            out += &format!(
                "{name:<32}{:>6}{:>14.4e}{:>14.4e}{:>14.4e}\n",
                s.n, s.p05, s.p50, s.p95
            );
        }
    }
    for f in &summary.failed {
        out += &format!("failed: run {} (seed {}): {}\n", f.run, f.seed, f.error);
    }
    out
}

/// FNV-1a 64 of a text, as hex: a cheap fingerprint to match shards of one campaign.
pub fn fingerprint(text: &str) -> String {
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{hash:016x}")
}

/// Runs `indices` on every core with `fly`, calling `done` with each result as it
/// finishes, and returns the results in run order whatever the scheduling. A run whose
/// `fly` fails is a failed run (named by index and seed); the campaign goes on. Once
/// `interrupt` is set no new run starts.
pub fn run_parallel(
    base: &Scenario,
    seed: u64,
    indices: &[u32],
    fly: &(dyn Fn(&Scenario) -> Result<Summary, String> + Sync),
    done: &(dyn Fn(&RunResult) + Sync),
    interrupt: &std::sync::atomic::AtomicBool,
) -> Vec<RunResult> {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let results = Mutex::new(Vec::with_capacity(indices.len()));
    let workers = std::thread::available_parallelism()
        .map_or(1, usize::from)
        .min(indices.len().max(1));
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                while !interrupt.load(Ordering::Relaxed)
                    && let Some(&run) = indices.get(next.fetch_add(1, Ordering::Relaxed))
                {
                    let scenario = dispersed(base, seed, run);
                    let (summary, failed) = match fly(&scenario) {
                        Ok(summary) => (Some(summary), None),
                        Err(error) => (None, Some(error)),
                    };
                    let result = RunResult {
                        run,
                        seed: scenario.seed,
                        summary,
                        failed,
                    };
                    done(&result);
                    results.lock().map(|mut r| r.push(result)).ok();
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap_or_default();
    results.sort_by_key(|r| r.run);
    results
}

/// Joins shard results into one campaign summary, after checking they belong together and
/// cover every run exactly once.
///
/// # Errors
/// [`CampaignError::Mismatch`] or [`CampaignError::Coverage`].
pub fn merge(shards: &[ShardResult]) -> Result<CampaignSummary, CampaignError> {
    let first = shards
        .first()
        .ok_or_else(|| CampaignError::Coverage("no shard files".into()))?;
    for s in shards {
        // Another build may fly another controller or plant: its runs are not this
        // campaign's, even with the same scenario and seed.
        if s.version != first.version {
            return Err(CampaignError::Mismatch(format!(
                "shard {}/{} was written by tether-sim {}, shard {}/{} by {}",
                s.shard.index,
                s.shard.count,
                s.version,
                first.shard.index,
                first.shard.count,
                first.version
            )));
        }
        if (s.scenario_fingerprint.as_str(), s.runs, s.seed)
            != (first.scenario_fingerprint.as_str(), first.runs, first.seed)
        {
            return Err(CampaignError::Mismatch(format!(
                "shard {}/{} has scenario {} ({}), {} runs, seed {}; shard {}/{} has {} ({}), {} runs, seed {}",
                s.shard.index,
                s.shard.count,
                s.scenario,
                s.scenario_fingerprint,
                s.runs,
                s.seed,
                first.shard.index,
                first.shard.count,
                first.scenario,
                first.scenario_fingerprint,
                first.runs,
                first.seed
            )));
        }
    }
    let mut outcomes: Vec<&RunResult> = shards.iter().flat_map(|s| s.outcomes.iter()).collect();
    outcomes.sort_by_key(|o| o.run);
    for (expected, o) in (0..first.runs).zip(outcomes.iter()) {
        if o.run != expected {
            return Err(CampaignError::Coverage(format!(
                "run {expected} missing or duplicated"
            )));
        }
    }
    if outcomes.len() != first.runs as usize {
        return Err(CampaignError::Coverage(format!(
            "{} runs found, {} expected",
            outcomes.len(),
            first.runs
        )));
    }
    Ok(summarize(
        &first.scenario,
        first.runs,
        first.seed,
        &outcomes,
    ))
}

/// Outcome counts and, per outcome kind, percentiles of the rates.
pub fn summarize(scenario: &str, runs: u32, seed: u64, results: &[&RunResult]) -> CampaignSummary {
    use std::collections::BTreeMap;
    let mut outcomes = BTreeMap::new();
    for r in results {
        *outcomes.entry(r.kind().to_owned()).or_insert(0) += 1;
    }
    let named: [(&str, crate::output::report::RateOf); 4] = [
        ("a_m_per_h", |r| r.a_m_per_h),
        ("e_per_day", |r| r.e_per_day),
        ("omega_deg_per_s", |r| r.omega_deg_per_s),
        ("spin_momentum_per_orbit_m2_s", |r| {
            r.spin_momentum_per_orbit_m2_s
        }),
    ];
    let mut spreads = BTreeMap::new();
    for kind in outcomes.keys() {
        let of_kind: Vec<&Summary> = results
            .iter()
            .filter(|r| r.kind() == kind)
            .filter_map(|r| r.summary.as_ref())
            .collect();
        let mut by_name = BTreeMap::new();
        for (name, get) in named {
            let values = of_kind
                .iter()
                .filter_map(|s| s.rates_full.as_ref().and_then(get))
                .collect();
            if let Some(spread) = Spread::of(values) {
                by_name.insert(name.to_owned(), spread);
            }
        }
        if !by_name.is_empty() {
            spreads.insert(kind.clone(), by_name);
        }
    }
    let failed = results
        .iter()
        .filter_map(|r| {
            r.failed.as_ref().map(|error| FailedRun {
                run: r.run,
                seed: r.seed,
                error: error.clone(),
            })
        })
        .collect();
    CampaignSummary {
        scenario: scenario.to_owned(),
        runs,
        seed,
        outcomes,
        failed,
        spreads,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::report::Rates;

    #[test]
    fn shard_parsing_accepts_k_of_n_only() {
        assert_eq!(Shard::parse("3/8").unwrap(), Shard { index: 3, count: 8 });
        for bad in ["0/4", "5/4", "3", "a/b", "1/0"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    /// Shards partition the runs: every index exactly once whatever the split.
    #[test]
    fn shards_partition_the_runs() {
        for count in 1..6 {
            let mut all: Vec<u32> = (1..=count)
                .flat_map(|k| Shard { index: k, count }.runs(17))
                .collect();
            all.sort_unstable();
            assert_eq!(all, (0..17).collect::<Vec<_>>(), "{count} shards");
        }
    }

    /// Run seeds differ between runs and do not depend on the shard.
    #[test]
    fn run_seeds_are_distinct() {
        let seeds: std::collections::BTreeSet<u64> = (0..1000).map(|i| run_seed(7, i)).collect();
        assert_eq!(seeds.len(), 1000);
    }

    #[test]
    fn spread_percentiles_interpolate() {
        let s = Spread::of((0..=100).map(f64::from).collect()).unwrap();
        assert!(
            (s.p05 - 5.0).abs() < 1e-12
                && (s.p50 - 50.0).abs() < 1e-12
                && (s.p95 - 95.0).abs() < 1e-12
        );
        assert!(Spread::of(vec![f64::NAN]).is_none());
    }

    fn outcome(run: u32, a: f64) -> RunResult {
        let rates = Rates {
            a_m_per_h: Some(a),
            e_per_day: None,
            omega_deg_per_s: None,
            spin_momentum_per_orbit_m2_s: None,
        };
        RunResult {
            run,
            seed: run_seed(1, run),
            failed: None,
            summary: Some(Summary {
                version: crate::VERSION.into(),
                scenario: "s".into(),
                seed: 1,
                duration_s: 1.0,
                ticks: 10,
                outcome: crate::outcome::Outcome::Nominal,
                timeline: Vec::new(),
                telecommands_not_sent: Vec::new(),
                compared_span_s: None,
                averaged_schedules: Vec::new(),
                initial: None,
                final_: None,
                rates_full: Some(rates),
                rates_averaged: None,
                commands: Default::default(),
                reasons: Default::default(),
                expected_efficiency: None,
                length_overrides: 0,
                faults_injected: 0,
                conservation: None,
                wall_time_s: 0.0,
            }),
        }
    }

    fn shard(index: u32, count: u32, runs: u32, fingerprint: &str) -> ShardResult {
        let s = Shard { index, count };
        ShardResult {
            version: crate::VERSION.into(),
            scenario: "s".into(),
            scenario_fingerprint: fingerprint.into(),
            runs,
            seed: 1,
            shard: s,
            outcomes: s.runs(runs).map(|r| outcome(r, f64::from(r))).collect(),
        }
    }

    /// Shard files are JSON: reading them back gives the same campaign bit for bit (this
    /// needs serde_json's exact float parsing; without it the last digit of a percentile
    /// differed between a sharded and a whole campaign).
    #[test]
    fn shard_files_round_trip_exactly() {
        let mut s = shard(1, 1, 9, "x");
        for (i, o) in s.outcomes.iter_mut().enumerate() {
            let rates = o.summary.as_mut().unwrap().rates_full.as_mut().unwrap();
            rates.a_m_per_h = Some(1.2018259528919483e-7 * (1.0 + i as f64 / 7.0));
        }
        let back: ShardResult = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
        assert_eq!(merge(&[back]).unwrap(), merge(&[s]).unwrap());
    }

    /// Two shards of one campaign merge into the same percentiles as the whole campaign;
    /// a missing shard, one of another campaign or one written by another build is refused.
    #[test]
    fn merge_checks_coverage_and_campaign() {
        let whole = merge(&[shard(1, 1, 9, "x")]).unwrap();
        let split = merge(&[shard(2, 2, 9, "x"), shard(1, 2, 9, "x")]).unwrap();
        assert_eq!(whole, split);
        assert!(matches!(
            merge(&[shard(1, 2, 9, "x")]),
            Err(CampaignError::Coverage(_))
        ));
        assert!(matches!(
            merge(&[shard(1, 2, 9, "x"), shard(2, 2, 9, "y")]),
            Err(CampaignError::Mismatch(_))
        ));
        assert!(matches!(
            merge(&[shard(1, 2, 9, "x"), shard(1, 2, 9, "x")]),
            Err(CampaignError::Coverage(_))
        ));
        let mut other_build = shard(2, 2, 9, "x");
        other_build.version = "0.0.9 (commit 0123456789ab)".into();
        assert!(matches!(
            merge(&[shard(1, 2, 9, "x"), other_build]),
            Err(CampaignError::Mismatch(m)) if m.contains("0.0.9")
        ));
    }
}
