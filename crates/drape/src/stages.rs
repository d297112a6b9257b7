use crate::DrapeError;

/// Which pipeline runs. PEN-based stages arrive with the network crate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stages {
    /// Direct linear blend skinning (baseline).
    Lbs,
    /// Motion-aware ARAP.
    Arap,
}

impl Stages {
    pub fn parse(text: &str) -> Result<Self, DrapeError> {
        match text {
            "lbs" => Ok(Stages::Lbs),
            "arap" => Ok(Stages::Arap),
            other => Err(DrapeError::UnknownStages(other.into())),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Stages::Lbs => "lbs",
            Stages::Arap => "arap",
        }
    }
}
