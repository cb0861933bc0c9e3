//! The radio link (paper section 2): one half-duplex 40 kbit/s channel shared by every
//! robot, fed by the command server over one serial link. Each radio frame carries the
//! identification code of its robot (or the broadcast code) and the robots ignore frames
//! for others; a broadcast frame carries the wheel speeds of several robots at once.
//!
//! Frame layout, 8 bytes addressed, `4 + 4 n` bytes broadcast for n robots: sync `0xA5`,
//! robot code (`0xFF` broadcast), sequence number (u8), then per robot its code (broadcast
//! only), left and right wheel speeds (i16 each, mm/s, little-endian) for an addressed
//! frame as `[left, right]` directly, and last an 8-bit checksum (the two's complement of
//! the sum of the previous bytes, so that all bytes sum to zero). On the serial line each
//! byte costs 10 bits (start, 8 data, stop), and the half-duplex radio turns round between
//! frames.
//!
//! [`RadioLink`] schedules frames in time: a frame waits until the channel is free, and a
//! frame that would still be waiting when its robot's next command is due is dropped, so
//! that the robots always get the newest command the bandwidth allows.

use std::collections::VecDeque;

/// The robot code that every robot listens to.
pub const BROADCAST: u8 = 0xFF;
const SYNC: u8 = 0xA5;

/// One robot's wheel speeds for the radio, mm/s.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WheelCommand {
    pub code: u8,
    pub left: i16,
    pub right: i16,
}

/// Encodes one addressed frame.
pub fn addressed_frame(seq: u8, command: WheelCommand) -> Vec<u8> {
    let mut out = vec![SYNC, command.code, seq];
    out.extend_from_slice(&command.left.to_le_bytes());
    out.extend_from_slice(&command.right.to_le_bytes());
    seal(out)
}

/// Encodes one broadcast frame for several robots.
pub fn broadcast_frame(seq: u8, commands: &[WheelCommand]) -> Vec<u8> {
    let mut out = vec![SYNC, BROADCAST, seq];
    for c in commands {
        out.push(c.code);
        out.extend_from_slice(&c.left.to_le_bytes());
        out.extend_from_slice(&c.right.to_le_bytes());
    }
    seal(out)
}

fn seal(mut frame: Vec<u8>) -> Vec<u8> {
    let sum = frame.iter().fold(0u8, |s, b| s.wrapping_add(*b));
    frame.push(0u8.wrapping_sub(sum));
    frame
}

/// What robot `code` takes from a received frame: its wheel speeds, or `None` when the
/// frame is corrupt (checksum, sync, length) or not for it.
pub fn receive(frame: &[u8], code: u8) -> Option<(i16, i16)> {
    if frame.len() < 4 || frame[0] != SYNC {
        return None;
    }
    if frame.iter().fold(0u8, |s, b| s.wrapping_add(*b)) != 0 {
        return None;
    }
    let body = &frame[3..frame.len() - 1];
    let pair = |b: &[u8]| {
        (
            i16::from_le_bytes([b[0], b[1]]),
            i16::from_le_bytes([b[2], b[3]]),
        )
    };
    match frame[1] {
        BROADCAST if body.len().is_multiple_of(5) => {
            body.chunks(5).find(|c| c[0] == code).map(|c| pair(&c[1..]))
        }
        c if c == code && body.len() == 4 => Some(pair(body)),
        _ => None,
    }
}

/// The physical link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkConfig {
    /// Bits per second on air.
    pub bit_rate: f64,
    /// Bits on the line per byte (start and stop bits included).
    pub bits_per_byte: f64,
    /// Seconds the half-duplex radio needs between frames to turn round.
    pub turnaround: f64,
}

impl Default for LinkConfig {
    fn default() -> Self {
        LinkConfig {
            bit_rate: 40_000.0,
            bits_per_byte: 10.0,
            turnaround: 0.0005,
        }
    }
}

impl LinkConfig {
    /// Seconds on air for a frame of `bytes` bytes, turnaround included.
    pub fn airtime(&self, bytes: usize) -> f64 {
        bytes as f64 * self.bits_per_byte / self.bit_rate + self.turnaround
    }

    /// Commands per second per robot the link carries for `robots` robots, addressed
    /// frames or one broadcast frame for all.
    pub fn command_rate(&self, robots: usize, broadcast: bool) -> f64 {
        if robots == 0 {
            return 0.0;
        }
        if broadcast {
            1.0 / self.airtime(4 + 5 * robots)
        } else {
            1.0 / (self.airtime(8) * robots as f64)
        }
    }
}

/// A frame on its way: when it was queued, when it is on air, its bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Delivery {
    pub queued: f64,
    pub delivered: f64,
    pub frame: Vec<u8>,
}

/// The shared channel, frame by frame in time.
#[derive(Debug, Clone)]
pub struct RadioLink {
    config: LinkConfig,
    queue: VecDeque<(f64, f64, Vec<u8>)>,
    free_at: f64,
    dropped: u64,
    sent: u64,
}

impl RadioLink {
    pub fn new(config: LinkConfig) -> RadioLink {
        RadioLink {
            config,
            queue: VecDeque::new(),
            free_at: 0.0,
            dropped: 0,
            sent: 0,
        }
    }

    /// Queues `frame` at time `t`; it is dropped if still waiting at `deadline`.
    pub fn send(&mut self, t: f64, deadline: f64, frame: Vec<u8>) {
        self.queue.push_back((t, deadline, frame));
    }

    /// Everything delivered up to time `t`, in order.
    pub fn advance(&mut self, t: f64) -> Vec<Delivery> {
        let mut out = Vec::new();
        while let Some((queued, deadline, _)) = self.queue.front() {
            let start = self.free_at.max(*queued);
            if start > t {
                break;
            }
            let (queued, deadline) = (*queued, *deadline);
            let Some((_, _, frame)) = self.queue.pop_front() else {
                break;
            };
            if start > deadline {
                self.dropped += 1;
                continue;
            }
            let done = start + self.config.airtime(frame.len());
            self.free_at = done;
            self.sent += 1;
            out.push(Delivery {
                queued,
                delivered: done,
                frame,
            });
        }
        out
    }

    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    pub fn sent(&self) -> u64 {
        self.sent
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_reach_their_robot_only_and_corruption_is_caught() {
        let c = WheelCommand {
            code: 3,
            left: 500,
            right: -250,
        };
        let f = addressed_frame(7, c);
        assert_eq!(f.len(), 8);
        assert_eq!(receive(&f, 3), Some((500, -250)));
        assert_eq!(receive(&f, 2), None);
        let mut bad = f.clone();
        bad[4] ^= 0x10;
        assert_eq!(receive(&bad, 3), None);
        let all: Vec<WheelCommand> = (0..5)
            .map(|code| WheelCommand {
                code,
                left: code as i16 * 100,
                right: 1,
            })
            .collect();
        let b = broadcast_frame(1, &all);
        assert_eq!(b.len(), 4 + 5 * 5);
        for code in 0..5u8 {
            assert_eq!(receive(&b, code), Some((code as i16 * 100, 1)));
        }
        assert_eq!(receive(&b, 9), None);
    }

    #[test]
    fn thirty_commands_a_second_for_five_robots_fit_in_40_kbit() {
        let link = LinkConfig::default();
        // 8 bytes of 10 bits at 40 kbit/s: 2 ms, plus 0.5 ms turnaround.
        assert!((link.airtime(8) - 0.0025).abs() < 1e-12);
        let addressed = link.command_rate(5, false);
        let broadcast = link.command_rate(5, true);
        assert!((addressed - 80.0).abs() < 1e-9, "{addressed}");
        assert!(broadcast > 100.0 && broadcast > addressed, "{broadcast}");
        assert!(addressed >= 30.0);
    }

    #[test]
    fn a_saturated_link_drops_what_it_cannot_send_in_time() {
        let mut radio = RadioLink::new(LinkConfig::default());
        // 40 addressed frames queued at once, all due within 33 ms: only 13 fit.
        for i in 0..40u8 {
            let frame = addressed_frame(
                i,
                WheelCommand {
                    code: i % 5,
                    left: 0,
                    right: 0,
                },
            );
            radio.send(0.0, 1.0 / 30.0, frame);
        }
        let delivered = radio.advance(1.0);
        assert_eq!(delivered.len(), 14);
        assert_eq!(radio.dropped(), 26);
        // In order, back to back.
        for pair in delivered.windows(2) {
            assert!((pair[1].delivered - pair[0].delivered - 0.0025).abs() < 1e-12);
        }
    }
}
