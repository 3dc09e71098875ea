//! A fixed-size log-scale histogram of planner times: the mean and the maximum exactly,
//! percentiles to within one bin (1 %), in constant memory however long the run.

/// Bins grow by this ratio.
const RATIO: f64 = 1.01;
/// The lower edge of the first bin (ms); smaller times land in it.
const LOWEST_MS: f64 = 1e-4;
/// Bins from 0.1 µs to 10 s: ln(1e8) / ln(1.01) ≈ 1851.
const BINS: usize = 1852;

/// Planner times (ms).
#[derive(Clone, Debug)]
pub struct TimeHistogram {
    counts: Box<[u32; BINS]>,
    n: u64,
    sum: f64,
    max: f64,
}

impl Default for TimeHistogram {
    fn default() -> Self {
        Self {
            counts: Box::new([0; BINS]),
            n: 0,
            sum: 0.0,
            max: 0.0,
        }
    }
}

impl TimeHistogram {
    /// Adds one time (ms).
    pub fn add(&mut self, ms: f64) {
        let bin = if ms > LOWEST_MS {
            ((ms / LOWEST_MS).ln() / RATIO.ln()) as usize
        } else {
            0
        };
        self.counts[bin.min(BINS - 1)] += 1;
        self.n += 1;
        self.sum += ms;
        self.max = self.max.max(ms);
    }

    /// Number of times added.
    pub fn len(&self) -> u64 {
        self.n
    }

    /// Whether none was added.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The sum of the times (ms).
    pub fn sum(&self) -> f64 {
        self.sum
    }

    /// The largest time (ms).
    pub fn max(&self) -> f64 {
        self.max
    }

    /// The `q`-quantile (upper edge of its bin, capped at the maximum); 0 when empty.
    pub fn quantile(&self, q: f64) -> f64 {
        if self.n == 0 {
            return 0.0;
        }
        let rank = ((self.n - 1) as f64 * q).round() as u64;
        let mut seen = 0u64;
        for (bin, &c) in self.counts.iter().enumerate() {
            seen += c as u64;
            if seen > rank {
                return (LOWEST_MS * RATIO.powi(bin as i32 + 1)).min(self.max);
            }
        }
        self.max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_are_within_one_percent() {
        let mut h = TimeHistogram::default();
        // 1000 times 0.001 … 1.000 ms: the exact 99th percentile (rank 989) is 0.990 ms.
        for i in 1..=1000 {
            h.add(i as f64 * 1e-3);
        }
        let p99 = h.quantile(0.99);
        assert!((p99 / 0.990 - 1.0).abs() <= 0.01, "p99 {p99}");
        assert_eq!(h.max(), 1.0);
        assert!((h.sum() / h.len() as f64 - 0.5005).abs() < 1e-12);
        assert_eq!(h.quantile(1.0), 1.0, "capped at the maximum");
    }

    #[test]
    fn extremes_land_in_the_end_bins() {
        let mut h = TimeHistogram::default();
        h.add(0.0);
        h.add(1e9);
        assert_eq!(h.len(), 2);
        assert_eq!(h.quantile(0.0), LOWEST_MS * RATIO);
        assert_eq!(TimeHistogram::default().quantile(0.99), 0.0);
    }
}
