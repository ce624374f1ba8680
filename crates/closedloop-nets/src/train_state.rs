//! A trainer's exact state as plain data, for runs that resume where a kill left them:
//! the parameters' ids (the keys of the optimiser's record, saved with the values and
//! given back to the rebuilt nets) and the optimiser's record as bytes.
//!
//! Not here: the parameter values themselves ([`crate::named_tensors`] /
//! [`crate::load_named`]), generators and counters (each trainer's own), files
//! (closedloop-data).

use crate::NetsError;
use burn::module::{Module, ModuleMapper, ModuleVisitor, Param, ParamId};
use burn::optim::ModuleOptimizer;
use burn::tensor::{Bytes, Tensor};

struct Ids(Vec<u64>);

impl ModuleVisitor for Ids {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        self.0.push(param.id.val());
    }
}

/// The module's parameter ids in visiting order.
pub fn param_ids<M: Module>(module: &M) -> Vec<u64> {
    let mut ids = Ids(Vec::new());
    module.visit(&mut ids);
    ids.0
}

struct SetIds<'a> {
    ids: &'a [u64],
    next: usize,
}

impl ModuleMapper for SetIds<'_> {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let (id, value, mapper) = param.consume();
        let id = self.ids.get(self.next).map_or(id, |v| ParamId::from(*v));
        self.next += 1;
        Param::from_mapped_value(id, value, mapper)
    }
}

/// `module` with its parameters' ids replaced by `ids` (visiting order); the count must
/// match.
pub fn with_param_ids<M: Module>(module: M, ids: &[u64]) -> Result<M, NetsError> {
    let have = param_ids(&module).len();
    if have != ids.len() {
        return Err(NetsError::Checkpoint(format!(
            "the saved state has {} parameters, the nets {have}",
            ids.len()
        )));
    }
    Ok(module.map(&mut SetIds { ids, next: 0 }))
}

/// The optimiser's record as bytes.
pub fn optimizer_bytes(optim: &ModuleOptimizer) -> Result<Vec<u8>, NetsError> {
    optim
        .into_bytes()
        .map(|b| b.to_vec())
        .map_err(|e| NetsError::Checkpoint(format!("optimiser state: {e}")))
}

/// `optim` with the record `bytes` loaded.
pub fn optimizer_from(optim: ModuleOptimizer, bytes: &[u8]) -> Result<ModuleOptimizer, NetsError> {
    optim
        .from_bytes(Bytes::from_bytes_vec(bytes.to_vec()))
        .map_err(|e| NetsError::Checkpoint(format!("optimiser state: {e}")))
}
