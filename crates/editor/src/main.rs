//! `revbump`: the command line (CONTRACT §3) and the editor window.

fn main() -> std::process::ExitCode {
    match editor::cli::run(std::env::args_os()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            // One clear sentence: the context chain joined, on stderr.
            eprintln!("revbump: {error:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
