//! The `covib` command-line tool (spec/CLI.md).

fn main() {
    eprintln!("error: no subcommand is implemented yet");
    std::process::exit(2);
}
