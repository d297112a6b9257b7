use std::collections::BTreeMap;

use serde::de::Error as _;
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::Terms;

/// The energy's weights (`[loss]` of a training config): γ1..γ6 of the six terms, keyed by the
/// terms' names, and the collision margin ε_coll. The terms are physical, so the defaults are
/// too: gravity, restrain and bending are joules of the garment and weigh 1; pin and collision
/// are stiff penalties (1 = 1 cm off every pin, every vertex on the body surface); smoothing
/// (m⁻²) is a weak regulariser of mesh-scale noise that leaves the shape to the physics; and
/// cloth rests ε_coll = 4 mm off the skin, the contact distance of the reference cloth
/// simulator (`tools/reference/`). Unknown keys are an error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LossWeights {
    pub gamma: Terms<f64>,
    /// ε_coll, metres.
    pub collision_margin_m: f64,
}

const MARGIN_KEY: &str = "collision_margin_m";
const KEYS: [&str; 7] = ["gravity", "restrain", "pin", "bending", "smoothing", "collision", MARGIN_KEY];

impl Default for LossWeights {
    fn default() -> Self {
        Self {
            gamma: Terms { gravity: 1.0, restrain: 1.0, pin: 10.0, bending: 1.0, smoothing: 1e-7, collision: 30.0 },
            collision_margin_m: 0.004,
        }
    }
}

impl Serialize for LossWeights {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(KEYS.len()))?;
        for (name, value) in self.gamma.named() {
            map.serialize_entry(name, value)?;
        }
        map.serialize_entry(MARGIN_KEY, &self.collision_margin_m)?;
        map.end()
    }
}

impl<'de> Deserialize<'de> for LossWeights {
    /// Flat keys as written in `[loss]`; a missing key keeps its default.
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut w = Self::default();
        for (key, value) in BTreeMap::<String, f64>::deserialize(d)? {
            if key == MARGIN_KEY {
                w.collision_margin_m = value;
            } else if let Some(slot) = w.gamma.get_mut(&key) {
                *slot = value;
            } else {
                return Err(D::Error::unknown_field(&key, &KEYS));
            }
        }
        Ok(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_writes_flat_keys_and_rejects_typos() {
        let w: LossWeights = toml::from_str("collision = 300.0\ncollision_margin_m = 0.004").expect("flat keys");
        assert_eq!(w.gamma.collision, 300.0);
        assert_eq!(w.collision_margin_m, 0.004);
        assert_eq!(w.gamma.gravity, LossWeights::default().gamma.gravity);
        let back: LossWeights = toml::from_str(&toml::to_string(&w).expect("writes")).expect("reads back");
        assert_eq!(back, w);
        let e = toml::from_str::<LossWeights>("colision = 1.0").expect_err("typo");
        assert!(e.to_string().contains("colision"), "{e}");
    }
}
