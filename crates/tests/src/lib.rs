//! Cross-crate integration tests for revbump live in `tests/`. The analytic ground truth they
//! measure the renderer against is `renderer::analytic` (also used by `revbump bench accuracy`).

pub mod browser;

pub use renderer::analytic;
