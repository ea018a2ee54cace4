//! The shared key of authenticated `CUE1` packets and their tags:
//! HMAC-SHA256 over the packet, truncated to its first 16 bytes
//! (docs/PROTOCOL.md, "Authenticated CUE1").

use std::fmt;
use std::path::Path;

use hmac::{Hmac, Mac};
use sha2::Sha256;

use crate::error::KeyError;

/// Bytes of a key.
pub const KEY_LEN: usize = 32;
/// Bytes of a tag (the left half of HMAC-SHA256).
pub const TAG_LEN: usize = 16;

/// A 32-byte key shared by the sender and `serve`, ready to tag and verify
/// (the HMAC's keyed state is computed once). `Debug` does not show it.
///
/// ```
/// use live::Key;
/// let key = Key::new([7; 32]);
/// let tag = key.tag(b"CUE1 packet");
/// assert!(key.verify(b"CUE1 packet", &tag));
/// assert!(!key.verify(b"CUE1 packeT", &tag));
/// assert!(!key.verify(b"CUE1 packet", &tag[..8]));
/// ```
#[derive(Clone)]
pub struct Key {
    bytes: [u8; KEY_LEN],
    mac: Hmac<Sha256>,
}

impl PartialEq for Key {
    fn eq(&self, other: &Key) -> bool {
        self.bytes == other.bytes
    }
}

impl Eq for Key {}

impl fmt::Debug for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("Key(..)")
    }
}

impl Key {
    /// The key of these bytes.
    pub fn new(bytes: [u8; KEY_LEN]) -> Key {
        Key {
            bytes,
            mac: Hmac::<Sha256>::new_from_slice(&bytes).expect("HMAC takes keys of any length"),
        }
    }

    /// Reads a key file: exactly 32 bytes (raw), or 64 hex digits
    /// (surrounding whitespace ignored). Refuses a missing or unreadable
    /// file, one that group or others may read or write (Unix), and a key
    /// of any other length.
    pub fn from_file(path: &Path) -> Result<Key, KeyError> {
        let read = |source| KeyError::Read {
            path: path.to_owned(),
            source,
        };
        let metadata = std::fs::metadata(path).map_err(read)?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = metadata.permissions().mode() & 0o7777;
            if mode & 0o077 != 0 {
                return Err(KeyError::Permissions {
                    path: path.to_owned(),
                    mode,
                });
            }
        }
        #[cfg(not(unix))]
        let _ = metadata;
        let bytes = std::fs::read(path).map_err(read)?;
        let key = parse_key(&bytes).map_err(|got| KeyError::Length {
            path: path.to_owned(),
            got,
            expected: KEY_LEN,
        })?;
        Ok(Key::new(key))
    }

    /// The tag of `message`: the first 16 bytes of HMAC-SHA256.
    pub fn tag(&self, message: &[u8]) -> [u8; TAG_LEN] {
        let mut mac = self.mac.clone();
        mac.update(message);
        let full = mac.finalize().into_bytes();
        full[..TAG_LEN].try_into().expect("SHA-256 has 32 bytes")
    }

    /// Whether `tag` is the tag of `message`, compared in constant time
    /// (a tag of another length never is).
    pub fn verify(&self, message: &[u8], tag: &[u8]) -> bool {
        if tag.len() != TAG_LEN {
            return false;
        }
        let mut mac = self.mac.clone();
        mac.update(message);
        mac.verify_truncated_left(tag).is_ok()
    }
}

/// The key in a key file's bytes, or the number of key bytes found.
fn parse_key(bytes: &[u8]) -> Result<[u8; KEY_LEN], usize> {
    if let Ok(raw) = <[u8; KEY_LEN]>::try_from(bytes) {
        return Ok(raw);
    }
    let text = bytes.trim_ascii();
    if !text.iter().all(u8::is_ascii_hexdigit) {
        return Err(bytes.len());
    }
    if text.len() != 2 * KEY_LEN {
        return Err(text.len() / 2);
    }
    let digit = |c: u8| (c as char).to_digit(16).expect("a hex digit") as u8;
    Ok(std::array::from_fn(|i| {
        16 * digit(text[2 * i]) + digit(text[2 * i + 1])
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Raw and hex key files give the same key; other lengths say how many
    /// bytes they have.
    #[test]
    fn key_file_contents() {
        let raw: [u8; 32] = std::array::from_fn(|i| i as u8 * 7);
        let hex: String = raw.iter().map(|b| format!("{b:02x}")).collect();
        assert_eq!(parse_key(&raw), Ok(raw));
        assert_eq!(parse_key(hex.as_bytes()), Ok(raw));
        assert_eq!(parse_key(format!("  {hex}\n").as_bytes()), Ok(raw));
        assert_eq!(parse_key(hex.to_uppercase().as_bytes()), Ok(raw));
        assert_eq!(parse_key(&raw[..31]), Err(31));
        assert_eq!(parse_key(&hex.as_bytes()[..62]), Err(31));
        assert_eq!(parse_key(format!("{hex}00\n").as_bytes()), Err(33));
        assert_eq!(parse_key(b""), Err(0));
        assert_eq!(parse_key(b"not a key\n"), Err(10));
    }

    /// Files refused: missing, readable by others, too short; each error
    /// names the file and what is wrong.
    #[cfg(unix)]
    #[test]
    fn key_files_refused() {
        use std::os::unix::fs::PermissionsExt;
        let dir = std::env::temp_dir().join(format!("cuegen-key-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let write = |name: &str, bytes: &[u8], mode: u32| {
            let path = dir.join(name);
            std::fs::write(&path, bytes).unwrap();
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(mode)).unwrap();
            path
        };
        let good = write("good.key", &[3; 32], 0o600);
        let key = Key::from_file(&good).unwrap();
        assert_eq!(key.tag(b"x"), Key::new([3; 32]).tag(b"x"));
        assert_eq!(format!("{key:?}"), "Key(..)");

        let open = write("open.key", &[3; 32], 0o644);
        let err = Key::from_file(&open).unwrap_err();
        assert!(
            matches!(err, KeyError::Permissions { mode: 0o644, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("open.key"), "{err}");
        let group = write("group.key", &[3; 32], 0o620);
        assert!(matches!(
            Key::from_file(&group),
            Err(KeyError::Permissions { .. })
        ));

        let short = write("short.key", &[3; 16], 0o600);
        let err = Key::from_file(&short).unwrap_err();
        assert!(
            matches!(
                err,
                KeyError::Length {
                    got: 16,
                    expected: 32,
                    ..
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("short.key: 16 bytes"), "{err}");

        let missing = dir.join("missing.key");
        let err = Key::from_file(&missing).unwrap_err();
        assert!(matches!(err, KeyError::Read { .. }), "{err}");
        assert!(err.to_string().contains("missing.key"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
