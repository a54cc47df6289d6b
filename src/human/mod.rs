//! Human arm model, motion-data readers, the synthetic participant and per-action statistics (method.md section 4).
