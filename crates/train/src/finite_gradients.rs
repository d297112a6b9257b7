use burn::module::{Module, ModuleVisitor, Param};
use burn::optim::GradientsParams;
use burn::tensor::Tensor;
use gensim_tensor::to_vec;

/// Whether every gradient of `module`'s float parameters in `grads` is finite: a step whose
/// loss is finite can still carry a NaN or an infinity in its gradient (a collapsed edge, an
/// overflow in the backward pass), and one such step ruins every weight it touches.
pub fn gradients_are_finite<M: Module>(module: &M, grads: &GradientsParams) -> bool {
    let mut check = FiniteCheck { grads, finite: true };
    module.visit(&mut check);
    check.finite
}

struct FiniteCheck<'a> {
    grads: &'a GradientsParams,
    finite: bool,
}

impl ModuleVisitor for FiniteCheck<'_> {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if !self.finite {
            return;
        }
        if let Some(g) = self.grads.get::<D>(param.id) {
            // 0·x is NaN exactly where x is NaN or infinite: one reduction, one number read.
            let probe = to_vec(g.mul_scalar(0.0).sum());
            self.finite = probe.iter().all(|v| v.is_finite());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::nn::{Linear, LinearConfig};

    #[test]
    fn a_nan_or_infinite_gradient_is_found() {
        let device = gensim_tensor::cpu_device().autodiff();
        let layer: Linear = LinearConfig::new(3, 2).init(&device);
        let x = Tensor::<2>::ones([4, 3], &device);
        let grads = GradientsParams::from_grads(layer.forward(x.clone()).sum().backward(), &layer);
        assert!(gradients_are_finite(&layer, &grads));
        let bad = layer.forward(x.clone()).sum() * f32::INFINITY;
        let grads = GradientsParams::from_grads(bad.backward(), &layer);
        assert!(!gradients_are_finite(&layer, &grads));
        let nan = layer.forward(x).sum() * f32::NAN;
        let grads = GradientsParams::from_grads(nan.backward(), &layer);
        assert!(!gradients_are_finite(&layer, &grads));
    }
}
