//! The GLB container: a 12-byte header, a JSON chunk and a binary chunk, each padded to 4 bytes.

/// `glTF` in little-endian ASCII.
pub const GLB_MAGIC: u32 = 0x4654_6C67;
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// The bytes of a GLB file holding `json` and `bin` (which must already be a multiple of 4).
pub(crate) fn glb_bytes(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let json_len = json.len().next_multiple_of(4);
    let bin_len = bin.len().next_multiple_of(4);
    let total = 12 + 8 + json_len + if bin.is_empty() { 0 } else { 8 + bin_len };
    let mut out = Vec::with_capacity(total);
    for word in [GLB_MAGIC, 2, total as u32, json_len as u32, CHUNK_JSON] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    out.extend_from_slice(json);
    out.resize(20 + json_len, b' ');
    if !bin.is_empty() {
        out.extend_from_slice(&(bin_len as u32).to_le_bytes());
        out.extend_from_slice(&CHUNK_BIN.to_le_bytes());
        out.extend_from_slice(bin);
        out.resize(total, 0);
    }
    out
}

/// Splits a GLB file into its JSON and binary chunks; `None` when it is not one.
pub fn glb_chunks(bytes: &[u8]) -> Option<(&[u8], &[u8])> {
    let word = |at: usize| bytes.get(at..at + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    if word(0)? != GLB_MAGIC || word(4)? != 2 || word(8)? as usize != bytes.len() || word(16)? != CHUNK_JSON {
        return None;
    }
    let json_end = 20 + word(12)? as usize;
    let json = bytes.get(20..json_end)?;
    if json_end == bytes.len() {
        return Some((json, &[]));
    }
    let bin_len = word(json_end)? as usize;
    if word(json_end + 4)? != CHUNK_BIN {
        return None;
    }
    Some((json, bytes.get(json_end + 8..json_end + 8 + bin_len)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_round_trip_with_padding() {
        let bytes = glb_bytes(b"{\"a\":1}", &[1, 2, 3, 4, 5, 6, 7, 8]);
        assert_eq!(bytes.len() % 4, 0);
        let (json, bin) = glb_chunks(&bytes).expect("a GLB");
        assert_eq!(json, b"{\"a\":1} ");
        assert_eq!(bin, &[1, 2, 3, 4, 5, 6, 7, 8]);
        assert!(glb_chunks(&bytes[..bytes.len() - 4]).is_none(), "a cut file is no GLB");
    }
}
