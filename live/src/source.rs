//! Who may send (`serve --allow`): IP networks, and the policy that picks
//! the one sender whose packets are used (docs/PROTOCOL.md, "Who may
//! send").

use std::fmt;
use std::net::IpAddr;
use std::str::FromStr;

use crate::error::AllowError;

/// An IP network: an address and a prefix length (`10.0.0.0/8`,
/// `fd00::/8`); a bare address is the network of that host alone. IPv4
/// senders seen through a dual-stack IPv6 socket (`::ffff:a.b.c.d`) are
/// matched as IPv4.
///
/// ```
/// use live::IpNet;
/// let lan: IpNet = "192.168.1.0/24".parse().unwrap();
/// assert!(lan.contains("192.168.1.20".parse().unwrap()));
/// assert!(!lan.contains("192.168.2.20".parse().unwrap()));
/// assert!(lan.contains("::ffff:192.168.1.20".parse().unwrap()));
/// let host: IpNet = "127.0.0.1".parse().unwrap();
/// assert!(!host.contains("127.0.0.2".parse().unwrap()));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IpNet {
    addr: IpAddr,
    prefix: u8,
}

impl IpNet {
    /// Whether `ip` is in the network.
    pub fn contains(&self, ip: IpAddr) -> bool {
        match (self.addr, ip.to_canonical()) {
            (IpAddr::V4(net), IpAddr::V4(ip)) => {
                let mask = u32::MAX
                    .checked_shl(32 - u32::from(self.prefix))
                    .unwrap_or(0);
                u32::from(net) & mask == u32::from(ip) & mask
            }
            (IpAddr::V6(net), IpAddr::V6(ip)) => {
                let mask = u128::MAX
                    .checked_shl(128 - u32::from(self.prefix))
                    .unwrap_or(0);
                u128::from(net) & mask == u128::from(ip) & mask
            }
            _ => false,
        }
    }
}

impl fmt::Display for IpNet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.addr, self.prefix)
    }
}

impl FromStr for IpNet {
    type Err = AllowError;
    fn from_str(text: &str) -> Result<Self, AllowError> {
        let syntax = || AllowError::Syntax {
            text: text.to_owned(),
        };
        let (addr, prefix) = match text.split_once('/') {
            Some((addr, prefix)) => (addr, Some(prefix)),
            None => (text, None),
        };
        let addr = addr.parse::<IpAddr>().map_err(|_| syntax())?.to_canonical();
        let bits = if addr.is_ipv4() { 32 } else { 128 };
        let prefix = match prefix {
            None => bits,
            Some(p) => p.parse::<u8>().map_err(|_| syntax())?,
        };
        if prefix > bits {
            return Err(AllowError::Prefix {
                text: text.to_owned(),
                prefix,
                bits,
            });
        }
        Ok(IpNet { addr, prefix })
    }
}

/// One `--allow` value: a network, or `any`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Allow {
    /// Every sender, each packet used (no latch).
    Any,
    /// Senders in this network.
    Net(IpNet),
}

impl FromStr for Allow {
    type Err = AllowError;
    fn from_str(text: &str) -> Result<Self, AllowError> {
        if text == "any" {
            Ok(Allow::Any)
        } else {
            text.parse().map(Allow::Net)
        }
    }
}

/// Whose packets `serve` uses. With [`SourcePolicy::FirstSender`] and
/// [`SourcePolicy::Allowed`], the first sender (address and port) with a
/// valid packet takes the latch, and every other sender is ignored
/// (counted as foreign) until it has been silent for longer than the
/// silence timeout; `Allowed` also ignores senders outside its networks.
///
/// ```
/// use live::{Allow, SourcePolicy};
/// let lan = SourcePolicy::from_allow(&["10.0.0.0/8".parse().unwrap()]).unwrap();
/// assert_eq!(lan.to_string(), "10.0.0.0/8 (one sender at a time)");
/// assert_eq!(SourcePolicy::from_allow(&[]), Ok(SourcePolicy::FirstSender));
/// assert_eq!(SourcePolicy::from_allow(&[Allow::Any]), Ok(SourcePolicy::Any));
/// assert!(SourcePolicy::from_allow(&[Allow::Any, "::1".parse().unwrap()]).is_err());
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum SourcePolicy {
    /// Latch onto the first valid sender (the default).
    #[default]
    FirstSender,
    /// Latch onto the first valid sender in these networks.
    Allowed(Vec<IpNet>),
    /// Every sender's packets, one stream (no latch): any host on the
    /// network moves the cabin.
    Any,
}

impl SourcePolicy {
    /// The policy of the `--allow` values: none is
    /// [`SourcePolicy::FirstSender`]; `any` must stand alone.
    pub fn from_allow(values: &[Allow]) -> Result<SourcePolicy, AllowError> {
        let nets: Vec<IpNet> = values
            .iter()
            .filter_map(|a| match a {
                Allow::Net(n) => Some(*n),
                Allow::Any => None,
            })
            .collect();
        match (values.contains(&Allow::Any), nets.is_empty()) {
            (true, true) => Ok(SourcePolicy::Any),
            (true, false) => Err(AllowError::AnyWithOthers),
            (false, true) => Ok(SourcePolicy::FirstSender),
            (false, false) => Ok(SourcePolicy::Allowed(nets)),
        }
    }

    /// Whether a packet from `ip` may be considered at all.
    pub(crate) fn admits(&self, ip: IpAddr) -> bool {
        match self {
            SourcePolicy::FirstSender | SourcePolicy::Any => true,
            SourcePolicy::Allowed(nets) => nets.iter().any(|n| n.contains(ip)),
        }
    }

    /// Whether one sender at a time takes the latch.
    pub(crate) fn latches(&self) -> bool {
        !matches!(self, SourcePolicy::Any)
    }
}

impl fmt::Display for SourcePolicy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SourcePolicy::FirstSender => f.write_str("first sender"),
            SourcePolicy::Any => f.write_str("any"),
            SourcePolicy::Allowed(nets) => {
                for (i, n) in nets.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{n}")?;
                }
                f.write_str(" (one sender at a time)")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ip(s: &str) -> IpAddr {
        s.parse().unwrap()
    }

    /// Networks of both families and prefix lengths 0 and full; malformed
    /// values say what is wrong.
    #[test]
    fn networks() {
        let all4: IpNet = "0.0.0.0/0".parse().unwrap();
        assert!(all4.contains(ip("203.0.113.9")));
        assert!(!all4.contains(ip("::1")), "families never mix");
        let v6: IpNet = "fd00::/8".parse().unwrap();
        assert!(v6.contains(ip("fd12::5")));
        assert!(!v6.contains(ip("fe80::1")));
        let host: IpNet = "::1".parse().unwrap();
        assert_eq!(host.to_string(), "::1/128");
        assert!(host.contains(ip("::1")));
        let masked: IpNet = "10.1.2.3/8".parse().unwrap();
        assert!(masked.contains(ip("10.200.0.1")));
        for bad in [
            "",
            "10.0.0",
            "10.0.0.0/",
            "10.0.0.0/x",
            "host.lan",
            "10.0.0.1:4444",
        ] {
            assert!(
                matches!(bad.parse::<IpNet>(), Err(AllowError::Syntax { .. })),
                "{bad}"
            );
        }
        assert_eq!(
            "10.0.0.0/33".parse::<IpNet>(),
            Err(AllowError::Prefix {
                text: "10.0.0.0/33".into(),
                prefix: 33,
                bits: 32
            })
        );
    }

    /// The policies admit what they say.
    #[test]
    fn policies_admit() {
        let lan = SourcePolicy::Allowed(vec!["192.168.1.0/24".parse().unwrap()]);
        assert!(lan.admits(ip("192.168.1.7")));
        assert!(!lan.admits(ip("192.168.7.1")));
        assert!(lan.latches());
        assert!(SourcePolicy::FirstSender.admits(ip("8.8.8.8")));
        assert!(SourcePolicy::FirstSender.latches());
        assert!(!SourcePolicy::Any.latches());
    }
}
