//! A small dense perceptron `h: ℝⁿ → ℝᵐ` with leaky-ReLU hidden layers and a linear output,
//! over a flat parameter slice owned by the caller (so one optimiser steps every parameter):
//!
//! ```text
//! a₀ = x,   aₗ = σ(Wₗ aₗ₋₁ + bₗ)  (l < L),   h(x) = W_L a_{L−1} + b_L,
//! σ(s) = s (s > 0), 0.01 s (s ≤ 0)
//! ```
//!
//! `forward` keeps the activations; `backward` then adds `∂(dᵀ h)/∂θ` to a gradient and
//! `input_jacobian` gives `∂h/∂x = W_L D_{L−1} W_{L−1} ⋯ D₁ W₁` (`Dₗ = diag σ′`) at that point.
//! Nothing allocates after construction.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Slope of the leaky ReLU for negative inputs.
pub const LEAKY_SLOPE: f64 = 0.01;

/// One layer's shape and where its parameters sit in the flat slice.
#[derive(Clone, Debug)]
struct Layer {
    inputs: usize,
    outputs: usize,
    /// Offset of `W` (`outputs × inputs`, row-major); `b` follows it.
    offset: usize,
}

impl Layer {
    fn bias(&self) -> usize {
        self.offset + self.inputs * self.outputs
    }

    /// `W` in `params`.
    fn weights<'p>(&self, params: &'p [f64]) -> &'p [f64] {
        &params[self.offset..self.bias()]
    }

    /// `b` in `params`.
    fn biases<'p>(&self, params: &'p [f64]) -> &'p [f64] {
        &params[self.bias()..self.bias() + self.outputs]
    }
}

/// The network's shapes and scratch (its parameters live in the caller's slice).
#[derive(Clone, Debug)]
pub struct Network {
    layers: Vec<Layer>,
    params: usize,
    /// `a₀ … a_L` of the last forward pass.
    acts: Vec<Vec<f64>>,
    /// Pre-activations of the hidden layers of the last forward pass.
    pre: Vec<Vec<f64>>,
    delta: [Vec<f64>; 2],
    product: [Vec<f64>; 2],
}

/// `a · b` with four independent partial sums (a sequential sum is bound by the latency of
/// one add per product; four chains let the compiler pipeline and vectorise them).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut lanes = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            lanes[k] += x[k] * y[k];
        }
    }
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail
}

fn leaky(s: f64) -> f64 {
    if s > 0.0 {
        s
    } else {
        LEAKY_SLOPE * s
    }
}

fn leaky_slope(s: f64) -> f64 {
    if s > 0.0 {
        1.0
    } else {
        LEAKY_SLOPE
    }
}

impl Network {
    /// `inputs → hidden… → outputs`.
    pub fn new(inputs: usize, hidden: &[usize], outputs: usize) -> Self {
        let widths: Vec<usize> = std::iter::once(inputs)
            .chain(hidden.iter().copied())
            .chain(std::iter::once(outputs))
            .collect();
        let mut offset = 0;
        let layers: Vec<Layer> = widths
            .windows(2)
            .map(|w| {
                let layer = Layer {
                    inputs: w[0],
                    outputs: w[1],
                    offset,
                };
                offset += w[0] * w[1] + w[1];
                layer
            })
            .collect();
        let widest = *widths.iter().max().expect("at least two widths");
        Self {
            params: offset,
            acts: widths.iter().map(|&w| vec![0.0; w]).collect(),
            pre: hidden.iter().map(|&w| vec![0.0; w]).collect(),
            delta: [vec![0.0; widest], vec![0.0; widest]],
            product: [vec![0.0; outputs * widest], vec![0.0; outputs * widest]],
            layers,
        }
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.params
    }

    /// Whether it has no parameters (never).
    pub fn is_empty(&self) -> bool {
        self.params == 0
    }

    /// `(inputs, outputs)` of every layer, input first.
    pub fn shapes(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.layers.iter().map(|l| (l.inputs, l.outputs))
    }

    /// `(weights, bias)` of layer `l` in `params`.
    pub fn layer<'p>(&self, params: &'p [f64], l: usize) -> (&'p [f64], &'p [f64]) {
        let layer = &self.layers[l];
        (layer.weights(params), layer.biases(params))
    }

    /// Mutable `(weights, bias)` of layer `l`.
    pub fn layer_mut<'p>(&self, params: &'p mut [f64], l: usize) -> (&'p mut [f64], &'p mut [f64]) {
        let layer = &self.layers[l];
        let (w, rest) = params[layer.offset..].split_at_mut(layer.inputs * layer.outputs);
        (w, &mut rest[..layer.outputs])
    }

    /// Seeded initial parameters: hidden weights uniform in `±√(6 / fan_in)` (He, for
    /// ReLU-like units), biases 0, and the output layer 0 so that `h ≡ 0` at the start.
    pub fn init(&self, params: &mut [f64], seed: u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        params.fill(0.0);
        let last = self.layers.len() - 1;
        for layer in &self.layers[..last] {
            let bound = (6.0 / layer.inputs as f64).sqrt();
            for w in &mut params[layer.offset..layer.bias()] {
                let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                *w = bound * (2.0 * u - 1.0);
            }
        }
    }

    /// `h(x)` into `out`, keeping the activations for `backward` and `input_jacobian`.
    pub fn forward(&mut self, params: &[f64], x: &[f64], out: &mut [f64]) {
        self.acts[0].copy_from_slice(x);
        let last = self.layers.len() - 1;
        for (l, layer) in self.layers.iter().enumerate() {
            let (w, b) = (layer.weights(params), layer.biases(params));
            let (before, after) = self.acts.split_at_mut(l + 1);
            let input = &before[l];
            let output = &mut after[0];
            for (o, (row, bias)) in w.chunks_exact(layer.inputs).zip(b).enumerate() {
                let s = bias + dot(row, input);
                if l < last {
                    self.pre[l][o] = s;
                    output[o] = leaky(s);
                } else {
                    output[o] = s;
                }
            }
        }
        out.copy_from_slice(&self.acts[last + 1]);
    }

    /// Adds `∂(dᵀ h)/∂θ` at the last forward point to `grad` (same layout as `params`).
    pub fn backward(&mut self, params: &[f64], d: &[f64], grad: &mut [f64]) {
        let [cur, prev] = &mut self.delta;
        cur[..d.len()].copy_from_slice(d);
        for l in (0..self.layers.len()).rev() {
            let layer = &self.layers[l];
            let input = &self.acts[l];
            let (gw, rest) = grad[layer.offset..].split_at_mut(layer.inputs * layer.outputs);
            for (o, row) in gw.chunks_exact_mut(layer.inputs).enumerate() {
                let e = cur[o];
                rest[o] += e;
                for (g, a) in row.iter_mut().zip(input) {
                    *g += e * a;
                }
            }
            if l == 0 {
                break;
            }
            // δₗ₋₁ = (Wₗᵀ δₗ) ∘ σ′(preₗ₋₁).
            let w = layer.weights(params);
            prev[..layer.inputs].fill(0.0);
            for (row, e) in w.chunks_exact(layer.inputs).zip(cur.iter()) {
                for (p, wv) in prev.iter_mut().zip(row) {
                    *p += wv * e;
                }
            }
            for (p, s) in prev.iter_mut().zip(&self.pre[l - 1]) {
                *p *= leaky_slope(*s);
            }
            std::mem::swap(cur, prev);
        }
    }

    /// `∂h/∂x` at the last forward point into `jac` (`outputs × inputs`, row-major), built
    /// from the output side: `T ← (T Dₗ) Wₗ`.
    pub fn input_jacobian(&mut self, params: &[f64], jac: &mut [f64]) {
        let last = self.layers.len() - 1;
        let m = self.layers[last].outputs;
        let [t, next] = &mut self.product;
        // T = W_L (m × inputs of the last layer).
        let top = &self.layers[last];
        t[..m * top.inputs].copy_from_slice(top.weights(params));
        let mut width = top.inputs;
        for l in (0..last).rev() {
            let layer = &self.layers[l];
            let w = layer.weights(params);
            let slopes = &self.pre[l];
            next[..m * layer.inputs].fill(0.0);
            for r in 0..m {
                let t_row = &t[r * width..(r + 1) * width];
                let out_row = &mut next[r * layer.inputs..(r + 1) * layer.inputs];
                for (k, (tv, s)) in t_row.iter().zip(slopes).enumerate() {
                    let c = tv * leaky_slope(*s);
                    if c != 0.0 {
                        let w_row = &w[k * layer.inputs..(k + 1) * layer.inputs];
                        for (o, wv) in out_row.iter_mut().zip(w_row) {
                            *o += c * wv;
                        }
                    }
                }
            }
            std::mem::swap(t, next);
            width = layer.inputs;
        }
        jac.copy_from_slice(&t[..m * width]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_params(net: &Network, seed: u64) -> Vec<f64> {
        let mut p = vec![0.0; net.len()];
        net.init(&mut p, seed);
        // A nonzero output layer and biases, so that every path is exercised.
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 1);
        for v in &mut p {
            if *v == 0.0 {
                *v = ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.6;
            }
        }
        p
    }

    #[test]
    fn parameter_gradient_matches_finite_differences() {
        let mut net = Network::new(4, &[7, 5], 3);
        let p = random_params(&net, 3);
        let x = [0.3, -0.7, 0.2, 0.9];
        let d = [0.5, -1.0, 2.0];
        let mut out = [0.0; 3];
        let f = |net: &mut Network, p: &[f64]| {
            let mut o = [0.0; 3];
            net.forward(p, &x, &mut o);
            o.iter().zip(&d).map(|(a, b)| a * b).sum::<f64>()
        };
        net.forward(&p, &x, &mut out);
        let mut grad = vec![0.0; net.len()];
        net.backward(&p, &d, &mut grad);
        let h = 1e-6;
        let mut worst: f64 = 0.0;
        for i in 0..net.len() {
            let mut plus = p.clone();
            plus[i] += h;
            let mut minus = p.clone();
            minus[i] -= h;
            let fd = (f(&mut net, &plus) - f(&mut net, &minus)) / (2.0 * h);
            worst = worst.max((fd - grad[i]).abs());
        }
        assert!(worst < 1e-7, "largest |FD − backprop| = {worst:e}");
    }

    #[test]
    fn input_jacobian_matches_finite_differences() {
        let mut net = Network::new(4, &[7, 5, 3], 6);
        let p = random_params(&net, 11);
        let x = [0.1, -0.4, 0.8, -0.2];
        let mut out = [0.0; 6];
        net.forward(&p, &x, &mut out);
        let mut jac = [0.0; 24];
        net.input_jacobian(&p, &mut jac);
        let h = 1e-6;
        for j in 0..4 {
            let (mut plus, mut minus) = (x, x);
            plus[j] += h;
            minus[j] -= h;
            let (mut op, mut om) = ([0.0; 6], [0.0; 6]);
            net.forward(&p, &plus, &mut op);
            net.forward(&p, &minus, &mut om);
            for r in 0..6 {
                let fd = (op[r] - om[r]) / (2.0 * h);
                assert!(
                    (fd - jac[r * 4 + j]).abs() < 1e-7,
                    "∂h{r}/∂x{j}: FD {fd} vs {}",
                    jac[r * 4 + j]
                );
            }
        }
    }

    #[test]
    fn starts_at_zero_output() {
        let mut net = Network::new(15, &[100, 50, 10], 15);
        let mut p = vec![0.0; net.len()];
        net.init(&mut p, 7);
        assert_eq!(
            net.len(),
            15 * 100 + 100 + 100 * 50 + 50 + 50 * 10 + 10 + 10 * 15 + 15
        );
        let mut out = [1.0; 15];
        net.forward(&p, &[0.5; 15], &mut out);
        assert_eq!(out, [0.0; 15]);
    }
}
