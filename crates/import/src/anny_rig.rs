use std::collections::HashMap;

use gensim_mesh::Vec3;
use serde_json::Value;

use crate::ImportError;

/// Where a bone end sits on the mesh (MPFB2's rig strategies).
#[derive(Debug, Clone, PartialEq)]
pub enum JointAnchor {
    /// Centroid of a vertex group of the base mesh (a helper "joint cube").
    Cube(String),
    /// Mean of listed vertices.
    Mean(Vec<usize>),
}

/// One bone of an MPFB2 rig: head and tail anchored on the mesh, so they follow shape targets.
#[derive(Debug, Clone, PartialEq)]
pub struct RigBone {
    pub name: String,
    pub parent: Option<usize>,
    pub head: JointAnchor,
    pub tail: JointAnchor,
}

/// An MPFB2 rig (`rigs/standard/rig.*.json`), bones ordered parents first.
#[derive(Debug, Clone, PartialEq)]
pub struct AnnyRig {
    pub bones: Vec<RigBone>,
}

fn anchor(bone: &str, end: &str, v: &Value, file: &str) -> Result<JointAnchor, ImportError> {
    let bad = |m: &str| ImportError::Invalid(format!("{file}: bone {bone} {end}: {m}"));
    match v.get("strategy").and_then(Value::as_str) {
        Some("CUBE") => Ok(JointAnchor::Cube(
            v.get("cube_name").and_then(Value::as_str).ok_or_else(|| bad("CUBE without cube_name"))?.to_string(),
        )),
        Some("MEAN") => {
            let idx =
                v.get("vertex_indices").and_then(Value::as_array).ok_or_else(|| bad("MEAN without vertex_indices"))?;
            let idx: Option<Vec<usize>> = idx.iter().map(|x| x.as_u64().map(|i| i as usize)).collect();
            let idx = idx.ok_or_else(|| bad("bad vertex index"))?;
            if idx.is_empty() {
                return Err(bad("MEAN with no vertices"));
            }
            Ok(JointAnchor::Mean(idx))
        }
        other => Err(bad(&format!("unsupported strategy {other:?}"))),
    }
}

impl AnnyRig {
    pub fn parse(json: &str, file: &str) -> Result<Self, ImportError> {
        let root: Value = serde_json::from_str(json).map_err(|e| ImportError::parse(file, e.line(), e.to_string()))?;
        let obj = root.as_object().ok_or_else(|| ImportError::parse(file, 1, "expected an object of bones"))?;
        let mut raw = Vec::new();
        for (name, b) in obj {
            let parent = b.get("parent").and_then(Value::as_str).unwrap_or("").to_string();
            let head = anchor(name, "head", b.get("head").unwrap_or(&Value::Null), file)?;
            let tail = anchor(name, "tail", b.get("tail").unwrap_or(&Value::Null), file)?;
            raw.push((name.clone(), parent, head, tail));
        }
        // Parents first.
        let mut bones: Vec<RigBone> = Vec::new();
        let mut index: HashMap<String, usize> = HashMap::new();
        while index.len() < raw.len() {
            let before = index.len();
            for (name, parent, head, tail) in &raw {
                if index.contains_key(name) {
                    continue;
                }
                let p = if parent.is_empty() {
                    None
                } else if let Some(&p) = index.get(parent) {
                    Some(p)
                } else {
                    continue;
                };
                index.insert(name.clone(), bones.len());
                bones.push(RigBone { name: name.clone(), parent: p, head: head.clone(), tail: tail.clone() });
            }
            if index.len() == before {
                return Err(ImportError::Invalid(format!("{file}: bones with missing parents or a parent cycle")));
            }
        }
        if bones.iter().filter(|b| b.parent.is_none()).count() != 1 {
            return Err(ImportError::Invalid(format!("{file}: a rig needs exactly one root bone")));
        }
        Ok(Self { bones })
    }

    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.bones.iter().position(|b| b.name == name)
    }

    /// Head and tail positions of every bone on a mesh with the given positions and vertex groups.
    pub fn place(
        &self,
        positions: &[Vec3],
        groups: &HashMap<String, Vec<(usize, usize)>>,
    ) -> Result<(Vec<Vec3>, Vec<Vec3>), ImportError> {
        let at = |a: &JointAnchor| -> Result<Vec3, ImportError> {
            let (mut sum, mut n) = (Vec3::zeros(), 0usize);
            match a {
                JointAnchor::Cube(g) => {
                    let ranges = groups.get(g).ok_or_else(|| ImportError::Invalid(format!("no vertex group {g}")))?;
                    for &(lo, hi) in ranges {
                        for p in positions.get(lo..=hi.min(positions.len().saturating_sub(1))).into_iter().flatten() {
                            sum += p;
                            n += 1;
                        }
                    }
                }
                JointAnchor::Mean(idx) => {
                    for &v in idx {
                        sum += *positions
                            .get(v)
                            .ok_or_else(|| ImportError::Invalid(format!("rig vertex {v} out of range")))?;
                        n += 1;
                    }
                }
            }
            if n == 0 {
                return Err(ImportError::Invalid(format!("rig anchor {a:?} has no vertices")));
            }
            Ok(sum / n as f64)
        };
        let heads = self.bones.iter().map(|b| at(&b.head)).collect::<Result<Vec<_>, _>>()?;
        let tails = self.bones.iter().map(|b| at(&b.tail)).collect::<Result<Vec<_>, _>>()?;
        Ok((heads, tails))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RIG: &str = r#"{
        "Child": {"parent": "Root", "head": {"strategy": "CUBE", "cube_name": "b"},
                  "tail": {"strategy": "MEAN", "vertex_indices": [2, 3]}},
        "Root": {"parent": "", "head": {"strategy": "CUBE", "cube_name": "a"},
                 "tail": {"strategy": "CUBE", "cube_name": "b"}}
    }"#;

    #[test]
    fn parents_come_first_and_anchors_are_centroids() {
        let rig = AnnyRig::parse(RIG, "rig.json").expect("parse");
        assert_eq!(rig.bones[0].name, "Root");
        assert_eq!(rig.bones[1].parent, Some(0));
        let pos = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 4.0, 0.0),
            Vec3::new(0.0, 6.0, 0.0),
        ];
        let groups = HashMap::from([("a".to_string(), vec![(0, 1)]), ("b".to_string(), vec![(2, 2)])]);
        let (h, t) = rig.place(&pos, &groups).expect("place");
        assert_eq!(h[0], Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(t[0], Vec3::new(0.0, 4.0, 0.0));
        assert_eq!(t[1], Vec3::new(0.0, 5.0, 0.0));
    }

    #[test]
    fn bad_rigs_are_errors() {
        for bad in [
            "[]",
            r#"{"A": {"parent": "B", "head": {"strategy": "CUBE", "cube_name": "a"}, "tail": {"strategy": "CUBE", "cube_name": "a"}}}"#,
            r#"{"A": {"parent": "", "head": {"strategy": "X"}, "tail": {"strategy": "CUBE", "cube_name": "a"}}}"#,
            "{not json",
        ] {
            assert!(AnnyRig::parse(bad, "rig.json").is_err(), "{bad}");
        }
    }
}
