use crate::{Outcome, scratch_file};

/// A training config (`train --config`).
pub fn train_config(data: &[u8]) -> Outcome {
    let path = scratch_file("train.toml", data);
    gensim_train::TrainConfig::load(&path).map(|_| ()).into()
}

/// An eval config (`gensim eval --config`).
pub fn eval_config(data: &[u8]) -> Outcome {
    let path = scratch_file("eval.toml", data);
    gensim_eval::EvalConfig::load(&path).map(|_| ()).into()
}

/// An ARAP config (`--arap-config`).
pub fn arap_config(data: &[u8]) -> Outcome {
    let path = scratch_file("arap.toml", data);
    gensim_arap::ArapConfig::load(&path).map(|_| ()).into()
}

/// A fabric library (`--fabrics`).
pub fn fabrics(data: &[u8]) -> Outcome {
    let path = scratch_file("fabrics.toml", data);
    gensim_scene::FabricLibrary::load(&path).map(|_| ()).into()
}
