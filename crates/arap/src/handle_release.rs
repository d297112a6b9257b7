use gensim_mesh::Vec3;

use crate::PreparedArap;

/// The handles of `prep` that hold at `positions` (an alignment made with `prep`): a handle with
/// an edge stretched or compressed by more than `max_strain` (relative length change) is let go,
/// since cloth slides where the body pulls it apart rather than stretch with the skin. Pins
/// always hold. Returns the handles kept, sorted.
pub fn holding_handles(prep: &PreparedArap, positions: &[Vec3], pins: &[u32], max_strain: f64) -> Vec<u32> {
    let rest = &prep.garment_rest;
    let mut worst = vec![0.0f64; rest.len()];
    for f in &prep.data.faces {
        for k in 0..3 {
            let (a, b) = (f[k] as usize, f[(k + 1) % 3] as usize);
            let l0 = (rest[a] - rest[b]).norm();
            if l0 > 0.0 {
                let strain = ((positions[a] - positions[b]).norm() - l0).abs() / l0;
                worst[a] = worst[a].max(strain);
                worst[b] = worst[b].max(strain);
            }
        }
    }
    let mut kept: Vec<u32> = prep.data.handles.iter().copied().filter(|&h| worst[h as usize] <= max_strain).collect();
    kept.extend_from_slice(pins);
    kept.sort_unstable();
    kept.dedup();
    kept
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ArapConfig, align_releasing, prepare_arap_with_handles};
    use gensim_mesh::TriMesh;

    /// A strip of 4 vertices 1 mm over a 2-triangle body plane: handles 0..4, pin 0.
    fn strip() -> (TriMesh, TriMesh) {
        crate::test_strip::strip(0.001)
    }

    #[test]
    fn stretched_handles_let_go_and_pins_hold() {
        let (g, body) = strip();
        let prep =
            prepare_arap_with_handles(&g, &body, None, &[1, 2, 3], &[0], &ArapConfig::default()).expect("prepares");
        assert_eq!(holding_handles(&prep, &g.positions, &[0], 0.1), vec![0, 1, 2, 3], "at rest every handle holds");
        // Vertex 3 pulled 5 cm away: the edges 3-1 and 3-2 stretch by 12 and 50 %, so 1, 2 and 3 go.
        let mut x = g.positions.clone();
        x[3].x += 0.05;
        assert_eq!(holding_handles(&prep, &x, &[0], 0.1), vec![0]);
        // Vertex 0 pulled instead: it is a pin and holds; its neighbours 1 and 2 go, 3 holds.
        let mut x = g.positions.clone();
        x[0].x -= 0.05;
        assert_eq!(holding_handles(&prep, &x, &[0], 0.1), vec![0, 3]);
    }

    #[test]
    fn a_body_stretching_under_the_cloth_lets_its_handles_go() {
        let (g, body) = strip();
        let mut target = body.clone();
        for p in &mut target.positions {
            p.x *= 1.5; // the skin stretches by half along x
        }
        // The body is a plane, not a closed surface: no body contact.
        let on = ArapConfig { contact_weight: 0.0, ..ArapConfig::default() };
        let off = ArapConfig { release_rounds: 0, ..on.clone() };
        let (kept, plain) = align_releasing(&g, &body, &[0], &target, &off, None).expect("runs");
        assert_eq!(kept.data.handles, vec![0, 1, 2, 3], "without release every handle follows the skin");
        let (released, slid) = align_releasing(&g, &body, &[0], &target, &on, None).expect("runs");
        assert_eq!(released.data.handles, vec![0], "only the pin holds");
        // Followed, the strip stretches with the skin; let go, ARAP keeps its edge lengths.
        let len = |x: &[Vec3]| (x[1] - x[0]).norm();
        assert!(len(&plain.positions) > 0.14, "{}", len(&plain.positions));
        assert!((len(&slid.positions) - 0.1).abs() < 1e-3, "{}", len(&slid.positions));
    }

    /// A later release round starts from the previous probe, rotations included: settling a
    /// probe of a rigidly turned body with the same handles leaves it where it was.
    #[test]
    fn a_later_round_starts_where_the_probe_ended() {
        use crate::motion_aware_arap::{run_arap_inner, settle_on_target};
        let (g, body) = strip();
        let turn = nalgebra::Rotation3::from_axis_angle(&Vec3::x_axis(), 1.2);
        let mut target = body.clone();
        for p in &mut target.positions {
            *p = turn * *p + Vec3::new(0.1, 0.0, 0.0);
        }
        let cfg = ArapConfig { contact_weight: 0.0, ..ArapConfig::default() };
        let prep = prepare_arap_with_handles(&g, &body, None, &[1, 2], &[0], &cfg).expect("prepares");
        let (probe, rotations) = run_arap_inner(&prep, &target, &cfg, cfg.energy_report(), &|| None).expect("probes");
        let expected: Vec<Vec3> = g.positions.iter().map(|p| turn * p + Vec3::new(0.1, 0.0, 0.0)).collect();
        let (settled, _) = settle_on_target(&prep, &target, probe.positions.clone(), rotations, &cfg).expect("settles");
        for (k, (s, e)) in settled.iter().zip(&expected).enumerate() {
            assert!((s - e).norm() < 1e-9, "vertex {k}: {s:?} against {e:?}");
        }
    }
}
