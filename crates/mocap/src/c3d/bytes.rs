//! Byte order and number formats of the three C3D processor types.
//!
//! A C3D file states its processor type in the fourth byte of the parameter section:
//! 84 = Intel (little-endian integers, IEEE-754 floats), 85 = DEC (little-endian integers,
//! VAX F-floating floats), 86 = SGI/MIPS (big-endian integers and IEEE-754 floats).

/// Processor type of a C3D file: fixes the byte order and the float format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Processor {
    /// Intel x86: little-endian, IEEE-754 (code 84).
    Intel,
    /// DEC VAX/Alpha: little-endian integers, VAX F-floating reals (code 85).
    Dec,
    /// SGI/MIPS: big-endian, IEEE-754 (code 86).
    Mips,
}

impl Processor {
    /// The processor for the code byte of the parameter section, if it is one of 84, 85, 86.
    pub fn from_code(code: u8) -> Option<Self> {
        match code {
            84 => Some(Processor::Intel),
            85 => Some(Processor::Dec),
            86 => Some(Processor::Mips),
            _ => None,
        }
    }

    /// The code byte written in the parameter section.
    pub fn code(self) -> u8 {
        match self {
            Processor::Intel => 84,
            Processor::Dec => 85,
            Processor::Mips => 86,
        }
    }

    /// Human name, as used in messages and `exodyn inspect`.
    pub fn name(self) -> &'static str {
        match self {
            Processor::Intel => "Intel",
            Processor::Dec => "DEC",
            Processor::Mips => "SGI/MIPS",
        }
    }

    /// A signed 16-bit integer from two bytes.
    #[inline]
    pub fn i16(self, b: [u8; 2]) -> i16 {
        match self {
            Processor::Mips => i16::from_be_bytes(b),
            _ => i16::from_le_bytes(b),
        }
    }

    /// An unsigned 16-bit integer from two bytes.
    #[inline]
    pub fn u16(self, b: [u8; 2]) -> u16 {
        match self {
            Processor::Mips => u16::from_be_bytes(b),
            _ => u16::from_le_bytes(b),
        }
    }

    /// A 32-bit real from four bytes.
    #[inline]
    pub fn f32(self, b: [u8; 4]) -> f32 {
        match self {
            Processor::Intel => f32::from_le_bytes(b),
            Processor::Mips => f32::from_be_bytes(b),
            Processor::Dec => dec_to_f32(b),
        }
    }
}

/// Converts a VAX F-floating number (as stored by DEC processors) to IEEE-754.
///
/// VAX F: the first 16-bit little-endian word holds sign, 8-bit exponent (bias 128) and the high
/// mantissa bits; the second word the low mantissa bits; value = (−1)^s · 0.1m₂ · 2^(e−128),
/// i.e. 1.m₂ · 2^(e−129). Read as IEEE bits (bias 127, hidden 1.m) the same pattern is 4× the
/// value, so the IEEE exponent is the VAX one minus 2. An exponent of 0 is zero (VAX has no
/// denormals); exponents 1 and 2 become IEEE subnormals.
#[inline]
pub fn dec_to_f32(b: [u8; 4]) -> f32 {
    let hi = u32::from(u16::from_le_bytes([b[0], b[1]]));
    let lo = u32::from(u16::from_le_bytes([b[2], b[3]]));
    let bits = (hi << 16) | lo;
    let exp = (bits >> 23) & 0xff;
    if exp == 0 {
        return 0.0;
    }
    if exp >= 3 {
        return f32::from_bits((bits & !(0xff << 23)) | ((exp - 2) << 23));
    }
    let sign = if bits >> 31 == 1 { -1.0 } else { 1.0 };
    let mantissa = 1.0 + f64::from(bits & 0x7f_ffff) / f64::from(1u32 << 23);
    (sign * mantissa * 2f64.powi(exp as i32 - 129)) as f32
}

/// Inverse of [`dec_to_f32`] for finite values in the VAX range (used by tests).
#[cfg(test)]
pub fn f32_to_dec(v: f32) -> [u8; 4] {
    if v == 0.0 {
        return [0; 4];
    }
    let bits = v.to_bits();
    let exp = (bits >> 23) & 0xff;
    let vax = (bits & !(0xff << 23)) | ((exp + 2) << 23);
    let hi = ((vax >> 16) as u16).to_le_bytes();
    let lo = (vax as u16).to_le_bytes();
    [hi[0], hi[1], lo[0], lo[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dec_one_is_0x4080_word_swapped() {
        // VAX F 1.0 = 0x40800000 as (hi word, lo word): bytes 80 40 00 00.
        assert_eq!(dec_to_f32([0x80, 0x40, 0, 0]), 1.0);
        assert_eq!(dec_to_f32([0x80, 0xc0, 0, 0]), -1.0);
        assert_eq!(dec_to_f32([0, 0, 0, 0]), 0.0);
    }

    #[test]
    fn dec_round_trips_over_magnitudes() {
        for &v in &[1.5f32, -0.1, 1234.5678, 3.0e-30, -7.0e30, 0.05456176] {
            assert_eq!(dec_to_f32(f32_to_dec(v)), v, "{v}");
        }
    }

    #[test]
    fn dec_extreme_exponents_are_finite() {
        // Exponent 255 is an ordinary number in VAX (no infinities).
        let big = dec_to_f32([0xff, 0x7f, 0xff, 0xff]);
        assert!(big.is_finite() && big > 1.0e38);
        // Exponent 1: 2^-128, an IEEE subnormal.
        let tiny = dec_to_f32([0x80, 0x00, 0, 0]);
        assert_eq!(f64::from(tiny), 2f64.powi(-128));
    }

    #[test]
    fn byte_orders() {
        assert_eq!(Processor::Intel.i16([0x01, 0x80]), -32767);
        assert_eq!(Processor::Mips.i16([0x80, 0x01]), -32767);
        assert_eq!(Processor::Mips.f32(1.0f32.to_be_bytes()), 1.0);
        assert_eq!(Processor::Intel.u16([0xff, 0xff]), 65535);
    }
}
