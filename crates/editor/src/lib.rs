//! The `revbump` binary's library: the command line (CONTRACT §3) and the editor window, as a
//! library so the integration tests can drive the editor with egui_kittest.

pub mod app;
pub mod bench_accuracy;
pub mod bench_cmd;
pub mod bench_instances;
pub mod bench_mesh;
pub mod chart_png;
pub mod cli;
pub mod export_cmd;
pub mod render_cmd;
