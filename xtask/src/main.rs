//! `cargo xtask`: project automation. See `cargo xtask` (no arguments) for help.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

const HELP: &str = "\
usage: cargo xtask reproduce [--out DIR] [--quick] [--check] [--update-docs] [--root DIR]

Reproduces every table and figure of Zhang et al. (2015) that the project covers
(docs/CLAIMS.md lists them) and writes REPRODUCTION.md beside them.

options:
  --out DIR       output directory (default: target/reproduce)
  --quick         fewer samples and shorter simulations; the report says so
  --check         regenerate the full run into a temporary directory and fail,
                  naming the files, if docs/REPRODUCTION.md or docs/figures/ differ
  --update-docs   after a full run, copy its output into docs/ (REPRODUCTION.md
                  and docs/figures/)
  --root DIR      the tree whose docs/ --check compares (default: this repository);
                  with --root, --check also takes --quick, to check a tree that a
                  quick run wrote (the tests do)

exit status: 0 on success, 1 when --check finds stale files or a run fails, 2 for
a usage error
";

#[derive(Debug)]
struct Args {
    out: PathBuf,
    quick: bool,
    check: bool,
    update_docs: bool,
    /// `--root DIR`, if given.
    root: Option<PathBuf>,
}

fn parse(args: &[String]) -> Result<Args, String> {
    let mut it = args.iter();
    match it.next().map(String::as_str) {
        Some("reproduce") => {}
        Some(other) => {
            return Err(format!(
                "unknown command `{other}`: the only command is `reproduce`"
            ));
        }
        None => return Err(String::new()),
    }
    let mut a = Args {
        out: xtask::project_root().join("target").join("reproduce"),
        quick: false,
        check: false,
        update_docs: false,
        root: None,
    };
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--out" => match it.next() {
                Some(d) if !d.starts_with("--") => a.out = PathBuf::from(d),
                _ => return Err("--out needs a directory: --out DIR".into()),
            },
            "--root" => match it.next() {
                Some(d) if !d.starts_with("--") => a.root = Some(PathBuf::from(d)),
                _ => return Err("--root needs a directory: --root DIR".into()),
            },
            "--quick" => a.quick = true,
            "--check" => a.check = true,
            "--update-docs" => a.update_docs = true,
            "-h" | "--help" => return Err(String::new()),
            other => {
                return Err(format!(
                    "unknown option `{other}`: allowed are --out DIR, --quick, --check, \
                     --update-docs, --root DIR"
                ));
            }
        }
    }
    if a.check && a.update_docs {
        return Err("--check compares, --update-docs writes: use one of them".into());
    }
    if a.check && a.quick && a.root.is_none() {
        return Err(
            "the committed docs are a full run: --check takes --quick only with \
             --root DIR (a tree a quick run wrote)"
                .into(),
        );
    }
    if a.quick && a.update_docs {
        return Err("--update-docs needs the full run: drop --quick".into());
    }
    Ok(a)
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let args = match parse(&argv) {
        Ok(a) => a,
        Err(msg) if msg.is_empty() => {
            print!("{HELP}");
            return if argv.is_empty() || argv.iter().any(|a| a == "-h" || a == "--help") {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(2)
            };
        }
        Err(msg) => {
            eprintln!("error: {msg}\n\n{HELP}");
            return ExitCode::from(2);
        }
    };
    let t0 = Instant::now();
    let root = args.root.clone().unwrap_or_else(xtask::project_root);
    let result = if args.check {
        xtask::check_run(&root, args.quick).map(|stale| {
            if stale.is_empty() {
                eprintln!("docs/REPRODUCTION.md and docs/figures/ are up to date");
                true
            } else {
                eprintln!(
                    "error: stale generated files (run `cargo xtask reproduce --update-docs`):"
                );
                for s in &stale {
                    eprintln!("  {s}");
                }
                false
            }
        })
    } else {
        xtask::reproduce(&xtask::Options {
            out: args.out.clone(),
            quick: args.quick,
        })
        .and_then(|report| {
            let mut n: Vec<(&str, usize)> = Vec::new();
            for r in &report.rows {
                let k = r.verdict.short();
                match n.iter_mut().find(|c| c.0 == k) {
                    Some(c) => c.1 += 1,
                    None => n.push((k, 1)),
                }
            }
            eprintln!(
                "wrote {} files into {}; verdicts: {}",
                report.files.len(),
                report.out.display(),
                n.iter()
                    .map(|(k, c)| format!("{c} {k}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            if args.update_docs {
                xtask::update_docs(&report, &root)?;
                eprintln!("copied into docs/REPRODUCTION.md and docs/figures/");
            }
            Ok(true)
        })
    };
    let secs = t0.elapsed().as_secs_f64();
    match result {
        Ok(ok) => {
            eprintln!("time: {secs:.1} s");
            if ok {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            }
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(a: &[&str]) -> Vec<String> {
        a.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn no_arguments_asks_for_help() {
        assert_eq!(parse(&[]).err().as_deref(), Some(""));
        assert_eq!(
            parse(&args(&["reproduce", "--help"])).err().as_deref(),
            Some("")
        );
    }

    #[test]
    fn options_are_parsed() {
        let a = parse(&args(&["reproduce", "--out", "x/y", "--quick"])).unwrap();
        assert_eq!(a.out, PathBuf::from("x/y"));
        assert!(a.quick && !a.check && !a.update_docs);
        let a = parse(&args(&["reproduce", "--check"])).unwrap();
        assert!(a.check && !a.quick);
        assert!(a.out.ends_with("target/reproduce"));
    }

    #[test]
    fn bad_arguments_are_errors_with_a_message() {
        let e = parse(&args(&["reproduce", "--fast"])).unwrap_err();
        assert!(e.contains("unknown option `--fast`"), "{e}");
        let e = parse(&args(&["build"])).unwrap_err();
        assert!(e.contains("unknown command `build`"), "{e}");
        let e = parse(&args(&["reproduce", "--out"])).unwrap_err();
        assert!(e.contains("--out needs a directory"), "{e}");
        let e = parse(&args(&["reproduce", "--out", "--quick"])).unwrap_err();
        assert!(e.contains("--out needs a directory"), "{e}");
        let e = parse(&args(&["reproduce", "--check", "--quick"])).unwrap_err();
        assert!(e.contains("--check"), "{e}");
        let e = parse(&args(&["reproduce", "--quick", "--update-docs"])).unwrap_err();
        assert!(e.contains("--update-docs"), "{e}");
        let e = parse(&args(&["reproduce", "--check", "--update-docs"])).unwrap_err();
        assert!(e.contains("use one of them"), "{e}");
        let e = parse(&args(&["reproduce", "--root"])).unwrap_err();
        assert!(e.contains("--root needs a directory"), "{e}");
    }

    #[test]
    fn a_quick_check_needs_a_root() {
        let a = parse(&args(&["reproduce", "--check", "--quick", "--root", "t"])).unwrap();
        assert!(a.check && a.quick && a.root == Some(PathBuf::from("t")));
    }
}
