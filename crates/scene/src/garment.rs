use gensim_mesh::{BodyQuery, TriMesh, Vec3};

use crate::body_field::{BodyField, BodyPart, Chain, PartKind};
use crate::marching_tetrahedra::{RawMesh, marching_tetrahedra};
use crate::surface_relax::{clip_mesh, relax};
use crate::{BodyShape, GarmentType, Joint, SceneError, Skeleton, find_pins};

/// A garment template fitted on a rest body.
#[derive(Debug, Clone)]
pub struct GarmentTemplate {
    pub kind: GarmentType,
    /// Open surface with cylindrical UVs, outside the body it was fitted on.
    pub mesh: TriMesh,
    /// Pinned vertices (see [`find_pins`]).
    pub pins: Vec<u32>,
}

/// Gap kept between every garment vertex and the body mesh after fitting, metres.
pub const MIN_CLEARANCE_M: f64 = 0.004;

/// Resolutions the kit accepts.
pub const VERTEX_RANGE: std::ops::RangeInclusive<usize> = 300..=120_000;

/// How a garment type is cut from the body.
struct Recipe {
    /// Which body parts the garment's surface wraps.
    wrap: fn(&BodyPart) -> bool,
    /// Distance from the body, metres.
    clearance: f64,
    /// Blend multiplier: larger bridges concave regions (armpits, small of the back).
    blend: f64,
    /// A skirt tube from the hips down to `hem` with this flare (metres per metre below the hips).
    skirt_flare: Option<f64>,
    /// Lowest point of the garment, metres above the ground.
    hem: f64,
    /// Top edge for waist garments (`None` for garments that hang from the shoulders).
    waist: Option<f64>,
    /// Sleeve length along the arm from the shoulder joint (`None`: sleeveless with armholes).
    sleeve: Option<f64>,
}

fn recipe(kind: GarmentType, sk: &Skeleton, s: f64) -> Recipe {
    let hip_y = sk.joint(Joint::LHip).y;
    let knee_y = sk.joint(Joint::LKnee).y;
    let ankle_y = sk.joint(Joint::LAnkle).y;
    let waist_y = sk.joint(Joint::Spine).y - 0.01 * s;
    let torso = |p: &BodyPart| p.chain == Chain::Torso;
    let upper = |p: &BodyPart| {
        p.chain == Chain::Torso || (matches!(p.chain, Chain::LArm | Chain::RArm) && p.kind != PartKind::Hand)
    };
    let lower = |p: &BodyPart| {
        p.chain == Chain::Torso || (matches!(p.chain, Chain::LLeg | Chain::RLeg) && p.kind != PartKind::Foot)
    };
    let skirt = |hem: f64, flare: f64| Recipe {
        wrap: torso,
        clearance: 0.012,
        blend: 2.0,
        skirt_flare: Some(flare),
        hem,
        waist: Some(waist_y),
        sleeve: None,
    };
    match kind {
        GarmentType::SkirtShort => skirt(hip_y - 0.24 * s, 0.15),
        GarmentType::SkirtLong => skirt(ankle_y + 0.17 * s, 0.06),
        GarmentType::SkirtFlared => skirt(knee_y, 0.45),
        GarmentType::Top => Recipe {
            wrap: upper,
            clearance: 0.015,
            blend: 2.0,
            skirt_flare: None,
            hem: hip_y - 0.02 * s,
            waist: None,
            sleeve: Some(0.51 * s),
        },
        GarmentType::TShirt => Recipe {
            wrap: upper,
            clearance: 0.015,
            blend: 2.0,
            skirt_flare: None,
            hem: hip_y,
            waist: None,
            sleeve: Some(0.16 * s),
        },
        GarmentType::Tank => Recipe {
            wrap: torso,
            clearance: 0.013,
            blend: 2.0,
            skirt_flare: None,
            hem: hip_y + 0.01 * s,
            waist: None,
            sleeve: None,
        },
        GarmentType::Dress => Recipe {
            wrap: torso,
            clearance: 0.014,
            blend: 2.0,
            skirt_flare: Some(0.2),
            hem: knee_y + 0.04 * s,
            waist: None,
            sleeve: None,
        },
        GarmentType::Pants => Recipe {
            wrap: lower,
            clearance: 0.011,
            blend: 1.4,
            skirt_flare: None,
            hem: ankle_y + 0.06 * s,
            waist: Some(waist_y),
            sleeve: None,
        },
        GarmentType::Shorts => Recipe {
            wrap: lower,
            clearance: 0.011,
            blend: 1.4,
            skirt_flare: None,
            hem: hip_y - 0.2 * s,
            waist: Some(waist_y),
            sleeve: None,
        },
    }
}

/// A superelliptic tube (exponent 4) around the legs: the straight hang of a skirt below the
/// hips, wide enough to contain the rest body's hips and legs, flaring below `top`.
struct SkirtTube {
    centre_z: f64,
    a: f64,
    b: f64,
    top: f64,
    flare: f64,
}

impl SkirtTube {
    fn fit(field: &BodyField, hem: f64, top: f64, clearance: f64, flare: f64) -> Self {
        let keep = |p: &BodyPart| matches!(p.chain, Chain::Torso | Chain::LLeg | Chain::RLeg);
        let mut inside = Vec::new();
        let mut y = hem;
        while y <= top + 1e-9 {
            for i in -50..=50 {
                for k in -40..=40 {
                    let p = Vec3::new(i as f64 * 0.01, y, k as f64 * 0.01);
                    if field.eval_selected(&p, keep, 1.0) < 0.0 {
                        inside.push((p.x, p.z));
                    }
                }
            }
            y += 0.04;
        }
        let (zmin, zmax) =
            inside.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(_, z)| (lo.min(z), hi.max(z)));
        let centre_z = if zmin.is_finite() { (zmin + zmax) / 2.0 } else { 0.0 };
        let a0 = inside.iter().map(|&(x, _)| x.abs()).fold(0.05, f64::max);
        let b0 = inside.iter().map(|&(_, z)| (z - centre_z).abs()).fold(0.05, f64::max);
        let grow = inside.iter().map(|&(x, z)| super_norm(x / a0, (z - centre_z) / b0)).fold(1.0, f64::max);
        Self { centre_z, a: a0 * grow + clearance, b: b0 * grow + clearance, top, flare }
    }

    /// About a signed distance (negative inside). Above `top` the tube narrows quickly so the
    /// torso surface takes over at the waist.
    fn eval(&self, p: &Vec3) -> f64 {
        let drop = self.top - p.y;
        let (a, b) = if drop >= 0.0 {
            (self.a + self.flare * drop, self.b + 0.8 * self.flare * drop)
        } else {
            ((self.a + 1.5 * drop).max(0.01), (self.b + 1.5 * drop).max(0.01))
        };
        (super_norm(p.x / a, (p.z - self.centre_z) / b) - 1.0) * a.min(b)
    }
}

fn super_norm(u: f64, v: f64) -> f64 {
    (u.powi(4) + v.powi(4)).powf(0.25)
}

/// Fits a garment of `kind` with about `target_vertices` vertices on the rest body of `shape`
/// (`body` is that body's mesh, used to guarantee the garment starts outside it).
pub fn build_garment(
    kind: GarmentType,
    target_vertices: usize,
    shape: &BodyShape,
    body: &TriMesh,
) -> Result<GarmentTemplate, SceneError> {
    if !VERTEX_RANGE.contains(&target_vertices) {
        return Err(SceneError::Invalid(format!(
            "garment resolution {target_vertices} is outside {}..={} vertices",
            VERTEX_RANGE.start(),
            VERTEX_RANGE.end()
        )));
    }
    shape.validate()?;
    let field = BodyField::new(shape);
    let sk = Skeleton::rest(shape);
    let s = field.scale;
    let r = recipe(kind, &sk, s);
    let tube = r.skirt_flare.map(|flare| SkirtTube::fit(&field, r.hem, sk.joint(Joint::LHip).y, r.clearance, flare));
    let garment_field = |p: &Vec3| {
        let wrapped = field.eval_selected(p, r.wrap, r.blend) - r.clearance;
        match &tube {
            Some(t) => crate::sdf::smin(wrapped, t.eval(p), 0.05 * s),
            None => wrapped,
        }
    };
    // The cut: keep where clip ≤ 0.
    let neck = sk.joint(Joint::Neck);
    let neck_hole = 0.082 * s;
    let arm_axes =
        [(Joint::LShoulder, Joint::LWrist), (Joint::RShoulder, Joint::RWrist)].map(|(a, b)| (sk.joint(a), sk.tip(b)));
    let arms_only = |p: &BodyPart| matches!(p.chain, Chain::LArm | Chain::RArm);
    let clip = |p: &Vec3| {
        let mut g = r.hem - p.y;
        if let Some(w) = r.waist {
            g = g.max(p.y - w);
        } else {
            let dxz = ((p.x - neck.x).powi(2) + (p.z - neck.z).powi(2)).sqrt();
            g = g.max(neck_hole - dxz);
            match r.sleeve {
                Some(len) => {
                    for (sh, tip) in arm_axes {
                        let d = (tip - sh).normalize();
                        let along = (p - sh).dot(&d);
                        let off_axis = ((p - sh) - d * along).norm();
                        g = g.max((along - len).min(0.11 * s - off_axis));
                    }
                }
                None => g = g.max(0.025 * s - field.eval_selected(p, arms_only, 1.0)),
            }
        }
        g
    };
    // Region of interest: the garment's height band over the body's width.
    let (mut lo, mut hi) = field.bounds(0.1);
    lo.y = r.hem - 0.03;
    if let Some(w) = r.waist {
        hi.y = w + 0.03;
    } else {
        hi.y = neck.y + 0.08;
    }
    let extract = |h: f64| -> RawMesh {
        let raw = marching_tetrahedra(lo, hi, h, &garment_field);
        clip_mesh(&raw, &clip).cleaned(true)
    };
    // Calibrate the grid to the resolution: vertex count goes as 1/h².
    let h0 = 0.03 * s;
    let n0 = extract(h0).positions.len().max(1);
    let h = (h0 * (n0 as f64 / target_vertices as f64).sqrt()).clamp(0.0015, 0.06);
    let mut raw = extract(h);
    relax(&mut raw, &garment_field, Some(&clip), 10, 1e-4);
    let mut mesh = TriMesh::new(raw.positions, raw.faces)?;
    push_outside(&mut mesh, body)?;
    add_cylindrical_uvs(&mut mesh);
    let pins = find_pins(kind, &mesh);
    Ok(GarmentTemplate { kind, mesh, pins })
}

/// Moves garment vertices that are inside the body or closer than [`MIN_CLEARANCE_M`] out along
/// the body normal.
pub fn push_outside(mesh: &mut TriMesh, body: &TriMesh) -> Result<(), SceneError> {
    push_outside_of(mesh, &BodyQuery::new(body)?)
}

/// [`push_outside`] with the body's query structure already built.
pub fn push_outside_of(mesh: &mut TriMesh, q: &BodyQuery) -> Result<(), SceneError> {
    for _ in 0..3 {
        let cps = q.closest_many(&mesh.positions)?;
        let mut moved = false;
        for (p, c) in mesh.positions.iter_mut().zip(cps) {
            if c.signed_distance < MIN_CLEARANCE_M {
                *p = c.point + c.normal * (MIN_CLEARANCE_M * 1.5);
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    Ok(())
}

/// Cylindrical UVs about the vertical body axis: u = angle / 2π, v = height (normalised).
fn add_cylindrical_uvs(mesh: &mut TriMesh) {
    let (lo, hi) = mesh.bounding_box();
    let span = (hi.y - lo.y).max(1e-9);
    mesh.uvs = mesh
        .positions
        .iter()
        .map(|p| [p.x.atan2(p.z) / (2.0 * std::f64::consts::PI) + 0.5, (p.y - lo.y) / span])
        .collect();
    mesh.uv_faces = mesh.faces.clone();
}
