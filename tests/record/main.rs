//! The tests of Rerun recording, a test binary of their own so that CI's step for the
//! `record` feature builds only these beside the library: the recording commands as a user
//! meets them (with and without the feature) and, with the feature, a recording read back
//! with Rerun's decoder.

mod cli;
mod readback;
