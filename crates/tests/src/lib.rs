//! Cross-crate integration tests for revbump live in `tests/`; this library holds what they
//! share: the analytic ground truth the renderer is measured against.

pub mod analytic;
