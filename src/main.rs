//! The `mantra` command-line tool: a thin shell over the library (see `mantra::cli`).

fn main() -> std::process::ExitCode {
    mantra::cli::main()
}
