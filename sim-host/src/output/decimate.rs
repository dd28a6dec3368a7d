//! Long series reduced for drawing: at most
//! [`BUCKETS`](crate::output::decimate::BUCKETS) samples, each the mean of its bucket of x
//! with the bucket's min and max, so a month of 10 s samples draws as fast as an hour and
//! no spike is lost. Points can be pushed one at a time, so a series of any length is
//! reduced in bounded memory.

/// Most samples a decimated series keeps.
pub const BUCKETS: usize = 1_500;

/// One drawn sample: `y` with the envelope `lo..=hi` of the points it stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// x (the bucket's mean x).
    pub x: f64,
    /// y (the bucket's mean y; the point itself when it stands alone).
    pub y: f64,
    /// Smallest y of the bucket.
    pub lo: f64,
    /// Largest y of the bucket.
    pub hi: f64,
}

impl Sample {
    /// A point that stands for itself.
    pub fn exact(x: f64, y: f64) -> Self {
        Self { x, y, lo: y, hi: y }
    }
}

#[derive(Debug, Clone, Copy)]
struct Bucket {
    n: u32,
    x_sum: f64,
    y_sum: f64,
    lo: f64,
    hi: f64,
}

/// Reduces points pushed in any order over a known x range to [`BUCKETS`] samples.
#[derive(Debug, Clone)]
pub struct Decimator {
    x0: f64,
    per_x: f64,
    buckets: Vec<Bucket>,
}

impl Decimator {
    /// A decimator for x in `x0..=x1`.
    pub fn new(x0: f64, x1: f64) -> Self {
        let span = x1 - x0;
        let per_x = if span > 0.0 {
            BUCKETS as f64 / span
        } else {
            0.0
        };
        let empty = Bucket {
            n: 0,
            x_sum: 0.0,
            y_sum: 0.0,
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        };
        Self {
            x0,
            per_x,
            buckets: vec![empty; BUCKETS],
        }
    }

    /// Adds a point (a non-finite y is not drawn and skipped).
    pub fn push(&mut self, x: f64, y: f64) {
        if !(x.is_finite() && y.is_finite()) {
            return;
        }
        let i = (((x - self.x0) * self.per_x) as usize).min(BUCKETS - 1);
        let b = &mut self.buckets[i];
        b.n = b.n.saturating_add(1);
        b.x_sum += x;
        b.y_sum += y;
        b.lo = b.lo.min(y);
        b.hi = b.hi.max(y);
    }

    /// The samples, in x order.
    pub fn finish(self) -> Vec<Sample> {
        self.buckets
            .iter()
            .filter(|b| b.n > 0)
            .map(|b| {
                let n = f64::from(b.n);
                let (x, y) = (b.x_sum / n, b.y_sum / n);
                if b.n == 1 {
                    Sample::exact(x, y)
                } else {
                    Sample {
                        x,
                        y,
                        lo: b.lo,
                        hi: b.hi,
                    }
                }
            })
            .collect()
    }
}

/// The points as drawn: each point itself when there are at most [`BUCKETS`] of them,
/// else their decimation.
pub fn samples(points: &[(f64, f64)]) -> Vec<Sample> {
    if points.len() <= BUCKETS {
        return points.iter().map(|&(x, y)| Sample::exact(x, y)).collect();
    }
    let xs = points.iter().map(|p| p.0).filter(|x| x.is_finite());
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let mut d = Decimator::new(x0, x1);
    for &(x, y) in points {
        d.push(x, y);
    }
    d.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A month of 10 s samples of an oscillation with one spike reduces to at most
    /// `BUCKETS` samples whose envelope still holds the spike and the oscillation's
    /// extremes. Catches a decimation that keeps every n-th point (the spike lost).
    #[test]
    fn decimation_keeps_the_envelope() {
        let n = 30 * 8_640;
        let mut points: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = f64::from(i) * 10.0;
                (t, (t / 95.0).sin())
            })
            .collect();
        points[123_457].1 = -400.0;
        let s = samples(&points);
        assert!(s.len() <= BUCKETS);
        let lo = s.iter().map(|p| p.lo).fold(f64::INFINITY, f64::min);
        let hi = s.iter().map(|p| p.hi).fold(f64::NEG_INFINITY, f64::max);
        assert!((lo + 400.0).abs() < 1e-12, "{lo}");
        assert!(hi > 0.999_9, "{hi}");
        let few = samples(&points[..10]);
        assert_eq!(few[3], Sample::exact(30.0, (30.0_f64 / 95.0).sin()));
    }
}
