//! Robot and simulation models in: URDF and MJCF files read into screwkit graph files.
//!
//! Owns: writing a mechanism as MJCF ([`model_mjcf`], `screwkit export --mjcf`), with its
//! mass properties when it has them, and as binary glTF 2.0 with a motion as an animation
//! ([`model_glb`], `screwkit export --gltf`; the bodies' bars come from `kinematics::bodies`); reading URDF (with the closure file that gives its loops) and MJCF models — their
//! XML, pose chains composed into world coordinates at the reference configuration, the
//! joints, closures, points and inputs screwkit can use — and writing the equivalent graph file
//! (TOML text that [`screwkit_graph::load`] reads); refusing what cannot be used with the
//! file's place and a hint ([`ImportError`]); choosing the reader from a file's name and root
//! element ([`Format`]). The contract is `shared/design/interop.md`; the reference is
//! `docs/import.md`.
//!
//! Does not own: the graph format and its checks (the graph crate: the import is checked again
//! when the graph file is loaded), assembling a model whose loops are open at the reference
//! (that needs the kinematics; the readers refuse such models), reading files from disk or printing (the CLI) — callers pass
//! [`Source`]s.

#![deny(missing_docs)]

mod closures;
mod error;
mod gltf;
mod mjcf;
mod mjcf_defaults;
mod mjcf_export;
mod mjcf_groups;
mod model;
mod pose;
mod urdf;
mod xml;

pub use error::{ImportError, ImportErrorKind, InFile, Span};
pub use gltf::{GltfError, Motion, model_glb};
pub use mjcf_export::model_mjcf;
pub use model::Imported;

use screwkit_graph::Source;
use std::path::Path;

/// The kind of model file, from its name (and, for `.xml`, its root element).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// A screwkit graph file (TOML): anything that is not a model.
    Graph,
    /// A URDF robot description (a tree; loops come from a closure file).
    Urdf,
    /// A MuJoCo MJCF model (loops from its equality constraints).
    Mjcf,
}

impl Format {
    /// `.urdf` is URDF; `.xml` and `.mjcf` are MJCF, unless the root element is `<robot>` (URDF
    /// saved as `.xml`, as some ROS packages do); anything else is a graph file. Only the start
    /// of `text` is looked at.
    pub fn of(path: &Path, text: &str) -> Format {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("urdf") => Format::Urdf,
            Some("xml") | Some("mjcf") if root_is_robot(text) => Format::Urdf,
            Some("xml") | Some("mjcf") => Format::Mjcf,
            _ => Format::Graph,
        }
    }

    /// The format's name in messages: `graph file`, `URDF`, `MJCF`.
    pub fn name(self) -> &'static str {
        match self {
            Format::Graph => "graph file",
            Format::Urdf => "URDF",
            Format::Mjcf => "MJCF",
        }
    }
}

/// The first element's name is `robot`: skip the XML declaration, comments and processing
/// instructions without parsing the whole file.
fn root_is_robot(text: &str) -> bool {
    let mut rest = text.trim_start_matches('\u{FEFF}');
    loop {
        rest = rest.trim_start();
        if let Some(r) = rest.strip_prefix("<?") {
            let Some(end) = r.find("?>") else {
                return false;
            };
            rest = &r[end + 2..];
        } else if let Some(r) = rest.strip_prefix("<!--") {
            let Some(end) = r.find("-->") else {
                return false;
            };
            rest = &r[end + 3..];
        } else if let Some(r) = rest.strip_prefix('<') {
            let name: String = r
                .chars()
                .take_while(|c| !c.is_whitespace() && *c != '>' && *c != '/')
                .collect();
            return name == "robot";
        } else {
            return false;
        }
    }
}

/// The graph file of a model: a URDF with its optional closure file, or an MJCF (which has its
/// closures in `<equality>`; a closure file for it is refused).
pub fn import(
    format: Format,
    model: &Source,
    closures: Option<&Source>,
) -> Result<Imported, ImportError> {
    match format {
        Format::Urdf => urdf::read(model, closures),
        Format::Mjcf => match closures {
            None => mjcf::read(model),
            Some(_) => Err(ImportError::new(
                ImportErrorKind::Unsupported,
                "a closure file is for URDF models: an MJCF model gives its closures as <equality> elements",
            )
            .help("drop --closures, or write the closures as <connect>/<weld> in the model's <equality>")),
        },
        Format::Graph => Err(ImportError::new(
            ImportErrorKind::UnknownFormat,
            "a graph file needs no import",
        )
        .help("import reads URDF (.urdf) and MJCF (.xml) models")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_from_names_and_roots() {
        let p = Path::new;
        assert_eq!(Format::of(p("a.urdf"), ""), Format::Urdf);
        assert_eq!(Format::of(p("a.xml"), "<mujoco/>"), Format::Mjcf);
        assert_eq!(
            Format::of(
                p("a.XML"),
                "<?xml version=\"1.0\"?>\n<!-- r --><robot name=\"x\">"
            ),
            Format::Urdf
        );
        assert_eq!(Format::of(p("a.toml"), "<robot>"), Format::Graph);
        assert_eq!(Format::of(p("a"), ""), Format::Graph);
        assert!(!root_is_robot("<?xml"));
        assert!(!root_is_robot("<robots>"));
    }
}
