use std::collections::HashMap;

use gensim_mesh::Vec3;
use rayon::prelude::*;

/// Triangle soup with shared vertices, before it becomes a validated `TriMesh`.
#[derive(Debug, Clone, Default)]
pub struct RawMesh {
    pub positions: Vec<Vec3>,
    pub faces: Vec<[u32; 3]>,
}

/// Extracts the zero level set of `field` (negative inside) on a grid of spacing `h` over the
/// box `[lo, hi]`, by marching tetrahedra on the Kuhn (Freudenthal) split of each cube into six
/// tetrahedra. Neighbouring cubes split their shared faces the same way and every crossing
/// vertex is shared by edge, so a level set that stays inside the box comes out closed and
/// manifold (nodes exactly on the level are nudged outside). Faces are oriented with the
/// normal pointing towards increasing `field`.
pub fn marching_tetrahedra(lo: Vec3, hi: Vec3, h: f64, field: &(impl Fn(&Vec3) -> f64 + Sync)) -> RawMesh {
    let dims: [usize; 3] = std::array::from_fn(|k| (((hi[k] - lo[k]) / h).ceil() as usize + 1).max(2));
    let node = |i: usize, j: usize, k: usize| lo + Vec3::new(i as f64 * h, j as f64 * h, k as f64 * h);
    let idx = |i: usize, j: usize, k: usize| i + dims[0] * (j + dims[1] * k);
    let values: Vec<f64> = (0..dims[2])
        .into_par_iter()
        .flat_map_iter(|k| {
            (0..dims[1]).flat_map(move |j| {
                (0..dims[0]).map(move |i| {
                    let v = field(&node(i, j, k));
                    if v == 0.0 || v.is_nan() { 1e-12 } else { v }
                })
            })
        })
        .collect();
    let mut out = RawMesh::default();
    let mut edge_vertex: HashMap<(usize, usize), u32> = HashMap::new();
    const PERMS: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    for k in 0..dims[2] - 1 {
        for j in 0..dims[1] - 1 {
            for i in 0..dims[0] - 1 {
                let corner = |b: usize| (i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1));
                let ids: [usize; 8] = std::array::from_fn(|b| {
                    let (x, y, z) = corner(b);
                    idx(x, y, z)
                });
                let inside = ids.iter().filter(|&&n| values[n] < 0.0).count();
                if inside == 0 || inside == 8 {
                    continue;
                }
                for perm in PERMS {
                    let b1 = 1 << perm[0];
                    let b2 = b1 | (1 << perm[1]);
                    let tet = [0usize, b1, b2, 7];
                    let g = tet.map(|b| ids[b]);
                    let pos = tet.map(|b| {
                        let (x, y, z) = corner(b);
                        node(x, y, z)
                    });
                    polygonise(&g, &pos, &values, &mut edge_vertex, &mut out);
                }
            }
        }
    }
    out
}

fn polygonise(
    g: &[usize; 4],
    pos: &[Vec3; 4],
    values: &[f64],
    edge_vertex: &mut HashMap<(usize, usize), u32>,
    out: &mut RawMesh,
) {
    let v = g.map(|n| values[n]);
    let ins: Vec<usize> = (0..4).filter(|&a| v[a] < 0.0).collect();
    let outs: Vec<usize> = (0..4).filter(|&a| v[a] >= 0.0).collect();
    let mut vert = |a: usize, b: usize, out: &mut RawMesh| -> u32 {
        let key = (g[a].min(g[b]), g[a].max(g[b]));
        *edge_vertex.entry(key).or_insert_with(|| {
            let t = v[a] / (v[a] - v[b]);
            out.positions.push(pos[a] + (pos[b] - pos[a]) * t.clamp(0.0, 1.0));
            (out.positions.len() - 1) as u32
        })
    };
    let tris: Vec<[u32; 3]> = match ins.len() {
        1 => vec![[vert(ins[0], outs[0], out), vert(ins[0], outs[1], out), vert(ins[0], outs[2], out)]],
        3 => vec![[vert(outs[0], ins[0], out), vert(outs[0], ins[1], out), vert(outs[0], ins[2], out)]],
        2 => {
            let a = vert(ins[0], outs[0], out);
            let b = vert(ins[0], outs[1], out);
            let c = vert(ins[1], outs[1], out);
            let d = vert(ins[1], outs[0], out);
            vec![[a, b, c], [a, c, d]]
        }
        _ => vec![],
    };
    let centroid = |set: &[usize]| set.iter().map(|&a| pos[a]).sum::<Vec3>() / set.len() as f64;
    let outward = centroid(&outs) - centroid(&ins);
    for mut t in tris {
        let [a, b, c] = t.map(|i| out.positions[i as usize]);
        if (b - a).cross(&(c - a)).dot(&outward) < 0.0 {
            t.swap(1, 2);
        }
        out.faces.push(t);
    }
}

impl RawMesh {
    /// Drops faces that repeat a vertex and vertices no face uses; keeps the component with the
    /// most faces when `largest_only`.
    pub fn cleaned(mut self, largest_only: bool) -> RawMesh {
        self.faces.retain(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
        if largest_only && !self.faces.is_empty() {
            // Union-find over face corners.
            let mut parent: Vec<u32> = (0..self.positions.len() as u32).collect();
            fn find(p: &mut [u32], mut x: u32) -> u32 {
                while p[x as usize] != x {
                    p[x as usize] = p[p[x as usize] as usize];
                    x = p[x as usize];
                }
                x
            }
            for t in &self.faces {
                for k in 1..3 {
                    let (a, b) = (find(&mut parent, t[0]), find(&mut parent, t[k]));
                    if a != b {
                        parent[a as usize] = b;
                    }
                }
            }
            let mut count: HashMap<u32, usize> = HashMap::new();
            for t in &self.faces {
                *count.entry(find(&mut parent, t[0])).or_default() += 1;
            }
            let best = count.iter().max_by_key(|(r, c)| (**c, std::cmp::Reverse(**r))).map(|(r, _)| *r).unwrap_or(0);
            let faces = std::mem::take(&mut self.faces);
            self.faces = faces.into_iter().filter(|t| find(&mut parent, t[0]) == best).collect();
        }
        let mut remap = vec![u32::MAX; self.positions.len()];
        let mut positions = Vec::new();
        for t in &mut self.faces {
            for i in t.iter_mut() {
                if remap[*i as usize] == u32::MAX {
                    remap[*i as usize] = positions.len() as u32;
                    positions.push(self.positions[*i as usize]);
                }
                *i = remap[*i as usize];
            }
        }
        self.positions = positions;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gensim_mesh::{Topology, TriMesh, manifold_report};

    #[test]
    fn sphere_comes_out_closed_with_euler_two() {
        let raw =
            marching_tetrahedra(Vec3::repeat(-1.0), Vec3::repeat(1.0), 0.1, &|p: &Vec3| p.norm() - 0.63).cleaned(true);
        let m = TriMesh::new(raw.positions, raw.faces).expect("valid");
        let r = manifold_report(&m, &Topology::new(&m));
        assert!(r.is_watertight(), "{r:?}");
        assert_eq!(r.euler_characteristic, 2);
        // Outward orientation: the signed volume is positive.
        let vol: f64 = m
            .faces
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| m.positions[i as usize]);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum();
        assert!((vol - 4.0 / 3.0 * std::f64::consts::PI * 0.63f64.powi(3)).abs() < 0.05);
    }
}
