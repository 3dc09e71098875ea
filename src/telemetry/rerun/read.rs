//! Reading a recording back with Rerun's own decoder.

use std::collections::BTreeMap;
use std::path::Path;

use re_log_encoding::DecoderApp;
use rerun::archetypes;
use rerun::external::re_log_types::{LogMsg, StoreKind};
use rerun::log::Chunk;

use super::{TelemetryError, TIMELINE};

/// A recording read back: its messages, decoded by Rerun's own decoder.
pub struct Recording {
    /// `(entity path, rows)` per data chunk, in file order.
    pub chunks: Vec<(String, usize)>,
    /// Data stores found.
    pub recordings: usize,
    /// Blueprint stores found.
    pub blueprints: usize,
    /// Every logged scalar: entity path → `(time, value)` rows.
    pub scalars: BTreeMap<String, Vec<(f64, f64)>>,
    /// Text events `(time, text)` in order.
    pub events: Vec<(f64, String)>,
    /// How many data chunks preceded the command making a blueprint active (none: no
    /// blueprint is made active).
    pub blueprint_active_after: Option<usize>,
}

/// Decodes `path` whole (both streams, footers included).
pub fn read_recording(path: &Path) -> Result<Recording, TelemetryError> {
    let read_err = |message: String| TelemetryError::Read {
        path: path.to_path_buf(),
        message,
    };
    let bytes = std::fs::read(path).map_err(|e| read_err(e.to_string()))?;
    let mut rec = Recording {
        chunks: Vec::new(),
        recordings: 0,
        blueprints: 0,
        scalars: BTreeMap::new(),
        events: Vec::new(),
        blueprint_active_after: None,
    };
    for msg in DecoderApp::decode_lazy(bytes.as_slice()) {
        let msg = msg.map_err(|e| read_err(e.to_string()))?;
        match msg {
            LogMsg::SetStoreInfo(info) => match info.info.store_id.kind() {
                StoreKind::Recording => rec.recordings += 1,
                StoreKind::Blueprint => rec.blueprints += 1,
            },
            LogMsg::ArrowMsg(store, arrow) => {
                if store.kind() != StoreKind::Recording {
                    continue;
                }
                let chunk = Chunk::from_arrow_msg(&arrow).map_err(|e| read_err(e.to_string()))?;
                let entity = chunk.entity_path().to_string();
                let entity = entity.trim_start_matches('/').to_string();
                rec.chunks.push((entity.clone(), chunk.num_rows()));
                let times: Vec<f64> = chunk
                    .timelines()
                    .get(&TIMELINE.into())
                    .map(|tc| tc.times_raw().iter().map(|n| *n as f64 * 1e-9).collect())
                    .unwrap_or_default();
                if entity.starts_with("plots/") {
                    let values: Vec<f64> = chunk
                        .iter_slices::<f64>(archetypes::Scalars::descriptor_scalars().component)
                        .map(|s| s.first().copied().unwrap_or(f64::NAN))
                        .collect();
                    let series = rec.scalars.entry(entity).or_default();
                    series.extend(times.iter().copied().zip(values));
                } else if entity == "log" {
                    let texts: Vec<String> = chunk
                        .iter_slices::<String>(archetypes::TextLog::descriptor_text().component)
                        .map(|s| s.first().map(|t| t.to_string()).unwrap_or_default())
                        .collect();
                    rec.events.extend(times.iter().copied().zip(texts));
                }
            }
            LogMsg::BlueprintActivationCommand(command) => {
                if command.make_active && rec.blueprint_active_after.is_none() {
                    rec.blueprint_active_after = Some(rec.chunks.len());
                }
            }
        }
    }
    Ok(rec)
}
