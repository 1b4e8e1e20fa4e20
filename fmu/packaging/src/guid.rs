//! The FMU GUID: a content hash (SHA-256) of everything the binary is generated from.

use sha2::{Digest, Sha256};

/// GUID `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from the first 16 bytes of
/// SHA-256(len₁ ‖ part₁ ‖ len₂ ‖ part₂ ‖ …) (length prefixes keep part boundaries unambiguous).
pub fn content_guid(parts: &[&[u8]]) -> String {
    let mut hasher = Sha256::new();
    for part in parts {
        hasher.update((part.len() as u64).to_le_bytes());
        hasher.update(part);
    }
    let digest = hasher.finalize();
    let hex: String = digest.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depends_on_every_part_and_on_boundaries() {
        let a = content_guid(&[b"urdf", b"opts"]);
        assert_eq!(a.len(), 38);
        assert_eq!(a, content_guid(&[b"urdf", b"opts"]));
        assert_ne!(a, content_guid(&[b"urdf", b"opts2"]));
        assert_ne!(a, content_guid(&[b"urd", b"fopts"]));
    }
}
