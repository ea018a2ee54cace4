//! Live motion cueing over UDP: a vehicle simulation streams its motion, a
//! cueing controller runs at its own rate on a monotonic clock, and every
//! tick a setpoint goes to the motion computer (docs/PROTOCOL.md).
//!
//! [`serve`] is the loop, [`replay`] the client that streams a drive;
//! [`Sample`] and [`Setpoint`] are cuegen's packets (with [`Key`] for
//! authenticated ones), [`BeamNgMotion`] is BeamNG's MotionSim packet and
//! [`ForzaMotion`] Forza's Data Out, each with its conversion to specific
//! force and body rates; [`SourcePolicy`] says whose packets are used.
#![warn(missing_docs)]

mod attitude;
mod auth;
mod beamng;
mod error;
mod format;
mod forza;
mod inbox;
mod packet;
mod replay;
mod serve;
mod source;
mod stream;
#[cfg(test)]
mod test_drive;

pub use auth::{Key, KEY_LEN, TAG_LEN};
pub use beamng::{BeamNgEncoder, BeamNgMotion, BEAMNG_LEN};
pub use error::{AllowError, KeyError, LiveError, PacketError};
pub use format::Format;
pub use forza::{ForzaEncoder, ForzaMotion, FORZA_LENS, FORZA_SLED_LEN};
pub use packet::{
    fallback_code, status_code, Sample, Setpoint, AUTH_SAMPLE_LEN, COMMAND_HEADER_LEN, SAMPLE_LEN,
    STATUS_PARKING,
};
pub use replay::{replay, ReplayReport, ReplaySettings};
pub use serve::{serve, ServeReport, ServeSettings, Tick};
pub use source::{Allow, IpNet, SourcePolicy};
