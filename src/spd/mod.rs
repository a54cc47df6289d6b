//! The SPD manifold with the affine-invariant metric (method.md section 2).
