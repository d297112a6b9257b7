use gensim_mesh::Vec3;
use nalgebra::{Rotation3, UnitQuaternion};

use crate::ImportError;

/// One channel of a BVH joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    Xposition,
    Yposition,
    Zposition,
    Xrotation,
    Yrotation,
    Zrotation,
}

/// A joint of a BVH hierarchy. Rest frames are world-aligned (BVH has only offsets).
#[derive(Debug, Clone, PartialEq)]
pub struct BvhJoint {
    pub name: String,
    pub parent: Option<usize>,
    /// Offset from the parent's origin, in the file's units.
    pub offset: Vec3,
    pub channels: Vec<Channel>,
    /// Offset of the `End Site`, when the joint has one.
    pub end_site: Option<Vec3>,
    /// Index of this joint's first value in a frame.
    pub first_value: usize,
}

/// A parsed BVH motion: hierarchy (joints, parents first) and frames of channel values
/// (rotations in degrees, applied in the listed order: `Z Y X` means R = Rz·Ry·Rx).
#[derive(Debug, Clone, PartialEq)]
pub struct Bvh {
    pub joints: Vec<BvhJoint>,
    pub frame_time_s: f64,
    pub frames: Vec<Vec<f64>>,
}

struct Tokens<'a> {
    items: Vec<(usize, &'a str)>,
    at: usize,
    file: String,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str, file: &str) -> Self {
        let items = text.lines().enumerate().flat_map(|(i, l)| l.split_whitespace().map(move |t| (i + 1, t))).collect();
        Self { items, at: 0, file: file.into() }
    }
    fn line(&self) -> usize {
        self.items.get(self.at.min(self.items.len().saturating_sub(1))).map_or(0, |t| t.0)
    }
    fn err(&self, m: impl Into<String>) -> ImportError {
        ImportError::parse(&self.file, self.line(), m)
    }
    fn next(&mut self) -> Result<&'a str, ImportError> {
        let t = self.items.get(self.at).map(|t| t.1).ok_or_else(|| self.err("unexpected end of file"))?;
        self.at += 1;
        Ok(t)
    }
    fn expect(&mut self, what: &str) -> Result<(), ImportError> {
        let t = self.next()?;
        if t.eq_ignore_ascii_case(what) { Ok(()) } else { Err(self.err(format!("expected {what}, found {t}"))) }
    }
    fn number(&mut self) -> Result<f64, ImportError> {
        let t = self.next()?;
        let x: f64 = t.parse().map_err(|_| self.err(format!("expected a number, found {t}")))?;
        if x.is_finite() { Ok(x) } else { Err(self.err("non-finite number")) }
    }
    fn vec3(&mut self) -> Result<Vec3, ImportError> {
        Ok(Vec3::new(self.number()?, self.number()?, self.number()?))
    }
}

impl Bvh {
    /// Reads and parses a BVH file; errors name it.
    pub fn read(path: &std::path::Path) -> Result<Self, ImportError> {
        let text = std::fs::read_to_string(path).map_err(|source| ImportError::Io { path: path.into(), source })?;
        Self::parse(&text, &path.display().to_string())
    }

    pub fn parse(text: &str, file: &str) -> Result<Self, ImportError> {
        let mut t = Tokens::new(text, file);
        t.expect("HIERARCHY")?;
        t.expect("ROOT")?;
        let mut joints = Vec::new();
        let mut n_values = 0;
        Self::joint(&mut t, None, &mut joints, &mut n_values)?;
        t.expect("MOTION")?;
        t.expect("Frames:")?;
        let n_frames = t.number()?;
        if n_frames < 1.0 || n_frames.fract() != 0.0 {
            return Err(t.err("Frames: must be a positive integer"));
        }
        t.expect("Frame")?;
        t.expect("Time:")?;
        let frame_time_s = t.number()?;
        if n_values == 0 {
            return Err(t.err("the hierarchy has no CHANNELS, so its frames hold no motion"));
        }
        // Room for no more frames than the text can hold (a number takes two bytes at least):
        // a declared count is not trusted with the allocation.
        let mut frames = Vec::with_capacity((n_frames as usize).min(text.len() / (2 * n_values) + 1));
        for _ in 0..n_frames as usize {
            let mut f = Vec::with_capacity(n_values);
            for _ in 0..n_values {
                f.push(t.number().map_err(|_| t.err(format!("frame {} is short of values", frames.len())))?);
            }
            frames.push(f);
        }
        Ok(Self { joints, frame_time_s, frames })
    }

    fn joint(
        t: &mut Tokens,
        parent: Option<usize>,
        joints: &mut Vec<BvhJoint>,
        n_values: &mut usize,
    ) -> Result<(), ImportError> {
        let name = t.next()?.to_string();
        t.expect("{")?;
        t.expect("OFFSET")?;
        let offset = t.vec3()?;
        t.expect("CHANNELS")?;
        let n = t.number()?;
        if !(0.0..=6.0).contains(&n) || n.fract() != 0.0 {
            return Err(t.err("CHANNELS count must be 0 to 6"));
        }
        let mut channels = Vec::new();
        for _ in 0..n as usize {
            channels.push(match t.next()?.to_ascii_lowercase().as_str() {
                "xposition" => Channel::Xposition,
                "yposition" => Channel::Yposition,
                "zposition" => Channel::Zposition,
                "xrotation" => Channel::Xrotation,
                "yrotation" => Channel::Yrotation,
                "zrotation" => Channel::Zrotation,
                other => return Err(t.err(format!("unknown channel {other}"))),
            });
        }
        let me = joints.len();
        joints.push(BvhJoint { name, parent, offset, channels, end_site: None, first_value: *n_values });
        *n_values += n as usize;
        loop {
            let tok = t.next()?;
            match tok {
                "JOINT" => Self::joint(t, Some(me), joints, n_values)?,
                "End" => {
                    t.expect("Site")?;
                    t.expect("{")?;
                    t.expect("OFFSET")?;
                    joints[me].end_site = Some(t.vec3()?);
                    t.expect("}")?;
                }
                "}" => return Ok(()),
                other => return Err(t.err(format!("unexpected {other} in joint {}", joints[me].name))),
            }
        }
    }

    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    pub fn n_frames(&self) -> usize {
        self.frames.len()
    }

    fn frame(&self, frame: usize) -> Result<&[f64], ImportError> {
        self.frames.get(frame).map(Vec::as_slice).ok_or_else(|| {
            ImportError::Invalid(format!("frame {frame} is out of range: the clip has {} frames", self.frames.len()))
        })
    }

    /// Local rotation of every joint and the root position channels at `frame`.
    pub fn local_pose(&self, frame: usize) -> Result<(Vec<UnitQuaternion<f64>>, Vec3), ImportError> {
        let values = self.frame(frame)?;
        let mut root = self.joints.first().map_or(Vec3::zeros(), |j| j.offset);
        let rots = self
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let mut r = Rotation3::identity();
                for (k, c) in j.channels.iter().enumerate() {
                    let v = values[j.first_value + k];
                    let a = v.to_radians();
                    match c {
                        Channel::Xrotation => r *= Rotation3::from_axis_angle(&Vec3::x_axis(), a),
                        Channel::Yrotation => r *= Rotation3::from_axis_angle(&Vec3::y_axis(), a),
                        Channel::Zrotation => r *= Rotation3::from_axis_angle(&Vec3::z_axis(), a),
                        Channel::Xposition if i == 0 => root.x += v,
                        Channel::Yposition if i == 0 => root.y += v,
                        Channel::Zposition if i == 0 => root.z += v,
                        _ => {}
                    }
                }
                UnitQuaternion::from_rotation_matrix(&r)
            })
            .collect();
        Ok((rots, root))
    }

    /// Global rotations and joint positions at `frame` (forward kinematics).
    pub fn global_pose(&self, frame: usize) -> Result<(Vec<UnitQuaternion<f64>>, Vec<Vec3>), ImportError> {
        let (local, root) = self.local_pose(frame)?;
        let mut g = vec![UnitQuaternion::identity(); self.joints.len()];
        let mut p = vec![Vec3::zeros(); self.joints.len()];
        for (i, j) in self.joints.iter().enumerate() {
            match j.parent {
                Some(par) => {
                    g[i] = g[par] * local[i];
                    p[i] = p[par] + g[par] * j.offset;
                }
                None => {
                    g[i] = local[i];
                    p[i] = root;
                }
            }
        }
        Ok((g, p))
    }

    /// Rest direction of a joint's bone: the sum of what its children reach (a child with a zero
    /// offset, as CMU's hip sockets and neck base, reaches on through its own children) and its
    /// end site, normalised; `None` when it vanishes.
    pub fn rest_direction(&self, joint: usize) -> Option<Vec3> {
        let d = self.reach_below(joint, 0);
        let n = d.norm();
        (n > 1e-9).then(|| d / n)
    }

    /// Where joint `joint` stands in the rest pose, relative to the root: the sum of the offsets
    /// down to it.
    pub fn rest_position(&self, joint: usize) -> Vec3 {
        let mut p = Vec3::zeros();
        let mut at = Some(joint);
        for _ in 0..=self.joints.len() {
            let Some(j) = at.filter(|&j| j < self.joints.len()) else { break };
            p += self.joints[j].offset;
            at = self.joints[j].parent;
        }
        p
    }

    fn reach_below(&self, joint: usize, depth: usize) -> Vec3 {
        let mut d = self.joints[joint].end_site.unwrap_or_else(Vec3::zeros);
        if depth > 64 {
            return d;
        }
        for (c, child) in self.joints.iter().enumerate().filter(|(_, c)| c.parent == Some(joint)) {
            d += if child.offset.norm() > 1e-9 { child.offset } else { self.reach_below(c, depth + 1) };
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) const TOY: &str = "HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT LeftArm
  {
    OFFSET 1 0 0
    CHANNELS 3 Zrotation Yrotation Xrotation
    End Site
    {
      OFFSET 2 0 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.5
0 10 0 0 0 0 0 0 0
1 10 2 0 0 0 90 0 0
";

    #[test]
    fn parses_a_toy_clip_and_poses_it_by_hand() {
        let b = Bvh::parse(TOY, "toy.bvh").expect("parse");
        assert_eq!(b.joints.len(), 2);
        assert_eq!(b.n_frames(), 2);
        assert_eq!(b.frame_time_s, 0.5);
        assert_eq!(b.rest_direction(0), Some(Vec3::x()));
        let (g, p) = b.global_pose(1).expect("pose");
        assert!((p[0] - Vec3::new(1.0, 10.0, 2.0)).norm() < 1e-12);
        assert!((p[1] - Vec3::new(2.0, 10.0, 2.0)).norm() < 1e-12);
        // LeftArm rotated 90° about z: its end site (2, 0, 0) points up.
        assert!((g[1] * Vec3::new(2.0, 0.0, 0.0) - Vec3::new(0.0, 2.0, 0.0)).norm() < 1e-12);
        assert!(b.global_pose(2).is_err());
    }

    #[test]
    fn channel_order_is_respected() {
        // Z then X: R = Rz(90)·Rx(90); applied to y: Rx(90) y = z, Rz(90) z = z.
        let text = TOY
            .replace("CHANNELS 3 Zrotation Yrotation Xrotation", "CHANNELS 2 Zrotation Xrotation")
            .replace("1 10 2 0 0 0 90 0 0", "1 10 2 0 0 0 90 90")
            .replace("0 10 0 0 0 0 0 0 0", "0 10 0 0 0 0 0 0");
        let b = Bvh::parse(&text, "toy.bvh").expect("parse");
        let (l, _) = b.local_pose(1).expect("pose");
        assert!((l[1] * Vec3::y() - Vec3::z()).norm() < 1e-12);
    }

    #[test]
    fn malformed_clips_are_errors_with_lines() {
        for (bad, why) in [
            (TOY.replace("HIERARCHY", "HIERARCH"), "header"),
            (TOY.replace("1 10 2 0 0 0 90 0 0", "1 10 2 0 0"), "short frame"),
            (TOY.replace("Xrotation\n  JOINT", "Wrotation\n  JOINT"), "channel"),
            (TOY.replace("OFFSET 1 0 0", "OFFSET 1 nan 0"), "nan"),
            (TOY.replace("Frames: 2", "Frames: 0"), "no frames"),
            // Found by fuzzing: a frame count past any allocation panicked.
            (TOY.replace("Frames: 2", "Frames: 222222222222222222"), "huge frame count"),
            (
                TOY.replace("CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation", "CHANNELS 0")
                    .replace("CHANNELS 3 Zrotation Yrotation Xrotation", "CHANNELS 0"),
                "no channels",
            ),
            (TOY[..60].to_string(), "truncated"),
        ] {
            let err = Bvh::parse(&bad, "toy.bvh").err().unwrap_or_else(|| panic!("{why} parsed"));
            assert!(err.to_string().starts_with("toy.bvh:"), "{why}: {err}");
        }
    }
}
