//! Where a [`super::Simulation`] writes its traces: a sink it borrows (`Simulation::new`,
//! the CLI and the tests, which read the sink afterwards) or one it owns
//! (`Simulation::owning`, for a caller such as the Python extension that keeps the
//! simulation alive across calls and has nowhere else to keep the sink).

use std::ops::{Deref, DerefMut};

use crate::telemetry::Sink;

/// A borrowed or an owned sink.
pub enum SinkSlot<'a> {
    /// Borrowed for the simulation's lifetime.
    Borrowed(&'a mut dyn Sink),
    /// Owned by the simulation, dropped with it.
    Owned(Box<dyn Sink + 'a>),
}

impl<'a> Deref for SinkSlot<'a> {
    type Target = dyn Sink + 'a;

    fn deref(&self) -> &Self::Target {
        match self {
            SinkSlot::Borrowed(s) => &**s,
            SinkSlot::Owned(s) => &**s,
        }
    }
}

impl DerefMut for SinkSlot<'_> {
    fn deref_mut(&mut self) -> &mut Self::Target {
        match self {
            SinkSlot::Borrowed(s) => &mut **s,
            SinkSlot::Owned(s) => &mut **s,
        }
    }
}
