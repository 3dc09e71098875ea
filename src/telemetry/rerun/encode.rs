//! Writing RRD streams deterministically, as the run goes.
//!
//! Every message is appended to the file as it is logged (and the file flushed with every
//! batch of columns), so memory stays flat with run length and a killed process leaves a
//! readable stream up to its last flush. The footer that indexes the recording is written at
//! the end — deterministically: Rerun's encoder builds the footer's Sorbet schema from a
//! `HashMap`, so its field order changes from process to process. The encoder therefore
//! writes through a [`Diverter`], which passes the messages on to the file but keeps the
//! encoder's own footer in memory; that footer is read back in its transport form (the
//! chunk index inside stays as encoded), its schema's fields sorted by name (the schema's
//! SHA-256 is defined over the sorted fields, so nothing else changes) and written where the
//! encoder's would have gone, framed as the encoder frames it (an `End` message header, the
//! footer, the stream footer with its offset and checksum). The same run gives the same
//! file, byte for byte. (Decoding the whole footer into its application form and encoding it
//! again, as this did before, cost a fifth of a 10 s run's recording overhead.)

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use re_log_encoding::{
    Encodable, Encoder, EncodingOptions, MessageHeader, MessageKind, StreamFooter,
};
use rerun::external::arrow::datatypes::Schema as ArrowSchema;
use rerun::external::re_log_types::LogMsg;

/// A writer that passes bytes on to `W`, counts them, and keeps what is written while
/// `capture` is set (the encoder's footer) instead of passing it on.
struct Diverter<W: Write> {
    out: W,
    written: u64,
    capture: Arc<AtomicBool>,
    tail_start: u64,
    tail: Vec<u8>,
}

impl<W: Write> Write for Diverter<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.capture.load(Ordering::Relaxed) {
            if self.tail.is_empty() {
                self.tail_start = self.written;
            }
            self.tail.extend_from_slice(buf);
        } else {
            self.out.write_all(buf)?;
        }
        self.written += buf.len() as u64;
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

/// An RRD stream being written to `W`, message by message, with a deterministic footer.
/// Dropped without [`StreamWriter::finish`] (an error path), the file keeps no footer, as a
/// killed run's does: the encoder's own footer, which it writes when dropped, is diverted.
pub(super) struct StreamWriter<W: Write> {
    /// The encoder (taken by `finish`).
    out: Option<Encoder<Diverter<W>>>,
    capture: Arc<AtomicBool>,
}

impl<W: Write> Drop for StreamWriter<W> {
    fn drop(&mut self) {
        self.capture.store(true, Ordering::Relaxed);
    }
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
        let diverter = Diverter {
            out,
            written: 0,
            capture: capture.clone(),
            tail_start: 0,
            tail: Vec::new(),
        };
        let out =
            Encoder::new_eager(version, options, diverter).map_err(at("starting the stream"))?;
        Ok(Self {
            out: Some(out),
            capture,
        })
    }

    /// Appends one message.
    pub(super) fn append(&mut self, msg: &LogMsg) -> Result<(), StreamError> {
        self.encoder()?
            .append(msg)
            .map_err(at("appending a message"))?;
        Ok(())
    }

    /// The encoder, until `finish` takes it.
    fn encoder(&mut self) -> Result<&mut Encoder<Diverter<W>>, StreamError> {
        self.out
            .as_mut()
            .ok_or_else(|| at("writing")("the stream is finished"))
    }

    /// Pushes what was appended to the writer's destination.
    pub(super) fn flush(&mut self) -> Result<(), StreamError> {
        self.encoder()?.flush_blocking().map_err(at("flushing"))
    }

    /// Writes the footer (sorted as described above) and returns the writer.
    pub(super) fn finish(mut self) -> Result<W, StreamError> {
        self.capture.store(true, Ordering::Relaxed);
        let mut encoder = self
            .out
            .take()
            .ok_or_else(|| at("finishing the stream")("it is finished already"))?;
        encoder.finish().map_err(at("finishing the stream"))?;
        let Diverter {
            mut out,
            tail_start,
            tail,
            ..
        } = encoder.into_inner().map_err(at("closing the stream"))?;
        let bytes = sorted_footer(&tail, tail_start)?;
        out.write_all(&bytes).map_err(at("writing the footer"))?;
        out.flush().map_err(at("flushing"))?;
        Ok(out)
    }
}

/// The encoder's footer `tail` (its `End` message, the footer, the stream footer), written at
/// byte `start` of the stream, with its manifests sorted: the recording's manifest only (with
/// two, the footer's order of manifests would come from a HashMap again; the blueprint is
/// small and read in full anyway), its schema's fields by name. Done on the footer's
/// transport form, so the manifest's chunk index stays as encoded: only the schema is
/// decoded and re-encoded.
fn sorted_footer(tail: &[u8], start: u64) -> Result<Vec<u8>, StreamError> {
    use re_log_encoding::Decodable as _;
    use re_protos::external::prost::Message as _;
    let (head, rest) = tail
        .split_at_checked(MessageHeader::ENCODED_SIZE_BYTES)
        .ok_or_else(|| at("reading the footer")("the encoder wrote no footer"))?;
    let header = MessageHeader::from_rrd_bytes(head).map_err(at("reading the footer"))?;
    let payload = rest
        .get(..header.len as usize)
        .filter(|_| header.kind == MessageKind::End)
        .ok_or_else(|| at("reading the footer")("the encoder wrote no footer"))?;
    let mut footer = re_protos::log_msg::v1alpha1::RrdFooter::decode(payload)
        .map_err(at("reading the footer"))?;
    footer.manifests.retain(|m| {
        m.store_id.as_ref().map(|id| id.kind)
            == Some(re_protos::common::v1alpha1::StoreKind::Recording as i32)
    });
    for manifest in &mut footer.manifests {
        let Some(schema) = &manifest.sorbet_schema else {
            continue;
        };
        let schema = ArrowSchema::try_from(schema).map_err(at("reading the footer"))?;
        let mut fields: Vec<_> = schema.fields().iter().cloned().collect();
        fields.sort_by(|a, b| a.name().cmp(b.name()));
        let sorted = ArrowSchema::new_with_metadata(fields, schema.metadata().clone());
        manifest.sorbet_schema = Some((&sorted).try_into().map_err(at("encoding the footer"))?);
    }
    framed(&footer, start)
}

/// `footer` framed as the encoder frames its own at byte `start` of the stream: the `End`
/// message's header, the footer, then the stream footer with the footer's checksum and its
/// offset from the start of the file (past the `End` message's own header).
fn framed(
    footer: &re_protos::log_msg::v1alpha1::RrdFooter,
    start: u64,
) -> Result<Vec<u8>, StreamError> {
    let mut payload = Vec::new();
    footer
        .to_rrd_bytes(&mut payload)
        .map_err(at("encoding the footer"))?;
    let mut bytes = Vec::with_capacity(
        MessageHeader::ENCODED_SIZE_BYTES + payload.len() + StreamFooter::ENCODED_SIZE_BYTES,
    );
    let header = MessageHeader {
        kind: MessageKind::End,
        len: payload.len() as u64,
    };
    header
        .to_rrd_bytes(&mut bytes)
        .map_err(at("encoding the footer"))?;
    let offset = start + bytes.len() as u64;
    bytes.extend_from_slice(&payload);
    StreamFooter::from_rrd_footer_bytes(offset, &payload)
        .to_rrd_bytes(&mut bytes)
        .map_err(at("encoding the footer"))?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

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
    use std::cell::RefCell;
    use std::rc::Rc;

    /// A writer whose bytes stay readable after it is dropped.
    #[derive(Clone, Default)]
    struct Shared(Rc<RefCell<Vec<u8>>>);

    impl Write for Shared {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            self.0.borrow_mut().extend_from_slice(buf);
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_finished_stream_ends_in_its_footer_and_a_dropped_one_keeps_none() {
        let finished = Shared::default();
        StreamWriter::new(finished.clone())
            .unwrap()
            .finish()
            .unwrap();
        let dropped = Shared::default();
        drop(StreamWriter::new(dropped.clone()).unwrap());
        let (finished, dropped) = (finished.0.borrow(), dropped.0.borrow());
        // Both begin with the same stream header; only the finished one has more.
        assert!(!dropped.is_empty());
        assert_eq!(finished[..dropped.len()], dropped[..]);
        assert!(
            finished.len() >= dropped.len() + 2 * MessageHeader::ENCODED_SIZE_BYTES,
            "{} vs {} bytes",
            finished.len(),
            dropped.len()
        );
        // The footer is framed as the encoder frames it: a reader finds it.
        let footer = block_on(re_log_encoding::read_rrd_footer(&bytes::Bytes::from(
            finished.to_vec(),
        )))
        .unwrap();
        assert!(footer.is_some());
    }
}
