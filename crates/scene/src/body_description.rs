//! The one grammar for describing a target body, used by the CLI (`--pose`, `--shape`), the
//! configs and the training and evaluation draws:
//!
//! - pose: a library name (`walk`, …), `random:SEED` (a seeded pose over the joint limits) or
//!   `random:SEED@STRENGTH` (that pose blended from the rest pose by STRENGTH in [0, 1]);
//! - shape: `default`, `random:SEED` (a seeded body shape; an adult phenotype on Anny) or
//!   `girth:FACTOR` (the mannequin's limbs and torso scaled);
//! - a bare `random` in either takes the seed given beside the text (`--seed`).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::{BodyShape, POSE_NAMES, Pose, SceneError};

/// A parsed pose description.
#[derive(Debug, Clone, PartialEq)]
pub enum PoseDescription {
    Library(String),
    Random { seed: u64, strength: Option<f64> },
}

/// A parsed shape description; [`ShapeDescription::mannequin_shape`] realises it on the
/// mannequin, `gensim_import::Phenotype::of` on Anny.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShapeDescription {
    Default,
    Random { seed: u64 },
    Girth { factor: f64 },
}

/// The seed of `random` or `random:SEED` (`Ok(None)`: not a random description).
fn random_seed<'a>(text: &'a str, seed: u64, what: &'static str) -> Result<Option<(u64, Option<&'a str>)>, SceneError> {
    if text == "random" {
        return Ok(Some((seed, None)));
    }
    let Some(rest) = text.strip_prefix("random:") else { return Ok(None) };
    let (seed_text, tail) = match rest.split_once('@') {
        Some((s, t)) => (s, Some(t)),
        None => (rest, None),
    };
    let seed = seed_text
        .parse::<u64>()
        .map_err(|_| SceneError::Invalid(format!("bad {what} '{text}': expected random:SEED (a whole number)")))?;
    Ok(Some((seed, tail)))
}

impl PoseDescription {
    /// Parses `text`; `seed` is what a bare `random` means.
    pub fn parse(text: &str, seed: u64) -> Result<Self, SceneError> {
        match random_seed(text, seed, "pose")? {
            Some((seed, None)) => Ok(Self::Random { seed, strength: None }),
            Some((seed, Some(s))) => match s.parse::<f64>() {
                Ok(strength) if (0.0..=1.0).contains(&strength) => Ok(Self::Random { seed, strength: Some(strength) }),
                _ => Err(SceneError::Invalid(format!(
                    "bad pose '{text}': STRENGTH in random:SEED@STRENGTH lies in [0, 1]"
                ))),
            },
            None if POSE_NAMES.contains(&text) => Ok(Self::Library(text.to_string())),
            None => Err(SceneError::Unknown {
                what: "pose",
                name: text.into(),
                known: format!("{}, random, random:SEED, random:SEED@STRENGTH", POSE_NAMES.join(", ")),
            }),
        }
    }

    pub fn pose(&self) -> Result<Pose, SceneError> {
        match self {
            Self::Library(name) => Pose::library(name),
            Self::Random { seed, strength: None } => Ok(Pose::random(*seed)),
            Self::Random { seed, strength: Some(s) } => Ok(Pose::rest().lerp(&Pose::random(*seed), *s)),
        }
    }
}

impl ShapeDescription {
    /// Parses `text`; `seed` is what a bare `random` means.
    pub fn parse(text: &str, seed: u64) -> Result<Self, SceneError> {
        if let Some((seed, tail)) = random_seed(text, seed, "shape")? {
            if tail.is_some() {
                return Err(SceneError::Invalid(format!("bad shape '{text}': expected random:SEED")));
            }
            return Ok(Self::Random { seed });
        }
        match text {
            "default" => Ok(Self::Default),
            g if g.starts_with("girth:") => {
                let factor: f64 =
                    g[6..].parse().map_err(|_| SceneError::Invalid(format!("bad girth factor in '{g}'")))?;
                Ok(Self::Girth { factor })
            }
            other => Err(SceneError::Unknown {
                what: "shape",
                name: other.into(),
                known: "default, random, random:SEED, girth:FACTOR".into(),
            }),
        }
    }

    /// The mannequin's body shape (validated).
    pub fn mannequin_shape(&self) -> Result<BodyShape, SceneError> {
        let shape = match *self {
            Self::Default => BodyShape::default(),
            Self::Random { seed } => BodyShape::random(&mut ChaCha8Rng::seed_from_u64(seed)),
            Self::Girth { factor } => BodyShape::default().with_girth_scale(factor),
        };
        shape.validate()?;
        Ok(shape)
    }
}

/// The pose of a description (see the module's grammar).
pub fn parse_pose(text: &str, seed: u64) -> Result<Pose, SceneError> {
    PoseDescription::parse(text, seed)?.pose()
}

/// The mannequin's shape of a description (see the module's grammar).
pub fn parse_shape(text: &str, seed: u64) -> Result<BodyShape, SceneError> {
    ShapeDescription::parse(text, seed)?.mannequin_shape()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_grammar_for_poses_and_shapes() {
        assert_eq!(PoseDescription::parse("walk", 0).expect("library"), PoseDescription::Library("walk".into()));
        assert_eq!(
            PoseDescription::parse("random", 9).expect("bare"),
            PoseDescription::parse("random:9", 0).expect("seeded")
        );
        let half = PoseDescription::parse("random:9@0.5", 0).expect("blend").pose().expect("pose");
        assert_eq!(half, Pose::rest().lerp(&Pose::random(9), 0.5));
        assert_eq!(ShapeDescription::parse("random", 4).expect("bare"), ShapeDescription::Random { seed: 4 });
        assert_eq!(ShapeDescription::parse("girth:1.2", 0).expect("girth"), ShapeDescription::Girth { factor: 1.2 });
        for bad in ["moonwalk", "random:x", "random:3@2", "random:3@"] {
            assert!(PoseDescription::parse(bad, 0).is_err(), "{bad}");
        }
        for bad in ["tall", "random:-1", "random:3@0.5", "girth:big"] {
            assert!(ShapeDescription::parse(bad, 0).is_err(), "{bad}");
        }
        assert!(parse_shape("girth:100", 0).is_err(), "validated");
    }
}
