//! The `janssen` command line: parse, dispatch, print. No physics here: every subcommand in
//! `cli/` calls the library (`janssen::…`).

mod cli;

use clap::Parser;

fn main() {
    let cli = cli::Cli::parse();
    if let Err(e) = cli::run(cli) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
