//! The messages made only of numbers (FIRASim's ball, robot, field, wheel command and ball
//! replacement; VSSReferee's robot), written by hand instead of generated.
//!
//! Why: in proto3 a field equal to its default is left off the wire, and prost compares
//! a double with `!= 0.0`, so it drops `-0.0`; upstream encoders (C++, Python) compare the
//! bits and send it (a robot standing still facing down reports `vy = -0.0`). Encoding a
//! double when its bits are not zero keeps our bytes equal to theirs, field for field, and
//! decoding is the ordinary proto3 decoding (unknown fields skipped).

use prost::bytes::{Buf, BufMut};
use prost::encoding::{self, DecodeContext, WireType};
use prost::DecodeError;

/// Whether a field holds its proto3 default as upstream encoders see it (bitwise).
trait WireDefault {
    fn is_wire_default(&self) -> bool;
}

impl WireDefault for f64 {
    fn is_wire_default(&self) -> bool {
        self.to_bits() == 0
    }
}

impl WireDefault for u32 {
    fn is_wire_default(&self) -> bool {
        *self == 0
    }
}

impl WireDefault for bool {
    fn is_wire_default(&self) -> bool {
        !*self
    }
}

/// A proto3 message of scalar fields: `name: rust_type = encoding_module(tag)`.
macro_rules! scalar_message {
    ($(#[$meta:meta])* $name:ident { $($(#[$field_meta:meta])* $field:ident : $ty:ty = $kind:ident($tag:literal)),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, PartialEq, Default, Debug)]
        pub struct $name {
            $($(#[$field_meta])* pub $field: $ty,)*
        }

        impl prost::Message for $name {
            fn encode_raw(&self, buf: &mut impl BufMut) {
                $(if !self.$field.is_wire_default() {
                    encoding::$kind::encode($tag, &self.$field, buf);
                })*
            }

            fn merge_field(
                &mut self,
                tag: u32,
                wire_type: WireType,
                buf: &mut impl Buf,
                ctx: DecodeContext,
            ) -> Result<(), DecodeError> {
                match tag {
                    $($tag => encoding::$kind::merge(wire_type, &mut self.$field, buf, ctx)
                        .map_err(|mut e| {
                            e.push(stringify!($name), stringify!($field));
                            e
                        }),)*
                    _ => encoding::skip_field(wire_type, tag, buf, ctx),
                }
            }

            fn encoded_len(&self) -> usize {
                0 $(+ if self.$field.is_wire_default() {
                    0
                } else {
                    encoding::$kind::encoded_len($tag, &self.$field)
                })*
            }

            fn clear(&mut self) {
                *self = Self::default();
            }
        }
    };
}

scalar_message! {
    /// FIRASim's ball (`fira_message.Ball`): metres and m/s.
    Ball {
        x: f64 = double(1),
        y: f64 = double(2),
        z: f64 = double(3),
        vx: f64 = double(4),
        vy: f64 = double(5),
        vz: f64 = double(6),
    }
}

scalar_message! {
    /// FIRASim's robot (`fira_message.Robot`): metres, radians (degrees in a replacement),
    /// m/s, rad/s.
    Robot {
        robot_id: u32 = uint32(1),
        x: f64 = double(2),
        y: f64 = double(3),
        orientation: f64 = double(4),
        vx: f64 = double(5),
        vy: f64 = double(6),
        vorientation: f64 = double(7),
    }
}

scalar_message! {
    /// FIRASim's field (`fira_message.Field`), metres.
    Field {
        width: f64 = double(1),
        length: f64 = double(2),
        goal_width: f64 = double(3),
        goal_depth: f64 = double(4),
        center_radius: f64 = double(5),
        penalty_width: f64 = double(6),
        penalty_depth: f64 = double(7),
        penalty_point: f64 = double(8),
    }
}

scalar_message! {
    /// One robot's wheel speeds (`fira_message.sim_to_ref.Command`), rad/s.
    Command {
        id: u32 = uint32(1),
        yellowteam: bool = bool(2),
        wheel_left: f64 = double(6),
        wheel_right: f64 = double(7),
    }
}

scalar_message! {
    /// Where the ball is put (`fira_message.sim_to_ref.BallReplacement`), metres and m/s.
    BallReplacement {
        x: f64 = double(1),
        y: f64 = double(2),
        vx: f64 = double(3),
        vy: f64 = double(4),
    }
}

scalar_message! {
    /// A robot's place in a referee message (`VSSRef.Robot`): metres, degrees.
    RefRobot {
        robot_id: u32 = uint32(1),
        x: f64 = double(2),
        y: f64 = double(3),
        orientation: f64 = double(4),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use prost::Message;

    #[test]
    fn negative_zero_is_sent_and_positive_zero_is_not() {
        let still = Robot {
            vy: -0.0,
            ..Robot::default()
        };
        assert_eq!(still.encode_to_vec(), [0x31, 0, 0, 0, 0, 0, 0, 0, 0x80]);
        assert!(Robot::default().encode_to_vec().is_empty());
        let back = Robot::decode(&still.encode_to_vec()[..]).unwrap();
        assert!(back.vy.is_sign_negative());
    }

    #[test]
    fn unknown_fields_are_skipped() {
        // Field 9 (varint 5), then robot_id 3.
        let bytes = [0x48, 0x05, 0x08, 0x03];
        assert_eq!(Robot::decode(&bytes[..]).unwrap().robot_id, 3);
    }
}
