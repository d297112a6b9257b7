use gensim_mesh::Vec3;

/// A hinge's geometry at some positions, for differentiating its dihedral angle: edge (a, b)
/// with opposite vertices c (face a,b,c) and d (face b,a,d), the face normals
/// n0 = u0 × v0 (u0 = b − a, v0 = c − a) and n1 = u1 × v1 (u1 = a − b, v1 = d − b), the unit
/// edge ê, C = n0·n1 and S = (n0 × n1)·ê (cos θ = C/l and sin θ = S/l for l = |n0||n1|).
pub(crate) struct HingeFrame {
    u0: Vec3,
    v0: Vec3,
    u1: Vec3,
    v1: Vec3,
    n0: Vec3,
    n1: Vec3,
    e: Vec3,
    pub(crate) c: f64,
    pub(crate) s: f64,
    /// |n0||n1|, before any floor.
    pub(crate) l: f64,
}

impl HingeFrame {
    pub(crate) fn new(x: &[Vec3], [a, b]: [usize; 2], [c, d]: [usize; 2]) -> Self {
        let (u0, v0) = (x[b] - x[a], x[c] - x[a]);
        let (u1, v1) = (x[a] - x[b], x[d] - x[b]);
        let (n0, n1) = (u0.cross(&v0), u1.cross(&v1));
        let e = u0 / u0.norm().max(1e-12);
        let (cc, ss) = (n0.dot(&n1), n0.cross(&n1).dot(&e));
        Self { u0, v0, u1, v1, n0, n1, e, c: cc, s: ss, l: n0.norm() * n1.norm() }
    }

    /// The gradient of dc·C + ds·S with respect to u0, v0, u1 and v1 (ê's own change does not
    /// move S: n0 × n1 is along the edge). Vertex a gets −(u0 + v0) + u1, b gets u0 − (u1 + v1),
    /// c gets v0, d gets v1.
    pub(crate) fn chain(&self, dc: f64, ds: f64) -> [Vec3; 4] {
        // ∂C/∂n0 = n1, ∂S/∂n0 = n1×ê; ∂C/∂n1 = n0, ∂S/∂n1 = ê×n0.
        let g0 = self.n1 * dc + self.n1.cross(&self.e) * ds;
        let g1 = self.n0 * dc + self.e.cross(&self.n0) * ds;
        // n = u×v: ∂(g·n)/∂u = v×g, ∂(g·n)/∂v = g×u.
        [self.v0.cross(&g0), g0.cross(&self.u0), self.v1.cross(&g1), g1.cross(&self.u1)]
    }
}
