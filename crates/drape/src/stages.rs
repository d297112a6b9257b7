use crate::DrapeError;

/// The alignment that starts a drape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Alignment {
    /// Direct linear blend skinning (baseline).
    Lbs,
    /// Motion-aware ARAP.
    Arap,
}

/// Which pipeline runs: an alignment, optionally the network, optionally test-time refinement.
/// Written `lbs`, `arap`, `lbs+pen`, `arap+pen`, `arap+pen+refine`, `arap+refine`, ...
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stages {
    pub alignment: Alignment,
    pub pen: bool,
    pub refine: bool,
}

impl Stages {
    pub const LBS: Stages = Stages { alignment: Alignment::Lbs, pen: false, refine: false };
    pub const ARAP: Stages = Stages { alignment: Alignment::Arap, pen: false, refine: false };
    pub const ARAP_PEN: Stages = Stages { alignment: Alignment::Arap, pen: true, refine: false };
    /// The default drape, [`Stages::DEFAULT_NAME`]: at the same time, refinement from ARAP drapes
    /// nearer a cloth simulator than the network then fewer refinement steps
    /// (`docs/measurements/refinement.md`).
    pub const DEFAULT: Stages = Stages { alignment: Alignment::Arap, pen: false, refine: true };
    /// [`Stages::DEFAULT`] as written on the command line.
    pub const DEFAULT_NAME: &'static str = "arap+refine";

    pub fn parse(text: &str) -> Result<Self, DrapeError> {
        let bad = || DrapeError::UnknownStages(text.into());
        let mut parts = text.split('+');
        let alignment = match parts.next() {
            Some("lbs") => Alignment::Lbs,
            Some("arap") => Alignment::Arap,
            _ => return Err(bad()),
        };
        let mut s = Stages { alignment, pen: false, refine: false };
        for p in parts {
            match p {
                "pen" if !s.pen && !s.refine => s.pen = true,
                "refine" if !s.refine => s.refine = true,
                _ => return Err(bad()),
            }
        }
        Ok(s)
    }

    pub fn name(self) -> String {
        let mut n = self.alignment_name().to_string();
        if self.pen {
            n.push_str("+pen");
        }
        if self.refine {
            n.push_str("+refine");
        }
        n
    }

    /// The alignment stage's key in `stage_ms`.
    pub fn alignment_name(self) -> &'static str {
        match self.alignment {
            Alignment::Lbs => "lbs",
            Alignment::Arap => "arap",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_pipeline_and_rejects_others() {
        for s in ["lbs", "arap", "lbs+pen", "arap+pen", "arap+pen+refine", "arap+refine", "lbs+pen+refine"] {
            assert_eq!(Stages::parse(s).expect(s).name(), s);
        }
        for s in ["", "pen", "arap+pen+pen", "arap+refine+pen", "arap+", "ARAP"] {
            assert!(Stages::parse(s).is_err(), "{s}");
        }
        assert_eq!(Stages::parse(Stages::DEFAULT_NAME).expect("the default"), Stages::DEFAULT);
    }
}
