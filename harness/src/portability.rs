//! Which glibc a packaged library needs. The FMUs promise glibc 2.17 (`scripts/portable.sh`
//! links their libraries against its symbols); `limbic fmu build` reads what the library it
//! packaged really asks for and says so, warning when it is a native build that needs more.

use crate::fmu_build::{BuildError, PORTABLE_TARGET};
use std::path::Path;

/// The glibc that FMU libraries are built for (`scripts/portable.sh`): what the README promises.
pub const PORTABLE_GLIBC: (u32, u32) = (2, 17);

/// The newest glibc symbol version a shared library asks for (`GLIBC_2.34` → (2, 34)), read
/// from the version names in its dynamic string table; None if it names none.
pub fn glibc_needed(library: &Path) -> Result<Option<(u32, u32)>, BuildError> {
    let bytes = std::fs::read(library).map_err(|source| BuildError::Io {
        path: library.display().to_string(),
        source,
    })?;
    Ok(glibc_versions(&bytes).max())
}

fn glibc_versions(bytes: &[u8]) -> impl Iterator<Item = (u32, u32)> + '_ {
    const TAG: &[u8] = b"GLIBC_";
    let number = |b: &[u8]| -> Option<(u32, usize)> {
        let n = b.iter().take_while(|c| c.is_ascii_digit()).count();
        let v = std::str::from_utf8(&b[..n]).ok()?.parse().ok()?;
        Some((v, n))
    };
    bytes
        .windows(TAG.len())
        .enumerate()
        .filter_map(move |(i, w)| {
            if w != TAG || (i > 0 && bytes[i - 1].is_ascii_alphanumeric()) {
                return None;
            }
            let rest = &bytes[i + TAG.len()..];
            let (major, n) = number(rest)?;
            let minor = match rest.get(n) {
                Some(b'.') => number(&rest[n + 1..])?.0,
                _ => 0,
            };
            Some((major, minor))
        })
}

/// A line for `limbic fmu build` about the library it packaged: the glibc it needs, and why it
/// is not the portable one when it needs more than [`PORTABLE_GLIBC`].
pub fn portability_note(library: &Path) -> Result<String, BuildError> {
    let shown = library.display();
    Ok(match glibc_needed(library)? {
        Some(v) if v > PORTABLE_GLIBC => format!(
            "warning: packaged {shown}, which needs glibc {}.{}: the FMU loads only on systems \
             with that glibc or newer. The portable library (glibc {}.{}, scripts/portable.sh \
             builds it into target/{PORTABLE_TARGET}/) is missing or older than this native \
             build; run scripts/portable.sh and build the FMU again",
            v.0, v.1, PORTABLE_GLIBC.0, PORTABLE_GLIBC.1
        ),
        Some(v) => format!("packaged {shown} (needs glibc {}.{} or newer)", v.0, v.1),
        None => format!("packaged {shown} (names no glibc version)"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_newest_glibc_version_named_is_found() {
        let bytes =
            b"\0libc.so.6\0GLIBC_2.2.5\0GLIBC_2.17\0GLIBC_2.34\0XGLIBC_9.9\0GLIBC_PRIVATE\0";
        let mut v: Vec<_> = glibc_versions(bytes).collect();
        v.sort();
        assert_eq!(v, [(2, 2), (2, 17), (2, 34)]);
        assert_eq!(glibc_versions(b"none here").max(), None);
    }
}
