use crate::{Outcome, scratch_file};

/// A network file (`--model`, burnpack or safetensors, told apart by content).
pub fn model_file(data: &[u8]) -> Outcome {
    let path = scratch_file("model.bpk", data);
    gensim_pen::load_model(&path, &gensim_tensor::cpu_device()).map(|_| ()).into()
}
