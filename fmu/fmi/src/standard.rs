//! What differs between an FMI 2.0 and an FMI 3.0 archive of the same model: the
//! description's writer and the folder of the binary. One place that knows both standards, so
//! that neither description module needs the other's.

use super::description::Description;
use super::fmi2::description::model_description;
use super::fmi3::description::model_description3;
use super::machine::Version;

/// The description in the standard `version` asks for.
pub fn describe(version: Version, d: &Description) -> String {
    match version {
        Version::Fmi2 => model_description(d),
        Version::Fmi3 => model_description3(d),
    }
}

/// Where an FMU archive keeps its Linux x86-64 binary: FMI 2.0's platform name or FMI 3.0's
/// platform tuple.
pub fn binaries_dir(version: Version) -> &'static str {
    match version {
        Version::Fmi2 => "binaries/linux64",
        Version::Fmi3 => "binaries/x86_64-linux",
    }
}
