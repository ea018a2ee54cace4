//! The order of one sender's packets: next, duplicate, late, or a restart
//! of the sender (docs/PROTOCOL.md, "Faults" and "Who may send").

/// Where a packet stands in its sender's stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Order {
    /// A sequence number, one more per packet (`CUE1`).
    Counter(u32),
    /// A clock in milliseconds (Forza's `TimestampMS`).
    Millis(u32),
    /// None (BeamNG): every packet is the next.
    Unordered,
}

impl Order {
    /// How far back a packet may be and still be a late one of the same
    /// stream: about a second of packets (100 sequence numbers, 1 s at
    /// 100 Hz; 1000 ms). Further back is a restart of the sender.
    fn window(self) -> u32 {
        match self {
            Order::Counter(_) => 100,
            Order::Millis(_) | Order::Unordered => 1000,
        }
    }

    fn value(self) -> Option<u32> {
        match self {
            Order::Counter(v) | Order::Millis(v) => Some(v),
            Order::Unordered => None,
        }
    }
}

/// What a packet is to its sender's stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// Newer than every packet so far: used; `dropped` packets were
    /// skipped (sequence numbers only).
    Next {
        /// Sequence numbers skipped.
        dropped: u64,
    },
    /// The sender started again: used, and the stream goes on from it.
    Restart,
    /// The same order as the newest: not used.
    Duplicate,
    /// Older than the newest, within the window: not used.
    Late,
}

/// The newest order of one sender's stream, and whether a jump back
/// beyond the window counts as a restart (not with a key: a recorded
/// packet replayed is such a jump, and only a silence may restart an
/// authenticated stream).
#[derive(Clone, Debug)]
pub(crate) struct Stream {
    newest: Option<u32>,
    jump_back_restarts: bool,
}

impl Stream {
    /// A stream with nothing received yet.
    pub(crate) fn new(jump_back_restarts: bool) -> Self {
        Stream {
            newest: None,
            jump_back_restarts,
        }
    }

    /// Judges a packet of order `order`; `after_silence`: the sender was
    /// silent for longer than the silence timeout before it, so any order
    /// not newer than the newest is a restart.
    pub(crate) fn judge(&mut self, order: Order, after_silence: bool) -> Verdict {
        let (Some(s), Some(newest)) = (order.value(), self.newest) else {
            self.newest = order.value();
            return Verdict::Next { dropped: 0 };
        };
        let verdict = if s > newest {
            let dropped = match order {
                Order::Counter(_) => u64::from(s - newest - 1),
                _ => 0,
            };
            Verdict::Next { dropped }
        } else if after_silence || (self.jump_back_restarts && newest - s > order.window()) {
            Verdict::Restart
        } else if s == newest {
            Verdict::Duplicate
        } else {
            Verdict::Late
        };
        if matches!(verdict, Verdict::Next { .. } | Verdict::Restart) {
            self.newest = Some(s);
        }
        verdict
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Order::{Counter, Millis};

    /// In order, a gap, a duplicate and reordering within the window.
    #[test]
    fn in_order_gaps_duplicates_late() {
        let mut s = Stream::new(true);
        assert_eq!(s.judge(Counter(10), false), Verdict::Next { dropped: 0 });
        assert_eq!(s.judge(Counter(11), false), Verdict::Next { dropped: 0 });
        assert_eq!(s.judge(Counter(14), false), Verdict::Next { dropped: 2 });
        assert_eq!(s.judge(Counter(14), false), Verdict::Duplicate);
        assert_eq!(s.judge(Counter(12), false), Verdict::Late);
        assert_eq!(s.judge(Counter(15), false), Verdict::Next { dropped: 0 });
    }

    /// A jump back by more than the window restarts the stream, which then
    /// goes on from there; exactly the window back is still late.
    #[test]
    fn jump_back_beyond_the_window_is_a_restart() {
        let mut s = Stream::new(true);
        s.judge(Counter(5000), false);
        assert_eq!(s.judge(Counter(4900), false), Verdict::Late);
        assert_eq!(s.judge(Counter(4899), false), Verdict::Restart);
        assert_eq!(s.judge(Counter(0), false), Verdict::Restart);
        assert_eq!(s.judge(Counter(1), false), Verdict::Next { dropped: 0 });
        // One huge number (forged or not) is followed by a restart at once.
        assert_eq!(
            s.judge(Counter(4_000_000_000), false),
            Verdict::Next {
                dropped: 3_999_999_998
            }
        );
        assert_eq!(s.judge(Counter(2), false), Verdict::Restart);
        // Forza's clock: a window of 1000 ms; the clock wrapping to 0 is a
        // restart too.
        let mut m = Stream::new(true);
        m.judge(Millis(u32::MAX - 5), false);
        assert_eq!(m.judge(Millis(u32::MAX - 1005), false), Verdict::Late);
        assert_eq!(m.judge(Millis(3), false), Verdict::Restart);
        assert_eq!(m.judge(Millis(19), false), Verdict::Next { dropped: 0 });
    }

    /// After a silence, any order not newer is a restart (even within the
    /// window, even equal); a newer one simply goes on.
    #[test]
    fn after_silence_anything_restarts() {
        let mut s = Stream::new(true);
        s.judge(Counter(50), false);
        assert_eq!(s.judge(Counter(50), true), Verdict::Restart);
        assert_eq!(s.judge(Counter(40), true), Verdict::Restart);
        assert_eq!(s.judge(Counter(60), true), Verdict::Next { dropped: 19 });
    }

    /// With a key, a jump back while the sender is live is a replay: late,
    /// however far back; only a silence restarts.
    #[test]
    fn authenticated_streams_restart_only_after_silence() {
        let mut s = Stream::new(false);
        s.judge(Counter(5000), false);
        assert_eq!(s.judge(Counter(0), false), Verdict::Late);
        assert_eq!(s.judge(Counter(5000), false), Verdict::Duplicate);
        assert_eq!(s.judge(Counter(0), true), Verdict::Restart);
    }

    /// Unordered packets (BeamNG) are all used.
    #[test]
    fn unordered_are_all_next() {
        let mut s = Stream::new(true);
        for _ in 0..3 {
            assert_eq!(
                s.judge(Order::Unordered, false),
                Verdict::Next { dropped: 0 }
            );
        }
    }
}
