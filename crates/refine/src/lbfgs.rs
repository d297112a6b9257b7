use std::collections::VecDeque;

/// The limited-memory BFGS approximation of an inverse Hessian (Nocedal & Wright, *Numerical
/// Optimization*, Alg. 7.4, the two-loop recursion) over flat `f64` vectors, on top of a
/// caller's initial inverse H0 (a preconditioner: a solve with a fixed approximate Hessian).
/// Only the direction and the memory live here; the caller owns the line search.
#[derive(Debug, Clone)]
pub struct Lbfgs {
    memory: usize,
    /// (s, y, 1 / (y·s)) of the latest steps, oldest first.
    pairs: VecDeque<(Vec<f64>, Vec<f64>, f64)>,
}

impl Lbfgs {
    /// Keeps the last `memory` steps (at least one).
    pub fn new(memory: usize) -> Self {
        Self { memory: memory.max(1), pairs: VecDeque::new() }
    }

    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// Forgets every step.
    pub fn clear(&mut self) {
        self.pairs.clear();
    }

    /// Remembers the step `s = x_new − x` with the gradient change `y = g_new − g`; a pair
    /// without positive curvature (y·s ≤ 1e-12 |y| |s|) is skipped, which keeps the
    /// approximation positive definite. Returns whether it was kept.
    pub fn remember(&mut self, s: Vec<f64>, y: Vec<f64>) -> bool {
        let ys = dot(&y, &s);
        let scale = (dot(&y, &y) * dot(&s, &s)).sqrt();
        if !(ys > 1e-12 * scale && ys.is_finite()) {
            return false;
        }
        if self.pairs.len() == self.memory {
            self.pairs.pop_front();
        }
        self.pairs.push_back((s, y, 1.0 / ys));
        true
    }

    /// The quasi-Newton direction −H g, with `h0(q)` the initial inverse applied to q. Each
    /// pass that updates the vector also takes the next pair's dot product with it (the same
    /// sums in the same order as apart, in half the passes).
    pub fn direction(&self, g: &[f64], h0: impl FnOnce(&[f64]) -> Vec<f64>) -> Vec<f64> {
        let n = self.pairs.len();
        let mut q = g.to_vec();
        let mut alpha = vec![0.0; n];
        // Newest to oldest: a_k = ρ_k s_k·q, then q −= a_k y_k.
        let mut sq = self.pairs.back().map_or(0.0, |(s, _, _)| dot(s, &q));
        for k in (0..n).rev() {
            let (_, y, rho) = &self.pairs[k];
            alpha[k] = rho * sq;
            sq = axpy_dot(-alpha[k], y, &mut q, k.checked_sub(1).map(|j| self.pairs[j].0.as_slice()));
        }
        let mut r = h0(&q);
        // Oldest to newest: b = ρ_k y_k·r, then r += (a_k − b) s_k.
        let mut yr = self.pairs.front().map_or(0.0, |(_, y, _)| dot(y, &r));
        for k in 0..n {
            let (s, _, rho) = &self.pairs[k];
            let b = rho * yr;
            yr = axpy_dot(alpha[k] - b, s, &mut r, self.pairs.get(k + 1).map(|p| p.1.as_slice()));
        }
        r.iter_mut().for_each(|v| *v = -*v);
        r
    }
}

/// y += a x, and then z · y (0 without z), summed in index order as [`dot`] sums.
fn axpy_dot(a: f64, x: &[f64], y: &mut [f64], z: Option<&[f64]>) -> f64 {
    match z {
        None => {
            axpy(a, x, y);
            0.0
        }
        Some(z) => {
            let mut sum = -0.0;
            for ((y, x), z) in y.iter_mut().zip(x).zip(z) {
                *y += a * x;
                sum += z * *y;
            }
            sum
        }
    }
}

/// a · b.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// y += a x.
fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    y.iter_mut().zip(x).for_each(|(y, x)| *y += a * x);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Minimises f from x0 with backtracking (Armijo), H0 = `h0`; returns (x, steps used).
    fn minimise(
        f: impl Fn(&[f64]) -> (f64, Vec<f64>),
        h0: impl Fn(&[f64]) -> Vec<f64>,
        x0: Vec<f64>,
        iters: usize,
    ) -> (Vec<f64>, usize) {
        let mut opt = Lbfgs::new(8);
        let mut x = x0;
        let (mut fx, mut g) = f(&x);
        for it in 0..iters {
            if dot(&g, &g).sqrt() < 1e-10 {
                return (x, it);
            }
            let d = opt.direction(&g, &h0);
            let slope = dot(&g, &d);
            assert!(slope < 0.0, "not a descent direction");
            let mut t = 1.0;
            let (xn, fnew, gn) = loop {
                let xn: Vec<f64> = x.iter().zip(&d).map(|(x, d)| x + t * d).collect();
                let (fnew, gn) = f(&xn);
                if fnew <= fx + 1e-4 * t * slope || t < 1e-20 {
                    break (xn, fnew, gn);
                }
                t *= 0.5;
            };
            let s = xn.iter().zip(&x).map(|(a, b)| a - b).collect();
            let y = gn.iter().zip(&g).map(|(a, b)| a - b).collect();
            opt.remember(s, y);
            (x, fx, g) = (xn, fnew, gn);
        }
        (x, iters)
    }

    fn quadratic(scales: &[f64]) -> impl Fn(&[f64]) -> (f64, Vec<f64>) + '_ {
        move |x: &[f64]| {
            let v = x.iter().zip(scales).map(|(x, s)| 0.5 * s * (x - 1.0).powi(2)).sum();
            (v, x.iter().zip(scales).map(|(x, s)| s * (x - 1.0)).collect())
        }
    }

    #[test]
    fn solves_an_ill_conditioned_quadratic_and_an_exact_preconditioner_in_one_step() {
        // Curvatures 1 to 1e4; H0 right to within a factor of 2 per coordinate (what an
        // approximate Hessian gives).
        let scales: Vec<f64> = (0..20).map(|i| 10f64.powf(4.0 * i as f64 / 19.0)).collect();
        let rough = |q: &[f64]| {
            q.iter().zip(&scales).enumerate().map(|(i, (v, s))| v / s * 2f64.powf((i as f64 * 2.3).sin())).collect()
        };
        let (x, used) = minimise(quadratic(&scales), rough, vec![0.0; 20], 500);
        assert!(x.iter().all(|v| (v - 1.0).abs() < 1e-6), "{x:?}");
        assert!(used < 40, "took {used} steps");
        let exact = |q: &[f64]| q.iter().zip(&scales).map(|(v, s)| v / s).collect::<Vec<f64>>();
        let (x, used) = minimise(quadratic(&scales), exact, vec![0.0; 20], 5);
        assert!(used <= 2 && x.iter().all(|v| (v - 1.0).abs() < 1e-9), "{used} steps, {x:?}");
    }

    #[test]
    fn follows_the_rosenbrock_valley() {
        let f = |x: &[f64]| {
            let (a, b) = (x[0], x[1]);
            let v = (1.0 - a).powi(2) + 100.0 * (b - a * a).powi(2);
            (v, vec![-2.0 * (1.0 - a) - 400.0 * a * (b - a * a), 200.0 * (b - a * a)])
        };
        let (x, _) = minimise(f, |q: &[f64]| q.iter().map(|v| v * 1e-3).collect(), vec![-1.2, 1.0], 2000);
        assert!((x[0] - 1.0).abs() < 1e-5 && (x[1] - 1.0).abs() < 1e-5, "{x:?}");
    }

    #[test]
    fn skips_pairs_without_curvature_and_forgets_the_oldest() {
        let mut opt = Lbfgs::new(3);
        assert!(!opt.remember(vec![1.0, 0.0], vec![-1.0, 0.0]));
        assert!(!opt.remember(vec![0.0, 0.0], vec![0.0, 0.0]));
        assert!(opt.is_empty());
        assert_eq!(opt.direction(&[2.0, -3.0], |q| q.to_vec()), vec![-2.0, 3.0]);
        for k in 1..=5 {
            assert!(opt.remember(vec![k as f64, 0.0], vec![2.0 * k as f64, 0.0]));
        }
        assert_eq!(opt.pairs.len(), 3);
        // The remembered curvature along x is 2: the direction there is the Newton step.
        let d = opt.direction(&[4.0, 0.0], |q| q.to_vec());
        assert!((d[0] + 2.0).abs() < 1e-12 && d[1] == 0.0, "{d:?}");
    }
}
