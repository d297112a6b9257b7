use std::collections::BTreeMap;
use std::path::Path;

use gltf_json as json;
use json::validation::{Checked::Valid, USize64};

use crate::glb::glb_bytes;

#[derive(Debug, thiserror::Error)]
pub enum AnimationError {
    #[error("animation: {0}")]
    Invalid(String),
    #[error("cannot write {path}: {source}")]
    Io { path: String, source: std::io::Error },
}

/// One mesh of an animation: fixed faces, positions per frame.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimatedMesh {
    pub name: String,
    pub faces: Vec<[u32; 3]>,
    /// #frames × #V positions, metres.
    pub frames: Vec<Vec<[f32; 3]>>,
    /// Base colour, linear RGB in 0..1.
    pub rgb: [f32; 3],
}

/// Meshes that move over the same frames, played at one frame every `frame_time_s`. As glTF:
/// each mesh holds its first frame as positions and every later frame k as morph target k − 1
/// (the displacement from the first frame); one animation keys the target weights, one-hot at
/// frame k, linearly blended between frames.
#[derive(Debug, Clone, PartialEq)]
pub struct MorphAnimation {
    pub meshes: Vec<AnimatedMesh>,
    pub frame_time_s: f64,
}

/// Appends accessor data to the binary chunk and records its view and accessor.
struct Builder {
    root: json::Root,
    bin: Vec<u8>,
}

impl Builder {
    fn view(&mut self, bytes: &[u8], target: Option<json::buffer::Target>) -> json::Index<json::buffer::View> {
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: target.map(Valid),
            extensions: None,
            extras: Default::default(),
        })
    }

    fn accessor(
        &mut self,
        bytes: &[u8],
        count: usize,
        (component, type_): (json::accessor::ComponentType, json::accessor::Type),
        target: Option<json::buffer::Target>,
        bounds: Option<(Vec<f32>, Vec<f32>)>,
    ) -> json::Index<json::Accessor> {
        let view = self.view(bytes, target);
        let (min, max) = match bounds {
            Some((lo, hi)) => (Some(serde_json::json!(lo)), Some(serde_json::json!(hi))),
            None => (None, None),
        };
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// A VEC3 float accessor of vertex data, with the bounds glTF requires of positions.
    fn vec3(&mut self, points: &[[f32; 3]]) -> json::Index<json::Accessor> {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        let mut bytes = Vec::with_capacity(points.len() * 12);
        for p in points {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
                bytes.extend_from_slice(&p[k].to_le_bytes());
            }
        }
        let kind = (json::accessor::ComponentType::F32, json::accessor::Type::Vec3);
        self.accessor(&bytes, points.len(), kind, Some(json::buffer::Target::ArrayBuffer), Some((lo.into(), hi.into())))
    }

    fn scalars(&mut self, values: &[f32], bounds: bool) -> json::Index<json::Accessor> {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let bounds = bounds.then(|| {
            let lo = values.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = values.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            (vec![lo], vec![hi])
        });
        let kind = (json::accessor::ComponentType::F32, json::accessor::Type::Scalar);
        self.accessor(&bytes, values.len(), kind, None, bounds)
    }
}

impl MorphAnimation {
    /// Frames of the animation (of its first mesh; all meshes have as many).
    pub fn n_frames(&self) -> usize {
        self.meshes.first().map_or(0, |m| m.frames.len())
    }

    fn validate(&self) -> Result<(), AnimationError> {
        let bad = |m: String| Err(AnimationError::Invalid(m));
        let n = self.n_frames();
        if self.meshes.is_empty() || n == 0 {
            return bad("no meshes or no frames".into());
        }
        if !(self.frame_time_s.is_finite() && self.frame_time_s > 0.0) {
            return bad(format!("frame time {} s is not a positive number", self.frame_time_s));
        }
        for m in &self.meshes {
            let nv = m.frames[0].len();
            if m.frames.len() != n {
                return bad(format!("mesh {} has {} frames, not {n}", m.name, m.frames.len()));
            }
            if let Some(k) = m.frames.iter().position(|f| f.len() != nv) {
                return bad(format!("frame {k} of mesh {} has another vertex count", m.name));
            }
            if m.faces.iter().flatten().any(|&i| i as usize >= nv) {
                return bad(format!("mesh {} has a face beyond its {nv} vertices", m.name));
            }
            if let Some(k) = m.frames.iter().position(|f| f.iter().flatten().any(|x| !x.is_finite())) {
                return bad(format!("frame {k} of mesh {} is not finite", m.name));
            }
        }
        Ok(())
    }

    /// The animation as the bytes of a GLB file.
    pub fn to_glb(&self) -> Result<Vec<u8>, AnimationError> {
        self.validate()?;
        let n = self.n_frames();
        let mut b = Builder {
            root: json::Root {
                asset: json::Asset { generator: Some("gensim-rs".into()), version: "2.0".into(), ..Default::default() },
                ..Default::default()
            },
            bin: Vec::new(),
        };
        let times: Vec<f32> = (0..n).map(|k| (k as f64 * self.frame_time_s) as f32).collect();
        let times = (n > 1).then(|| b.scalars(&times, true));
        let mut animation = json::Animation {
            extensions: None,
            extras: Default::default(),
            channels: Vec::new(),
            name: Some("drape".into()),
            samplers: Vec::new(),
        };
        let mut nodes = Vec::new();
        for m in &self.meshes {
            let base = &m.frames[0];
            let position = b.vec3(base);
            let indices: Vec<u8> = m.faces.iter().flatten().flat_map(|i| i.to_le_bytes()).collect();
            let kind = (json::accessor::ComponentType::U32, json::accessor::Type::Scalar);
            let indices =
                b.accessor(&indices, m.faces.len() * 3, kind, Some(json::buffer::Target::ElementArrayBuffer), None);
            let targets: Vec<json::mesh::MorphTarget> = m.frames[1..]
                .iter()
                .map(|f| {
                    let d: Vec<[f32; 3]> =
                        f.iter().zip(base).map(|(p, q)| [p[0] - q[0], p[1] - q[1], p[2] - q[2]]).collect();
                    json::mesh::MorphTarget { positions: Some(b.vec3(&d)), normals: None, tangents: None }
                })
                .collect();
            let material = b.root.push(json::Material {
                name: Some(m.name.clone()),
                double_sided: true,
                pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                    base_color_factor: json::material::PbrBaseColorFactor([m.rgb[0], m.rgb[1], m.rgb[2], 1.0]),
                    metallic_factor: json::material::StrengthFactor(0.0),
                    roughness_factor: json::material::StrengthFactor(0.9),
                    ..Default::default()
                },
                ..Default::default()
            });
            let mut attributes = BTreeMap::new();
            attributes.insert(Valid(json::mesh::Semantic::Positions), position);
            let n_targets = targets.len();
            let mesh = b.root.push(json::Mesh {
                extensions: None,
                extras: Default::default(),
                name: Some(m.name.clone()),
                primitives: vec![json::mesh::Primitive {
                    attributes,
                    extensions: None,
                    extras: Default::default(),
                    indices: Some(indices),
                    material: Some(material),
                    mode: Valid(json::mesh::Mode::Triangles),
                    targets: (n_targets > 0).then_some(targets),
                }],
                weights: (n_targets > 0).then(|| vec![0.0; n_targets]),
            });
            let node = b.root.push(json::Node { mesh: Some(mesh), name: Some(m.name.clone()), ..Default::default() });
            nodes.push(node);
            if let Some(input) = times {
                // Keyframe k: weight 1 on target k − 1 (none at the first frame).
                let mut weights = vec![0f32; n * n_targets];
                for k in 1..n {
                    weights[k * n_targets + k - 1] = 1.0;
                }
                let output = b.scalars(&weights, false);
                let sampler = json::Index::push(
                    &mut animation.samplers,
                    json::animation::Sampler {
                        extensions: None,
                        extras: Default::default(),
                        input,
                        interpolation: Valid(json::animation::Interpolation::Linear),
                        output,
                    },
                );
                animation.channels.push(json::animation::Channel {
                    sampler,
                    target: json::animation::Target {
                        extensions: None,
                        extras: Default::default(),
                        node,
                        path: Valid(json::animation::Property::MorphTargetWeights),
                    },
                    extensions: None,
                    extras: Default::default(),
                });
            }
        }
        if !animation.channels.is_empty() {
            b.root.push(animation);
        }
        let scene = b.root.push(json::Scene { extensions: None, extras: Default::default(), name: None, nodes });
        b.root.scene = Some(scene);
        b.root.push(json::Buffer {
            byte_length: USize64::from(b.bin.len()),
            name: None,
            uri: None,
            extensions: None,
            extras: Default::default(),
        });
        let text = b.root.to_vec().map_err(|e| AnimationError::Invalid(e.to_string()))?;
        Ok(glb_bytes(&text, &b.bin))
    }

    /// Writes the GLB file whole (a temporary file beside it, then a rename).
    pub fn write_glb(&self, path: &Path) -> Result<(), AnimationError> {
        let bytes = self.to_glb()?;
        let io = |source| AnimationError::Io { path: path.display().to_string(), source };
        let tmp = path.with_extension("glb.tmp");
        std::fs::write(&tmp, bytes).map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glb_chunks;

    fn triangle_animation(frames: usize) -> MorphAnimation {
        let frames =
            (0..frames).map(|k| vec![[0.0, 0.0, 0.0], [1.0, k as f32 * 0.1, 0.0], [0.0, 1.0, k as f32]]).collect();
        MorphAnimation {
            meshes: vec![AnimatedMesh { name: "garment".into(), faces: vec![[0, 1, 2]], frames, rgb: [0.8, 0.3, 0.2] }],
            frame_time_s: 1.0 / 30.0,
        }
    }

    /// Reads accessor `i` as f32 values.
    fn floats(root: &json::Root, bin: &[u8], i: json::Index<json::Accessor>) -> Vec<f32> {
        let a = root.get(i).expect("accessor");
        let v = root.get(a.buffer_view.expect("view")).expect("view");
        let at = v.byte_offset.map_or(0, |o| o.0 as usize);
        bin[at..at + v.byte_length.0 as usize]
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect()
    }

    #[test]
    fn every_frame_is_its_base_plus_its_target_and_keyed_in_time() {
        let anim = triangle_animation(4);
        let bytes = anim.to_glb().expect("glb");
        let (text, bin) = glb_chunks(&bytes).expect("a GLB");
        let root = json::Root::from_slice(text).expect("parses");
        let prim = &root.meshes[0].primitives[0];
        let base = floats(&root, bin, prim.attributes[&Valid(json::mesh::Semantic::Positions)]);
        let targets = prim.targets.as_ref().expect("targets");
        assert_eq!(targets.len(), 3);
        for (k, t) in targets.iter().enumerate() {
            let d = floats(&root, bin, t.positions.expect("positions"));
            let frame: Vec<f32> = anim.meshes[0].frames[k + 1].iter().flatten().copied().collect();
            for ((b, d), f) in base.iter().zip(&d).zip(&frame) {
                assert!((b + d - f).abs() < 1e-6);
            }
        }
        let sampler = &root.animations[0].samplers[0];
        let times = floats(&root, bin, sampler.input);
        assert_eq!(times.len(), 4);
        assert!((times[3] - 0.1).abs() < 1e-6);
        let weights = floats(&root, bin, sampler.output);
        assert_eq!(weights.len(), 4 * 3);
        assert_eq!(&weights[6..9], &[0.0, 1.0, 0.0], "frame 2 shows target 1 alone");
        // The JSON is valid by the gltf-json crate's own checks.
        let mut errors = Vec::new();
        json::validation::Validate::validate(&root, &root, json::Path::new, &mut |p, e| errors.push((p(), e)));
        assert!(errors.is_empty(), "{errors:?}");
    }

    #[test]
    fn a_single_frame_has_no_animation_and_bad_frames_are_refused() {
        let bytes = triangle_animation(1).to_glb().expect("glb");
        let root = json::Root::from_slice(glb_chunks(&bytes).expect("glb").0).expect("parses");
        assert!(root.animations.is_empty() && root.meshes[0].primitives[0].targets.is_none());
        let mut anim = triangle_animation(3);
        anim.meshes[0].frames[2][1][0] = f32::NAN;
        assert!(anim.to_glb().expect_err("refused").to_string().contains("frame 2"));
        let mut anim = triangle_animation(3);
        anim.meshes[0].frames[1].pop();
        assert!(anim.to_glb().is_err());
        let mut anim = triangle_animation(3);
        anim.frame_time_s = 0.0;
        assert!(anim.to_glb().is_err());
    }
}
