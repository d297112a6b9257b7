use gensim_mesh::Vec3;

use crate::ImportError;

/// A MakeHuman shape target: sparse per-vertex offsets of the base mesh, in the base mesh's
/// units (decimetres). File format: one `index dx dy dz` per line, `#` comments.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MakeHumanTarget {
    pub offsets: Vec<(u32, Vec3)>,
}

impl MakeHumanTarget {
    pub fn parse(text: &str, file: &str, n_vertices: usize) -> Result<Self, ImportError> {
        let mut offsets = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.len() != 4 {
                return Err(ImportError::parse(file, i + 1, "expected `index dx dy dz`"));
            }
            let v: u32 = f[0].parse().map_err(|_| ImportError::parse(file, i + 1, "bad vertex index"))?;
            if v as usize >= n_vertices {
                return Err(ImportError::parse(file, i + 1, format!("vertex {v} is out of range ({n_vertices})")));
            }
            let mut d = [0.0; 3];
            for (k, s) in f[1..].iter().enumerate() {
                d[k] = s.parse().map_err(|_| ImportError::parse(file, i + 1, "bad offset"))?;
            }
            if !d.iter().all(|x: &f64| x.is_finite()) {
                return Err(ImportError::parse(file, i + 1, "non-finite offset"));
            }
            offsets.push((v, Vec3::from(d)));
        }
        Ok(Self { offsets })
    }

    /// Adds `weight` × this target to `positions`.
    pub fn apply(&self, positions: &mut [Vec3], weight: f64) {
        for (v, d) in &self.offsets {
            positions[*v as usize] += d * weight;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_applies_with_a_weight() {
        let t = MakeHumanTarget::parse("# c\n1 0.5 -1 2\n\n0 1 0 0\n", "t", 3).expect("parse");
        let mut p = vec![Vec3::zeros(); 3];
        t.apply(&mut p, 0.5);
        assert_eq!(p[0], Vec3::new(0.5, 0.0, 0.0));
        assert_eq!(p[1], Vec3::new(0.25, -0.5, 1.0));
        assert_eq!(p[2], Vec3::zeros());
    }

    #[test]
    fn bad_lines_are_errors_with_their_line() {
        for bad in ["0 1 2", "7 0 0 0", "x 0 0 0", "0 nan 0 0", "0 a 0 0"] {
            let err = MakeHumanTarget::parse(bad, "t.target", 3).expect_err("error");
            assert!(err.to_string().starts_with("t.target:1:"), "{err}");
        }
    }
}
