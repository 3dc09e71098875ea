//! The replay buffer: the last M transitions `(z_k, r_k, z_{k+1})` as a chain of samples.

use std::collections::VecDeque;

use super::NZ;

/// A transition `(z_k, r_k, z_{k+1})`.
pub type Transition<'a> = (&'a [f64; NZ], f64, &'a [f64; NZ]);

/// One buffered sample: `z_k`, `r_k`, and whether it follows the previous sample.
#[derive(Clone, Debug)]
struct Sample {
    z: [f64; NZ],
    cost: f64,
    continues: bool,
}

/// Samples in arrival order; M transitions need M + 1 samples.
#[derive(Clone, Debug)]
pub struct Replay {
    samples: VecDeque<Sample>,
    capacity: usize,
    transitions: usize,
}

impl Replay {
    /// An empty buffer of `capacity` transitions (allocated once).
    pub fn new(capacity: usize) -> Self {
        Self {
            samples: VecDeque::with_capacity(capacity + 1),
            capacity,
            transitions: 0,
        }
    }

    /// Adds a sample; with `continues` it forms a transition with the previous one.
    pub fn push(&mut self, z: &[f64; NZ], cost: f64, continues: bool) {
        self.push_tracked(z, cost, continues, &mut |_, _| {});
    }

    /// [`Replay::push`], reporting each transition that enters (`true`) or leaves
    /// (`false`) the buffer to `change` (for running sums over the buffer).
    pub fn push_tracked(
        &mut self,
        z: &[f64; NZ],
        cost: f64,
        continues: bool,
        change: &mut dyn FnMut(Transition<'_>, bool),
    ) {
        let continues = continues && !self.samples.is_empty();
        if continues {
            let last = self
                .samples
                .back()
                .expect("a transition continues a sample");
            change((&last.z, last.cost, z), true);
        }
        self.samples.push_back(Sample {
            z: *z,
            cost,
            continues,
        });
        self.transitions += usize::from(continues);
        while self.samples.len() > self.capacity + 1 {
            let gone = self
                .samples
                .pop_front()
                .expect("the buffer is over capacity");
            if let Some(first) = self.samples.front_mut() {
                if first.continues {
                    self.transitions -= 1;
                    change((&gone.z, gone.cost, &first.z), false);
                }
                first.continues = false;
            }
        }
    }

    /// Transitions in the buffer.
    pub fn transitions(&self) -> usize {
        self.transitions
    }

    /// The latest sample's `z`.
    pub fn latest(&self) -> Option<&[f64; NZ]> {
        self.samples.back().map(|s| &s.z)
    }

    /// Samples in the buffer.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// `(z_k, r_k, z_{k+1})` of every buffered transition, oldest first.
    pub fn pairs(&self) -> impl Iterator<Item = (&[f64; NZ], f64, &[f64; NZ])> {
        self.samples
            .iter()
            .zip(self.samples.iter().skip(1))
            .filter(|(_, next)| next.continues)
            .map(|(s, next)| (&s.z, s.cost, &next.z))
    }

    /// Every buffered sample in order: `(z, cost, continues)`; sample `k` forms a transition
    /// with sample `k − 1` when it continues (what [`Replay::pairs`] pairs).
    pub fn samples(&self) -> impl Iterator<Item = (&[f64; NZ], f64, bool)> {
        self.samples.iter().map(|s| (&s.z, s.cost, s.continues))
    }

    /// The transition starting at sample `i`, if sample `i + 1` continues it.
    pub fn pair(&self, i: usize) -> Option<(&[f64; NZ], f64, &[f64; NZ])> {
        let next = self.samples.get(i + 1)?;
        let s = &self.samples[i];
        next.continues.then_some((&s.z, s.cost, &next.z))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_buffer_keeps_the_last_m_transitions() {
        let mut r = Replay::new(5);
        for k in 0..20 {
            r.push(&[k as f64; NZ], k as f64, true);
            assert_eq!(r.transitions(), k.min(5), "after {} samples", k + 1);
            assert_eq!(r.pairs().count(), r.transitions());
        }
        // The oldest kept transition starts at sample 14.
        let (z, cost, next) = r.pair(0).unwrap();
        assert_eq!((z[0], cost, next[0]), (14.0, 14.0, 15.0));
    }

    #[test]
    fn tracked_pushes_report_every_transition_that_enters_and_leaves() {
        let mut r = Replay::new(3);
        let mut net = 0i64;
        let mut left = Vec::new();
        for k in 0..10 {
            r.push_tracked(&[k as f64; NZ], k as f64, k != 4, &mut |t, entered| {
                if entered {
                    net += 1;
                } else {
                    net -= 1;
                    left.push(t.1);
                }
            });
            assert_eq!(net, r.transitions() as i64, "after {} samples", k + 1);
        }
        // Transitions start at samples 0..=8 except 3 (sample 4 starts a new chain); the
        // last three stay.
        assert_eq!(left, vec![0.0, 1.0, 2.0, 4.0, 5.0]);
    }

    #[test]
    fn a_new_chain_breaks_the_transition() {
        let mut r = Replay::new(10);
        r.push(&[0.0; NZ], 0.0, true);
        r.push(&[1.0; NZ], 1.0, true);
        r.push(&[2.0; NZ], 2.0, false);
        r.push(&[3.0; NZ], 3.0, true);
        assert_eq!(r.transitions(), 2);
        assert!(r.pair(1).is_none());
        assert_eq!(r.pair(2).map(|p| p.1), Some(2.0));
    }
}
