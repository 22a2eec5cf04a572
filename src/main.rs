//! The `janssen` command line: parse, dispatch, print. No physics here.

use clap::Parser;

fn main() {
    let cli = janssen::cli::Cli::parse();
    if let Err(e) = janssen::cli::run(cli) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
