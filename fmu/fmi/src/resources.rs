//! `fmuResourceLocation` is a URI (FMI 2.0 §2.1.5): masters pass `file:///abs/path`,
//! `file:/abs/path` or `file://localhost/abs/path`, percent-encoded (`%20` for a space).

use std::path::PathBuf;

/// The local directory a `file:` URI names.
pub fn resource_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file:")
        .ok_or_else(|| format!("fmuResourceLocation {uri:?} is not a file: URI"))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // An authority: empty or localhost, then the absolute path.
        let slash = after.find('/').unwrap_or(after.len());
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "fmuResourceLocation {uri:?} names host {host:?}; only local files are supported"
            ));
        }
        &after[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!(
            "fmuResourceLocation {uri:?} is not an absolute path"
        ));
    }
    Ok(PathBuf::from(percent_decode(path)?))
}

fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s
                .get(i + 1..i + 3)
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent-escape in {s:?}"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("{s:?} does not decode to UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::resource_path;
    use std::path::Path;

    #[test]
    fn the_uri_forms_masters_use() {
        for uri in [
            "file:///tmp/my%20fmu/resources",
            "file:/tmp/my%20fmu/resources",
            "file://localhost/tmp/my%20fmu/resources",
        ] {
            assert_eq!(
                resource_path(uri).unwrap(),
                Path::new("/tmp/my fmu/resources"),
                "{uri}"
            );
        }
        assert!(resource_path("http://x/y").is_err());
        assert!(resource_path("file://server/share").is_err());
        assert!(resource_path("file:relative").is_err());
        assert!(resource_path("file:///bad%2").is_err());
    }
}
