//! A module's float parameters as one flat vector (and gradients likewise), in the order
//! Burn's visitor walks them, and back — what TRPO's conjugate gradient works on.

use burn::module::{Module, ModuleMapper, ModuleVisitor, Param};
use burn::tensor::Gradients;
use burn::tensor::{Tensor, TensorData};

struct Collect<'a> {
    out: Vec<f32>,
    grads: Option<&'a Gradients>,
}

impl ModuleVisitor for Collect<'_> {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let t = param.val();
        let n = t.shape().num_elements();
        let v = match self.grads {
            None => Some(t.inner()),
            Some(g) => t.grad(g),
        };
        match v.map(|v| v.try_into_vec_as::<f32>()) {
            Some(Ok(v)) => self.out.extend(v),
            // No gradient reached this parameter (or it could not be read): zero.
            _ => self.out.extend(std::iter::repeat_n(0.0, n)),
        }
    }
}

/// The parameters, flattened.
pub fn params<M: Module>(m: &M) -> Vec<f32> {
    let mut c = Collect {
        out: Vec::new(),
        grads: None,
    };
    m.visit(&mut c);
    c.out
}

/// The gradients of the parameters in `grads`, flattened like [`params`] (zeros where a
/// parameter received none).
pub fn grads<M: Module>(m: &M, grads: &Gradients) -> Vec<f32> {
    let mut c = Collect {
        out: Vec::new(),
        grads: Some(grads),
    };
    m.visit(&mut c);
    c.out
}

struct Assign<'a> {
    values: &'a [f32],
    at: usize,
}

impl ModuleMapper for Assign<'_> {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let values = self.values;
        let at = self.at;
        let n = param.shape().num_elements();
        self.at += n;
        param.map(|t| {
            let device = t.device();
            let shape = t.shape();
            let fresh = Tensor::<D>::from_data(
                TensorData::new(values[at..at + n].to_vec(), shape),
                &device,
            );
            if device.is_autodiff() {
                fresh.require_grad()
            } else {
                fresh
            }
        })
    }
}

/// The module with its parameters replaced by `values` (as laid out by [`params`]).
pub fn set_params<M: Module>(m: M, values: &[f32]) -> M {
    m.map(&mut Assign { values, at: 0 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_nets::MlpConfig;

    #[test]
    fn params_round_trip_through_a_flat_vector() {
        let device = burn::tensor::Device::flex().autodiff();
        let m = MlpConfig::new(3, vec![4], 2).init(&device);
        let p = params(&m);
        assert_eq!(p.len(), 3 * 4 + 4 + 4 * 2 + 2);
        let shifted: Vec<f32> = p.iter().map(|v| v + 1.0).collect();
        let m2 = set_params(m, &shifted);
        assert_eq!(params(&m2), shifted);
        // The new parameters are trainable leaves.
        let x = Tensor::<2>::ones([1, 3], &device);
        let g = m2.forward(x).sum().backward();
        assert!(grads(&m2, &g).iter().any(|v| *v != 0.0));
    }
}
