use crate::Topology;

/// Labels vertices by connected component (through edges); returns (label per vertex, count).
/// Isolated vertices form their own components.
pub fn connected_components(n_vertices: usize, topo: &Topology) -> (Vec<u32>, usize) {
    let mut label = vec![u32::MAX; n_vertices];
    let mut count = 0u32;
    let mut stack = Vec::new();
    for s in 0..n_vertices {
        if label[s] != u32::MAX {
            continue;
        }
        label[s] = count;
        stack.push(s as u32);
        while let Some(v) = stack.pop() {
            for &w in topo.neighbours_of(v as usize) {
                if label[w as usize] == u32::MAX {
                    label[w as usize] = count;
                    stack.push(w);
                }
            }
        }
        count += 1;
    }
    (label, count as usize)
}
