//! A strict decoder of CDR-encoded `sensor_msgs/msg/JointState` (what `ros2 bag record`
//! stores in MCAP).
//!
//! Layout (OMG CDR, XCDR1, as ROS 2's middlewares write it):
//!
//! * a 4-byte encapsulation header: `00 01` little-endian CDR or `00 00` big-endian CDR,
//!   then two option bytes (ignored);
//! * `header.stamp.sec` (`int32`), `header.stamp.nanosec` (`uint32`, below 10⁹),
//!   `header.frame_id` (string);
//! * `name` (`sequence<string>`), `position`, `velocity`, `effort`
//!   (`sequence<double>`).
//!
//! A string is a `uint32` length that counts its terminating NUL, the bytes, the NUL;
//! a sequence is a `uint32` count then its elements. Every primitive is aligned to its
//! size (at most 8) counted from the end of the encapsulation header. Refused: another
//! encapsulation, a length or count beyond the bytes left, a string without its NUL or
//! not UTF-8, a `nanosec` of 10⁹ or more, and more than 7 bytes after `effort` (the
//! middleware pads a message to a multiple of 4 or 8 bytes, never more).

/// One decoded `sensor_msgs/msg/JointState`.
#[derive(Debug, Clone, PartialEq)]
pub struct JointStateMsg {
    /// `header.stamp.sec`.
    pub sec: i32,
    /// `header.stamp.nanosec` (below 10⁹).
    pub nanosec: u32,
    /// `header.frame_id`.
    pub frame_id: String,
    /// Joint names.
    pub name: Vec<String>,
    /// Joint positions (radians or metres), one per name (or empty).
    pub position: Vec<f64>,
    /// Joint velocities (may be empty).
    pub velocity: Vec<f64>,
    /// Joint efforts (may be empty).
    pub effort: Vec<f64>,
}

impl JointStateMsg {
    /// `header.stamp` in seconds (`sec + nanosec · 1e-9`).
    pub fn stamp(&self) -> f64 {
        self.sec as f64 + self.nanosec as f64 * 1e-9
    }

    /// Whether `header.stamp` is zero (not set by the publisher).
    pub fn stamp_is_zero(&self) -> bool {
        self.sec == 0 && self.nanosec == 0
    }
}

/// The reader's cursor over one message.
struct Cursor<'a> {
    data: &'a [u8],
    /// Position in `data` (the encapsulation header included).
    pos: usize,
    little: bool,
}

/// Bytes of the encapsulation header: alignment counts from its end.
const ENCAPSULATION: usize = 4;

impl<'a> Cursor<'a> {
    fn align(&mut self, n: usize, what: &str) -> Result<(), String> {
        let rel = self.pos - ENCAPSULATION;
        let pad = (n - rel % n) % n;
        if self.pos + pad > self.data.len() {
            return Err(format!("the message ends before {what}"));
        }
        self.pos += pad;
        Ok(())
    }

    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        if n > self.data.len() - self.pos {
            return Err(format!(
                "{what} needs {n} bytes at byte {}, but only {} are left",
                self.pos,
                self.data.len() - self.pos
            ));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    fn u32(&mut self, what: &str) -> Result<u32, String> {
        self.align(4, what)?;
        let b: [u8; 4] = self.take(4, what)?.try_into().expect("4 bytes");
        Ok(if self.little {
            u32::from_le_bytes(b)
        } else {
            u32::from_be_bytes(b)
        })
    }

    fn f64(&mut self, what: &str) -> Result<f64, String> {
        self.align(8, what)?;
        let b: [u8; 8] = self.take(8, what)?.try_into().expect("8 bytes");
        Ok(if self.little {
            f64::from_le_bytes(b)
        } else {
            f64::from_be_bytes(b)
        })
    }

    fn string(&mut self, what: &str) -> Result<String, String> {
        let n = self.u32(what)? as usize;
        if n == 0 {
            return Err(format!(
                "{what}: a string length of 0 (a CDR string counts its terminating NUL)"
            ));
        }
        let at = self.pos;
        let b = self.take(n, what)?;
        if b[n - 1] != 0 {
            return Err(format!(
                "{what}: the string at byte {at} lacks its terminating NUL"
            ));
        }
        std::str::from_utf8(&b[..n - 1])
            .map(str::to_string)
            .map_err(|_| format!("{what}: the string at byte {at} is not UTF-8"))
    }

    /// A sequence count, refused when its elements (at least `min_size` bytes each)
    /// cannot fit in the bytes left.
    fn count(&mut self, min_size: usize, what: &str) -> Result<usize, String> {
        let n = self.u32(what)? as usize;
        let left = self.data.len() - self.pos;
        if n.saturating_mul(min_size) > left {
            return Err(format!(
                "{what}: a count of {n} elements, but only {left} bytes are left"
            ));
        }
        Ok(n)
    }

    fn doubles(&mut self, what: &str) -> Result<Vec<f64>, String> {
        let n = self.count(8, what)?;
        (0..n).map(|_| self.f64(what)).collect()
    }
}

/// Decodes one CDR-serialised `sensor_msgs/msg/JointState`; the error says what is
/// wrong and where (byte offsets count from the start of the message).
pub fn decode_joint_state(data: &[u8]) -> Result<JointStateMsg, String> {
    if data.len() < ENCAPSULATION {
        return Err(format!(
            "{} bytes: too short for the 4-byte CDR encapsulation header",
            data.len()
        ));
    }
    let little = match (data[0], data[1]) {
        (0, 1) => true,
        (0, 0) => false,
        (a, b) => {
            return Err(format!(
                "encapsulation {a:02x} {b:02x} is not plain CDR (00 01 little-endian or 00 00 \
                 big-endian)"
            ))
        }
    };
    let mut c = Cursor {
        data,
        pos: ENCAPSULATION,
        little,
    };
    let sec = c.u32("header.stamp.sec")? as i32;
    let nanosec = c.u32("header.stamp.nanosec")?;
    if nanosec >= 1_000_000_000 {
        return Err(format!(
            "header.stamp.nanosec = {nanosec} is not below 1000000000"
        ));
    }
    let frame_id = c.string("header.frame_id")?;
    let n = c.count(5, "name")?;
    let name = (0..n)
        .map(|k| c.string(&format!("name[{k}]")))
        .collect::<Result<Vec<_>, _>>()?;
    let position = c.doubles("position")?;
    let velocity = c.doubles("velocity")?;
    let effort = c.doubles("effort")?;
    let rest = data.len() - c.pos;
    if rest > 7 {
        return Err(format!(
            "{rest} bytes after the end of the message (at byte {}): not a \
             sensor_msgs/msg/JointState",
            c.pos
        ));
    }
    Ok(JointStateMsg {
        sec,
        nanosec,
        frame_id,
        name,
        position,
        velocity,
        effort,
    })
}

/// Encodes a `sensor_msgs/msg/JointState` as little-endian CDR (for tests and fuzz
/// corpora; [`decode_joint_state`] reads it back exactly).
pub fn encode_joint_state(m: &JointStateMsg) -> Vec<u8> {
    let mut out = vec![0u8, 1, 0, 0];
    fn align(out: &mut Vec<u8>, n: usize) {
        while (out.len() - ENCAPSULATION) % n != 0 {
            out.push(0);
        }
    }
    fn u32(out: &mut Vec<u8>, v: u32) {
        align(out, 4);
        out.extend_from_slice(&v.to_le_bytes());
    }
    fn string(out: &mut Vec<u8>, s: &str) {
        u32(out, s.len() as u32 + 1);
        out.extend_from_slice(s.as_bytes());
        out.push(0);
    }
    fn doubles(out: &mut Vec<u8>, v: &[f64]) {
        u32(out, v.len() as u32);
        for x in v {
            align(out, 8);
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    u32(&mut out, m.sec as u32);
    u32(&mut out, m.nanosec);
    string(&mut out, &m.frame_id);
    u32(&mut out, m.name.len() as u32);
    for n in &m.name {
        string(&mut out, n);
    }
    doubles(&mut out, &m.position);
    doubles(&mut out, &m.velocity);
    doubles(&mut out, &m.effort);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn msg() -> JointStateMsg {
        JointStateMsg {
            sec: 12,
            nanosec: 500_000_000,
            frame_id: "base".into(),
            name: vec!["a".into(), "bb".into(), "ccc".into()],
            position: vec![0.1, -0.2, 0.3],
            velocity: vec![],
            effort: vec![1.0, 2.0, 3.0],
        }
    }

    #[test]
    fn round_trip_and_hand_made_bytes() {
        let m = msg();
        let bytes = encode_joint_state(&m);
        assert_eq!(decode_joint_state(&bytes).unwrap(), m);
        // The layout by hand: header, stamp, frame_id "base" (5 bytes with NUL), pad to 4,
        // name count.
        assert_eq!(&bytes[..4], &[0, 1, 0, 0]);
        assert_eq!(&bytes[4..8], &12u32.to_le_bytes());
        assert_eq!(&bytes[8..12], &500_000_000u32.to_le_bytes());
        assert_eq!(&bytes[12..16], &5u32.to_le_bytes());
        assert_eq!(&bytes[16..21], b"base\0");
        assert_eq!(&bytes[24..28], &3u32.to_le_bytes());
    }

    #[test]
    fn big_endian_is_read() {
        // Empty frame_id "" (length 1), no names, one position.
        let mut b = vec![0u8, 0, 0, 0];
        b.extend_from_slice(&7u32.to_be_bytes());
        b.extend_from_slice(&0u32.to_be_bytes());
        b.extend_from_slice(&1u32.to_be_bytes());
        b.extend_from_slice(&[0, 0, 0, 0]); // "" + 3 bytes of padding
        b.extend_from_slice(&0u32.to_be_bytes()); // name: 0
        b.extend_from_slice(&1u32.to_be_bytes()); // position: 1 (at rel 20; rel 24 is aligned)
        b.extend_from_slice(&0.25f64.to_be_bytes());
        b.extend_from_slice(&0u32.to_be_bytes());
        b.extend_from_slice(&0u32.to_be_bytes());
        let m = decode_joint_state(&b).unwrap();
        assert_eq!(m.stamp(), 7.0);
        assert_eq!(m.position, vec![0.25]);
    }

    #[test]
    fn malformed_messages_are_refused_with_a_reason() {
        let good = encode_joint_state(&msg());
        let e = decode_joint_state(&good[..good.len() - 3]).unwrap_err();
        assert!(e.contains("effort"), "{e}");
        let mut bad = good.clone();
        bad[1] = 7;
        assert!(decode_joint_state(&bad)
            .unwrap_err()
            .contains("encapsulation"));
        let mut bad = good.clone();
        bad[24..28].copy_from_slice(&1_000_000u32.to_le_bytes());
        let e = decode_joint_state(&bad).unwrap_err();
        assert!(e.contains("name") && e.contains("1000000"), "{e}");
        let mut bad = good.clone();
        bad[20] = b'x'; // the NUL of "base"
        assert!(decode_joint_state(&bad).unwrap_err().contains("NUL"));
        let mut long = good.clone();
        long.extend_from_slice(&[0; 8]);
        assert!(decode_joint_state(&long)
            .unwrap_err()
            .contains("after the end"));
        assert!(decode_joint_state(&[0, 1])
            .unwrap_err()
            .contains("too short"));
    }
}
