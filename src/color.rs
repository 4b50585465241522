//! Colour as every layer shares it: sRGB-encoded bytes as a user types them (`#rrggbb` or
//! `#rrggbbaa`), and the sRGB curve between stored values and linear light, written once.

use std::fmt;

use serde::{Deserialize, Deserializer, Serialize, Serializer, de};

/// An sRGB-encoded colour, 8 bits a channel, written `#rrggbb` in scene files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Srgb(pub [u8; 3]);

/// An sRGB-encoded colour with straight alpha, written `#rrggbbaa` (or `#rrggbb`, opaque).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Srgba(pub [u8; 4]);

impl Srgb {
    pub const WHITE: Srgb = Srgb([255, 255, 255]);
    pub const BLACK: Srgb = Srgb([0, 0, 0]);

    /// The stored values as fractions, byte / 255.
    pub fn to_unit(self) -> [f32; 3] {
        self.0.map(|c| c as f32 / 255.0)
    }

    /// Linear light (clamped to 0..1) encoded as sRGB bytes, rounded.
    pub fn from_linear(linear: [f32; 3]) -> Srgb {
        Srgb(linear.map(|c| (linear_to_srgb(c.clamp(0.0, 1.0)) * 255.0).round() as u8))
    }
}

impl Srgba {
    pub fn to_unit(self) -> [f32; 4] {
        self.0.map(|c| c as f32 / 255.0)
    }
}

/// sRGB decode, the exact IEC 61966-2-1 curve.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// sRGB encode, the exact IEC 61966-2-1 curve.
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Parses `#rrggbb` or `#rrggbbaa` (the `#` may be left out) into 3 or 4 bytes.
fn parse_hex(text: &str) -> Option<Vec<u8>> {
    let digits = text.strip_prefix('#').unwrap_or(text);
    if !(digits.len() == 6 || digits.len() == 8) || !digits.is_ascii() {
        return None;
    }
    (0..digits.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&digits[i..i + 2], 16).ok())
        .collect()
}

/// Text that is no `#rrggbb` (or, with alpha, `#rrggbbaa`) colour.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum NotAColour {
    #[error("expected a colour like \"#ff8800\", got \"{0}\"")]
    Rgb(String),
    #[error("expected a colour like \"#ff8800\" or \"#ff880080\", got \"{0}\"")]
    Rgba(String),
}

impl std::str::FromStr for Srgb {
    type Err = NotAColour;
    fn from_str(text: &str) -> Result<Self, NotAColour> {
        match parse_hex(text).as_deref() {
            Some(&[r, g, b]) => Ok(Srgb([r, g, b])),
            _ => Err(NotAColour::Rgb(text.to_string())),
        }
    }
}

impl std::str::FromStr for Srgba {
    type Err = NotAColour;
    fn from_str(text: &str) -> Result<Self, NotAColour> {
        match parse_hex(text).as_deref() {
            Some(&[r, g, b]) => Ok(Srgba([r, g, b, 255])),
            Some(&[r, g, b, a]) => Ok(Srgba([r, g, b, a])),
            _ => Err(NotAColour::Rgba(text.to_string())),
        }
    }
}

impl fmt::Display for Srgb {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [r, g, b] = self.0;
        write!(f, "#{r:02x}{g:02x}{b:02x}")
    }
}

impl fmt::Display for Srgba {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [r, g, b, a] = self.0;
        write!(f, "#{r:02x}{g:02x}{b:02x}{a:02x}")
    }
}

macro_rules! serde_as_string {
    ($ty:ty) => {
        impl Serialize for $ty {
            fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                serializer.collect_str(self)
            }
        }
        impl<'de> Deserialize<'de> for $ty {
            fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
                let text = String::deserialize(deserializer)?;
                text.parse().map_err(de::Error::custom)
            }
        }
    };
}
serde_as_string!(Srgb);
serde_as_string!(Srgba);
