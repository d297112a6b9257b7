use std::path::Path;

use gensim_import::{
    AnnyBody, Bvh, Phenotype, anny_garment, clip_floor, require_cmu_joints, retarget_bvh_above,
    retarget_bvh_on_mannequin, shared_anny,
};
use gensim_mesh::TriMesh;
use gensim_scene::{BodyFrames, BodyShape, GarmentTemplate, GarmentType, Mannequin, SceneError, build_garment};

use crate::{BodySource, DrawError};

/// Frames `start` to `end` (inclusive) every `step`, written `START:END:STEP`, `START:END` or
/// `START:` (to the clip's last frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameRange {
    pub start: usize,
    /// Last frame, inclusive; `None`: the clip's last.
    pub end: Option<usize>,
    pub step: usize,
}

impl FrameRange {
    pub fn parse(text: &str) -> Result<Self, DrawError> {
        let bad = || DrawError::Invalid(format!("--frames '{text}' is not START:END:STEP (e.g. 0:240:2)"));
        let parts: Vec<&str> = text.split(':').map(str::trim).collect();
        if parts.len() > 3 || text.trim().is_empty() {
            return Err(bad());
        }
        let num = |s: &str| s.parse::<usize>().map_err(|_| bad());
        let start = if parts[0].is_empty() { 0 } else { num(parts[0])? };
        let end = match parts.get(1) {
            None if parts.len() == 1 => Some(start),
            Some(s) if !s.is_empty() => Some(num(s)?),
            _ => None,
        };
        let step = match parts.get(2) {
            Some(s) if !s.is_empty() => num(s)?,
            _ => 1,
        };
        if step == 0 || end.is_some_and(|e| e < start) {
            return Err(bad());
        }
        Ok(Self { start, end, step })
    }

    /// The frames of a clip of `n_frames` frames.
    pub fn frames(&self, n_frames: usize) -> Result<Vec<usize>, DrawError> {
        let last = self.end.unwrap_or(n_frames.saturating_sub(1));
        if last >= n_frames {
            return Err(DrawError::Invalid(format!(
                "frame {last} is out of range: the clip has {n_frames} frames (0 to {})",
                n_frames.saturating_sub(1)
            )));
        }
        Ok((self.start..=last).step_by(self.step).collect())
    }
}

/// The posable body a clip moves.
enum Rig {
    Anny(Box<AnnyBody>),
    Mannequin(&'static Mannequin),
}

/// A BVH clip with CMU joint names retargeted onto Anny's default phenotype or the default
/// mannequin, frame by frame: the bodies of `gensim sequence --motion`.
pub struct MotionBodies {
    clip: Bvh,
    frames: Vec<usize>,
    floor: f64,
    rig: Rig,
}

impl MotionBodies {
    /// Reads the clip and checks it has every joint the retarget uses.
    pub fn load(body: BodySource, clip: &Path, range: &FrameRange) -> Result<Self, DrawError> {
        let clip = Bvh::read(clip)?;
        let frames = range.frames(clip.n_frames())?;
        require_cmu_joints(&clip)
            .map_err(|e| DrawError::Invalid(format!("frame {}: {e}", frames.first().copied().unwrap_or(0))))?;
        let rig = match body {
            BodySource::Anny => Rig::Anny(Box::new(shared_anny()?.body(&Phenotype::default())?)),
            BodySource::Mannequin => Rig::Mannequin(Mannequin::standard()?),
        };
        Ok(Self { floor: clip_floor(&clip), clip, frames, rig })
    }

    /// The rest body garments are fitted on (the template of every frame).
    pub fn template_body(&self) -> TriMesh {
        match &self.rig {
            Rig::Anny(a) => a.mesh.clone(),
            Rig::Mannequin(m) => m.mesh.clone(),
        }
    }

    /// A scene-kit garment fitted on [`Self::template_body`].
    pub fn garment(&self, kind: GarmentType, vertices: usize) -> Result<GarmentTemplate, DrawError> {
        Ok(match &self.rig {
            Rig::Anny(a) => anny_garment(kind, vertices, a)?,
            Rig::Mannequin(m) => build_garment(kind, vertices, &m.shape, &m.mesh)?,
        })
    }

    fn pose(&self, frame: usize) -> Result<TriMesh, DrawError> {
        Ok(match &self.rig {
            Rig::Anny(a) => {
                let (global, root) = retarget_bvh_above(a, &self.clip, frame, self.floor)?;
                a.posed(&a.bone_transforms(&global, &root)?)?
            }
            Rig::Mannequin(m) => {
                let pose = retarget_bvh_on_mannequin(&m.skeleton, &self.clip, frame, self.floor)?;
                m.body(&BodyShape::default(), &pose)?
            }
        })
    }
}

impl BodyFrames for MotionBodies {
    fn len(&self) -> usize {
        self.frames.len()
    }

    fn frame_number(&self, i: usize) -> usize {
        self.frames.get(i).copied().unwrap_or(i)
    }

    fn frame_time_s(&self) -> f64 {
        self.clip.frame_time_s * self.frames.windows(2).next().map_or(1, |w| w[1] - w[0]) as f64
    }

    fn body(&self, i: usize) -> Result<TriMesh, SceneError> {
        let frame = self.frames.get(i).copied().ok_or_else(|| SceneError::Invalid(format!("no frame {i}")))?;
        self.pose(frame).map_err(|e| SceneError::Invalid(e.to_string()))
    }

    fn generated(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_ranges_parse_and_stay_in_the_clip() {
        let r = FrameRange::parse("0:240:2").expect("range");
        assert_eq!(r.frames(2752).expect("frames").len(), 121);
        assert_eq!(FrameRange::parse("5").expect("one").frames(10).expect("frames"), vec![5]);
        assert_eq!(FrameRange::parse("7:").expect("open").frames(10).expect("frames"), vec![7, 8, 9]);
        assert_eq!(FrameRange::parse("2:6").expect("two").frames(10).expect("frames"), vec![2, 3, 4, 5, 6]);
        for bad in ["", "a:b", "4:2", "0:10:0", "1:2:3:4"] {
            assert!(FrameRange::parse(bad).is_err(), "{bad}");
        }
        let err = FrameRange::parse("0:300").expect("range").frames(100).expect_err("out of range").to_string();
        assert!(err.contains("frame 300") && err.contains("100 frames"), "{err}");
    }
}
