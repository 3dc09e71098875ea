//! The RQL critic on synthetic data with a known Q-function, its bounds, and the monotone
//! TD residual of each update.

use quadlab::control::critic::{CriticSettings, Diagonal, NZ};

/// A deterministic pseudo-random number in [-1, 1].
fn noise(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed as f64 / u64::MAX as f64) * 2.0 - 1.0
}

/// 15 independent closed-loop channels `z_{k+1,i} = a_i z_{k,i}` (a fixed linear policy on
/// a linear system) with cost `r = Σ p_i z_i²`: the exact Q is diagonal with
/// `w_i = p_i / (1 − γ a_i²)`. Channel scales span 1e-2 … 1e2 like angles and forces do.
struct Synthetic {
    a: [f64; NZ],
    p: [f64; NZ],
    scale: [f64; NZ],
}

impl Synthetic {
    fn new() -> Self {
        Self::spanning(4.0)
    }

    /// Channel scales spanning `decades` orders of magnitude around 1.
    fn spanning(decades: f64) -> Self {
        Self {
            a: std::array::from_fn(|i| 0.5 + 0.03 * i as f64),
            p: std::array::from_fn(|i| 1.0 + (i % 4) as f64),
            scale: std::array::from_fn(|i| {
                10f64.powf(decades * (i as f64 / (NZ - 1) as f64 - 0.5))
            }),
        }
    }

    fn true_weights(&self, gamma: f64) -> [f64; NZ] {
        std::array::from_fn(|i| self.p[i] / (1.0 - gamma * self.a[i] * self.a[i]))
    }

    fn cost(&self, z: &[f64; NZ]) -> f64 {
        (0..NZ).map(|i| self.p[i] * z[i] * z[i]).sum()
    }

    /// Feeds one chain of `len` samples from a random start.
    fn feed(&self, critic: &mut Diagonal, seed: &mut u64, len: usize) {
        let mut z: [f64; NZ] = std::array::from_fn(|i| noise(seed) * self.scale[i]);
        critic.observe_first(&z, self.cost(&z));
        for _ in 1..len {
            z = std::array::from_fn(|i| self.a[i] * z[i]);
            critic.observe(&z, self.cost(&z));
        }
    }
}

fn settings(gamma: f64) -> CriticSettings {
    CriticSettings {
        gamma,
        lambda: 1e-6,
        w_max: 1e9,
        warmup: 10,
        buffer: 500,
        floor_at_running_cost: false,
        ..CriticSettings::default()
    }
}

#[test]
fn the_critic_converges_to_the_known_q_function() {
    let sys = Synthetic::new();
    let gamma = 0.9;
    let mut critic = Diagonal::new(settings(gamma), [1.0; NZ], [0.0; NZ]);
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    for _ in 0..300 {
        sys.feed(&mut critic, &mut seed, 12);
        for _ in 0..3 {
            critic.update();
        }
    }
    let truth = sys.true_weights(gamma);
    for i in 0..NZ {
        let rel = (critic.weights()[i] - truth[i]).abs() / truth[i];
        assert!(
            rel < 0.05,
            "w[{i}] = {} vs {} ({:.1} %)",
            critic.weights()[i],
            truth[i],
            rel * 100.0
        );
    }
    assert!(critic.report().updates > 500);
    // 500 samples in the buffer; chain starts are not transitions.
    assert!(
        critic.transitions() > 450 && critic.transitions() <= 500,
        "{}",
        critic.transitions()
    );
}

#[test]
fn bounds_hold_and_each_update_lowers_the_td_loss() {
    let sys = Synthetic::new();
    let gamma = 0.9;
    // Upper bounds below some true weights, lower bounds above others: both bind.
    let s = CriticSettings {
        w_max: 10.0,
        w_min: 1.5,
        ..settings(gamma)
    };
    let mut critic = Diagonal::new(s, [2.0; NZ], [0.0; NZ]);
    let mut seed = 42u64;
    let mut binding_hi = false;
    let mut binding_lo = false;
    for _ in 0..100 {
        sys.feed(&mut critic, &mut seed, 12);
        let before = *critic.weights();
        let loss_before = critic.td_loss(&before, &before);
        if !critic.update() {
            continue;
        }
        let after = *critic.weights();
        for (i, w) in after.iter().enumerate() {
            assert!((1.5..=10.0).contains(w), "w[{i}] = {w} outside [1.5, 10]");
            binding_hi |= (*w - 10.0).abs() < 1e-9;
            binding_lo |= (*w - 1.5).abs() < 1e-9;
        }
        let loss_after = critic.td_loss(&after, &before);
        assert!(
            loss_after <= loss_before * (1.0 + 1e-12) + 1e-300,
            "TD loss rose: {loss_before} -> {loss_after}"
        );
    }
    assert!(
        binding_hi && binding_lo,
        "both bounds should bind in this set-up: {:?}",
        critic.weights()
    );
}

#[test]
fn no_update_during_warm_up() {
    let sys = Synthetic::new();
    let mut critic = Diagonal::new(settings(0.9), [3.0; NZ], [0.0; NZ]);
    let mut seed = 7u64;
    sys.feed(&mut critic, &mut seed, 5);
    assert_eq!(critic.transitions(), 4);
    assert!(!critic.update());
    assert_eq!(critic.weights(), &[3.0; NZ]);
}

/// The largest relative weight difference between a critic on running sums and one whose
/// sums are recomputed from the buffer before every update, over 200 chains of 12 through a
/// buffer of 500 (so eviction runs), and the largest TD-residual difference.
fn incremental_against_afresh(sys: &Synthetic) -> (f64, f64) {
    let mut fast = Diagonal::new(settings(0.9), [2.0; NZ], [0.0; NZ]);
    let mut exact = fast.clone();
    let (mut s1, mut s2) = (11u64, 11u64);
    let (mut worst_w, mut worst_r) = (0.0f64, 0.0f64);
    for _ in 0..200 {
        sys.feed(&mut fast, &mut s1, 12);
        sys.feed(&mut exact, &mut s2, 12);
        exact.resum();
        assert_eq!(fast.update(), exact.update());
        for (a, b) in fast.weights().iter().zip(exact.weights()) {
            worst_w = worst_w.max((a - b).abs() / b.abs());
        }
        let (ra, rb) = (fast.report().td_residual, exact.report().td_residual);
        worst_r = worst_r.max((ra - rb).abs());
    }
    assert!(fast.report().updates > 150);
    (worst_w, worst_r)
}

#[test]
fn the_incremental_refit_gives_the_weights_of_a_refit_over_the_whole_buffer() {
    // Channels of one scale, and scales over 4 decades (features over 8, as angles² beside
    // newtons²): with compensated running sums the two agree to 1e-9 even where the normal
    // equations are badly conditioned (plain running sums differed by 4e-8 and 5e-6).
    for decades in [0.0, 4.0] {
        let (w, r) = incremental_against_afresh(&Synthetic::spanning(decades));
        assert!(
            w <= 1e-9,
            "{decades} decades: relative weight difference {w:e}"
        );
        assert!(r <= 1e-9, "{decades} decades: TD residual difference {r:e}");
    }
}

#[test]
fn unit_aware_bounds_cap_each_weight_at_a_multiple_of_its_running_weight() {
    // True weights p / (1 − γ a²) are 1.3–40× p; capped at 3× the running weight p, the
    // slow channels bind at their own bound and the fast ones stay free.
    let sys = Synthetic::new();
    let s = CriticSettings {
        w_max_relative: Some(3.0),
        ..settings(0.9)
    };
    let mut critic = Diagonal::new(s, [0.0; NZ], sys.p);
    let mut seed = 5u64;
    for _ in 0..100 {
        sys.feed(&mut critic, &mut seed, 12);
        critic.update();
    }
    let truth = sys.true_weights(0.9);
    for i in 0..NZ {
        let w = critic.weights()[i];
        let cap = 3.0 * sys.p[i];
        assert!(w <= cap * (1.0 + 1e-12), "w[{i}] = {w} above {cap}");
        if truth[i] > 1.2 * cap {
            assert!(
                (w - cap).abs() < 1e-9 * cap,
                "w[{i}] = {w} should bind at {cap}"
            );
        }
    }
    assert!(
        (0..NZ).any(|i| truth[i] < 0.9 * 3.0 * sys.p[i]),
        "some channel is free"
    );
}
