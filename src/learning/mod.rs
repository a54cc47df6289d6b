//! GMM / GMR on R x S++ (method.md section 5).
