//! `revbump`: the command line (CONTRACT §3) and the editor window. Only subcommands that work
//! are offered; `export` arrives with its issue.

mod app;
mod bench_cmd;
mod cli;
mod render_cmd;

fn main() -> std::process::ExitCode {
    match cli::run(std::env::args_os()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            // One clear sentence: the context chain joined, on stderr.
            eprintln!("revbump: {error:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
