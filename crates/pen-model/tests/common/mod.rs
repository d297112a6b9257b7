//! Small scenes for the network's tests: a UV-sphere "body" and a jittered open cylinder
//! "garment" around it (jitter breaks the exact distance ties of a symmetric mesh, so sampling
//! does not depend on vertex order).
#![allow(dead_code)]

use gensim_mesh::{BodyQuery, TriMesh, Vec3};
use gensim_pen::{PenConfig, PenSample, SampleFeatures};
use gensim_scene::{Fabric, FabricLibrary};

pub fn sphere(radius: f64, rings: usize, segments: usize) -> TriMesh {
    let mut pos = vec![Vec3::new(0.0, radius, 0.0)];
    for r in 1..rings {
        let th = std::f64::consts::PI * r as f64 / rings as f64;
        for s in 0..segments {
            let ph = std::f64::consts::TAU * s as f64 / segments as f64;
            pos.push(Vec3::new(radius * th.sin() * ph.cos(), radius * th.cos(), radius * th.sin() * ph.sin()));
        }
    }
    pos.push(Vec3::new(0.0, -radius, 0.0));
    let last = (pos.len() - 1) as u32;
    let ring = |r: usize, s: usize| (1 + (r - 1) * segments + s % segments) as u32;
    let mut faces = Vec::new();
    for s in 0..segments {
        faces.push([0, ring(1, s + 1), ring(1, s)]);
        faces.push([last, ring(rings - 1, s), ring(rings - 1, s + 1)]);
    }
    for r in 1..rings - 1 {
        for s in 0..segments {
            let (a, b, c, d) = (ring(r, s), ring(r, s + 1), ring(r + 1, s), ring(r + 1, s + 1));
            faces.push([a, b, d]);
            faces.push([a, d, c]);
        }
    }
    TriMesh::new(pos, faces).expect("sphere")
}

/// An open cylinder of radius `r` from y0 to y1 with small deterministic jitter.
pub fn cylinder(r: f64, y0: f64, y1: f64, rows: usize, cols: usize) -> TriMesh {
    let mut pos = Vec::new();
    for i in 0..=rows {
        for j in 0..cols {
            let t = std::f64::consts::TAU * j as f64 / cols as f64;
            let y = y0 + (y1 - y0) * i as f64 / rows as f64;
            let k = (i * cols + j) as f64;
            let jitter = 1e-3 * ((k * 12.9898).sin() * 43758.5453).fract();
            pos.push(Vec3::new((r + jitter) * t.cos(), y + 0.5 * jitter, (r - jitter) * t.sin()));
        }
    }
    let idx = |i: usize, j: usize| (i * cols + j % cols) as u32;
    let mut faces = Vec::new();
    for i in 0..rows {
        for j in 0..cols {
            faces.push([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)]);
            faces.push([idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]);
        }
    }
    TriMesh::new(pos, faces).expect("cylinder")
}

pub struct Scene {
    pub body: TriMesh,
    pub query: BodyQuery,
    pub garment: TriMesh,
    pub aligned: Vec<Vec3>,
    pub pins: Vec<u32>,
    pub fabric: Fabric,
}

impl Scene {
    pub fn new(rows: usize, cols: usize) -> Self {
        let body = sphere(0.15, 24, 32);
        let query = BodyQuery::new(&body).expect("query");
        let garment = cylinder(0.16, -0.1, 0.1, rows, cols);
        // The "aligned" garment: the template pushed a little, as ARAP would leave it.
        let aligned = garment.positions.iter().map(|p| p + Vec3::new(0.002 * p.y.sin(), -0.003, 0.001)).collect();
        let pins = ((rows * cols) as u32..((rows + 1) * cols) as u32).collect();
        let fabric = FabricLibrary::embedded().get("cotton").expect("cotton");
        Self { body, query, garment, aligned, pins, fabric }
    }

    pub fn sample(&self) -> PenSample<'_> {
        PenSample {
            rest: &self.garment,
            aligned: &self.aligned,
            pins: &self.pins,
            fabric: &self.fabric,
            fabric_name: Some("cotton"),
            body: &self.body,
            body_query: &self.query,
        }
    }

    pub fn features(&self, config: &PenConfig) -> SampleFeatures {
        SampleFeatures::new(&self.sample(), config).expect("features")
    }
}

/// A small config so the tests run fast.
pub fn small_config() -> PenConfig {
    PenConfig {
        latent: 16,
        message_steps: 2,
        point_features: 8,
        garment_centres: 24,
        body_centres: 24,
        group_size: 8,
        ..PenConfig::default()
    }
}
