use serde::{Deserialize, Serialize};

use crate::SceneError;

/// The garment templates the scene kit can make.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GarmentType {
    SkirtShort,
    SkirtLong,
    SkirtFlared,
    /// Long-sleeved top.
    Top,
    #[serde(rename = "t-shirt")]
    TShirt,
    Tank,
    Dress,
    Pants,
    Shorts,
}

/// Where a garment hangs from, which decides its pins.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PinRegion {
    /// A ring at the top opening (skirts, pants, shorts).
    Waistband,
    /// The top strip over the shoulders (tops, tanks, dresses).
    ShoulderStrip,
}

impl GarmentType {
    pub const ALL: [GarmentType; 9] = [
        GarmentType::SkirtShort,
        GarmentType::SkirtLong,
        GarmentType::SkirtFlared,
        GarmentType::Top,
        GarmentType::TShirt,
        GarmentType::Tank,
        GarmentType::Dress,
        GarmentType::Pants,
        GarmentType::Shorts,
    ];

    pub fn name(self) -> &'static str {
        match self {
            GarmentType::SkirtShort => "skirt-short",
            GarmentType::SkirtLong => "skirt-long",
            GarmentType::SkirtFlared => "skirt-flared",
            GarmentType::Top => "top",
            GarmentType::TShirt => "t-shirt",
            GarmentType::Tank => "tank",
            GarmentType::Dress => "dress",
            GarmentType::Pants => "pants",
            GarmentType::Shorts => "shorts",
        }
    }

    /// Parses a name; a bare `skirt` means the long skirt.
    pub fn from_name(name: &str) -> Result<Self, SceneError> {
        if name == "skirt" {
            return Ok(GarmentType::SkirtLong);
        }
        Self::ALL.iter().copied().find(|g| g.name() == name).ok_or_else(|| SceneError::Unknown {
            what: "garment type",
            name: name.into(),
            known: Self::ALL.map(|g| g.name()).join(", "),
        })
    }

    pub fn pin_region(self) -> PinRegion {
        match self {
            GarmentType::SkirtShort
            | GarmentType::SkirtLong
            | GarmentType::SkirtFlared
            | GarmentType::Pants
            | GarmentType::Shorts => PinRegion::Waistband,
            GarmentType::Top | GarmentType::TShirt | GarmentType::Tank | GarmentType::Dress => PinRegion::ShoulderStrip,
        }
    }

    /// GenSim trains on tops and skirts only and tests on the rest.
    pub fn is_training_type(self) -> bool {
        matches!(self, GarmentType::SkirtShort | GarmentType::SkirtLong | GarmentType::SkirtFlared | GarmentType::Top)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for g in GarmentType::ALL {
            assert_eq!(GarmentType::from_name(g.name()).expect("known"), g);
            let toml_value: GarmentType =
                toml::from_str::<std::collections::HashMap<String, GarmentType>>(&format!("g = \"{}\"", g.name()))
                    .expect("serde name")["g"];
            assert_eq!(toml_value, g);
        }
        assert!(GarmentType::from_name("cape").is_err());
    }
}
