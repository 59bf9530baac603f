//! Unpacking a `.fmu` (a zip archive) and reading what a master needs from its
//! `modelDescription.xml`: the GUID, the Co-Simulation model identifier and the variables.

use std::path::{Path, PathBuf};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum ArchiveError {
    #[error("I/O error on {path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{path} is not a readable FMU archive: {message}")]
    Zip { path: String, message: String },
    #[error("modelDescription.xml: {0}")]
    Description(String),
}

/// One `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub causality: String,
    /// `Real`, `Integer`, `Boolean` or `String`.
    pub ty: String,
    pub start: Option<String>,
}

/// What a master reads from `modelDescription.xml`.
#[derive(Debug, Clone)]
pub struct ModelDescription {
    pub guid: String,
    pub model_identifier: String,
    pub step_size: Option<f64>,
    pub variables: Vec<ScalarVariable>,
}

impl ModelDescription {
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// An unpacked FMU.
#[derive(Debug, Clone)]
pub struct UnpackedFmu {
    pub dir: PathBuf,
    pub description: ModelDescription,
}

impl UnpackedFmu {
    /// `binaries/linux64/<modelIdentifier>.so`.
    pub fn library_path(&self) -> PathBuf {
        self.dir
            .join("binaries/linux64")
            .join(format!("{}.so", self.description.model_identifier))
    }

    /// `resources/` as the `file:///` URI that `fmi2Instantiate` takes: absolute (a relative
    /// folder is made absolute against the working directory) and percent-encoded.
    pub fn resource_uri(&self) -> String {
        let relative = self.dir.join("resources");
        let path = std::fs::canonicalize(&relative)
            .or_else(|_| std::path::absolute(&relative))
            .unwrap_or(relative);
        let mut uri = String::from("file://");
        for b in path.to_string_lossy().bytes() {
            if b.is_ascii_alphanumeric() || b"/-_.~".contains(&b) {
                uri.push(b as char);
            } else {
                uri.push_str(&format!("%{b:02X}"));
            }
        }
        uri
    }
}

/// Unpack `fmu` into `dir` (created) and read its description.
pub fn unpack(fmu: &Path, dir: &Path) -> Result<UnpackedFmu, ArchiveError> {
    let shown = fmu.display().to_string();
    let io = |path: &Path| {
        let path = path.display().to_string();
        move |source| ArchiveError::Io { path, source }
    };
    let file = std::fs::File::open(fmu).map_err(io(fmu))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| ArchiveError::Zip {
        path: shown.clone(),
        message: e.to_string(),
    })?;
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    zip.extract(dir).map_err(|e| ArchiveError::Zip {
        path: shown,
        message: e.to_string(),
    })?;
    let xml_path = dir.join("modelDescription.xml");
    let xml = std::fs::read_to_string(&xml_path).map_err(io(&xml_path))?;
    Ok(UnpackedFmu {
        dir: dir.to_path_buf(),
        description: parse_description(&xml)?,
    })
}

/// An FMU already unpacked in `dir`.
pub fn read_unpacked(dir: &Path) -> Result<UnpackedFmu, ArchiveError> {
    let xml_path = dir.join("modelDescription.xml");
    let xml = std::fs::read_to_string(&xml_path).map_err(|source| ArchiveError::Io {
        path: xml_path.display().to_string(),
        source,
    })?;
    Ok(UnpackedFmu {
        dir: dir.to_path_buf(),
        description: parse_description(&xml)?,
    })
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// The value of attribute `name` in the start tag `tag`.
fn attr(tag: &str, name: &str) -> Option<String> {
    let mut rest = tag;
    let key = format!("{name}=\"");
    while let Some(i) = rest.find(&key) {
        let preceded_by_space = i > 0 && rest.as_bytes()[i - 1].is_ascii_whitespace();
        let after = &rest[i + key.len()..];
        if preceded_by_space {
            let end = after.find('"')?;
            return Some(unescape(&after[..end]));
        }
        rest = after;
    }
    None
}

/// The start tag beginning at `from` (up to its `>`).
fn start_tag(xml: &str, from: usize) -> &str {
    let end = xml[from..].find('>').map_or(xml.len(), |e| from + e + 1);
    &xml[from..end]
}

pub fn parse_description(xml: &str) -> Result<ModelDescription, ArchiveError> {
    let err = |m: &str| ArchiveError::Description(m.to_string());
    let root = xml
        .find("<fmiModelDescription")
        .ok_or_else(|| err("no <fmiModelDescription>"))?;
    let guid = attr(start_tag(xml, root), "guid").ok_or_else(|| err("no guid"))?;
    let cs = xml
        .find("<CoSimulation")
        .ok_or_else(|| err("not a Co-Simulation FMU"))?;
    let model_identifier =
        attr(start_tag(xml, cs), "modelIdentifier").ok_or_else(|| err("no modelIdentifier"))?;
    let step_size = xml
        .find("<DefaultExperiment")
        .and_then(|i| attr(start_tag(xml, i), "stepSize"))
        .and_then(|s| s.parse().ok());
    let mut variables = Vec::new();
    let mut pos = 0;
    while let Some(i) = xml[pos..].find("<ScalarVariable") {
        let at = pos + i;
        let tag = start_tag(xml, at);
        let body_end = xml[at..]
            .find("</ScalarVariable>")
            .map_or(xml.len(), |e| at + e);
        let body = &xml[at + tag.len()..body_end];
        let type_at = body
            .find('<')
            .ok_or_else(|| err("a ScalarVariable without a type element"))?;
        let type_tag = start_tag(body, type_at);
        let ty: String = type_tag[1..]
            .chars()
            .take_while(|c| c.is_ascii_alphabetic())
            .collect();
        let name = attr(tag, "name").ok_or_else(|| err("a ScalarVariable without a name"))?;
        let vr = attr(tag, "valueReference")
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| err(&format!("{name}: no valueReference")))?;
        variables.push(ScalarVariable {
            causality: attr(tag, "causality").unwrap_or_else(|| "local".into()),
            start: attr(type_tag, "start"),
            value_reference: vr,
            ty,
            name,
        });
        pos = body_end.max(at + 1);
    }
    Ok(ModelDescription {
        guid,
        model_identifier,
        step_size,
        variables,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris_are_absolute_and_encoded() {
        let fmu = UnpackedFmu {
            dir: PathBuf::from("some dir/unpacked"),
            description: ModelDescription {
                guid: String::new(),
                model_identifier: "m".into(),
                step_size: None,
                variables: Vec::new(),
            },
        };
        let uri = fmu.resource_uri();
        assert!(uri.starts_with("file:///"), "{uri}");
        assert!(uri.ends_with("/some%20dir/unpacked/resources"), "{uri}");
    }
}
