//! The `railwear` binary: parses the command line, runs the command, maps errors to exit
//! codes (0 ok, 1 user error — including a malformed command line —, 2 internal error). A
//! panic is a bug and exits with 2.

use clap::Parser;
use railwear::cli::{run, Cli};

fn main() {
    std::panic::set_hook(Box::new(|info| {
        // A reader that stopped reading (`railwear … | head`) is not an error of ours.
        if info.to_string().contains("Broken pipe") {
            std::process::exit(0);
        }
        eprintln!("internal error (please report): {info}");
        std::process::exit(2);
    }));
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            // --help and --version are successes; anything else is a user error.
            let code = if err.use_stderr() { 1 } else { 0 };
            let _ = err.print();
            std::process::exit(code);
        }
    };
    if let Err(err) = run(cli) {
        eprintln!("{err}");
        std::process::exit(err.exit_code());
    }
}
