//! A rendered frame: the colour image and the AOV channels (CONTRACT §3), with the `.npy`
//! encoding of the AOVs.

/// Names of the 8 AOV channels, in order.
pub const AOV_CHANNELS: [&str; 8] = ["hit", "x", "y", "z", "nx", "ny", "nz", "steps"];

/// A rendered image, rows from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// sRGB colour with alpha, row-major.
    pub colour: Vec<[u8; 4]>,
    /// Per pixel: hit (1/0), hit point x, y, z (object space), unit geometric normal nx, ny, nz
    /// (before bump), steps (march iterations plus refinement steps). Zeros but steps on a miss.
    pub aov: Vec<[f32; 8]>,
}

impl RenderImage {
    /// An image of the background with zero AOVs.
    pub fn new(width: u32, height: u32) -> Self {
        let count = width as usize * height as usize;
        Self {
            width,
            height,
            colour: vec![crate::frame::BACKGROUND_SRGB8; count],
            aov: vec![[0.0; 8]; count],
        }
    }

    /// The AOVs as a NumPy `.npy` file (format 1.0, `<f4`, C order, shape (height, width, 8)).
    pub fn aov_npy_bytes(&self) -> Vec<u8> {
        npy_f32_bytes(&[self.height as usize, self.width as usize, 8], self.aov.as_flattened())
    }

    /// Number of pixels whose ray hit the solid.
    pub fn hit_count(&self) -> usize {
        self.aov.iter().filter(|a| a[0] != 0.0).count()
    }
}

/// Encodes little-endian f32 `data` of the given C-order `shape` as a `.npy` file, format 1.0:
/// magic, version, a header dict padded with spaces to a multiple of 64 bytes, the data.
///
/// # Panics
/// If `data.len()` is not the product of `shape`.
pub fn npy_f32_bytes(shape: &[usize], data: &[f32]) -> Vec<u8> {
    assert_eq!(shape.iter().product::<usize>(), data.len(), "npy shape and data length");
    let dims = match shape {
        [single] => format!("({single},)"),
        _ => format!("({})", shape.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
    };
    let mut header = format!("{{'descr': '<f4', 'fortran_order': False, 'shape': {dims}, }}");
    // magic (6) + version (2) + header length (2) + header + '\n' ≡ 0 (mod 64).
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - unpadded % 64) % 64));
    header.push('\n');
    let mut bytes = Vec::with_capacity(10 + header.len() + 4 * data.len());
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for value in data {
        bytes.extend_from_slice(&value.to_le_bytes());
    }
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_header_is_aligned_and_parsable() {
        let bytes = npy_f32_bytes(&[2, 3, 8], &[1.5; 48]);
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + header_len) % 64, 0);
        let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
        assert!(header.starts_with("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3, 8), }"));
        assert!(header.ends_with('\n'));
        assert_eq!(bytes.len(), 10 + header_len + 48 * 4);
        assert_eq!(f32::from_le_bytes(bytes[10 + header_len..14 + header_len].try_into().unwrap()), 1.5);
    }
}
