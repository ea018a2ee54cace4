//! Errors of the live interface.

/// A packet that cannot be used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PacketError {
    /// The packet has the wrong length.
    #[error("wrong size: {got} bytes, expected {expected}")]
    Size {
        /// Bytes the format needs.
        expected: usize,
        /// Bytes received.
        got: usize,
    },
    /// The packet's length is none of the format's.
    #[error("wrong size: {got} bytes, expected one of {expected:?}")]
    Sizes {
        /// The lengths the format allows.
        expected: &'static [usize],
        /// Bytes received.
        got: usize,
    },
    /// With a key: the packet carries no tag, or a tag that does not
    /// verify (forged, altered, truncated, or made with another key).
    #[error("no valid authentication tag")]
    Unauthenticated,
    /// The first four bytes are not the format's magic.
    #[error("wrong magic")]
    Magic,
    /// A value is NaN or infinite.
    #[error("non-finite value in {field}")]
    NonFinite {
        /// The field.
        field: &'static str,
    },
    /// A BeamNG packet whose up vector disagrees with its angles by more
    /// than 5° (another angle convention).
    #[error("up vector inconsistent with roll, pitch and yaw")]
    Inconsistent,
}

/// An `--allow` value that is not a sender rule.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum AllowError {
    /// Neither an IP address, nor one with a prefix length, nor `any`.
    #[error("`{text}` is not an IP address, a network ADDR/PREFIX or `any`")]
    Syntax {
        /// The value given.
        text: String,
    },
    /// A prefix longer than the address.
    #[error("`{text}`: prefix /{prefix} is longer than the address ({bits} bits)")]
    Prefix {
        /// The value given.
        text: String,
        /// The prefix length.
        prefix: u8,
        /// Bits of the address.
        bits: u8,
    },
    /// `any` together with addresses.
    #[error("`any` admits every sender: it cannot be combined with addresses")]
    AnyWithOthers,
}

/// A key file that cannot be used (`serve --key`, `replay --key`).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum KeyError {
    /// The file cannot be read (missing, not permitted).
    #[error("key file {}: {source}", path.display())]
    Read {
        /// The file.
        path: std::path::PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Group or others may read or write the file.
    #[error("key file {}: mode {mode:04o} lets group or others at the key; `chmod 600` it", path.display())]
    Permissions {
        /// The file.
        path: std::path::PathBuf,
        /// Its permission bits.
        mode: u32,
    },
    /// The key is not 32 bytes long (raw, or 64 hex digits).
    #[error("key file {}: {got} bytes of key, expected {expected} (32 random bytes, raw or as 64 hex digits)", path.display())]
    Length {
        /// The file.
        path: std::path::PathBuf,
        /// Bytes of key found (raw bytes, or hex digits / 2).
        got: usize,
        /// Bytes needed.
        expected: usize,
    },
}

/// A failure of `serve` or `replay` (sockets).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LiveError {
    /// Binding or configuring a socket failed.
    #[error("{what} {addr}: {source}")]
    Socket {
        /// What the socket is for.
        what: &'static str,
        /// Its address.
        addr: std::net::SocketAddr,
        /// The cause.
        source: std::io::Error,
    },
    /// The output rate is not a whole multiple of the controller's.
    #[error("output rate {rate} Hz is not a whole multiple (≥ 1) of the controller's {} Hz (dt {dt} s)", 1.0 / dt)]
    OutputRate {
        /// The rate asked for, Hz.
        rate: f64,
        /// The controller step, s.
        dt: f64,
    },
    /// A key given for a format without tags.
    #[error("a key authenticates cuegen (CUE1) packets only, not {format}")]
    KeyFormat {
        /// The format asked for.
        format: crate::Format,
    },
    /// The settings are invalid.
    #[error(transparent)]
    Mpc(#[from] mpc::Error),
}
