//! Writing RRD streams deterministically.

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

/// Encodes `msgs` as one RRD stream with its footer, deterministically.
///
/// Rerun's encoder builds the footer's Sorbet schema from a `HashMap`, so its field order
/// changes from process to process. The stream is therefore encoded once in memory, its
/// footer read back and its schema fields sorted by name (the schema's SHA-256 is defined
/// over the sorted fields, so nothing else changes), and the same messages encoded again
/// with that footer.
pub(super) fn write_stream(out: &mut impl std::io::Write, msgs: &[LogMsg]) -> Result<(), String> {
    let version = rerun::external::re_build_info::CrateVersion::LOCAL;
    let options = EncodingOptions::PROTOBUF_COMPRESSED;
    let mut first = Encoder::new_eager(version, options, Vec::new()).map_err(|e| e.to_string())?;
    for m in msgs {
        first.append(m).map_err(|e| e.to_string())?;
    }
    first.finish().map_err(|e| e.to_string())?;
    let bytes = first.into_inner().map_err(|e| e.to_string())?;
    let footer = block_on(re_log_encoding::read_rrd_footer(&bytes::Bytes::from(bytes)))
        .map_err(|e| e.to_string())?
        .ok_or("the encoder wrote no footer")?;
    let mut footer = footer;
    // One manifest only (the recording's): with two, the footer's order of manifests would
    // come from a HashMap again. The blueprint is small and read in full anyway.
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
    let mut second = Encoder::new_eager(version, options, out).map_err(|e| e.to_string())?;
    second.do_not_emit_footer();
    for m in msgs {
        second.append(m).map_err(|e| e.to_string())?;
    }
    // SAFETY (in the encoder's sense: the footer must describe the stream): this footer was
    // computed by the encoder for exactly these messages, encoded identically; only the
    // order of its schema fields changed.
    #[allow(unsafe_code)]
    unsafe {
        second
            .finish_with_custom_footer(&footer)
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}
