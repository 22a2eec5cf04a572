//! The `janssen` command line: parse, dispatch, print. No physics here: every subcommand in
//! `cli/` calls the library (`janssen::…`).

// The doc comments in `cli` are clap's `--help` text, where `[σ]` and `<D>` are literal text.
#[allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]
mod cli;

use clap::Parser;

fn main() {
    let cli = cli::Cli::parse();
    if let Err(e) = cli::run(cli) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
