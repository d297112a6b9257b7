use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::ImportError;

/// MakeHuman's macro phenotype, each axis in [0, 1] as in MakeHuman and Anny: gender 0 = female,
/// 1 = male; age 0 = 1 year, 0.1875 = 11, 0.5 = 25, 1 = 90; muscle and weight 0.5 = average;
/// height 0.5 = the average for the rest; ethnic mix (normalised).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Phenotype {
    pub gender: f64,
    pub age: f64,
    pub muscle: f64,
    pub weight: f64,
    pub height: f64,
    pub african: f64,
    pub asian: f64,
    pub caucasian: f64,
}

impl Default for Phenotype {
    /// MakeHuman's default human: every axis at 0.5, the three ethnic groups equal.
    fn default() -> Self {
        Self { gender: 0.5, age: 0.5, muscle: 0.5, weight: 0.5, height: 0.5, african: 1.0, asian: 1.0, caucasian: 1.0 }
    }
}

/// Linear blend between two named end points at `x` in [0, 1].
fn pair(x: f64, low: &'static str, high: &'static str) -> Vec<(&'static str, f64)> {
    vec![(low, 1.0 - x), (high, x)]
}

/// Two segments meeting at 0.5 (MakeHuman's min / average / max axes).
fn three(x: f64, names: [&'static str; 3]) -> Vec<(&'static str, f64)> {
    if x < 0.5 {
        vec![(names[0], 1.0 - 2.0 * x), (names[1], 2.0 * x)]
    } else {
        vec![(names[1], 2.0 - 2.0 * x), (names[2], 2.0 * x - 1.0)]
    }
}

impl Phenotype {
    pub fn validate(&self) -> Result<(), ImportError> {
        let axes = [
            ("gender", self.gender),
            ("age", self.age),
            ("muscle", self.muscle),
            ("weight", self.weight),
            ("height", self.height),
            ("african", self.african),
            ("asian", self.asian),
            ("caucasian", self.caucasian),
        ];
        for (name, v) in axes {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return Err(ImportError::Invalid(format!("phenotype {name} = {v} is outside [0, 1]")));
            }
        }
        if self.african + self.asian + self.caucasian <= 0.0 {
            return Err(ImportError::Invalid("phenotype ethnic mix is all zero".into()));
        }
        Ok(())
    }

    /// The phenotype of a shape description (`gensim_scene::body_description`): `default`,
    /// or `random:SEED` for a seeded adult; a girth factor applies to the mannequin only.
    pub fn of(shape: &gensim_scene::ShapeDescription) -> Result<Self, ImportError> {
        use gensim_scene::ShapeDescription as S;
        match *shape {
            S::Default => Ok(Self::default()),
            S::Random { seed } => {
                Ok(Self::random_adult(&mut <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed)))
            }
            S::Girth { .. } => {
                Err(ImportError::Invalid("girth:FACTOR shapes the mannequin only (Anny: default or random)".into()))
            }
        }
    }

    /// A random adult: gender and muscle/weight anywhere, age 18–70 years, height 0.2–0.8, a
    /// random ethnic mix.
    pub fn random_adult(rng: &mut impl Rng) -> Self {
        Self {
            gender: rng.random_range(0.0..=1.0),
            // 18 years (0.5 - 7/14 * 0.3125 ≈ 0.34) to 70 years (0.5 + 45/65 * 0.5 ≈ 0.85).
            age: rng.random_range(0.34..0.85),
            muscle: rng.random_range(0.1..0.9),
            weight: rng.random_range(0.1..0.9),
            height: rng.random_range(0.2..0.8),
            african: rng.random_range(0.0..1.0),
            asian: rng.random_range(0.0..1.0),
            caucasian: rng.random_range(0.05..1.0),
        }
    }

    /// Age in years (MakeHuman's mapping).
    pub fn age_years(&self) -> f64 {
        if self.age < 0.1875 {
            1.0 + self.age / 0.1875 * 10.0
        } else if self.age < 0.5 {
            11.0 + (self.age - 0.1875) / 0.3125 * 14.0
        } else {
            25.0 + (self.age - 0.5) / 0.5 * 65.0
        }
    }

    fn genders(&self) -> Vec<(&'static str, f64)> {
        pair(self.gender, "female", "male")
    }

    fn ages(&self) -> Vec<(&'static str, f64)> {
        let a = self.age;
        if a < 0.1875 {
            pair(a / 0.1875, "baby", "child")
        } else if a < 0.5 {
            pair((a - 0.1875) / 0.3125, "child", "young")
        } else {
            pair((a - 0.5) / 0.5, "young", "old")
        }
    }

    /// The macro targets (paths under `targets/macrodetails/`) and their weights, MakeHuman's
    /// way: `universal-G-A-M-W` at w_G·w_A·w_M·w_W, `E-G-A` (ethnic) at w_E·w_G·w_A, and
    /// `height/G-A-M-W-{min,max}height` at w_G·w_A·w_M·w_W·w_H, where every axis value blends
    /// linearly between its two nearest named points. Zero weights are left out.
    pub fn target_weights(&self) -> Result<Vec<(String, f64)>, ImportError> {
        self.validate()?;
        let muscles = three(self.muscle, ["minmuscle", "averagemuscle", "maxmuscle"]);
        let weights = three(self.weight, ["minweight", "averageweight", "maxweight"]);
        let esum = self.african + self.asian + self.caucasian;
        let ethnic =
            [("african", self.african / esum), ("asian", self.asian / esum), ("caucasian", self.caucasian / esum)];
        let height: Vec<(&str, f64)> = if self.height < 0.5 {
            vec![("minheight", 1.0 - 2.0 * self.height)]
        } else {
            vec![("maxheight", 2.0 * self.height - 1.0)]
        };
        let mut out = Vec::new();
        for (g, wg) in self.genders() {
            for (a, wa) in self.ages() {
                for (e, we) in ethnic {
                    out.push((format!("{e}-{g}-{a}.target.gz"), we * wg * wa));
                }
                for (m, wm) in &muscles {
                    for (w, ww) in &weights {
                        let base = wg * wa * wm * ww;
                        out.push((format!("universal-{g}-{a}-{m}-{w}.target.gz"), base));
                        for (h, wh) in &height {
                            out.push((format!("height/{g}-{a}-{m}-{w}-{h}.target.gz"), base * wh));
                        }
                    }
                }
            }
        }
        out.retain(|(_, w)| *w > 1e-9);
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn weight_of(t: &[(String, f64)], name: &str) -> f64 {
        t.iter().filter(|(n, _)| n == name).map(|(_, w)| w).sum()
    }

    #[test]
    fn default_human_weights_by_hand() {
        let t = Phenotype::default().target_weights().expect("valid");
        // Gender 0.5 splits female/male; age 0.5 is exactly young; muscle, weight average;
        // height 0.5 adds no height target; each ethnic group is a third.
        assert!((weight_of(&t, "universal-female-young-averagemuscle-averageweight.target.gz") - 0.5).abs() < 1e-12);
        assert!((weight_of(&t, "caucasian-male-young.target.gz") - 0.5 / 3.0).abs() < 1e-12);
        assert!(t.iter().all(|(n, _)| !n.starts_with("height/")), "{t:?}");
        assert_eq!(t.len(), 2 + 6);
    }

    #[test]
    fn an_old_heavy_tall_man_by_hand() {
        let p = Phenotype { gender: 1.0, age: 0.75, muscle: 0.5, weight: 0.75, height: 1.0, ..Default::default() };
        let t = p.target_weights().expect("valid");
        // age 0.75: young 0.5, old 0.5; weight 0.75: average 0.5, max 0.5; height 1: max 1.
        let w = weight_of(&t, "universal-male-old-averagemuscle-maxweight.target.gz");
        assert!((w - 0.25).abs() < 1e-12, "{w}");
        let h = weight_of(&t, "height/male-young-averagemuscle-averageweight-maxheight.target.gz");
        assert!((h - 0.25).abs() < 1e-12, "{h}");
        assert!(weight_of(&t, "universal-female-young-averagemuscle-averageweight.target.gz") == 0.0);
        // Universal weights sum to one.
        let s: f64 = t.iter().filter(|(n, _)| n.starts_with("universal")).map(|(_, w)| w).sum();
        assert!((s - 1.0).abs() < 1e-12);
    }

    #[test]
    fn out_of_range_axes_are_errors() {
        for p in [
            Phenotype { gender: 1.5, ..Default::default() },
            Phenotype { age: f64::NAN, ..Default::default() },
            Phenotype { african: 0.0, asian: 0.0, caucasian: 0.0, ..Default::default() },
        ] {
            assert!(p.target_weights().is_err(), "{p:?}");
        }
    }

    #[test]
    fn ages_in_years() {
        let y = |a| Phenotype { age: a, ..Default::default() }.age_years();
        assert!((y(0.0) - 1.0).abs() < 1e-9 && (y(0.1875) - 11.0).abs() < 1e-9);
        assert!((y(0.5) - 25.0).abs() < 1e-9 && (y(1.0) - 90.0).abs() < 1e-9);
    }
}
