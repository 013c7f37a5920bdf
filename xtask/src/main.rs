//! `cargo xtask`: project automation.

fn main() {
    eprintln!("usage: cargo xtask reproduce [--out DIR] [--quick] [--check]");
    std::process::exit(2);
}
