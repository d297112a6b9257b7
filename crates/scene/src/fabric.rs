use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::SceneError;

/// Material parameters of a cloth (see `configs/fabrics.toml` for where the numbers come from).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fabric {
    /// Areal density, kg/m².
    pub density_kg_m2: f64,
    /// μ of the relative edge-length change φ = (l − l0)/l0 at rest.
    pub stretch_mean: f64,
    /// σ of φ.
    pub stretch_std: f64,
    /// In-plane (membrane) stiffness per unit width, N/m.
    pub stretch_stiffness_n_m: f64,
    /// Bending rigidity per unit width, N·m.
    pub bending_stiffness_nm: f64,
}

/// The fabrics of a `fabrics.toml`, by name.
#[derive(Debug, Clone, PartialEq)]
pub struct FabricLibrary {
    pub fabrics: BTreeMap<String, Fabric>,
}

const EMBEDDED: &str = include_str!("../../../configs/fabrics.toml");

impl FabricLibrary {
    /// The library shipped in `configs/fabrics.toml`, embedded at build time.
    pub fn embedded() -> Self {
        // The embedded file is checked by a unit test, so this parse cannot fail in a build
        // that passed its tests; fall back to an empty library rather than panic.
        Self::parse(EMBEDDED, Path::new("configs/fabrics.toml")).unwrap_or(Self { fabrics: BTreeMap::new() })
    }

    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io { path: path.into(), source })?;
        Self::parse(&text, path)
    }

    /// Parses and validates: at least one fabric, every value finite and positive (μ may be zero).
    pub fn parse(text: &str, path: &Path) -> Result<Self, SceneError> {
        let fabrics: BTreeMap<String, Fabric> =
            toml::from_str(text).map_err(|e| SceneError::Toml { path: path.into(), message: e.to_string() })?;
        if fabrics.is_empty() {
            return Err(SceneError::Toml { path: path.into(), message: "no fabric is defined ([name] tables)".into() });
        }
        for (name, f) in &fabrics {
            let ok = f.density_kg_m2 > 0.0
                && f.stretch_std > 0.0
                && f.bending_stiffness_nm > 0.0
                && f.stretch_stiffness_n_m > 0.0
                && f.stretch_mean >= 0.0
                && [f.density_kg_m2, f.stretch_mean, f.stretch_std, f.stretch_stiffness_n_m, f.bending_stiffness_nm]
                    .iter()
                    .all(|x| x.is_finite());
            if !ok {
                return Err(SceneError::Toml {
                    path: path.into(),
                    message: format!("fabric '{name}' needs finite positive values"),
                });
            }
        }
        Ok(Self { fabrics })
    }

    pub fn get(&self, name: &str) -> Result<Fabric, SceneError> {
        self.fabrics.get(name).copied().ok_or_else(|| SceneError::Unknown {
            what: "fabric",
            name: name.into(),
            known: self.fabrics.keys().cloned().collect::<Vec<_>>().join(", "),
        })
    }

    pub fn names(&self) -> Vec<&str> {
        self.fabrics.keys().map(String::as_str).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_library_has_the_four_fabrics() {
        let lib = FabricLibrary::parse(EMBEDDED, Path::new("embedded")).expect("embedded fabrics parse");
        assert_eq!(lib.names(), vec!["cotton", "denim", "leather", "silk"]);
        assert!(lib.get("leather").expect("known").stretch_std < lib.get("silk").expect("known").stretch_std);
        assert!(lib.get("wool").is_err());
    }

    #[test]
    fn bad_fabric_files_are_errors() {
        let p = Path::new("x.toml");
        assert!(FabricLibrary::parse("[silk]\ndensity_kg_m2 = 0.1\n", p).is_err()); // missing keys
        assert!(
            FabricLibrary::parse(
                "[silk]\ndensity_kg_m2 = -1\nstretch_mean = 0\nstretch_std = 0.1\nstretch_stiffness_n_m = 1e3\nbending_stiffness_nm = 1e-6\n",
                p
            )
            .is_err()
        );
        assert!(FabricLibrary::parse("[silk]\ndensity_kg_m2 = 0.1\nstretch_mean = 0\nstretch_std = 0.1\nstretch_stiffness_n_m = 1e3\nbending_stiffness_nm = 1e-6\ncolour = 3\n", p).is_err());
    }
}
