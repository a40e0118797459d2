//! FMU state serialization: a versioned, checksummed byte format.
//!
//! Layout: magic `SRVFMUST` (8 bytes), format version (u32 LE), payload length (u64 LE),
//! payload (JSON of [`Envelope`]: the GUID (FMI 2.0) or instantiationToken (FMI 3.0) of
//! the model, build and interface that wrote it, and the snapshot: the instance's
//! [`Times`] and the model's fields in one object, floats written to round-trip
//! exactly), FNV-1a-64 of the payload (u64 LE). Foreign, truncated or corrupted bytes,
//! and states of another model or build (GUID), are rejected; the model rejects a state
//! that does not fit its parameters ([`Model::state_from_fields`]).
//!
//! Version 2: the GUID envelope, and the vessel state's signalling and sliding vectors
//! (version 1 states lack them; read with defaults they would be empty).

use super::instance::{Snapshot, Times};
use super::model::{Model, StateFields};
use serde::{Deserialize, Serialize};

const MAGIC: &[u8; 8] = b"SRVFMUST";
const VERSION: u32 = 2;
const HEADER: usize = 8 + 4 + 8;

fn fnv64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x100000001b3)
    })
}

/// What the payload holds.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Envelope<S> {
    guid: String,
    snapshot: S,
}

/// The snapshot in the payload: the instance's fields and the model's, in one object
/// (the model's own type refuses fields it does not know).
#[derive(Serialize, Deserialize)]
struct Fields {
    #[serde(flatten)]
    times: Times,
    #[serde(flatten)]
    model: StateFields,
}

/// The bytes of `s`, a snapshot of `model`, stamped with `token` (the writing
/// interface's GUID or token).
pub fn serialize(s: &Snapshot, model: &dyn Model, token: &str) -> Result<Vec<u8>, String> {
    let envelope = Envelope {
        guid: token.to_string(),
        snapshot: Fields {
            times: s.times,
            model: model.state_fields(s.model.as_ref())?,
        },
    };
    let payload = serde_json::to_vec(&envelope).map_err(|e| e.to_string())?;
    let mut out = Vec::with_capacity(HEADER + payload.len() + 8);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    out.extend_from_slice(&fnv64(&payload).to_le_bytes());
    Ok(out)
}

/// A snapshot of `model` from `bytes`, written by the interface whose GUID or token is
/// `token`.
pub fn deserialize(bytes: &[u8], model: &dyn Model, token: &str) -> Result<Snapshot, String> {
    if bytes.len() < HEADER + 8 || &bytes[..8] != MAGIC {
        return Err("not a SelfRegulatedVessel FMU state (bad magic or too short)".into());
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != VERSION {
        return Err(format!(
            "FMU state format version {version} is not supported (expected {VERSION})"
        ));
    }
    let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
    if len != (bytes.len() - HEADER - 8) as u64 {
        return Err(format!(
            "FMU state is truncated or padded: payload says {len} bytes, {} present",
            bytes.len() - HEADER - 8
        ));
    }
    let payload = &bytes[HEADER..bytes.len() - 8];
    let sum = u64::from_le_bytes(bytes[bytes.len() - 8..].try_into().expect("8 bytes"));
    if sum != fnv64(payload) {
        return Err("FMU state checksum mismatch (corrupted bytes)".into());
    }
    let envelope: Envelope<Fields> = serde_json::from_slice(payload)
        .map_err(|e| format!("FMU state payload unreadable: {e}"))?;
    if envelope.guid != token {
        return Err(format!(
            "FMU state was saved by another build of this FMU (GUID {}, this binary is {token})",
            envelope.guid
        ));
    }
    let Fields {
        times,
        model: fields,
    } = envelope.snapshot;
    let model = model.state_from_fields(fields)?;
    Ok(Snapshot { times, model })
}
