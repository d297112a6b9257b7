use crate::{Outcome, scratch_file};

/// The Anny wheel (`assets/anny-*.whl`, read in place as a zip): the model loaded, then the
/// default body shaped from it.
pub fn anny_wheel(data: &[u8]) -> Outcome {
    let path = scratch_file("anny.whl", data);
    let model = match gensim_import::AnnyModel::load(&path) {
        Ok(m) => m,
        Err(e) => return Outcome::Refused(e.to_string()),
    };
    model.body(&gensim_import::Phenotype::default()).map(|_| ()).into()
}
