//! Reading a recording back, with Rerun's own decoder.

use std::path::Path;

use super::RecordError;

/// The chunks of the recording (not the blueprint) in the `.rrd` file at `path`, decoded
/// with Rerun's own decoder.
pub fn read_recording(path: &Path) -> Result<Vec<re_sdk::log::Chunk>, RecordError> {
    let io = |message: String| RecordError::Io {
        path: path.to_path_buf(),
        message,
    };
    let file = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
    let decoder = re_log_encoding::DecoderApp::decode_eager(std::io::BufReader::new(file))
        .map_err(|e| io(e.to_string()))?;
    let mut chunks = Vec::new();
    for message in decoder {
        let message = message.map_err(|e| io(e.to_string()))?;
        if let re_sdk::log::LogMsg::ArrowMsg(store, arrow) = &message
            && store.kind() == re_sdk::StoreKind::Recording
        {
            chunks.push(re_sdk::log::Chunk::from_arrow_msg(arrow).map_err(|e| io(e.to_string()))?);
        }
    }
    Ok(chunks)
}
