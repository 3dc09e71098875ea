//! Two sinks as one.

use super::{Event, FrameRecord, RunInfo, Sink, TelemetryError, TickRecord};

/// Two sinks as one: every call goes to both, in order.
pub struct Tee<'a>(pub &'a mut dyn Sink, pub &'a mut dyn Sink);

impl Sink for Tee<'_> {
    fn start(&mut self, info: &RunInfo) {
        self.0.start(info);
        self.1.start(info);
    }

    fn wants_ticks(&self) -> bool {
        self.0.wants_ticks() || self.1.wants_ticks()
    }

    fn frame_period(&self) -> Option<f64> {
        match (self.0.frame_period(), self.1.frame_period()) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    fn frame(&mut self, frame: &FrameRecord) {
        self.0.frame(frame);
        self.1.frame(frame);
    }

    fn tick(&mut self, record: &TickRecord) {
        self.0.tick(record);
        self.1.tick(record);
    }

    fn event(&mut self, time: f64, event: &Event) {
        self.0.event(time, event);
        self.1.event(time, event);
    }

    fn finish(&mut self) -> Result<(), TelemetryError> {
        let a = self.0.finish();
        let b = self.1.finish();
        a.and(b)
    }
}
