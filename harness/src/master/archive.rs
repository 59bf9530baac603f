//! Unpacking a `.fmu` (a zip archive) and reading what a master needs from its
//! `modelDescription.xml` (with an XML parser, FMI 2.0 or 3.0): the standard, the GUID (FMI
//! 3.0's instantiationToken), the Co-Simulation model identifier, the step size and the
//! variables.

pub use limbic_fmi::Version;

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

/// One `<ScalarVariable>` (FMI 2.0) or typed variable element (FMI 3.0).
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub causality: String,
    /// FMI 2.0's type name: `Real`, `Integer`, `Boolean`, `String`, `Enumeration` (FMI 3.0's
    /// `Float64` reads as `Real` and `Int32` as `Integer`; its other types keep their names).
    pub ty: String,
    pub start: Option<String>,
}

/// What a master reads from `modelDescription.xml`.
#[derive(Debug, Clone)]
pub struct ModelDescription {
    pub version: Version,
    /// The GUID (FMI 2.0) or instantiationToken (FMI 3.0).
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
    /// `binaries/linux64/<modelIdentifier>.so` (FMI 3.0: `binaries/x86_64-linux/`).
    pub fn library_path(&self) -> PathBuf {
        self.dir
            .join(limbic_fmi::standard::binaries_dir(self.description.version))
            .join(format!("{}.so", self.description.model_identifier))
    }

    /// `resources/` as an absolute path (a relative folder is made absolute against the
    /// working directory).
    fn resources(&self) -> PathBuf {
        let relative = self.dir.join("resources");
        std::fs::canonicalize(&relative)
            .or_else(|_| std::path::absolute(&relative))
            .unwrap_or(relative)
    }

    /// `resources/` as the native path with a trailing separator that
    /// `fmi3InstantiateCoSimulation` takes.
    pub fn resource_path(&self) -> String {
        format!("{}/", self.resources().display())
    }

    /// `resources/` as the `file:///` URI that `fmi2Instantiate` takes: absolute and
    /// percent-encoded.
    pub fn resource_uri(&self) -> String {
        let path = self.resources();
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

/// The types a `<ScalarVariable>` may hold (FMI 2.0 §2.2.7).
const TYPES: [&str; 5] = ["Real", "Integer", "Boolean", "String", "Enumeration"];

/// The first child element of `parent` named `name`.
fn child<'a, 'i>(parent: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
    parent
        .children()
        .find(|n| n.is_element() && n.tag_name().name() == name)
}

/// Reads `modelDescription.xml` with an XML parser: any quoting, comments, entities and
/// element order the XML standard allows are read as the FMU means them.
pub fn parse_description(xml: &str) -> Result<ModelDescription, ArchiveError> {
    let err = |m: &str| ArchiveError::Description(m.to_string());
    let doc = roxmltree::Document::parse(xml).map_err(|e| err(&e.to_string()))?;
    let root = doc.root_element();
    if root.tag_name().name() != "fmiModelDescription" {
        return Err(err("no <fmiModelDescription>"));
    }
    let version = match root.attribute("fmiVersion") {
        Some(v) if v.starts_with("3.") => Version::Fmi3,
        _ => Version::Fmi2,
    };
    let guid = match version {
        Version::Fmi2 => root.attribute("guid").ok_or_else(|| err("no guid"))?,
        Version::Fmi3 => root
            .attribute("instantiationToken")
            .ok_or_else(|| err("no instantiationToken"))?,
    };
    let cs = child(root, "CoSimulation").ok_or_else(|| err("not a Co-Simulation FMU"))?;
    let model_identifier = cs
        .attribute("modelIdentifier")
        .ok_or_else(|| err("no modelIdentifier"))?;
    let step_size = child(root, "DefaultExperiment")
        .and_then(|d| d.attribute("stepSize"))
        .and_then(|s| s.parse().ok());
    let mut variables = Vec::new();
    if let Some(list) = child(root, "ModelVariables") {
        for var in list.children().filter(|n| n.is_element()) {
            if version == Version::Fmi2 && var.tag_name().name() != "ScalarVariable" {
                continue;
            }
            let name = var
                .attribute("name")
                .ok_or_else(|| err("a variable without a name"))?;
            // FMI 2.0 types the variable in a child element, FMI 3.0 by its own tag.
            let (type_element, ty) = match version {
                Version::Fmi2 => {
                    let t = var
                        .children()
                        .find(|n| n.is_element() && TYPES.contains(&n.tag_name().name()))
                        .ok_or_else(|| {
                            err(&format!("{name}: a ScalarVariable without a type element"))
                        })?;
                    (t, t.tag_name().name())
                }
                Version::Fmi3 => match var.tag_name().name() {
                    "Float64" => (var, "Real"),
                    "Int32" => (var, "Integer"),
                    other => (var, other),
                },
            };
            let value_reference = var
                .attribute("valueReference")
                .and_then(|v| v.parse().ok())
                .ok_or_else(|| err(&format!("{name}: no valueReference")))?;
            variables.push(ScalarVariable {
                name: name.to_string(),
                value_reference,
                causality: var.attribute("causality").unwrap_or("local").to_string(),
                ty: ty.to_string(),
                start: type_element.attribute("start").map(str::to_string),
            });
        }
    }
    Ok(ModelDescription {
        version,
        guid: guid.to_string(),
        model_identifier: model_identifier.to_string(),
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
                version: Version::Fmi2,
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

    #[test]
    fn any_well_formed_description_is_read_as_meant() {
        // Single quotes, an annotation before the type element, entities, a comment that looks
        // like a variable, attributes in any order: what string search got wrong.
        let xml = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion='2.0' modelName='m' guid='{a&amp;b}'>
  <CoSimulation modelIdentifier='lib_m'/>
  <DefaultExperiment stopTime="10" stepSize='0.05'/>
  <!-- <ScalarVariable name="ghost" valueReference="9"><Real/></ScalarVariable> -->
  <ModelVariables>
    <ScalarVariable valueReference='3' causality="output" name='x &lt; 1'>
      <Annotations><Tool name="t"/></Annotations>
      <Real start='0.5'/>
    </ScalarVariable>
    <ScalarVariable name="b" valueReference="7"><Boolean/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;
        let d = parse_description(xml).unwrap();
        assert_eq!(d.guid, "{a&b}");
        assert_eq!(d.model_identifier, "lib_m");
        assert_eq!(d.step_size, Some(0.05));
        assert_eq!(d.variables.len(), 2, "{:?}", d.variables);
        let x = &d.variables[0];
        assert_eq!(
            (x.name.as_str(), x.value_reference, x.causality.as_str()),
            ("x < 1", 3, "output")
        );
        assert_eq!((x.ty.as_str(), x.start.as_deref()), ("Real", Some("0.5")));
        assert_eq!(d.variables[1].causality, "local");
        assert_eq!(d.variables[1].ty, "Boolean");
        for bad in [
            "<fmiModelDescription guid='g'>",
            "<other guid='g'/>",
            "<fmiModelDescription guid='g'><ModelExchange modelIdentifier='m'/></fmiModelDescription>",
        ] {
            assert!(parse_description(bad).is_err(), "{bad}");
        }
    }
}
