//! Cross-crate integration tests for revbump live in `tests/`; this library is empty.
