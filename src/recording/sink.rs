//! A sink that encodes each message into `.rrd` bytes as rerun's forwarding thread hands
//! it over: the encoding (Arrow IPC, LZ4, the footer's chunk manifest) then runs beside
//! the simulation and the summary, not after them as `MemorySinkStorage::drain_as_bytes`
//! does. The bytes are the same: the same encoder and options, the same messages in the
//! same order.

use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

use rerun::external::re_log_encoding::Encoder;
use rerun::log::LogMsg;
use rerun::sink::{LogSink, SinkFlushError};

/// What the sink holds: the encoder, or why it stopped.
struct State {
    encoder: Option<Encoder<Vec<u8>>>,
    error: Option<String>,
}

/// The sink given to the recording stream.
pub(crate) struct EncodingSink(Arc<Mutex<State>>);

/// The handle that takes the finished bytes.
pub(crate) struct EncodedBytes(Arc<Mutex<State>>);

/// A sink and the handle to its bytes.
pub(crate) fn encoding_sink() -> Result<(EncodingSink, EncodedBytes), String> {
    let encoder = Encoder::local().map_err(|e| e.to_string())?;
    let state = Arc::new(Mutex::new(State {
        encoder: Some(encoder),
        error: None,
    }));
    Ok((EncodingSink(state.clone()), EncodedBytes(state)))
}

impl LogSink for EncodingSink {
    fn send(&self, msg: LogMsg) {
        let mut state = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if state.error.is_some() {
            return;
        }
        let failed = match state.encoder.as_mut() {
            Some(e) => e.append(&msg).err().map(|e| e.to_string()),
            None => Some("a message after the recording was finished".into()),
        };
        state.error = failed;
    }

    fn flush_blocking(&self, _timeout: Duration) -> Result<(), SinkFlushError> {
        // Every message is encoded when it is sent: nothing is pending here.
        Ok(())
    }
}

impl EncodedBytes {
    /// The finished `.rrd` bytes (call after the stream is flushed), or the first
    /// encoding error.
    pub(crate) fn finish(&self) -> Result<Vec<u8>, String> {
        let mut state = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(e) = state.error.take() {
            return Err(e);
        }
        let mut encoder = state
            .encoder
            .take()
            .ok_or("the recording was already finished")?;
        encoder.finish().map_err(|e| e.to_string())?;
        encoder.into_inner().map_err(|e| e.to_string())
    }
}
