//! The portable byte format of a serialized FMU state (fmi2SerializeFMUstate): a sealed
//! container around a payload written with serde in the postcard format. No pointers, no
//! platform layout.
//!
//! Container layout (integers little-endian):
//!
//! ```text
//! offset  size  field
//! 0       8     magic "KAFOSTAT"
//! 8       4     format version (u32) = FORMAT_VERSION
//! 12      8     GUID length g (u64)
//! 20      g     GUID of the model (UTF-8), must equal the deserializing instance's GUID
//! 20+g    8     payload length p (u64)
//! 28+g    p     payload (see below)
//! 28+g+p  32    SHA-256 of bytes [0, 28+g+p)
//! ```
//!
//! Payload: the FMI layer's part ([`crate::instance::snapshot::FmiLevel`]), the experiment
//! ([`crate::fmu::slave::Experiment`]) and the model's part
//! ([`crate::fmu::slave::FmuModel::Saved`]), each a postcard value. Postcard
//! (wire format 1.0, frozen and specified) was chosen over bincode because it is
//! maintained, compact (varint integers, f64 as their 8 IEEE-754 bytes, so values round
//! trip bit for bit) and strict: it refuses a boolean byte other than 0/1, an unknown enum
//! variant, invalid UTF-8 and truncation. Trailing bytes are refused here.

use serde::de::DeserializeOwned;
use serde::Serialize;
use sha2::{Digest, Sha256};

/// First eight bytes of every serialized state.
pub const MAGIC: [u8; 8] = *b"KAFOSTAT";
/// Version of the layout above and of both models' payloads; bump on any change.
/// 1: hand-written field codec; 2: serde/postcard payload; 3: KafoOrthosis and PatientGait
/// carry the applied gait trial, KafoOrthosis the ∫Σ(f_j v_j)² integral and B_r; 4: start,
/// stop time, clock and initialization flag once, in the experiment, for every model; 5:
/// PatientGait and KneeController carry the start of the step last taken (taken again
/// when the inputs at its end are set).
pub const FORMAT_VERSION: u32 = 5;
const CHECKSUM_LEN: usize = 32;
const HEADER_LEN: usize = 8 + 4 + 8;

fn checksum(bytes: &[u8]) -> [u8; CHECKSUM_LEN] {
    let mut out = [0u8; CHECKSUM_LEN];
    out.copy_from_slice(&Sha256::digest(bytes));
    out
}

/// One postcard value at the start of `bytes`, and the bytes after it.
pub fn decode_value<'a, T: DeserializeOwned>(
    bytes: &'a [u8],
    what: &str,
) -> Result<(T, &'a [u8]), String> {
    postcard::take_from_bytes(bytes).map_err(|e| format!("invalid state: {what}: {e}"))
}

/// Appends the postcard bytes of `value`.
pub fn encode_value<T: Serialize>(value: &T, out: &mut Vec<u8>) -> Result<(), String> {
    let bytes = postcard::to_stdvec(value).map_err(|e| format!("cannot encode the state: {e}"))?;
    out.extend_from_slice(&bytes);
    Ok(())
}

/// Fails unless every payload byte was used.
pub fn expect_end(rest: &[u8]) -> Result<(), String> {
    if rest.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "invalid state: {} unread bytes after the last field",
            rest.len()
        ))
    }
}

/// Wraps a payload: magic, version, GUID, payload length, payload, SHA-256.
pub fn seal(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut b = Vec::with_capacity(HEADER_LEN + guid.len() + 8 + payload.len() + CHECKSUM_LEN);
    b.extend_from_slice(&MAGIC);
    b.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    b.extend_from_slice(&(guid.len() as u64).to_le_bytes());
    b.extend_from_slice(guid.as_bytes());
    b.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    b.extend_from_slice(payload);
    let sum = checksum(&b);
    b.extend_from_slice(&sum);
    b
}

/// The little-endian u64 at `at`, if the bytes hold one there.
fn u64_at(bytes: &[u8], at: usize) -> Option<u64> {
    let b = bytes.get(at..at.checked_add(8)?)?;
    Some(u64::from_le_bytes(b.try_into().ok()?))
}

/// Checks a sealed state against the instance's GUID and returns its payload.
/// Order: magic, version, checksum, GUID, lengths — each with its own reason.
pub fn unseal<'a>(bytes: &'a [u8], guid: &str) -> Result<&'a [u8], String> {
    let min = HEADER_LEN + 8 + CHECKSUM_LEN;
    if bytes.len() < min {
        return Err(format!(
            "{} bytes are too few for a serialized state (at least {min})",
            bytes.len()
        ));
    }
    if bytes[..8] != MAGIC {
        return Err("not a serialized state of this FMU (wrong magic number)".into());
    }
    let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized state format version {version} is not supported (this FMU reads version {FORMAT_VERSION})"
        ));
    }
    let (body, sum) = bytes.split_at(bytes.len() - CHECKSUM_LEN);
    if checksum(body) != sum {
        return Err(format!(
            "checksum mismatch: the {} bytes are truncated or corrupted",
            bytes.len()
        ));
    }
    let truncated = |what: &str| format!("truncated state: {what}");
    let guid_len = u64_at(body, 12)
        .and_then(|n| usize::try_from(n).ok())
        .filter(|&n| n <= body.len() - HEADER_LEN)
        .ok_or_else(|| truncated("GUID length"))?;
    let state_guid = std::str::from_utf8(&body[HEADER_LEN..HEADER_LEN + guid_len])
        .map_err(|_| "invalid state: the GUID is not UTF-8".to_string())?;
    if state_guid != guid {
        return Err(format!(
            "the state was serialized by a model with GUID {state_guid}, this instance's GUID is {guid}"
        ));
    }
    let at = HEADER_LEN + guid_len;
    let p = u64_at(body, at).ok_or_else(|| truncated("payload length"))?;
    let start = at + 8;
    if u64::try_from(body.len() - start).ok() != Some(p) {
        return Err(format!(
            "payload length {p} does not match the {} bytes present",
            body.len() - start
        ));
    }
    Ok(&body[start..])
}

/// One model's part of a payload: the saved value, with every byte used.
pub fn decode_model<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, String> {
    let (value, rest) = decode_value(bytes, "model state")?;
    expect_end(rest)?;
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_every_corruption_refused() {
        let value = (
            -0.0f64,
            f64::NAN,
            Some(2.5f64),
            None::<f64>,
            true,
            "ä%".to_string(),
            u64::MAX,
        );
        let mut payload = Vec::new();
        encode_value(&value, &mut payload).unwrap();
        let sealed = seal("{g}", &payload);
        let p = unseal(&sealed, "{g}").unwrap();
        let back: (f64, f64, Option<f64>, Option<f64>, bool, String, u64) =
            decode_model(p).unwrap();
        assert_eq!(back.0.to_bits(), (-0.0f64).to_bits());
        assert_eq!(back.1.to_bits(), f64::NAN.to_bits());
        assert_eq!((back.2, back.3, back.4), (Some(2.5), None, true));
        assert_eq!((back.5.as_str(), back.6), ("ä%", u64::MAX));

        assert!(unseal(&sealed, "{other}").unwrap_err().contains("GUID"));
        for n in 0..sealed.len() {
            assert!(unseal(&sealed[..n], "{g}").is_err(), "truncated to {n}");
        }
        for k in 0..sealed.len() {
            let mut b = sealed.clone();
            b[k] ^= 0x10;
            assert!(unseal(&b, "{g}").is_err(), "flip at {k}");
        }
        let mut b = sealed.clone();
        b[8] = 7;
        assert!(unseal(&b, "{g}").unwrap_err().contains("version 7"));
        // Inside a valid container: truncated, trailing and ill-typed payloads.
        type V = (f64, f64, Option<f64>, Option<f64>, bool, String, u64);
        assert!(decode_model::<V>(&payload[..payload.len() - 1]).is_err());
        let mut long = payload.clone();
        long.push(0);
        assert!(decode_model::<V>(&long)
            .unwrap_err()
            .contains("unread bytes"));
        assert!(decode_model::<bool>(&[2]).is_err());
        assert!(decode_model::<String>(&[2, 0xff, 0xfe]).is_err());
    }
}
