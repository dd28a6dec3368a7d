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

use crate::report::Summary;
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

/// What one run of a campaign produced.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Outcome {
    /// Run index in the campaign, 0-based.
    pub run: u32,
    /// The run's seed (repeat it with `tether-sim run --seed`).
    pub seed: u64,
    /// The run's summary.
    pub summary: Summary,
}

/// A shard's results, as written to `shard-K-of-N.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ShardResult {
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
    /// One outcome per run of the shard, in run order.
    pub outcomes: Vec<Outcome>,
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

/// The campaign summary: percentiles of the outcome rates.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CampaignSummary {
    /// Scenario name.
    pub scenario: String,
    /// Runs in the campaign.
    pub runs: u32,
    /// Campaign seed.
    pub seed: u64,
    /// Runs that ended before their duration (surface, fault), by end reason.
    pub ended: std::collections::BTreeMap<String, u32>,
    /// Percentiles by quantity name (`a_m_per_h`, `e_per_day`, ...).
    pub spreads: std::collections::BTreeMap<String, Spread>,
}

/// FNV-1a 64 of a text, as hex: a cheap fingerprint to match shards of one campaign.
pub fn fingerprint(text: &str) -> String {
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{hash:016x}")
}

/// Runs `indices` on every core with `fly`, returning outcomes in run order whatever the
/// scheduling.
pub fn run_parallel<E: Send>(
    base: &Scenario,
    seed: u64,
    indices: &[u32],
    fly: &(dyn Fn(&Scenario) -> Result<Summary, E> + Sync),
) -> Result<Vec<Outcome>, E> {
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
                while let Some(&run) = indices.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let scenario = dispersed(base, seed, run);
                    let outcome = fly(&scenario).map(|summary| Outcome {
                        run,
                        seed: scenario.seed,
                        summary,
                    });
                    results.lock().map(|mut r| r.push((run, outcome))).ok();
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap_or_default();
    results.sort_by_key(|(run, _)| *run);
    results.into_iter().map(|(_, outcome)| outcome).collect()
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
    let mut outcomes: Vec<&Outcome> = shards.iter().flat_map(|s| s.outcomes.iter()).collect();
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

/// Percentiles of the rates over the outcomes.
pub fn summarize(scenario: &str, runs: u32, seed: u64, outcomes: &[&Outcome]) -> CampaignSummary {
    let mut ended = std::collections::BTreeMap::new();
    for o in outcomes {
        *ended.entry(o.summary.ended.clone()).or_insert(0) += 1;
    }
    let quantity = |get: fn(&crate::report::Rates) -> Option<f64>| {
        Spread::of(
            outcomes
                .iter()
                .filter_map(|o| o.summary.rates_full.as_ref().and_then(get))
                .collect(),
        )
    };
    let mut spreads = std::collections::BTreeMap::new();
    let named: [(&str, crate::report::RateOf); 4] = [
        ("a_m_per_h", |r| r.a_m_per_h),
        ("e_per_day", |r| r.e_per_day),
        ("omega_deg_per_s", |r| r.omega_deg_per_s),
        ("spin_momentum_per_orbit_m2_s", |r| {
            r.spin_momentum_per_orbit_m2_s
        }),
    ];
    for (name, get) in named {
        if let Some(spread) = quantity(get) {
            spreads.insert(name.to_owned(), spread);
        }
    }
    CampaignSummary {
        scenario: scenario.to_owned(),
        runs,
        seed,
        ended,
        spreads,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::Rates;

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

    fn outcome(run: u32, a: f64) -> Outcome {
        let rates = Rates {
            a_m_per_h: Some(a),
            e_per_day: None,
            omega_deg_per_s: None,
            spin_momentum_per_orbit_m2_s: None,
        };
        Outcome {
            run,
            seed: run_seed(1, run),
            summary: Summary {
                scenario: "s".into(),
                seed: 1,
                duration_s: 1.0,
                ticks: 10,
                ended: "completed".into(),
                initial: None,
                final_: None,
                rates_full: Some(rates),
                rates_averaged: None,
                commands: Default::default(),
                reasons: Default::default(),
                expected_efficiency: None,
                faults_injected: 0,
                conservation: None,
                wall_time_s: 0.0,
            },
        }
    }

    fn shard(index: u32, count: u32, runs: u32, fingerprint: &str) -> ShardResult {
        let s = Shard { index, count };
        ShardResult {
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
            let rates = o.summary.rates_full.as_mut().unwrap();
            rates.a_m_per_h = Some(1.2018259528919483e-7 * (1.0 + i as f64 / 7.0));
        }
        let back: ShardResult = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
        assert_eq!(merge(&[back]).unwrap(), merge(&[s]).unwrap());
    }

    /// Two shards of one campaign merge into the same percentiles as the whole campaign;
    /// a missing shard or one of another campaign is refused.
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
    }
}
