//! Statistics over seeds: mean, sample standard deviation and the half-width of a 95 %
//! confidence interval of the mean from Student's t distribution (`t₀.₉₇₅,ₙ₋₁ · s / √n`),
//! the usual choice for a handful of independent seeds.

/// Mean, spread and interval of a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// Sample size.
    pub n: usize,
    /// Mean (NaN for an empty sample).
    pub mean: f64,
    /// Sample standard deviation (n − 1 in the denominator; 0 for n = 1).
    pub std: f64,
    /// Half-width of the 95 % interval of the mean (0 for n = 1).
    pub ci95: f64,
}

/// Two-sided 97.5 % quantiles of Student's t for 1..=30 degrees of freedom.
const T975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
    2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
    2.052, 2.048, 2.045, 2.042,
];

/// The 97.5 % quantile of Student's t with `df` degrees of freedom (tabulated to 30, then
/// the Cornish–Fisher expansion `z + (z³ + z)/(4 ν) + (5z⁵ + 16z³ + 3z)/(96 ν²)`, within
/// 0.001 of the exact value).
pub fn t975(df: usize) -> f64 {
    match df {
        0 => f64::NAN,
        1..=30 => T975[df - 1],
        _ => {
            let (z, nu) = (1.959_964f64, df as f64);
            z + (z.powi(3) + z) / (4.0 * nu)
                + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * nu * nu)
        }
    }
}

/// The spread of `values` (non-finite values are left out).
pub fn spread(values: &[f64]) -> Spread {
    let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    let n = v.len();
    if n == 0 {
        return Spread {
            n,
            mean: f64::NAN,
            std: f64::NAN,
            ci95: f64::NAN,
        };
    }
    let mean = v.iter().sum::<f64>() / n as f64;
    if n == 1 {
        return Spread {
            n,
            mean,
            std: 0.0,
            ci95: 0.0,
        };
    }
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    let std = var.sqrt();
    Spread {
        n,
        mean,
        std,
        ci95: t975(n - 1) * std / (n as f64).sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_sample() {
        // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sample variance 32/7.
        let s = spread(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(s.n, 8);
        assert!((s.mean - 5.0).abs() < 1e-12);
        assert!((s.std - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
        assert!((s.ci95 - 2.365 * s.std / 8f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn edge_cases() {
        let one = spread(&[3.0]);
        assert_eq!((one.mean, one.std, one.ci95), (3.0, 0.0, 0.0));
        assert!(spread(&[]).mean.is_nan());
        assert_eq!(spread(&[1.0, f64::NAN, 3.0]).n, 2);
        // Two values: t = 12.706, s = √2, half-width = 12.706 · √2 / √2.
        assert!((spread(&[1.0, 3.0]).ci95 - 12.706).abs() < 1e-12);
    }

    #[test]
    fn large_df_approaches_the_normal_quantile() {
        assert!((t975(40) - 2.021).abs() < 1e-3, "{}", t975(40));
        assert!((t975(120) - 1.980).abs() < 1e-3, "{}", t975(120));
        assert!((t975(100_000) - 1.960).abs() < 1e-3);
    }
}
