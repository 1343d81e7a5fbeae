//! The `aquatint` command. Argument parsing, printing and exit codes live in `cli`; the
//! rendering is the library's.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
