//! The binary format of everything limbic saves (replay buffers, checkpoints, later the FMU
//! state): `magic (8 bytes) | version (u32) | payload length (u64) | payload | CRC-32 (u32)`,
//! little-endian. Truncated or corrupted bytes are detected before anything is restored, and
//! files are written atomically (temporary file, fsync, rename) so a crash never leaves half a
//! checkpoint behind.

use crate::error::PersistError;
use std::io::Write;
use std::path::Path;

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320).
pub fn crc32(bytes: &[u8]) -> u32 {
    const TABLE: [u32; 256] = {
        let mut table = [0u32; 256];
        let mut i = 0;
        while i < 256 {
            let mut c = i as u32;
            let mut k = 0;
            while k < 8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
                k += 1;
            }
            table[i] = c;
            i += 1;
        }
        table
    };
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc = TABLE[((crc ^ b as u32) & 0xFF) as usize] ^ (crc >> 8);
    }
    !crc
}

/// Builds a payload.
#[derive(Debug, Default)]
pub struct Writer {
    buf: Vec<u8>,
}

impl Writer {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn u32(&mut self, v: u32) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn f64(&mut self, v: f64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    /// Length-prefixed slice.
    pub fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        for &x in v {
            self.f64(x);
        }
    }
    pub fn u32s(&mut self, v: &[u32]) {
        self.u64(v.len() as u64);
        for &x in v {
            self.u32(x);
        }
    }
    pub fn str(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }
    /// Length-prefixed bytes (a nested sealed blob, for instance).
    pub fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.buf.extend_from_slice(b);
    }
    pub fn bool(&mut self, v: bool) {
        self.buf.push(v as u8);
    }
    /// `None` as a 0 byte, `Some(v)` as 1 then v.
    pub fn opt_f64(&mut self, v: Option<f64>) {
        self.bool(v.is_some());
        if let Some(v) = v {
            self.f64(v);
        }
    }

    /// Wrap the payload in the header and checksum.
    pub fn seal(self, magic: &[u8; 8], version: u32) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.buf.len() + 24);
        out.extend_from_slice(magic);
        out.extend_from_slice(&version.to_le_bytes());
        out.extend_from_slice(&(self.buf.len() as u64).to_le_bytes());
        out.extend_from_slice(&self.buf);
        let crc = crc32(&out);
        out.extend_from_slice(&crc.to_le_bytes());
        out
    }
}

/// Reads a payload; every read is bounds-checked.
#[derive(Debug)]
pub struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    /// Check header, length and checksum; the reader then sees just the payload.
    pub fn open(
        bytes: &'a [u8],
        magic: &[u8; 8],
        what: &'static str,
        version: u32,
    ) -> Result<Reader<'a>, PersistError> {
        if bytes.len() < 24 {
            return Err(PersistError::Truncated);
        }
        if &bytes[..8] != magic {
            return Err(PersistError::BadMagic { expected: what });
        }
        let found = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if found != version {
            return Err(PersistError::Version {
                found,
                supported: version,
            });
        }
        let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        let total = 20usize
            .checked_add(usize::try_from(len).map_err(|_| PersistError::Truncated)?)
            .and_then(|n| n.checked_add(4))
            .ok_or(PersistError::Truncated)?;
        if bytes.len() < total {
            return Err(PersistError::Truncated);
        }
        if bytes.len() > total {
            return Err(PersistError::Corrupt("trailing bytes".into()));
        }
        let body = &bytes[..total - 4];
        let crc = u32::from_le_bytes(bytes[total - 4..total].try_into().expect("4 bytes"));
        if crc32(body) != crc {
            return Err(PersistError::Checksum);
        }
        Ok(Reader {
            buf: &body[20..],
            pos: 0,
        })
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], PersistError> {
        let end = self.pos.checked_add(n).ok_or(PersistError::Truncated)?;
        if end > self.buf.len() {
            return Err(PersistError::Truncated);
        }
        let s = &self.buf[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    pub fn u32(&mut self) -> Result<u32, PersistError> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    pub fn u64(&mut self) -> Result<u64, PersistError> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    pub fn f64(&mut self) -> Result<f64, PersistError> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn len_prefix(&mut self, elem: usize) -> Result<usize, PersistError> {
        let n = usize::try_from(self.u64()?).map_err(|_| PersistError::Truncated)?;
        // Refuse lengths that cannot fit in what is left before allocating for them.
        if n.checked_mul(elem)
            .is_none_or(|b| b > self.buf.len() - self.pos)
        {
            return Err(PersistError::Truncated);
        }
        Ok(n)
    }
    pub fn f64s(&mut self) -> Result<Vec<f64>, PersistError> {
        let n = self.len_prefix(8)?;
        (0..n).map(|_| self.f64()).collect()
    }
    pub fn u32s(&mut self) -> Result<Vec<u32>, PersistError> {
        let n = self.len_prefix(4)?;
        (0..n).map(|_| self.u32()).collect()
    }
    pub fn str(&mut self) -> Result<String, PersistError> {
        String::from_utf8(self.bytes()?.to_vec())
            .map_err(|_| PersistError::Corrupt("invalid UTF-8".into()))
    }
    pub fn bytes(&mut self) -> Result<&'a [u8], PersistError> {
        let n = self.len_prefix(1)?;
        self.take(n)
    }
    pub fn bool(&mut self) -> Result<bool, PersistError> {
        match self.take(1)?[0] {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(PersistError::Corrupt(format!("boolean byte {b}"))),
        }
    }
    pub fn opt_f64(&mut self) -> Result<Option<f64>, PersistError> {
        Ok(if self.bool()? {
            Some(self.f64()?)
        } else {
            None
        })
    }
    pub fn usize(&mut self) -> Result<usize, PersistError> {
        usize::try_from(self.u64()?).map_err(|_| PersistError::Corrupt("size".into()))
    }
    /// A length-prefixed slice into `dst`, whose length the saved one must match: a snapshot
    /// restores into an object built from the same configuration, so any other length means the
    /// bytes belong to another model.
    pub fn f64s_into(&mut self, what: &str, dst: &mut [f64]) -> Result<(), PersistError> {
        let n = self.len_prefix(8)?;
        if n != dst.len() {
            return Err(PersistError::Corrupt(format!(
                "{what}: {n} values saved, {} expected by this configuration",
                dst.len()
            )));
        }
        for d in dst {
            *d = self.f64()?;
        }
        Ok(())
    }
    /// Every payload byte must have been consumed.
    pub fn finish(self) -> Result<(), PersistError> {
        if self.pos == self.buf.len() {
            Ok(())
        } else {
            Err(PersistError::Corrupt("unread payload bytes".into()))
        }
    }
}

/// Saving and restoring the mutable state of an object that is rebuilt from its configuration
/// first (weights, optimiser moments, buffers, generator states — not sizes or settings): the
/// pieces of the FMU state and of checkpoints. `restore` checks every length against the
/// object it restores into and leaves the object unusable-but-safe on error (callers restore
/// into a scratch copy and swap it in only when everything succeeded).
pub trait Snapshot {
    fn save(&self, w: &mut Writer);
    fn restore(&mut self, r: &mut Reader<'_>) -> Result<(), PersistError>;
}

/// The generator's four words and its spare normal: a restored controller continues with the
/// draws it would have made.
impl Snapshot for crate::rng::Rng {
    fn save(&self, w: &mut Writer) {
        let (s, spare) = self.state();
        for v in s {
            w.u64(v);
        }
        w.opt_f64(spare);
    }
    fn restore(&mut self, r: &mut Reader<'_>) -> Result<(), PersistError> {
        let s = [r.u64()?, r.u64()?, r.u64()?, r.u64()?];
        let spare = r.opt_f64()?;
        *self = crate::rng::Rng::from_state(s, spare)
            .ok_or_else(|| PersistError::Corrupt("generator state".into()))?;
        Ok(())
    }
}

/// Write `bytes` to `path` atomically: a reader sees the old file or the new one, never a mix.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PersistError> {
    let io = |source| PersistError::Io {
        path: path.display().to_string(),
        source,
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| io(std::io::Error::other("no file name")))?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)?;
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MAGIC: &[u8; 8] = b"LMBCTEST";

    fn sample() -> Vec<u8> {
        let mut w = Writer::new();
        w.u32(7);
        w.f64s(&[1.5, -2.0, f64::MIN_POSITIVE]);
        w.str("cartpole");
        w.seal(MAGIC, 1)
    }

    #[test]
    fn crc32_reference_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn round_trip() {
        let bytes = sample();
        let mut r = Reader::open(&bytes, MAGIC, "test", 1).unwrap();
        assert_eq!(r.u32().unwrap(), 7);
        assert_eq!(r.f64s().unwrap(), vec![1.5, -2.0, f64::MIN_POSITIVE]);
        assert_eq!(r.str().unwrap(), "cartpole");
        r.finish().unwrap();
    }

    #[test]
    fn every_truncation_and_every_bit_flip_is_refused() {
        let bytes = sample();
        for n in 0..bytes.len() {
            assert!(
                Reader::open(&bytes[..n], MAGIC, "test", 1).is_err(),
                "len {n}"
            );
        }
        for i in 0..bytes.len() {
            for bit in 0..8 {
                let mut b = bytes.clone();
                b[i] ^= 1 << bit;
                assert!(
                    Reader::open(&b, MAGIC, "test", 1).is_err(),
                    "byte {i} bit {bit}"
                );
            }
        }
    }

    #[test]
    fn atomic_write_replaces_the_file() {
        let dir = std::env::temp_dir().join(format!("limbic-persist-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("x.bin");
        write_atomic(&path, b"old").unwrap();
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            1,
            "no temporary left"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
