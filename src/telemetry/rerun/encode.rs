//! Writing RRD streams deterministically, as the run goes.
//!
//! Every message is appended to the file as it is logged (and the file flushed with every
//! batch of columns), so memory stays flat with run length and a killed process leaves a
//! readable stream up to its last flush. The footer that indexes the recording is written at
//! the end — deterministically: Rerun's encoder builds the footer's Sorbet schema from a
//! `HashMap`, so its field order changes from process to process. A second, "shadow" encoder
//! therefore sees the same messages and writes only byte counts, then its footer into a small
//! capture; that footer is read back, its schema fields sorted by name (the schema's SHA-256
//! is defined over the sorted fields, so nothing else changes) and written after the streamed
//! messages. The same run gives the same file, byte for byte.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use re_log_encoding::{Encoder, EncodingOptions};
use rerun::external::re_log_types::{LogMsg, StoreKind};

/// Polls a future that never waits (in-memory reads) to completion.
fn block_on<F: std::future::Future>(future: F) -> F::Output {
    let mut future = std::pin::pin!(future);
    let mut cx = std::task::Context::from_waker(std::task::Waker::noop());
    loop {
        if let std::task::Poll::Ready(v) = future.as_mut().poll(&mut cx) {
            return v;
        }
    }
}

/// Bytes kept of the stream's start (its header).
const HEAD: usize = 64;

/// A writer that counts bytes, keeps the first [`HEAD`] of them, and keeps everything
/// written while `capture` is set (the footer).
struct Shadow {
    written: u64,
    head: Vec<u8>,
    capture: Arc<AtomicBool>,
    tail_start: u64,
    tail: Vec<u8>,
}

impl Write for Shadow {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.head.len() < HEAD {
            let n = (HEAD - self.head.len()).min(buf.len());
            self.head.extend_from_slice(&buf[..n]);
        }
        if self.capture.load(Ordering::Relaxed) {
            if self.tail.is_empty() {
                self.tail_start = self.written;
            }
            self.tail.extend_from_slice(buf);
        }
        self.written += buf.len() as u64;
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// An RRD stream being written to `W`, message by message, with a deterministic footer.
pub(super) struct StreamWriter<W: Write> {
    out: Encoder<W>,
    shadow: Encoder<Shadow>,
    capture: Arc<AtomicBool>,
}

/// A stream-encoding step that failed, with the encoder's error as its source.
#[derive(Debug, thiserror::Error)]
#[error("{step}: {source}")]
pub(super) struct StreamError {
    step: &'static str,
    #[source]
    source: Box<dyn std::error::Error + Send + Sync>,
}

/// Tags an error with the step it failed in.
fn at<E: Into<Box<dyn std::error::Error + Send + Sync>>>(
    step: &'static str,
) -> impl FnOnce(E) -> StreamError {
    move |e| StreamError {
        step,
        source: e.into(),
    }
}

impl<W: Write> StreamWriter<W> {
    /// Starts a stream on `out` (its header is written now).
    pub(super) fn new(out: W) -> Result<Self, StreamError> {
        let version = rerun::external::re_build_info::CrateVersion::LOCAL;
        let options = EncodingOptions::PROTOBUF_COMPRESSED;
        let capture = Arc::new(AtomicBool::new(false));
        let shadow = Shadow {
            written: 0,
            head: Vec::with_capacity(HEAD),
            capture: capture.clone(),
            tail_start: 0,
            tail: Vec::new(),
        };
        let mut out =
            Encoder::new_eager(version, options, out).map_err(at("starting the stream"))?;
        out.do_not_emit_footer();
        Ok(Self {
            out,
            shadow: Encoder::new_eager(version, options, shadow)
                .map_err(at("starting the footer's shadow"))?,
            capture,
        })
    }

    /// Appends one message.
    pub(super) fn append(&mut self, msg: &LogMsg) -> Result<(), StreamError> {
        self.out.append(msg).map_err(at("appending a message"))?;
        self.shadow
            .append(msg)
            .map_err(at("appending to the footer's shadow"))?;
        Ok(())
    }

    /// Pushes what was appended to the writer's destination.
    pub(super) fn flush(&mut self) -> Result<(), StreamError> {
        self.out.flush_blocking().map_err(at("flushing"))
    }

    /// Writes the footer (sorted as described above) and returns the writer.
    pub(super) fn finish(mut self) -> Result<W, StreamError> {
        self.capture.store(true, Ordering::Relaxed);
        self.shadow
            .finish()
            .map_err(at("finishing the footer's shadow"))?;
        let shadow = self
            .shadow
            .into_inner()
            .map_err(at("closing the footer's shadow"))?;
        // The shadow stream as a sparse image: its header and its footer at their offsets,
        // zeros (untouched, zero-allocated pages) between.
        let mut image = vec![0u8; shadow.written as usize];
        image[..shadow.head.len()].copy_from_slice(&shadow.head);
        let start = shadow.tail_start as usize;
        image[start..start + shadow.tail.len()].copy_from_slice(&shadow.tail);
        let mut footer = block_on(re_log_encoding::read_rrd_footer(&bytes::Bytes::from(image)))
            .map_err(at("reading the footer"))?
            .ok_or_else(|| at("reading the footer")("the encoder wrote no footer"))?;
        // One manifest only (the recording's): with two, the footer's order of manifests
        // would come from a HashMap again. The blueprint is small and read in full anyway.
        footer
            .manifests
            .retain(|store, _| store.kind() == StoreKind::Recording);
        for manifest in footer.manifests.values_mut() {
            let schema = &manifest.sorbet_schema;
            let mut fields: Vec<_> = schema.fields().iter().cloned().collect();
            fields.sort_by(|a, b| a.name().cmp(b.name()));
            manifest.sorbet_schema = rerun::external::arrow::datatypes::Schema::new_with_metadata(
                fields,
                schema.metadata().clone(),
            );
        }
        // SAFETY (in the encoder's sense: the footer must describe the stream): the shadow
        // encoder computed this footer for exactly the messages the output encoder wrote,
        // encoded identically; only the order of its schema fields changed.
        unsafe {
            self.out
                .finish_with_custom_footer(&footer)
                .map_err(at("writing the footer"))?;
        }
        self.out.flush_blocking().map_err(at("flushing"))?;
        self.out.into_inner().map_err(at("closing the stream"))
    }
}
